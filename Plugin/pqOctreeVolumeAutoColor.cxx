// SPDX-License-Identifier: BSD-3-Clause
#include "pqOctreeVolumeAutoColor.h"

#include "pqApplicationCore.h"
#include "pqRepresentation.h"
#include "pqServerManagerModel.h"
#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkDataObject.h"
#include "vtkNew.h"
#include "vtkSMArrayListDomain.h"
#include "vtkSMPVRepresentationProxy.h"
#include "vtkSMProperty.h"
#include "vtkSMPropertyHelper.h"

#include <cstring>

namespace
{
// Called when a representation's "Representation" property changes; client data: the proxy.
void OnRepresentationType(vtkObject*, unsigned long, void* clientData, void*)
{
  auto* proxy = static_cast<vtkSMPVRepresentationProxy*>(clientData);
  const char* type = vtkSMPropertyHelper(proxy, "Representation").GetAsString();
  if (!type || std::strcmp(type, "Octree Volume") != 0 || proxy->GetUsingScalarColoring())
  {
    return;
  }
  vtkSMProperty* colorArray = proxy->GetProperty("ColorArrayName");
  auto* domain = colorArray ? colorArray->FindDomain<vtkSMArrayListDomain>() : nullptr;
  if (!domain || domain->GetNumberOfStrings() == 0)
  {
    return;
  }
  unsigned int index = 0;
  for (unsigned int i = 0; i < domain->GetNumberOfStrings(); ++i)
  {
    if (domain->GetFieldAssociation(i) == vtkDataObject::POINT)
    {
      index = i;
      break;
    }
  }
  if (proxy->SetScalarColoring(domain->GetString(index), domain->GetFieldAssociation(index)))
  {
    proxy->RescaleTransferFunctionToDataRange(true);
  }
}
} // namespace

//------------------------------------------------------------------------------
pqOctreeVolumeAutoColor::pqOctreeVolumeAutoColor(QObject* p)
  : Superclass(p)
{
}

//------------------------------------------------------------------------------
pqOctreeVolumeAutoColor::~pqOctreeVolumeAutoColor() = default;

//------------------------------------------------------------------------------
void pqOctreeVolumeAutoColor::startup()
{
  pqServerManagerModel* model = pqApplicationCore::instance()->getServerManagerModel();
  QObject::connect(model, &pqServerManagerModel::representationAdded, this,
    &pqOctreeVolumeAutoColor::onRepresentationAdded);
  for (pqRepresentation* rep : model->findItems<pqRepresentation*>())
  {
    this->onRepresentationAdded(rep);
  }
}

//------------------------------------------------------------------------------
void pqOctreeVolumeAutoColor::shutdown() {}

//------------------------------------------------------------------------------
void pqOctreeVolumeAutoColor::onRepresentationAdded(pqRepresentation* rep)
{
  auto* proxy = rep ? vtkSMPVRepresentationProxy::SafeDownCast(rep->getProxy()) : nullptr;
  vtkSMProperty* type = proxy ? proxy->GetProperty("Representation") : nullptr;
  if (!type)
  {
    return;
  }
  vtkNew<vtkCallbackCommand> callback;
  callback->SetCallback(&OnRepresentationType);
  callback->SetClientData(proxy);
  // The property belongs to the proxy, so the observer lives exactly as long as the proxy.
  type->AddObserver(vtkCommand::ModifiedEvent, callback);
}
