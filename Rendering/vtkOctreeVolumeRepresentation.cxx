// SPDX-License-Identifier: BSD-3-Clause
#include "vtkOctreeVolumeRepresentation.h"

#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkObjectFactory.h"
#include "vtkOctreeVolumeMapper.h"
#include "vtkPVLODVolume.h"
#include "vtkPVRenderView.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkVolumeProperty.h"

#include <string>

vtkStandardNewMacro(vtkOctreeVolumeRepresentation);

namespace
{
// Bad input the mapper never sees, so would show nothing without a word: ParaView's
// vtkPVLODVolume skips a volume whose mapper finds no vtkDataArray to render (a colour array
// that is not numeric, such as a vtkStringArray), and the renderer culls a volume without
// bounds (an extent empty along some axis). Returns the message for it, or "".
std::string CheckInput(vtkImageData* image, const char* name, int association)
{
  const int* e = image->GetExtent();
  const bool empty[3] = { e[0] > e[1], e[2] > e[3], e[4] > e[5] };
  if ((empty[0] || empty[1] || empty[2]) && !(empty[0] && empty[1] && empty[2]))
  {
    // (Empty along every axis is "no data here": the client, a rank without a piece.)
    const int a = empty[0] ? 0 : (empty[1] ? 1 : 2);
    return "the input image has no points: its extent (" + std::to_string(e[0]) + ", " +
      std::to_string(e[1]) + ", " + std::to_string(e[2]) + ", " + std::to_string(e[3]) + ", " +
      std::to_string(e[4]) + ", " + std::to_string(e[5]) + ") is empty along " + "xyz"[a];
  }
  if (!name || !name[0])
  {
    return std::string();
  }
  vtkDataSetAttributes* data = nullptr;
  const char* where = "";
  if (association == vtkDataObject::FIELD_ASSOCIATION_POINTS)
  {
    data = image->GetPointData();
    where = "point";
  }
  else if (association == vtkDataObject::FIELD_ASSOCIATION_CELLS)
  {
    data = image->GetCellData();
    where = "cell";
  }
  vtkAbstractArray* array = data ? data->GetAbstractArray(name) : nullptr;
  if (!array || vtkArrayDownCast<vtkDataArray>(array))
  {
    return std::string(); // absent (ParaView hides the volume then) or numeric: the mapper's job
  }
  return std::string(where) + " array '" + name + "' is a " + array->GetClassName() + " of " +
    array->GetDataTypeAsString() + ", not numeric: it cannot be rendered";
}
} // namespace

//------------------------------------------------------------------------------
vtkOctreeVolumeRepresentation::vtkOctreeVolumeRepresentation()
{
  vtkNew<vtkOctreeVolumeMapper> mapper;
  this->OctreeMapper = mapper;
  this->VolumeMapper = mapper;
  this->Actor->SetMapper(this->VolumeMapper);
}

//------------------------------------------------------------------------------
vtkOctreeVolumeRepresentation::~vtkOctreeVolumeRepresentation() = default;

//------------------------------------------------------------------------------
void vtkOctreeVolumeRepresentation::SetSampleDistance(double v)
{
  this->OctreeMapper->SetSampleDistance(v);
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeRepresentation::SetCompositingMode(int v)
{
  if (v != this->OctreeMapper->GetCompositingMode())
  {
    this->OctreeMapper->SetCompositingMode(v);
    // The compositing across ranks (ordered vs depth) follows the mode: ask for an update.
    this->MarkModified();
  }
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeRepresentation::SetEarlyTerminationOpacity(double v)
{
  this->OctreeMapper->SetEarlyTerminationOpacity(v);
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeRepresentation::SetFirstHitOpacityThreshold(double v)
{
  this->OctreeMapper->SetFirstHitOpacityThreshold(v);
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeRepresentation::SetNumberOfThreads(int v)
{
  this->OctreeMapper->SetNumberOfThreads(v);
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeRepresentation::SetInteractiveImageSampleDistance(double v)
{
  this->OctreeMapper->SetInteractiveImageSampleDistance(v);
}

//------------------------------------------------------------------------------
int vtkOctreeVolumeRepresentation::ProcessViewRequest(
  vtkInformationRequestKey* request_type, vtkInformation* inInfo, vtkInformation* outInfo)
{
  if (!this->Superclass::ProcessViewRequest(request_type, inInfo, outInfo))
  {
    return 0;
  }
  if (request_type == vtkPVView::REQUEST_UPDATE() &&
    this->OctreeMapper->GetCompositingMode() == vtkOctreeVolumeMapper::FirstHit)
  {
    // Opaque first hits carry their true depth: IceT's Z-buffer compositing merges them with
    // every other rank's pieces and geometry, whatever the overlap.
    outInfo->Remove(vtkPVRenderView::NEED_ORDERED_COMPOSITING());
    vtkPVRenderView::SetOrderedCompositingConfiguration(inInfo, this, 0);
  }
  return 1;
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeRepresentation::UpdateMapperParameters()
{
  this->Superclass::UpdateMapperParameters();

  // Every rank samples on the whole dataset's grid, so the ordered composite of the pieces
  // equals the one-rank image.
  if (vtkImageData* piece = vtkImageData::SafeDownCast(this->Cache))
  {
    const int* e = this->WholeExtent;
    if (e[0] <= e[1] && e[2] <= e[3] && e[4] <= e[5])
    {
      double origin[3], spacing[3], bounds[6];
      piece->GetOrigin(origin);
      piece->GetSpacing(spacing);
      for (int q = 0; q < 6; ++q)
      {
        bounds[q] = origin[q / 2] + spacing[q / 2] * e[q];
      }
      this->OctreeMapper->SetSampleGridBounds(bounds);
    }
  }

  vtkInformation* info = this->GetInputArrayInformation(0);
  const char* name = (info && info->Has(vtkDataObject::FIELD_NAME()))
    ? info->Get(vtkDataObject::FIELD_NAME())
    : nullptr;
  if (vtkImageData* image = vtkImageData::SafeDownCast(this->Cache))
  {
    const std::string bad = CheckInput(image, name,
      (info && info->Has(vtkDataObject::FIELD_ASSOCIATION()))
        ? info->Get(vtkDataObject::FIELD_ASSOCIATION())
        : vtkDataObject::FIELD_ASSOCIATION_POINTS);
    if (!bad.empty() && bad != this->LastInputError)
    {
      vtkErrorMacro(<< bad); // once, not every frame
    }
    this->LastInputError = bad;
  }
  if (name && name[0])
  {
    return;
  }
  // No colour array chosen (ParaView picks one only for the type named "Volume"): fall back to
  // the data's own scalars so that the volume shows at once.
  vtkImageData* image = vtkImageData::SafeDownCast(this->Cache);
  if (!image)
  {
    return;
  }
  vtkDataArray* array = image->GetPointData()->GetScalars();
  bool cells = false;
  for (int pass = 0; pass < 2 && !array; ++pass)
  {
    vtkDataSetAttributes* attributes = pass == 0
      ? static_cast<vtkDataSetAttributes*>(image->GetPointData())
      : static_cast<vtkDataSetAttributes*>(image->GetCellData());
    for (int i = 0; i < attributes->GetNumberOfArrays() && !array; ++i)
    {
      vtkDataArray* a = attributes->GetArray(i);
      if (a && a->GetNumberOfComponents() == 1 && a->GetName())
      {
        array = a;
        cells = pass == 1;
      }
    }
  }
  if (!array || !array->GetName())
  {
    return;
  }
  this->VolumeMapper->SelectScalarArray(array->GetName());
  this->VolumeMapper->SetScalarMode(
    cells ? VTK_SCALAR_MODE_USE_CELL_FIELD_DATA : VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
  double range[2];
  array->GetRange(range, 0);
  if (!(range[1] > range[0]))
  {
    range[1] = range[0] + 1;
  }
  this->FallbackColor->RemoveAllPoints();
  this->FallbackColor->AddRGBPoint(range[0], 0.23, 0.30, 0.75);
  this->FallbackColor->AddRGBPoint(0.5 * (range[0] + range[1]), 0.87, 0.87, 0.87);
  this->FallbackColor->AddRGBPoint(range[1], 0.71, 0.02, 0.15);
  this->FallbackOpacity->RemoveAllPoints();
  this->FallbackOpacity->AddPoint(range[0], 0.0);
  this->FallbackOpacity->AddPoint(range[1], 1.0);
  this->Property->SetColor(this->FallbackColor);
  this->Property->SetScalarOpacity(this->FallbackOpacity);
  this->Property->SetIndependentComponents(true);
  this->Actor->SetVisibility(this->GetVisibility());
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "OctreeMapper: " << this->OctreeMapper << "\n";
}
