// SPDX-License-Identifier: BSD-3-Clause
#include "pqOctreeVolumePanelHints.h"

#include "pqApplicationCore.h"
#include "pqRepresentation.h"
#include "pqServerManagerModel.h"
#include "vtkNew.h"
#include "vtkPVXMLElement.h"
#include "vtkSMProperty.h"
#include "vtkSMPropertyGroup.h"
#include "vtkSMProxy.h"
#include "vtkSmartPointer.h"

#include <cstring>

namespace
{
const char* const OctreeVolumeType = "Octree Volume";

// Properties of "Volume" that vtkOctreeVolumeMapper and vtkOctreeVolumeRepresentation do not
// draw (each is warned about when set): hidden while the Representation is "Octree Volume".
const char* const IgnoredProperties[] = {
  "VolumeRenderingMode", // vtkSmartVolumeMapper
  "GlobalIlluminationReach", "VolumetricScatteringBlending", "VolumeAnisotropy", // GPU mapper
  "BlendMode", "IsosurfaceValues", "SliceFunction" // only Composite is drawn
};

// A GenericDecorator on the Representation property.
vtkSmartPointer<vtkPVXMLElement> NewRepresentationDecorator(const char* value, bool inverse)
{
  vtkNew<vtkPVXMLElement> decorator;
  decorator->SetName("PropertyWidgetDecorator");
  decorator->SetAttribute("type", "GenericDecorator");
  decorator->SetAttribute("mode", "visibility");
  decorator->SetAttribute("property", "Representation");
  decorator->SetAttribute("value", value);
  if (inverse)
  {
    decorator->SetAttribute("inverse", "1");
  }
  return decorator.GetPointer();
}

// Whether `e` is a GenericDecorator on the Representation property for `value` (inverted or not).
bool IsRepresentationDecorator(vtkPVXMLElement* e, const char* value, bool inverse = false)
{
  const char* name = e->GetName();
  const char* property = e->GetAttribute("property");
  const char* v = e->GetAttribute("value");
  const char* inv = e->GetAttribute("inverse");
  const bool inverted = inv && std::strcmp(inv, "1") == 0;
  return name && std::strcmp(name, "PropertyWidgetDecorator") == 0 && property && v &&
    std::strcmp(property, "Representation") == 0 && std::strcmp(v, value) == 0 &&
    inverted == inverse;
}

// Under `parent` (a copy of a group's hints), next to every decorator that shows for
// Representation "Volume", adds one for "Octree Volume": inside an <Expression type="or"> a
// sibling, elsewhere (a decorator of its own) an "or" of the two. Returns whether it changed
// anything.
bool AddOctreeVolumeWhereVolume(vtkPVXMLElement* parent)
{
  bool changed = false;
  const bool inOr = parent->GetName() && std::strcmp(parent->GetName(), "Expression") == 0 &&
    parent->GetAttribute("type") && std::strcmp(parent->GetAttribute("type"), "or") == 0;
  bool hasVolume = false;
  bool hasOctree = false;
  for (unsigned int i = 0; i < parent->GetNumberOfNestedElements(); ++i)
  {
    vtkPVXMLElement* child = parent->GetNestedElement(i);
    if (IsRepresentationDecorator(child, "Volume"))
    {
      hasVolume = true;
      if (!inOr)
      {
        // Replace it by <CompositeDecorator><Expression type="or">Volume, Octree Volume.
        vtkNew<vtkPVXMLElement> composite;
        composite->SetName("PropertyWidgetDecorator");
        composite->SetAttribute("type", "CompositeDecorator");
        vtkNew<vtkPVXMLElement> expression;
        expression->SetName("Expression");
        expression->SetAttribute("type", "or");
        vtkNew<vtkPVXMLElement> volume;
        child->CopyTo(volume);
        expression->AddNestedElement(volume);
        expression->AddNestedElement(NewRepresentationDecorator(OctreeVolumeType, false));
        composite->AddNestedElement(expression);
        parent->RemoveNestedElement(child);
        parent->AddNestedElement(composite);
        changed = true;
        --i;
      }
    }
    else if (IsRepresentationDecorator(child, OctreeVolumeType))
    {
      hasOctree = true;
    }
    else if (AddOctreeVolumeWhereVolume(child))
    {
      changed = true;
    }
  }
  if (inOr && hasVolume && !hasOctree)
  {
    parent->AddNestedElement(NewRepresentationDecorator(OctreeVolumeType, false));
    changed = true;
  }
  return changed;
}
} // namespace

//------------------------------------------------------------------------------
pqOctreeVolumePanelHints::pqOctreeVolumePanelHints(QObject* p)
  : Superclass(p)
{
}

//------------------------------------------------------------------------------
pqOctreeVolumePanelHints::~pqOctreeVolumePanelHints() = default;

//------------------------------------------------------------------------------
void pqOctreeVolumePanelHints::startup()
{
  pqServerManagerModel* model = pqApplicationCore::instance()->getServerManagerModel();
  // preRepresentationAdded: before anything (the Properties panel included) sees the new
  // representation, so the panel reads the edited hints when it first builds its widgets.
  QObject::connect(model, &pqServerManagerModel::preRepresentationAdded, this,
    &pqOctreeVolumePanelHints::onRepresentationAdded);
  for (pqRepresentation* rep : model->findItems<pqRepresentation*>())
  {
    this->onRepresentationAdded(rep);
  }
}

//------------------------------------------------------------------------------
void pqOctreeVolumePanelHints::shutdown() {}

//------------------------------------------------------------------------------
void pqOctreeVolumePanelHints::onRepresentationAdded(pqRepresentation* rep)
{
  if (rep)
  {
    pqOctreeVolumePanelHints::UpdateHints(rep->getProxy());
  }
}

//------------------------------------------------------------------------------
void pqOctreeVolumePanelHints::UpdateHints(vtkSMProxy* proxy)
{
  // Representation proxies that offer "Octree Volume" are those our XML's Extension gave the
  // property group labelled "Octree Volume" (vtkSMProxy::GetSubProxy is not public).
  bool ours = false;
  for (size_t g = 0; proxy && g < proxy->GetNumberOfPropertyGroups(); ++g)
  {
    const char* label = proxy->GetPropertyGroup(g)->GetXMLLabel();
    ours |= label && std::strcmp(label, OctreeVolumeType) == 0;
  }
  if (!ours || !proxy->GetProperty("Representation"))
  {
    return;
  }

  // Groups: the hints element may be shared with the proxy definition, so edit a copy and give
  // it to this proxy's group only.
  for (size_t g = 0; g < proxy->GetNumberOfPropertyGroups(); ++g)
  {
    vtkSMPropertyGroup* group = proxy->GetPropertyGroup(g);
    if (!group || !group->GetHints())
    {
      continue;
    }
    vtkNew<vtkPVXMLElement> hints;
    group->GetHints()->CopyTo(hints);
    if (AddOctreeVolumeWhereVolume(hints))
    {
      group->SetHints(hints);
    }
  }

  // Properties "Octree Volume" does not draw.
  for (const char* name : IgnoredProperties)
  {
    vtkSMProperty* property = proxy->GetProperty(name);
    if (!property)
    {
      continue;
    }
    vtkNew<vtkPVXMLElement> hints;
    if (property->GetHints())
    {
      property->GetHints()->CopyTo(hints);
    }
    else
    {
      hints->SetName("Hints");
    }
    bool present = false;
    for (unsigned int i = 0; i < hints->GetNumberOfNestedElements(); ++i)
    {
      present |= IsRepresentationDecorator(hints->GetNestedElement(i), OctreeVolumeType, true);
    }
    if (!present)
    {
      hints->AddNestedElement(NewRepresentationDecorator(OctreeVolumeType, true));
      property->SetHints(hints);
    }
  }
}
