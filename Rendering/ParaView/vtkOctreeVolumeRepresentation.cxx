// SPDX-License-Identifier: BSD-3-Clause
#include "vtkOctreeVolumeRepresentation.h"

#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMath.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkOctreeVolumeMapper.h"
#include "vtkOctreeVolumeReplicationLayout.h"
#include "vtkPVLODVolume.h"
#include "vtkPVRenderView.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <string>

vtkStandardNewMacro(vtkOctreeVolumeRepresentation);

namespace
{
using SDDP = vtkStreamingDemandDrivenPipeline;
using Layout = vtkOctreeVolumeReplicationLayout;

// The colour array chosen for the representation (name, association), if any.
const char* ChosenArray(vtkInformation* info, int& association)
{
  association = (info && info->Has(vtkDataObject::FIELD_ASSOCIATION()))
    ? info->Get(vtkDataObject::FIELD_ASSOCIATION())
    : vtkDataObject::FIELD_ASSOCIATION_POINTS;
  const char* name = (info && info->Has(vtkDataObject::FIELD_NAME()))
    ? info->Get(vtkDataObject::FIELD_NAME())
    : nullptr;
  return name && name[0] ? name : nullptr;
}

// What to render when no colour array is chosen (ParaView picks one only for the type named
// "Volume"): the active point scalars, else the first named one-component point array, else cell
// array.
vtkDataArray* FallbackArray(vtkImageData* image, bool& cells)
{
  cells = false;
  if (vtkDataArray* scalars = image->GetPointData()->GetScalars())
  {
    return scalars->GetName() ? scalars : nullptr;
  }
  for (int pass = 0; pass < 2; ++pass)
  {
    vtkDataSetAttributes* attributes = pass == 0
      ? static_cast<vtkDataSetAttributes*>(image->GetPointData())
      : static_cast<vtkDataSetAttributes*>(image->GetCellData());
    for (int i = 0; i < attributes->GetNumberOfArrays(); ++i)
    {
      vtkDataArray* a = attributes->GetArray(i);
      if (a && a->GetNumberOfComponents() == 1 && a->GetName())
      {
        cells = pass == 1;
        return a;
      }
    }
  }
  return nullptr;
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
void vtkOctreeVolumeRepresentation::SetPreIntegration(int v)
{
  this->OctreeMapper->SetPreIntegration(v != 0);
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeRepresentation::SetAdaptiveSteps(int v)
{
  this->OctreeMapper->SetAdaptiveSteps(v != 0);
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
void vtkOctreeVolumeRepresentation::SetReplicationGroupSize(int v)
{
  v = std::min(std::max(v, 0), 65536);
  if (v != this->ReplicationGroupSize)
  {
    this->ReplicationGroupSize = v;
    this->AutoPhase = 0;
    this->Modified();
    this->MarkModified(); // the input must deliver another piece
  }
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeRepresentation::SetLayout(int rank, const std::vector<int>& members)
{
  const Layout::Place place = Layout::Locate(rank, members);
  this->NumberOfGroups = place.NumberOfGroups;
  this->Group = place.Group;
  this->GroupMembers = place.GroupMembers;
  this->GroupMember = place.GroupMember;
}

//------------------------------------------------------------------------------
bool vtkOctreeVolumeRepresentation::SelectMapperArray(vtkImageData* image)
{
  int association;
  if (const char* name = ChosenArray(this->GetInputArrayInformation(0), association))
  {
    this->VolumeMapper->SelectScalarArray(name);
    this->VolumeMapper->SetScalarMode(association == vtkDataObject::FIELD_ASSOCIATION_CELLS
        ? VTK_SCALAR_MODE_USE_CELL_FIELD_DATA
        : VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
    return true;
  }
  bool cells = false;
  vtkDataArray* array = image ? FallbackArray(image, cells) : nullptr;
  if (!array)
  {
    return false;
  }
  this->VolumeMapper->SelectScalarArray(array->GetName());
  this->VolumeMapper->SetScalarMode(
    cells ? VTK_SCALAR_MODE_USE_CELL_FIELD_DATA : VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
  return true;
}

//------------------------------------------------------------------------------
double vtkOctreeVolumeRepresentation::EstimateCost(vtkDataObject* input)
{
  vtkImageData* image = vtkImageData::SafeDownCast(input);
  if (!image || !this->SelectMapperArray(image))
  {
    return 0;
  }
  // The octree's own count (the same rule that decides what a ray skips), built on this piece
  // with the current transfer function.
  const vtkIdType cells = this->OctreeMapper->CountNonEmptyCells(image, this->Property);
  return cells > 0 ? double(cells) : 0.0;
}

//------------------------------------------------------------------------------
bool vtkOctreeVolumeRepresentation::ComputeContentLayout(
  vtkInformation* inInfo, vtkDataObject* input)
{
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  const int ranks = controller->GetNumberOfProcesses();
  const int rank = controller->GetLocalProcessId();
  // Every rank's cost and extent (an empty extent where it has no image).
  double local[7] = { this->EstimateCost(input), 0, -1, 0, -1, 0, -1 };
  if (vtkImageData* image = vtkImageData::SafeDownCast(input))
  {
    const int* e = image->GetExtent();
    std::copy(e, e + 6, local + 1);
  }
  std::vector<double> all(7 * static_cast<std::size_t>(ranks));
  if (!controller->AllGather(local, all.data(), 7))
  {
    return false;
  }
  if (!inInfo->Has(SDDP::WHOLE_EXTENT()))
  {
    return false;
  }
  int whole[6];
  inInfo->Get(SDDP::WHOLE_EXTENT(), whole);
  std::vector<Layout::RankCost> measured(static_cast<std::size_t>(ranks));
  for (int r = 0; r < ranks; ++r)
  {
    measured[r].Cost = all[7 * r];
    for (int q = 0; q < 6; ++q)
    {
      measured[r].Extent[q] = static_cast<int>(all[7 * r + 1 + q]);
    }
  }
  this->SetLayout(rank, Layout::ContentGroups(ranks, measured, whole));
  return true;
}

//------------------------------------------------------------------------------
int vtkOctreeVolumeRepresentation::RequestUpdateExtent(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  if (!this->Superclass::RequestUpdateExtent(request, inputVector, outputVector))
  {
    return 0;
  }
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  const int ranks = controller ? controller->GetNumberOfProcesses() : 1;
  const int rank = controller ? controller->GetLocalProcessId() : 0;
  if (ranks <= 1 || this->ReplicationGroupSize == 1 ||
    (this->ReplicationGroupSize == 0 && this->AutoPhase != 2))
  {
    // One piece per rank (also the measuring pass of the automatic mode).
    this->NumberOfGroups = ranks;
    this->Group = rank;
    this->GroupMembers = 1;
    this->GroupMember = 0;
    this->AutoPhase = this->ReplicationGroupSize == 0 && ranks > 1 ? 1 : 0;
    return 1;
  }
  if (this->ReplicationGroupSize > 0)
  {
    this->SetLayout(rank, Layout::FixedGroups(ranks, this->ReplicationGroupSize));
  }
  for (int kk = 0; kk < inputVector[0]->GetNumberOfInformationObjects(); ++kk)
  {
    vtkInformation* info = inputVector[0]->GetInformationObject(kk);
    info->Set(SDDP::UPDATE_PIECE_NUMBER(), this->Group);
    info->Set(SDDP::UPDATE_NUMBER_OF_PIECES(), this->NumberOfGroups);
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkOctreeVolumeRepresentation::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  if (this->AutoPhase == 1 && inputVector[0]->GetNumberOfInformationObjects() == 1)
  {
    // Measured: choose the layout on every rank alike, then run again for the sub-volume.
    vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
    if (this->ComputeContentLayout(inInfo, vtkDataObject::GetData(inInfo)))
    {
      this->AutoPhase = 2;
      request->Set(SDDP::CONTINUE_EXECUTING(), 1);
      return 1;
    }
    this->AutoPhase = 0;
  }
  else if (this->AutoPhase == 2)
  {
    // The executive sets the flag again for the continued pass: this one is the last.
    request->Remove(SDDP::CONTINUE_EXECUTING());
    this->AutoPhase = 0;
  }
  return this->Superclass::RequestData(request, inputVector, outputVector);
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
  else if (request_type == vtkPVView::REQUEST_UPDATE() && this->GroupMembers > 1 &&
    vtkMath::AreBoundsInitialized(this->DataBounds))
  {
    // The members of a group report the same box: on a dyadic grid, so that the view's
    // visibility sort handles identical boxes (see vtkOctreeVolumeReplicationLayout).
    double whole[6], bounds[6];
    std::copy(this->DataBounds, this->DataBounds + 6, bounds);
    if (this->GetWholeBounds(whole))
    {
      Layout::SnapBoundsToDyadicGrid(bounds, whole);
      vtkPVRenderView::SetGeometryBounds(inInfo, this, bounds);
    }
  }
  return 1;
}

//------------------------------------------------------------------------------
bool vtkOctreeVolumeRepresentation::GetWholeBounds(double bounds[6])
{
  vtkImageData* piece = vtkImageData::SafeDownCast(this->Cache);
  const int* e = this->WholeExtent;
  if (!piece || !(e[0] <= e[1] && e[2] <= e[3] && e[4] <= e[5]))
  {
    return false;
  }
  double origin[3], spacing[3];
  piece->GetOrigin(origin);
  piece->GetSpacing(spacing);
  for (int q = 0; q < 6; ++q)
  {
    bounds[q] = origin[q / 2] + spacing[q / 2] * e[q];
  }
  return true;
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeRepresentation::UpdateMapperParameters()
{
  this->Superclass::UpdateMapperParameters();

  // Every rank samples on the whole dataset's grid, so the ordered composite of the pieces
  // equals the one-rank image.
  double whole[6];
  if (this->GetWholeBounds(whole))
  {
    this->OctreeMapper->SetSampleGridBounds(whole);
  }
  // A replication group's members split the image; in the translucent modes each also clears
  // the other members' pixels of any geometry the view copied to every member.
  this->OctreeMapper->SetNumberOfImageParts(this->GroupMembers);
  this->OctreeMapper->SetImagePart(this->GroupMember);
  this->OctreeMapper->SetClearOtherImageParts(this->GroupMembers > 1 &&
    this->OctreeMapper->GetCompositingMode() != vtkOctreeVolumeMapper::FirstHit);

  vtkImageData* image = vtkImageData::SafeDownCast(this->Cache);
  int association;
  const char* name = ChosenArray(this->GetInputArrayInformation(0), association);
  if (image)
  {
    // Input the mapper is never called for (ParaView skips such a volume) would show nothing
    // without a word: report it here, once, with the mapper's message.
    const std::string bad = vtkOctreeVolumeMapper::DescribeInputProblem(image, name, association);
    if (!bad.empty() && bad != this->LastInputError)
    {
      vtkErrorMacro(<< bad);
    }
    this->LastInputError = bad;
  }
  if (name || !image || !this->SelectMapperArray(image))
  {
    return;
  }
  // No colour array chosen (ParaView picks one only for the type named "Volume"): the fallback
  // array with a default colour and opacity ramp over its range, so that the volume shows at once.
  bool cells = false;
  vtkDataArray* array = FallbackArray(image, cells);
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
  os << indent << "ReplicationGroupSize: " << this->ReplicationGroupSize << "\n";
  os << indent << "NumberOfGroups: " << this->NumberOfGroups << " Group: " << this->Group
     << " GroupMembers: " << this->GroupMembers << " GroupMember: " << this->GroupMember << "\n";
}
