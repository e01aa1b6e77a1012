// SPDX-License-Identifier: BSD-3-Clause
#include "vtkOctreeVolumeRepresentation.h"

#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkCommunicator.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataArray.h"
#include "vtkDataObjectTree.h"
#include "vtkGhostCellsGenerator.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMath.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkOctreeVolumeCompositor.h"
#include "vtkOctreeVolumeMapper.h"
#include "vtkOctreeVolumeReplicationLayout.h"
#include "vtkPVLODVolume.h"
#include "vtkPVRenderView.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRemotingCoreConfiguration.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStructuredData.h"
#include "vtkUnsignedCharArray.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <string>

vtkStandardNewMacro(vtkOctreeVolumeRepresentation);

namespace
{
using SDDP = vtkStreamingDemandDrivenPipeline;
using Layout = vtkOctreeVolumeReplicationLayout;

// lo[i] and hi[i] become the minimum and maximum over every rank's (collective where there are
// several ranks).
void ReduceOverRanks(double* lo, double* hi, int n)
{
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  if (!controller || controller->GetNumberOfProcesses() <= 1)
  {
    return;
  }
  std::vector<double> all(static_cast<std::size_t>(n));
  controller->AllReduce(lo, all.data(), n, vtkCommunicator::MIN_OP);
  std::copy(all.begin(), all.end(), lo);
  controller->AllReduce(hi, all.data(), n, vtkCommunicator::MAX_OP);
  std::copy(all.begin(), all.end(), hi);
}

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
// One layer of ghost points around each piece: the neighbour's boundary values, so that the
// gradients of shading and gradient opacity at a piece's faces (central differences one voxel
// apart) are those of the whole dataset, not one-sided. Interpolation alone needs none (pieces
// share their boundary points), which is why only shaded images showed seams. The shortened
// steps' figures need one layer unlit and two shaded (ov::StepField::BuildPart).
void RequestGhostLevel(vtkInformationVector* inputs, int wanted)
{
  for (int kk = 0; kk < inputs->GetNumberOfInformationObjects(); ++kk)
  {
    vtkInformation* info = inputs->GetInformationObject(kk);
    const int pieces =
      info->Has(SDDP::UPDATE_NUMBER_OF_PIECES()) ? info->Get(SDDP::UPDATE_NUMBER_OF_PIECES()) : 1;
    const int levels = info->Has(SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS())
      ? info->Get(SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS())
      : 0;
    if (pieces > 1 && levels < wanted)
    {
      info->Set(SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS(), wanted);
    }
  }
}

// The point extent of the cells not marked as duplicates (ghosts), or the whole extent.
void NonGhostExtent(vtkImageData* image, int extent[6])
{
  image->GetExtent(extent);
  vtkUnsignedCharArray* ghosts = image->GetCellGhostArray();
  if (!ghosts || image->GetNumberOfCells() != ghosts->GetNumberOfTuples())
  {
    return;
  }
  int cells[6];
  vtkStructuredData::GetCellExtentFromPointExtent(extent, cells);
  int lo[3] = { cells[1] + 1, cells[3] + 1, cells[5] + 1 },
      hi[3] = { cells[0] - 1, cells[2] - 1, cells[4] - 1 };
  const vtkIdType n = ghosts->GetNumberOfTuples();
  for (vtkIdType id = 0; id < n; ++id)
  {
    if ((ghosts->GetValue(id) & vtkDataSetAttributes::DUPLICATECELL) == 0)
    {
      int ijk[3];
      vtkStructuredData::ComputeCellStructuredCoordsForExtent(id, extent, ijk);
      for (int a = 0; a < 3; ++a)
      {
        lo[a] = std::min(lo[a], ijk[a]);
        hi[a] = std::max(hi[a], ijk[a]);
      }
    }
  }
  for (int a = 0; a < 3; ++a)
  {
    if (lo[a] <= hi[a] && extent[2 * a] < extent[2 * a + 1])
    {
      extent[2 * a] = lo[a];
      extent[2 * a + 1] = hi[a] + 1;
    }
  }
}
} // namespace

//------------------------------------------------------------------------------
vtkOctreeVolumeRepresentation::vtkOctreeVolumeRepresentation()
{
  vtkNew<vtkOctreeVolumeMapper> mapper;
  this->OctreeMapper = mapper;
  // Multiblock leaves keep fixed steps here, on one rank as on many (ranks holding some of the
  // leaves have no ghost layers from the others'), so that the image does not depend on the
  // number of ranks; image data's pieces take the whole's steps (GatherPieceSteps).
  mapper->LeafAdaptiveStepsOff();
  this->VolumeMapper = mapper;
  this->Actor->SetMapper(this->VolumeMapper);
  this->Compositor = vtkSmartPointer<vtkOctreeVolumeCompositor>::New();
  this->Compositor->SetMapper(mapper);
  this->Compositor->SetVolume(this->Actor);
}

//------------------------------------------------------------------------------
vtkOctreeVolumeRepresentation::~vtkOctreeVolumeRepresentation()
{
  this->Compositor->SetView(nullptr);
}

//------------------------------------------------------------------------------
vtkOctreeVolumeCompositor* vtkOctreeVolumeRepresentation::GetCompositor()
{
  return this->Compositor;
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeRepresentation::SetExactParallelCompositing(bool v)
{
  if (v != this->ExactParallelCompositing)
  {
    this->ExactParallelCompositing = v;
    this->Modified();
    this->MarkModified(); // the view's compositing (ordered or by depth) follows
  }
}

//------------------------------------------------------------------------------
bool vtkOctreeVolumeRepresentation::AddToView(vtkView* view)
{
  if (!this->Superclass::AddToView(view))
  {
    return false;
  }
  this->Compositor->SetView(vtkPVRenderView::SafeDownCast(view));
  return true;
}

//------------------------------------------------------------------------------
bool vtkOctreeVolumeRepresentation::RemoveFromView(vtkView* view)
{
  this->Compositor->SetView(nullptr);
  this->Compositor->SetConfigured(false);
  return this->Superclass::RemoveFromView(view);
}

//------------------------------------------------------------------------------
bool vtkOctreeVolumeRepresentation::UseExactCompositing()
{
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  // Tile displays and CAVEs show IceT's tiles on several ranks: the compositor needs the whole
  // image on the root. (Command-line options, the same on every rank.)
  vtkRemotingCoreConfiguration* config = vtkRemotingCoreConfiguration::GetInstance();
  const int* tiles = config ? config->GetTileDimensions() : nullptr;
  const char* why = nullptr;
  if (!this->ExactParallelCompositing)
  {
    why = "ExactParallelCompositing is off";
  }
  else if (!controller || controller->GetNumberOfProcesses() < 2)
  {
    why = "one process";
  }
  else if (tiles && std::max(tiles[0], 1) * std::max(tiles[1], 1) > 1)
  {
    why = "a tile display";
  }
  else if (config && config->GetIsInCave())
  {
    why = "CAVE mode";
  }
  this->Compositor->SetNotConfiguredReason(why ? why : "");
  return !why;
}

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
  if ((v != 0) != this->OctreeMapper->GetPreIntegration())
  {
    this->OctreeMapper->SetPreIntegration(v != 0);
    this->MarkModified(); // the pieces' step figures are gathered in RequestData
  }
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeRepresentation::SetAdaptiveSteps(int v)
{
  if ((v != 0) != this->OctreeMapper->GetAdaptiveSteps())
  {
    this->OctreeMapper->SetAdaptiveSteps(v != 0);
    this->MarkModified(); // the pieces' step figures are gathered in RequestData
  }
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeRepresentation::SetShade(bool v)
{
  const int levels = this->GhostLevelsWanted();
  this->Superclass::SetShade(v);
  if (this->GhostLevelsWanted() != levels)
  {
    this->MarkModified(); // the pieces' ghost layers and step figures follow
  }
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
void vtkOctreeVolumeRepresentation::SetRequestedRenderMode(int mode)
{
  this->Superclass::SetRequestedRenderMode(mode);
  if (mode != 0) // vtkSmartVolumeMapper::DefaultRenderMode
  {
    this->WarnUnsupported("VolumeRenderingMode picks one of vtkSmartVolumeMapper's mappers and "
                          "does not apply to \"Octree Volume\"");
  }
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeRepresentation::SetGlobalIlluminationReach(float reach)
{
  this->Superclass::SetGlobalIlluminationReach(reach);
  if (reach != 0)
  {
    this->WarnUnsupported("GlobalIlluminationReach (the GPU mapper's volumetric shadows) is not "
                          "supported by \"Octree Volume\"");
  }
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeRepresentation::SetVolumetricScatteringBlending(float blending)
{
  this->Superclass::SetVolumetricScatteringBlending(blending);
  if (blending != 0)
  {
    this->WarnUnsupported("VolumetricScatteringBlending (the GPU mapper's scattering) is not "
                          "supported by \"Octree Volume\"");
  }
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeRepresentation::WarnUnsupported(const std::string& message)
{
  if (this->Warned.insert(message).second)
  {
    vtkWarningMacro(<< message);
  }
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
    RequestGhostLevel(inputVector[0], this->GhostLevelsWanted());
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
  RequestGhostLevel(inputVector[0], this->GhostLevelsWanted());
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
  vtkImageData* input = inputVector[0]->GetNumberOfInformationObjects() == 1
    ? vtkImageData::GetData(inputVector[0], 0)
    : nullptr;
  vtkSmartPointer<vtkImageData> keep = input; // the superclass crops its ghost cells away
  if (!this->Superclass::RequestData(request, inputVector, outputVector))
  {
    return 0;
  }
  this->KeepGhostLayers(keep);
  vtkDataObject* data = inputVector[0]->GetNumberOfInformationObjects() == 1
    ? vtkDataObject::GetData(inputVector[0], 0)
    : nullptr;
  this->GatherPieceSteps(data);
  this->GatherLeafBounds(data);
  this->GatherTransfer2DRanges(data);
  return 1;
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeRepresentation::GatherTransfer2DRanges(vtkDataObject* input)
{
  // UseTransfer2D is the same on every rank: the reduction is collective.
  double* r = this->Transfer2DRanges;
  r[0] = r[2] = 0.0;
  r[1] = r[3] = -1.0;
  if (!this->UseTransfer2D)
  {
    return;
  }
  int association;
  const char* name = ChosenArray(this->GetInputArrayInformation(0), association);
  const bool secondArray = !this->UseGradientForTransfer2D && !this->ColorArray2Name.empty();
  double x[2], y[2];
  vtkOctreeVolumeMapper::GetTransfer2DRanges(input,
    association == vtkDataObject::FIELD_ASSOCIATION_POINTS ? name : nullptr,
    secondArray ? this->ColorArray2Name.c_str() : nullptr, std::max(this->ColorArray2Component, 0),
    x, y);
  // As minima and maxima (an unknown range: +max, -max), reduced over the ranks.
  double lo[2] = { x[0] <= x[1] ? x[0] : VTK_DOUBLE_MAX, y[0] <= y[1] ? y[0] : VTK_DOUBLE_MAX };
  double hi[2] = { x[0] <= x[1] ? x[1] : -VTK_DOUBLE_MAX, y[0] <= y[1] ? y[1] : -VTK_DOUBLE_MAX };
  ReduceOverRanks(lo, hi, 2);
  for (int a = 0; a < 2; ++a)
  {
    if (lo[a] <= hi[a])
    {
      r[2 * a] = lo[a];
      r[2 * a + 1] = hi[a];
    }
  }
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeRepresentation::GatherLeafBounds(vtkDataObject* input)
{
  vtkDataObjectTree* tree = vtkDataObjectTree::SafeDownCast(input);
  double lo[3] = { VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX };
  double hi[3] = { -VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX };
  for (vtkImageData* image :
    tree ? vtkCompositeDataSet::GetDataSets<vtkImageData>(tree) : std::vector<vtkImageData*>())
  {
    const int* e = image->GetExtent();
    if (e[0] > e[1] || e[2] > e[3] || e[4] > e[5])
    {
      continue;
    }
    for (int a = 0; a < 3; ++a)
    {
      lo[a] = std::min(lo[a], image->GetOrigin()[a] + image->GetSpacing()[a] * e[2 * a]);
      hi[a] = std::max(hi[a], image->GetOrigin()[a] + image->GetSpacing()[a] * e[2 * a + 1]);
    }
  }
  // Every rank has composite input or none has (the pipeline's data type): the reductions are
  // collective.
  if (tree)
  {
    ReduceOverRanks(lo, hi, 3);
  }
  for (int a = 0; a < 3; ++a)
  {
    this->LeafBounds[2 * a] = tree ? lo[a] : 0.0;
    this->LeafBounds[2 * a + 1] = tree ? hi[a] : -1.0;
  }
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeRepresentation::KeepGhostLayers(vtkImageData* input)
{
  const double none[6] = { 0, -1, 0, -1, 0, -1 };
  this->OctreeMapper->SetPieceBounds(none);
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  if (!controller || controller->GetNumberOfProcesses() <= 1 || this->NumberOfGroups <= 1)
  {
    return;
  }
  // The superclass's cache is the piece without its ghost cells (its non-ghost extent): that is
  // what this rank renders and reports. The mapper gets the piece with its ghost layers.
  vtkImageData* cropped = vtkImageData::SafeDownCast(this->Cache);
  const bool hasPoints = input && input->GetNumberOfPoints() > 0;
  // A source that ignored the ghost-level request: generate the layers across the ranks. Every
  // rank takes the same decision (a collective filter), also ranks with an empty piece.
  // (A piece that is the whole dataset, as non-parallel readers give the first rank, has no
  // neighbours.)
  const bool whole =
    hasPoints && std::equal(this->WholeExtent, this->WholeExtent + 6, input->GetExtent());
  int lacks = hasPoints && !whole && !input->HasAnyGhostCells() ? 1 : 0;
  int anyLacks = 0;
  controller->AllReduce(&lacks, &anyLacks, 1, vtkCommunicator::MAX_OP);
  vtkSmartPointer<vtkImageData> ghosted = hasPoints && input->HasAnyGhostCells() ? input : nullptr;
  if (anyLacks)
  {
    vtkNew<vtkImageData> copy;
    if (hasPoints)
    {
      copy->ShallowCopy(input);
    }
    vtkNew<vtkGhostCellsGenerator> generator;
    generator->SetController(controller);
    generator->SetInputData(copy);
    generator->BuildIfRequiredOff();
    generator->SetNumberOfGhostLayers(this->GhostLevelsWanted());
    generator->Update();
    vtkImageData* out = vtkImageData::SafeDownCast(generator->GetOutputDataObject(0));
    ghosted = hasPoints && out && out->GetNumberOfPoints() > 0 ? out : nullptr;
  }
  if (!ghosted || !cropped)
  {
    return;
  }
  int owned[6];
  NonGhostExtent(ghosted, owned);
  vtkNew<vtkImageData> cache;
  cache->ShallowCopy(ghosted);
  if (this->UseSeparateOpacityArray)
  {
    this->AppendOpacityComponent(cache);
  }
  double origin[3], spacing[3], bounds[6];
  cache->GetOrigin(origin);
  cache->GetSpacing(spacing);
  for (int q = 0; q < 6; ++q)
  {
    bounds[q] = origin[q / 2] + spacing[q / 2] * owned[q];
  }
  this->Cache = cache;
  this->OctreeMapper->SetPieceBounds(bounds);
}

//------------------------------------------------------------------------------
int vtkOctreeVolumeRepresentation::GhostLevelsWanted()
{
  return this->Property && this->Property->GetShade() ? 2 : 1;
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeRepresentation::GatherPieceSteps(vtkDataObject* input)
{
  vtkOctreeVolumeMapper* mapper = this->OctreeMapper;
  mapper->ClearPieceSteps();
  // The same decision on every rank (the mapper's settings and the pipeline's data type).
  if (!mapper->GetAdaptiveSteps() || mapper->GetPreIntegration() ||
    vtkDataObjectTree::SafeDownCast(input))
  {
    return;
  }
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  const bool ranks = controller && controller->GetNumberOfProcesses() > 1;
  // The whole's cells (0 where unknown), the largest over the ranks, so that every rank's array
  // has the same length.
  const int* e = this->WholeExtent;
  int cells[3];
  for (int a = 0; a < 3; ++a)
  {
    cells[a] = e[2 * a] <= e[2 * a + 1] ? std::max(e[2 * a + 1] - e[2 * a], 1) : 0;
  }
  if (ranks)
  {
    int all[3];
    controller->AllReduce(cells, all, 3, vtkCommunicator::MAX_OP);
    std::copy(all, all + 3, cells);
  }
  if (cells[0] < 1 || cells[1] < 1 || cells[2] < 1)
  {
    return;
  }
  vtkImageData* image = vtkImageData::SafeDownCast(this->Cache);
  double whole[6];
  const bool known = image && this->GetWholeBounds(whole);
  const double origin[3] = { known ? whole[0] : 0, known ? whole[2] : 0, known ? whole[4] : 0 };
  std::vector<float> packed;
  mapper->ComputePieceSteps(known ? image : nullptr, this->Property, origin, cells, packed);
  if (ranks)
  {
    std::vector<float> all(packed.size());
    controller->AllReduce(
      packed.data(), all.data(), vtkIdType(packed.size()), vtkCommunicator::MAX_OP);
    packed.swap(all);
  }
  mapper->SetCombinedPieceSteps(packed);
}

//------------------------------------------------------------------------------
int vtkOctreeVolumeRepresentation::ProcessViewRequest(
  vtkInformationRequestKey* request_type, vtkInformation* inInfo, vtkInformation* outInfo)
{
  if (!this->Superclass::ProcessViewRequest(request_type, inInfo, outInfo))
  {
    return 0;
  }
  const bool exact = request_type == vtkPVView::REQUEST_UPDATE() && this->UseExactCompositing();
  if (request_type == vtkPVView::REQUEST_UPDATE())
  {
    this->Compositor->SetConfigured(exact);
  }
  if (exact)
  {
    // The compositor blends the volume's pieces itself, after IceT has composited the rest of
    // the scene by depth: no ordered compositing for us. The partitioning stays ours, so that a
    // view that needs ordered compositing for another representation sorts our pieces right
    // (the compositor then leaves such frames to IceT).
    outInfo->Remove(vtkPVRenderView::NEED_ORDERED_COMPOSITING());
  }
  else if (request_type == vtkPVView::REQUEST_UPDATE() &&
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
  const double* leaves = this->LeafBounds;
  if (leaves[0] <= leaves[1] && leaves[2] <= leaves[3] && leaves[4] <= leaves[5])
  {
    std::copy(leaves, leaves + 6, bounds);
    return true;
  }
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
    this->OctreeMapper->GetCompositingMode() != vtkOctreeVolumeMapper::FirstHit &&
    !this->Compositor->GetConfigured());

  // The intensity projections of the pieces combine across ranks by their extremes in the
  // compositor (which warns about the frames it leaves to IceT's blend).

  // The 2-D transfer function: the superclass sets the property's TF_2D mode and table and
  // gives the y-axis array to vtkMultiBlockVolumeMapper only; ours reads it by name too.
  const bool secondArray =
    this->UseTransfer2D && !this->UseGradientForTransfer2D && !this->ColorArray2Name.empty();
  this->OctreeMapper->SetTransfer2DYAxisArray(
    secondArray ? this->ColorArray2Name.c_str() : nullptr);
  this->OctreeMapper->SetTransfer2DYAxisComponent(
    secondArray ? std::max(this->ColorArray2Component, 0) : 0);
  // Its axes span the whole dataset's ranges (gathered over the ranks), on every rank alike.
  const double unset[2] = { 0, -1 };
  this->OctreeMapper->SetTransfer2DXRange(this->UseTransfer2D ? this->Transfer2DRanges : unset);
  this->OctreeMapper->SetTransfer2DYRange(
    this->UseTransfer2D && secondArray ? this->Transfer2DRanges + 2 : unset);

  // Vectors: what ParaView's "Volume" gives vtkSmartVolumeMapper, the colour map's vector
  // mode and component (MAGNITUDE, COMPONENT) with independent components; dependent
  // components ignore it.
  if (vtkColorTransferFunction* ctf = this->Property->GetRGBTransferFunction(0))
  {
    const bool independent = this->Property->GetIndependentComponents() != 0;
    const int mode = ctf->GetVectorMode();
    this->OctreeMapper->SetVectorMode(independent &&
          (mode == vtkScalarsToColors::MAGNITUDE || mode == vtkScalarsToColors::COMPONENT)
        ? mode
        : vtkOctreeVolumeMapper::DISABLED);
    this->OctreeMapper->SetVectorComponent(ctf->GetVectorComponent());
  }

  // The image, or for composite input its first image leaf (the array and its range there).
  vtkImageData* image = vtkImageData::SafeDownCast(this->Cache);
  if (vtkDataObjectTree* tree = image ? nullptr : vtkDataObjectTree::SafeDownCast(this->Cache))
  {
    const std::vector<vtkImageData*> leaves = vtkCompositeDataSet::GetDataSets<vtkImageData>(tree);
    image = leaves.empty() ? nullptr : leaves.front();
  }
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
  os << indent << "ExactParallelCompositing: " << this->ExactParallelCompositing << "\n";
  os << indent << "NumberOfGroups: " << this->NumberOfGroups << " Group: " << this->Group
     << " GroupMembers: " << this->GroupMembers << " GroupMember: " << this->GroupMember << "\n";
}
