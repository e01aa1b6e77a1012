// SPDX-License-Identifier: BSD-3-Clause
#include "vtkOctreeVolumeMapper.h"

#include "vtkBoundingBox.h"
#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkDataObjectTree.h"
#include "vtkDataObjectTreeIterator.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationObjectBaseVectorKey.h"
#include "vtkLight.h"
#include "vtkLightCollection.h"
#include "vtkMath.h"
#include "vtkMatrix3x3.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkOctreeVolumeImageFS.h" // the image shader, from glsl/vtkOctreeVolumeImageFS.glsl
#include "vtkOctreeVolumeInput.h"
#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderPass.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPlane.h"
#include "vtkPlaneCollection.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkShaderProgram.h"
#include "vtkSmartPointer.h"
#include "vtkTextureObject.h"
#include "vtkTimerLog.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkWeakPointer.h"
#include "vtk_glew.h"

#include "ovLayers.h"
#include "ovOctree.h"
#include "ovParallel.h"
#include "ovRenderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <new>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkOctreeVolumeMapper);

namespace
{
using Input = vtkOctreeVolumeInput;

// Edge of the kernel's image tiles, in cast pixels (the unit of image parts).
constexpr int CastTileSize = 16;

bool IsIdentity(const vtkMatrix3x3* m)
{
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      if (m->GetElement(i, j) != (i == j ? 1.0 : 0.0))
      {
        return false;
      }
    }
  }
  return true;
}

ov::Mat4 RowMajor(const vtkMatrix4x4* m)
{
  ov::Mat4 r;
  for (int i = 0; i < 4; ++i)
  {
    for (int j = 0; j < 4; ++j)
    {
      r[4 * i + j] = m->GetElement(i, j);
    }
  }
  return r;
}

// What the kernel's view of the input was made from: when any of it changes, the view (and the
// octree) is made again.
struct DataKey
{
  vtkDataArray* Scalars = nullptr;
  vtkMTimeType ScalarsTime = 0;
  vtkMTimeType InputTime = 0;
  const void* Pointer = nullptr;
  Input::Reading Reading;
  bool Cells = false;

  bool operator==(const DataKey& o) const
  {
    return this->Scalars == o.Scalars && this->ScalarsTime == o.ScalarsTime &&
      this->InputTime == o.InputTime && this->Pointer == o.Pointer && this->Reading == o.Reading &&
      this->Cells == o.Cells;
  }
  bool operator!=(const DataKey& o) const { return !(*this == o); }
};

// What the transfer-function tables were sampled from.
struct TableKey
{
  vtkMTimeType Time = 0; // the property's and its functions' modification times
  double Range[2] = { 0, 0 };
  double ColorRange[2] = { 0, 0 }; // the colour table of two dependent components
  int Resolution = 0;

  bool operator==(const TableKey& o) const
  {
    return this->Time == o.Time && this->Range[0] == o.Range[0] && this->Range[1] == o.Range[1] &&
      this->ColorRange[0] == o.ColorRange[0] && this->ColorRange[1] == o.ColorRange[1] &&
      this->Resolution == o.Resolution;
  }
};

// Modification time of everything in the property that the colour and opacity tables of
// functions 0 .. functions - 1 read.
vtkMTimeType TableTime(vtkVolumeProperty* prop, int functions)
{
  vtkMTimeType t = prop->GetMTime();
  for (int c = 0; c < functions; ++c)
  {
    t = std::max(t, prop->GetScalarOpacity(c)->GetMTime());
    t = std::max(t,
      prop->GetColorChannels(c) == 1 ? prop->GetGrayTransferFunction(c)->GetMTime()
                                     : prop->GetRGBTransferFunction(c)->GetMTime());
  }
  return t;
}

// The range a table spans: the nodes of the functions it samples (VTK's functions clamp outside
// them), not the data's range, so every piece of a distributed dataset classifies identically.
// Only functions whose nodes span nothing fall back to the data's range of `component` (-1: the
// magnitude; VTK computes it once per data change).
// `fn`: the index of the property's functions.
void FunctionRange(vtkVolumeProperty* prop, int fn, bool color, bool opacity, vtkDataArray* scalars,
  int component, double range[2])
{
  range[0] = std::numeric_limits<double>::infinity();
  range[1] = -range[0];
  double r[2];
  if (color)
  {
    if (prop->GetColorChannels(fn) == 1)
    {
      prop->GetGrayTransferFunction(fn)->GetRange(r);
    }
    else
    {
      prop->GetRGBTransferFunction(fn)->GetRange(r);
    }
    range[0] = std::min(range[0], r[0]);
    range[1] = std::max(range[1], r[1]);
  }
  if (opacity)
  {
    prop->GetScalarOpacity(fn)->GetRange(r);
    range[0] = std::min(range[0], r[0]);
    range[1] = std::max(range[1], r[1]);
  }
  if (!std::isfinite(range[0]) || !std::isfinite(range[1]) || !(range[1] > range[0]))
  {
    scalars->GetRange(range, component);
  }
  if (!std::isfinite(range[0]) || !std::isfinite(range[1]))
  {
    range[0] = range[1] = 0;
  }
  if (!(range[1] > range[0]))
  {
    range[1] = range[0] + 1;
  }
}

// Samples the property's colour (or gray) and scalar opacity functions of index `fn` into the
// kernel's tables. The opacity applies per ScalarOpacityUnitDistance of component
// `unitComponent`.
void FillTables(vtkVolumeProperty* prop, int fn, const double range[2], int n, int unitComponent,
  ov::TransferFunction& tf)
{
  std::vector<float> rgb(3 * std::size_t(n));
  std::vector<float> opacity(static_cast<std::size_t>(n));
  if (prop->GetColorChannels(fn) == 1)
  {
    std::vector<float> gray(static_cast<std::size_t>(n));
    prop->GetGrayTransferFunction(fn)->GetTable(range[0], range[1], n, gray.data());
    for (int i = 0; i < n; ++i)
    {
      rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = gray[i];
    }
  }
  else
  {
    prop->GetRGBTransferFunction(fn)->GetTable(range[0], range[1], n, rgb.data());
  }
  prop->GetScalarOpacity(fn)->GetTable(range[0], range[1], n, opacity.data());
  const double unit = prop->GetScalarOpacityUnitDistance(unitComponent);
  tf.SetTables(range[0], range[1], std::move(rgb), std::move(opacity), unit > 0 ? unit : 1.0);
}

// The kernel's tables for `volume` (VTK's rules for the functions of a vtkVolumeProperty):
// - the usual case: one table of colour and opacity over both functions' range, at the
//   voxel's scalar, with component 0's unit distance;
// - dependent components (IndependentComponents off): the functions of index 0, the opacity
//   table over the opacity function's range at the opacity component, with that component's
//   ScalarOpacityUnitDistance (as vtkOpenGLGPUVolumeRayCastMapper takes it; ParaView sets only
//   component 0's, so 1 applies there, for "Volume" as for us); with two components also a
//   colour table (`colors`) over the colour function's own range, at component 0;
// - independent components with functions of their own (`independent`): component c through
//   the functions of index c over their range, with its unit distance and weight
//   (ov::TransferFunction::SetComponents); tf's own tables are component 0's.
void MakeTables(vtkVolumeProperty* prop, vtkDataArray* scalars, const ov::Volume& volume,
  bool independent, int n, ov::TransferFunction& tf, ov::TransferFunction* colors, TableKey& key)
{
  key.Resolution = n;
  if (independent)
  {
    std::vector<ov::TransferFunction> parts(std::size_t(volume.components));
    std::vector<double> weights;
    for (int c = 0; c < volume.components; ++c)
    {
      double range[2];
      FunctionRange(prop, c, true, true, scalars, c, range);
      FillTables(prop, c, range, n, c, parts[std::size_t(c)]);
      weights.push_back(prop->GetComponentWeight(c));
      if (c == 0)
      {
        std::copy(range, range + 2, key.Range);
      }
    }
    tf = parts[0];
    tf.SetComponents(std::move(parts), std::move(weights));
    return;
  }
  tf.SetComponents({}, {});
  if (volume.color == ov::DependentColor::None)
  {
    FunctionRange(prop, 0, true, true, scalars, volume.scalarComponent, key.Range);
    FillTables(prop, 0, key.Range, n, 0, tf);
    return;
  }
  FunctionRange(prop, 0, false, true, scalars, volume.scalarComponent, key.Range);
  FillTables(prop, 0, key.Range, n, volume.scalarComponent, tf);
  if (volume.color == ov::DependentColor::OneComponent && colors)
  {
    FunctionRange(prop, 0, true, false, scalars, 0, key.ColorRange);
    FillTables(prop, 0, key.ColorRange, n, volume.scalarComponent, *colors);
  }
}

// Builds the octree; an allocation failure (a volume too big for the memory left) becomes a
// message instead of an exception through the render loop. The octree is left empty then.
std::string BuildOctree(ov::Octree& octree, const ov::Volume& volume,
  const ov::TransferFunction* tf, int threads, const std::function<void(double)>& progress)
{
  const char* what = nullptr;
  try
  {
    if (octree.Build(volume, tf, threads, progress))
    {
      return std::string();
    }
    return "octree build failed";
  }
  catch (const std::bad_alloc&)
  {
    what = "std::bad_alloc";
  }
  catch (const std::length_error&)
  {
    what = "std::length_error";
  }
  octree = ov::Octree(); // release what was allocated before the failure
  const auto c = volume.CellDims();
  std::ostringstream s;
  s << "out of memory: the octree for " << c[0] << " x " << c[1] << " x " << c[2]
    << " cells could not be allocated (" << what << "); nothing is rendered";
  return s.str();
}

// True when a pass of VTK's dual depth peeling is calling the volume (it calls it several times
// per frame).
bool IsDepthPeelingPass(vtkVolume* vol)
{
  vtkInformation* keys = vol->GetPropertyKeys();
  if (!keys || !keys->Has(vtkOpenGLRenderPass::RenderPasses()))
  {
    return false;
  }
  const int n = keys->Length(vtkOpenGLRenderPass::RenderPasses());
  for (int i = 0; i < n; ++i)
  {
    vtkObjectBase* pass = keys->Get(vtkOpenGLRenderPass::RenderPasses(), i);
    if (pass && pass->IsA("vtkDualDepthPeelingPass"))
    {
      return true;
    }
  }
  return false;
}

// Data (index space with the image's spacing and origin) -> world: the vtkVolume's matrix and the
// image's direction matrix, which rotates index space about the image origin.
void DataToWorldMatrix(vtkVolume* vol, vtkImageData* image, vtkMatrix4x4* dataToWorld)
{
  vol->GetModelToWorldMatrix(dataToWorld);
  vtkMatrix3x3* direction = image->GetDirectionMatrix();
  if (IsIdentity(direction))
  {
    return;
  }
  double origin[3];
  image->GetOrigin(origin);
  vtkNew<vtkMatrix4x4> d;
  for (int i = 0; i < 3; ++i)
  {
    double t = origin[i];
    for (int j = 0; j < 3; ++j)
    {
      d->SetElement(i, j, direction->GetElement(i, j));
      t -= direction->GetElement(i, j) * origin[j];
    }
    d->SetElement(i, 3, t);
  }
  vtkMatrix4x4::Multiply4x4(dataToWorld, d, dataToWorld);
}

// vtkVolumeMapper's clipping planes (world coordinates) in data coordinates: the world plane
// n . (x - o) >= 0 with x = A y + b becomes (A^T n) . y + n . (b - o) >= 0.
std::vector<ov::ClipPlane> ClipPlanesInData(vtkPlaneCollection* planes, vtkMatrix4x4* dataToWorld)
{
  std::vector<ov::ClipPlane> result;
  if (!planes)
  {
    return result;
  }
  planes->InitTraversal();
  while (vtkPlane* plane = planes->GetNextItem())
  {
    double n[3], o[3];
    plane->GetNormal(n);
    plane->GetOrigin(o);
    ov::ClipPlane p;
    p.offset = 0;
    for (int j = 0; j < 3; ++j)
    {
      p.normal[j] = 0;
      for (int i = 0; i < 3; ++i)
      {
        p.normal[j] += dataToWorld->GetElement(i, j) * n[i];
      }
      p.offset += n[j] * (dataToWorld->GetElement(j, 3) - o[j]);
    }
    result.push_back(p);
  }
  return result;
}

// The property's shading with the renderer's lights. Directions towards the lights are taken back
// from world to data coordinates (the inverse of the linear part; exact for rotations and uniform
// scales).
ov::Shading ShadingInData(vtkVolumeProperty* prop, vtkRenderer* ren, vtkMatrix4x4* dataToWorld)
{
  ov::Shading shading;
  if (!prop->GetShade(0))
  {
    return shading;
  }
  shading.enabled = true;
  shading.ambient = float(prop->GetAmbient(0));
  shading.diffuse = float(prop->GetDiffuse(0));
  shading.specular = float(prop->GetSpecular(0));
  shading.specularPower = float(prop->GetSpecularPower(0));
  vtkNew<vtkMatrix4x4> worldToData;
  vtkMatrix4x4::Invert(dataToWorld, worldToData);
  vtkLightCollection* lights = ren->GetLights();
  lights->InitTraversal();
  while (vtkLight* light = lights->GetNextItem())
  {
    if (!light->GetSwitch() || light->GetIntensity() <= 0)
    {
      continue;
    }
    double p[3], fp[3];
    light->GetTransformedPosition(p);
    light->GetTransformedFocalPoint(fp);
    const double w[3] = { p[0] - fp[0], p[1] - fp[1], p[2] - fp[2] };
    ov::Light l;
    for (int i = 0; i < 3; ++i)
    {
      l.direction[i] = worldToData->GetElement(i, 0) * w[0] + worldToData->GetElement(i, 1) * w[1] +
        worldToData->GetElement(i, 2) * w[2];
    }
    double c[3];
    light->GetDiffuseColor(c);
    l.color = { float(c[0]), float(c[1]), float(c[2]) };
    l.intensity = float(light->GetIntensity());
    shading.lights.push_back(l);
  }
  return shading;
}

// The property's gradient opacity as a 256-entry table (disabled when it has none).
ov::GradientOpacity GradientOpacityTable(vtkVolumeProperty* prop)
{
  ov::GradientOpacity g;
  if (!prop->HasGradientOpacity(0) || prop->GetDisableGradientOpacity(0))
  {
    return g;
  }
  vtkPiecewiseFunction* go = prop->GetGradientOpacity(0);
  double range[2];
  go->GetRange(range);
  g.enabled = true;
  g.rangeMin = range[0];
  g.rangeMax = range[1] > range[0] ? range[1] : range[0] + 1;
  g.table.resize(256);
  go->GetTable(g.rangeMin, g.rangeMax, 256, g.table.data());
  // A function that is 1 everywhere (vtkVolumeProperty::GetGradientOpacity makes one when the
  // property has none, e.g. after a DeepCopy) multiplies every sample by 1: no gradients needed,
  // which would cost a gradient per sample (2-4x the frame).
  if (std::all_of(g.table.begin(), g.table.end(), [](float v) { return v == 1.0f; }))
  {
    return ov::GradientOpacity{};
  }
  return g;
}
} // namespace

//------------------------------------------------------------------------------
class vtkOctreeVolumeMapper::vtkInternals
{
public:
  // ---- Kept between frames: the kernel's inputs and what they were made from.
  ov::Volume Volume;             // the kernel's view of the input array
  DataKey Data;                  // what Volume was made from
  std::vector<double> Converted; // scalars of types the kernel does not read directly

  ov::TransferFunction TF;      // colour and opacity tables (scalars only)
  ov::TransferFunction ColorTF; // two dependent components: the colour of component 0
  TableKey Tables;              // what TF was sampled from
  // TF_2D: the property's 2-D table (TF is then its maximum over y, for the octree), the
  // modification time it was made at, and whether it is in use this frame.
  ov::Transfer2D T2D;
  vtkMTimeType T2DTime = 0;
  bool Use2D = false;

  ov::Octree Octree;
  bool OctreeValid = false;
  ov::StepField Steps; // adaptive steps' per-block figures (point data), made with the octree
  ov::TransferFunction OctreeTF; // the tables the octree was classified with
  // Shortened steps of a piece of a larger dataset: the figures on the whole's block grid
  // (ComputePieceSteps, then SetCombinedPieceSteps) and the piece they were computed for.
  ov::StepField PieceSteps;
  struct PieceKey
  {
    DataKey Data; // InputTime unused: the image rendered is a shallow copy of the one computed
    std::array<std::int64_t, 3> Dims{ 0, 0, 0 };
    std::array<double, 3> Origin{ 0, 0, 0 }, Spacing{ 0, 0, 0 };
    std::array<double, 3> WholeOrigin{ 0, 0, 0 };
    std::array<std::int64_t, 3> WholeCells{ 0, 0, 0 };
  };
  PieceKey PieceFrom;
  bool PieceStepsCombined = false;
  // VoxelsModified() extents not yet applied to the octree (input structured coordinates).
  std::vector<std::array<int, 6>> PendingEdits;

  // The last cast image and what it depended on.
  ov::Image Image;
  std::vector<double> Signature;
  std::vector<float> Depth;      // full-resolution opaque depth of this frame
  std::vector<float> DepthSmall; // at the cast resolution
  std::vector<float> CastDepth;  // DepthSmall as it was for the cached image
  bool ImageValid = false;

  // ---- This frame: set by BeginFrame() and the stages, read by the later stages.
  struct FrameState
  {
    vtkRenderer* Renderer = nullptr;
    vtkVolume* Volume = nullptr;
    vtkVolumeProperty* Property = nullptr;
    vtkOpenGLRenderWindow* Window = nullptr;
    vtkImageData* Input = nullptr;
    vtkDataArray* Scalars = nullptr;
    bool Packed = false;      // colours carried by the voxels: no transfer function
    bool DataChanged = false; // the volume view was made again this frame
    vtkMTimeType TFTime = 0;  // the tables' and the gradient opacity's modification time
    int Width = 0, Height = 0, X0 = 0, Y0 = 0; // the (tiled) viewport
    int CastWidth = 0, CastHeight = 0;         // the cast image
    vtkNew<vtkMatrix4x4> DataToWorld;
    vtkNew<vtkMatrix4x4> DataToClip;
    ov::RenderSettings Settings;
    std::vector<double> Signature; // everything the image depends on but the opaque depth
    bool Cached = false;           // the cached image is drawn again
  };
  FrameState Frame;
  double StageTime[NumberOfStages] = {};

  // ---- Deferred casting (exact parallel compositing): the frame Render() prepared.
  struct DeferredFrame
  {
    bool Prepared = false;
    double WorldToClip[16];
    int Viewport[2] = { 0, 0 };
    int CastSize[2] = { 0, 0 };
    double ImageSampleDistance = 1.0;
    vtkNew<vtkMatrix4x4> DataToWorld;
    ov::RenderSettings Settings;
    bool Packed = false;
  };
  DeferredFrame Deferred;
  // Composite input: one mapper per image leaf (by flat index), and the leaves whose frames the
  // last deferred Render() prepared.
  std::map<unsigned int, vtkSmartPointer<vtkOctreeVolumeMapper>> Leaves;
  // Shading: each leaf with a ghost layer from its neighbours, and the state it was made from.
  struct Ghosted
  {
    vtkSmartPointer<vtkImageData> Image;
    vtkImageData* Leaf = nullptr;
    vtkDataArray* Array = nullptr;
    vtkMTimeType Time = 0;
    int Layers = 0;
  };
  // Composite input's adaptive steps: what the leaves' combined figures were computed from (the
  // leaves' rendered inputs, their arrays and times, the whole's grid, the settings read); empty
  // when the leaves keep fixed steps.
  std::vector<double> LeafStepsKey;
  std::map<unsigned int, Ghosted> GhostedLeaves;
  std::vector<vtkOctreeVolumeMapper*> DeferredLeaves;
  bool DrawingOtherImage = false; // DrawImage(): Image holds an image given from outside

  // Frame bookkeeping: several calls within one renderer frame (depth peeling passes).
  vtkWeakPointer<vtkRenderer> ObservedRenderer; // may die before the mapper
  unsigned long ObserverTag = 0;
  unsigned long FrameNumber = 0;
  unsigned long DrawnFrame = ~0ul;
  bool WarnedAboutPeeling = false;
  bool ProjectingIntensity = false; // this frame is a maximum / minimum intensity projection
  std::string LastError;
  vtkMTimeType LastErrorInputTime = 0; // the input as it was when LastError was reported
  std::set<std::string> Unsupported;   // warnings given (each once)

  // ---- OpenGL objects: all made in GLWindow's context. Each registers with that window, which
  // releases it (in its own context) when the window goes; ReleaseGL() does it earlier.
  vtkWeakPointer<vtkOpenGLRenderWindow> GLWindow;
  std::unique_ptr<vtkOpenGLQuadHelper> Quad;
  vtkSmartPointer<vtkTextureObject> ColorTexture;
  vtkSmartPointer<vtkTextureObject> DepthTexture;
  vtkSmartPointer<vtkTextureObject> PartTexture;
  bool TexturesHoldImage = false;      // the textures hold the current Image
  std::vector<float> PartMask;         // what PartTexture holds
  int PartMaskKey[4] = { 0, 0, 0, 0 }; // tiles x, tiles y, parts, part

  ~vtkInternals()
  {
    this->StopObserving();
    this->ReleaseGL();
  }

  void StopObserving()
  {
    if (vtkRenderer* ren = this->ObservedRenderer)
    {
      ren->RemoveObserver(this->ObserverTag);
    }
    this->ObservedRenderer = nullptr;
  }

  void Observe(vtkRenderer* ren)
  {
    if (ren == this->ObservedRenderer)
    {
      return;
    }
    this->StopObserving();
    this->ObservedRenderer = ren;
    this->ObserverTag = ren->AddObserver(vtkCommand::StartEvent, this, &vtkInternals::OnStart);
  }

  void OnStart(vtkObject*, unsigned long, void*) { ++this->FrameNumber; }

  // Releases the GL objects in the context they were made in. The resource callbacks of
  // vtkTextureObject and vtkOpenGLQuadHelper make that context current and restore the caller's.
  // Without the window (gone already) they were released with it; only memory is freed then.
  void ReleaseGL()
  {
    vtkOpenGLRenderWindow* w = this->GLWindow;
    if (this->Quad && w)
    {
      this->Quad->ReleaseGraphicsResources(w);
    }
    this->Quad.reset();
    for (vtkSmartPointer<vtkTextureObject>* t :
      { &this->ColorTexture, &this->DepthTexture, &this->PartTexture })
    {
      if (*t && w)
      {
        (*t)->ReleaseGraphicsResources(w);
      }
      *t = nullptr;
    }
    this->GLWindow = nullptr;
    this->TexturesHoldImage = false;
    this->PartMaskKey[2] = 0;
  }
};

//------------------------------------------------------------------------------
vtkOctreeVolumeMapper::vtkOctreeVolumeMapper()
  : Internals(new vtkInternals)
{
}

//------------------------------------------------------------------------------
vtkOctreeVolumeMapper::~vtkOctreeVolumeMapper()
{
  this->SetTransfer2DYAxisArray(nullptr);
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeMapper::ReleaseGraphicsResources(vtkWindow* window)
{
  // Only the window the objects belong to may release them; another window's release (the
  // mapper was shown there before, or is shown in two windows) has nothing of ours.
  vtkInternals& in = *this->Internals;
  if (!window || window == in.GLWindow.GetPointer())
  {
    in.ReleaseGL();
  }
}

//------------------------------------------------------------------------------
double vtkOctreeVolumeMapper::GetLastStageTime(int stage)
{
  return stage >= 0 && stage < NumberOfStages ? this->Internals->StageTime[stage] : 0.0;
}

//------------------------------------------------------------------------------
const char* vtkOctreeVolumeMapper::GetStageName(int stage)
{
  static const char* const names[NumberOfStages] = { "volume view", "transfer function", "octree",
    "settings", "opaque depth", "cast", "draw" };
  return stage >= 0 && stage < NumberOfStages ? names[stage] : "";
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeMapper::ReportError(const std::string& message)
{
  // One message per distinct problem, not one per frame: again only after a good frame (which
  // clears LastError) or once the input has changed.
  vtkInternals& in = *this->Internals;
  vtkDataObject* object = this->GetInputDataObject(0, 0);
  const vtkMTimeType inputTime = object ? object->GetMTime() : 0;
  if (message != in.LastError || inputTime != in.LastErrorInputTime)
  {
    vtkErrorMacro(<< message);
    in.LastError = message;
    in.LastErrorInputTime = inputTime;
  }
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeMapper::ReportUnsupported(const std::string& message)
{
  if (this->Internals->Unsupported.insert(message).second)
  {
    vtkWarningMacro(<< message);
  }
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  // The stages, in order. A stage that returns false ends the frame; the volume then draws
  // nothing (bad input was reported, or there is nothing to draw).
  using Stage = bool (vtkOctreeVolumeMapper::*)();
  static constexpr Stage stages[NumberOfStages] = { &vtkOctreeVolumeMapper::UpdateVolumeView,
    &vtkOctreeVolumeMapper::UpdateTransferFunction, &vtkOctreeVolumeMapper::UpdateOctree,
    &vtkOctreeVolumeMapper::UpdateSettings, &vtkOctreeVolumeMapper::ReadOpaqueDepth,
    &vtkOctreeVolumeMapper::Cast, &vtkOctreeVolumeMapper::Draw };

  vtkInternals& in = *this->Internals;
  std::fill(in.StageTime, in.StageTime + NumberOfStages, 0.0);
  in.DeferredLeaves.clear();
  this->LastNumberOfLeaves = 0;
  if (vtkDataObjectTree* tree = this->GetNumberOfInputConnections(0)
      ? vtkDataObjectTree::SafeDownCast(this->GetInputDataObject(0, 0))
      : nullptr)
  {
    this->RenderLeaves(ren, vol, tree);
    return;
  }
  in.Leaves.clear();
  if (!this->BeginFrame(ren, vol))
  {
    return;
  }
  for (int s = 0; s < NumberOfStages; ++s)
  {
    const double t0 = vtkTimerLog::GetUniversalTime();
    const bool go = (this->*stages[s])();
    in.StageTime[s] = vtkTimerLog::GetUniversalTime() - t0;
    if (!go)
    {
      return;
    }
    if (s == SettingsStage && this->DeferCasting)
    {
      this->RecordDeferredFrame();
      return; // CastDeferredFrame() casts it, once the rest of the scene is composited
    }
  }
  in.DrawnFrame = in.FrameNumber;
  this->TimeToDraw = in.StageTime[CastStage] + in.StageTime[DrawStage];
}

//------------------------------------------------------------------------------
bool vtkOctreeVolumeMapper::BeginFrame(vtkRenderer* ren, vtkVolume* vol)
{
  vtkInternals& in = *this->Internals;
  vtkInternals::FrameState& f = in.Frame;
  this->LastRaysCast = 0;
  this->LastSamples = 0;
  this->LastFrameWasCached = false;
  this->TimeToDraw = 0.0;
  f.Cached = false;

  vtkDataObject* object =
    this->GetNumberOfInputConnections(0) ? this->GetInputDataObject(0, 0) : nullptr;
  if (!object)
  {
    return false; // no input (the client, or a rank without data): nothing to draw, nothing to say
  }
  f.Input = vtkImageData::SafeDownCast(object);
  if (!f.Input && !vtkDataSet::SafeDownCast(object) &&
    object->GetNumberOfElements(vtkDataObject::POINT) == 0)
  {
    return false; // an empty placeholder (ParaView hands the client an empty partitioned dataset)
  }
  f.Renderer = ren;
  f.Volume = vol;
  f.Property = vol ? vol->GetProperty() : nullptr;
  f.Window = ren ? vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow()) : nullptr;
  if (!f.Input || !f.Property || !f.Window)
  {
    this->ReportError(!f.Input
        ? std::string("the input is a ") + object->GetClassName() +
          ": vtkOctreeVolumeMapper renders vtkImageData only"
        : (!f.Property ? "volume has no property" : "needs an OpenGL render window"));
    return false;
  }
  if (Input::HasNoExtentAtAll(f.Input))
  {
    return false; // an empty input renders nothing, silently (ranks without data)
  }
  const std::string bad = Input::CheckGeometry(f.Input);
  if (!bad.empty())
  {
    this->ReportError(bad);
    return false;
  }

  return !this->RepeatedPeelingPass(ren, vol);
}

//------------------------------------------------------------------------------
bool vtkOctreeVolumeMapper::RepeatedPeelingPass(vtkRenderer* ren, vtkVolume* vol)
{
  // Depth peeling calls the volume pass several times per frame: cast and draw once.
  vtkInternals& in = *this->Internals;
  in.Observe(ren);
  if (IsDepthPeelingPass(vol))
  {
    if (!in.WarnedAboutPeeling)
    {
      vtkWarningMacro("vtkOctreeVolumeMapper draws one image per frame and cannot take part in "
                      "depth peeling of volumes; turning UseDepthPeelingForVolumes off on the "
                      "renderer (the volume then composites after the translucent geometry).");
      in.WarnedAboutPeeling = true;
    }
    ren->SetUseDepthPeelingForVolumes(false);
    return in.DrawnFrame == in.FrameNumber;
  }
  return false;
}

//------------------------------------------------------------------------------
bool vtkOctreeVolumeMapper::UpdateVolumeView()
{
  vtkInternals& in = *this->Internals;
  vtkInternals::FrameState& f = in.Frame;
  int cellFlag = 0;
  f.Scalars = vtkAbstractMapper::GetScalars(
    f.Input, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
  const bool independent = f.Property->GetIndependentComponents() != 0;
  DataKey key;
  key.Reading =
    Input::Classify(f.Scalars, independent, cellFlag != 0, this->VectorMode, this->VectorComponent);
  if (key.Reading.kind == Input::Kind::Invalid)
  {
    this->ReportError(!f.Scalars
        ? Input::DescribeMissingScalars(
            f.Input, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName)
        : Input::DescribeUnsupportedArray(f.Scalars, independent, this->VectorMode));
    return false;
  }
  key.Scalars = f.Scalars;
  key.ScalarsTime = f.Scalars->GetMTime();
  key.InputTime = f.Input->GetMTime();
  key.Pointer = f.Scalars->GetVoidPointer(0);
  key.Cells = cellFlag != 0;
  f.Packed = key.Reading.kind != Input::Kind::Scalars;
  f.DataChanged = key != in.Data;
  ov::Volume v = Input::Grid(f.Input, key.Cells, key.Reading);
  if (f.DataChanged && !in.PendingEdits.empty() && in.OctreeValid &&
    key.Scalars == in.Data.Scalars && key.Pointer == in.Data.Pointer &&
    key.Reading == in.Data.Reading && key.Cells == in.Data.Cells && v.dims == in.Volume.dims &&
    v.spacing == in.Volume.spacing && v.origin == in.Volume.origin &&
    v.centering == in.Volume.centering)
  {
    // The same array, written in place, and only where VoxelsModified() said: its modification
    // time moved with the edits. UpdateOctree applies them; the view stands.
    in.Data = key;
    f.DataChanged = false;
  }
  if (!f.DataChanged)
  {
    return true;
  }
  in.PendingEdits.clear(); // a new view and a new octree cover them

  std::string bad = Input::CheckTupleCount(f.Scalars, v, key.Cells);
  if (bad.empty())
  {
    bad = Input::View(f.Scalars, key.Reading, v, in.Converted);
  }
  if (bad.empty())
  {
    const std::string err = v.Validate();
    if (!err.empty())
    {
      bad = "invalid image: " + err.substr(0, err.size() >= 2 ? err.size() - 2 : 0); // no "; "
    }
  }
  if (!bad.empty())
  {
    in.Data = DataKey(); // try again next frame
    this->ReportError(bad);
    return false;
  }
  in.Volume = v;
  in.Data = key;
  in.OctreeValid = false;
  in.ImageValid = false;
  return true;
}

//------------------------------------------------------------------------------
bool vtkOctreeVolumeMapper::UpdateTransferFunction()
{
  vtkInternals& in = *this->Internals;
  vtkInternals::FrameState& f = in.Frame;
  f.TFTime = f.Property->GetMTime();
  if (f.Packed)
  {
    return true; // colours carried by the voxels
  }
  if (this->UpdateTransfer2D())
  {
    return true; // TF_2D: the 2-D table, and its maximum over y for the octree
  }
  const bool independent = in.Data.Reading.independent;
  const int functions = independent ? in.Volume.components : 1;
  const std::string noNodes = Input::CheckTransferFunctions(f.Property, functions);
  if (!noNodes.empty())
  {
    this->ReportError(noNodes);
    return false;
  }
  // The tables are made again when the property, a function, the resolution or the data
  // changed; the ranges depend on nothing else (the functions' nodes, or the data's range).
  const vtkMTimeType time = TableTime(f.Property, functions);
  f.TFTime = time;
  if (time != in.Tables.Time || this->TransferFunctionResolution != in.Tables.Resolution ||
    f.DataChanged)
  {
    TableKey key;
    key.Time = time;
    MakeTables(f.Property, f.Scalars, in.Volume, independent, this->TransferFunctionResolution,
      in.TF, &in.ColorTF, key);
    in.Tables = key;
    in.ImageValid = false;
  }
  return true;
}

//------------------------------------------------------------------------------
bool vtkOctreeVolumeMapper::UpdateTransfer2D()
{
  vtkInternals& in = *this->Internals;
  vtkInternals::FrameState& f = in.Frame;
  const bool was2D = in.Use2D;
  in.Use2D = false;
  vtkVolumeProperty* prop = f.Property;
  vtkImageData* table = prop->GetTransferFunctionMode() == vtkVolumeProperty::TF_2D
    ? prop->GetTransferFunction2D()
    : nullptr;
  vtkDataArray* entries = table ? table->GetPointData()->GetScalars() : nullptr;
  const ov::Volume& v = in.Volume;
  if (!entries || entries->GetNumberOfComponents() != 4 || v.components != 1 ||
    v.centering != ov::Centering::Point || in.Data.Reading.independent)
  {
    if (was2D)
    {
      in.Tables = TableKey(); // the 1-D tables again
    }
    return false;
  }
  // The y axis: the named point array (same tuples as the scalars), else the gradient.
  vtkDataArray* yArray = nullptr;
  if (this->Transfer2DYAxisArray && *this->Transfer2DYAxisArray)
  {
    yArray = f.Input->GetPointData()->GetArray(this->Transfer2DYAxisArray);
    if (!yArray || yArray->GetNumberOfTuples() != v.NumberOfValues())
    {
      this->ReportUnsupported(std::string("Transfer2DYAxisArray '") + this->Transfer2DYAxisArray +
        "' is not a point array of the input: the gradient magnitude is the y axis");
      yArray = nullptr;
    }
  }
  ov::Volume yView;
  if (yArray)
  {
    yView = v;
    yView.components = yArray->GetNumberOfComponents();
    yView.scalarComponent = 0;
    yView.data = yArray->GetVoidPointer(0);
    switch (yArray->GetDataType())
    {
      case VTK_UNSIGNED_CHAR:
        yView.type = ov::VoxelType::UInt8;
        break;
      case VTK_SIGNED_CHAR:
      case VTK_CHAR:
        yView.type = ov::VoxelType::Int8;
        break;
      case VTK_UNSIGNED_SHORT:
        yView.type = ov::VoxelType::UInt16;
        break;
      case VTK_SHORT:
        yView.type = ov::VoxelType::Int16;
        break;
      case VTK_INT:
        yView.type = ov::VoxelType::Int32;
        break;
      case VTK_FLOAT:
        yView.type = ov::VoxelType::Float32;
        break;
      case VTK_DOUBLE:
        yView.type = ov::VoxelType::Float64;
        break;
      default:
        this->ReportUnsupported("Transfer2DYAxisArray: arrays of type " +
          std::string(yArray->GetDataTypeAsString()) +
          " are not read; the gradient magnitude is the y axis");
        yArray = nullptr;
    }
  }
  vtkMTimeType time = std::max({ prop->GetMTime(), table->GetMTime(), entries->GetMTime(),
    f.Scalars->GetMTime(), yArray ? yArray->GetMTime() : vtkMTimeType(0), this->GetMTime() });
  in.Use2D = true;
  const int component =
    yArray ? std::min(this->Transfer2DYAxisComponent, yArray->GetNumberOfComponents() - 1) : 0;
  if (was2D && time == in.T2DTime && !f.DataChanged && in.T2D.yComponent == component &&
    (in.T2D.yAxis == ov::Transfer2D::YAxis::Array) == (yArray != nullptr) &&
    (!yArray || in.T2D.yArray.data == yView.data))
  {
    f.TFTime = time;
    return true;
  }
  ov::Transfer2D& t = in.T2D;
  const int* dims = table->GetDimensions();
  t.width = std::max(dims[0], 1);
  t.height = std::max(dims[1], 1);
  t.rgba.resize(std::size_t(t.width) * std::size_t(t.height) * 4);
  for (vtkIdType e = 0; e < vtkIdType(t.width) * t.height; ++e)
  {
    for (int q = 0; q < 4; ++q)
    {
      t.rgba[std::size_t(e) * 4 + std::size_t(q)] = float(entries->GetComponent(e, q));
    }
  }
  // Both axes as VTK's GPU mapper lays its textures: x over the scalar's finite range; y over
  // the second array's finite range, or the gradient magnitude (per average spacing) over
  // [0, 0.25 x scalar range].
  // (Or over the whole dataset's ranges, where this input is a piece of it.)
  double range[2];
  const double* setX = this->Transfer2DXRange;
  const double* setY = this->Transfer2DYRange;
  if (setX[0] <= setX[1])
  {
    std::copy(setX, setX + 2, range);
  }
  else
  {
    f.Scalars->GetFiniteRange(range, v.scalarComponent);
  }
  t.xMin = range[0];
  t.xMax = range[1];
  if (yArray)
  {
    double yr[2];
    if (setY[0] <= setY[1])
    {
      std::copy(setY, setY + 2, yr);
    }
    else
    {
      yArray->GetFiniteRange(yr, component);
    }
    t.yAxis = ov::Transfer2D::YAxis::Array;
    t.yArray = yView;
    t.yComponent = component;
    t.yMin = yr[0];
    t.yMax = yr[1];
  }
  else
  {
    const double span = range[1] > range[0] ? range[1] - range[0] : 1.0;
    const double avgSpacing = (v.spacing[0] + v.spacing[1] + v.spacing[2]) / 3.0;
    t.yAxis = ov::Transfer2D::YAxis::Gradient;
    t.yArray = ov::Volume();
    t.yComponent = 0;
    t.yMin = 0.0;
    t.yMax = 0.25 * span / avgSpacing;
  }
  // The table's opacities are per sample of VTK's GPU mapper as vtkSmartVolumeMapper (hence
  // "Volume") drives it in a still render: LockSampleDistanceToInputSpacing, a step of
  // vtkVolumeMapper::SpacingAdjustedSampleDistance (half the average spacing, less for
  // volumes under 100^3).
  double spacing[3] = { v.spacing[0], v.spacing[1], v.spacing[2] };
  int extent[6];
  f.Input->GetExtent(extent);
  const double* grid = this->SampleGridBounds;
  if (grid[0] <= grid[1] && grid[2] <= grid[3] && grid[4] <= grid[5])
  {
    // A leaf or piece of a larger dataset: the whole one's step, so that all agree.
    for (int a = 0; a < 3; ++a)
    {
      extent[2 * a] = 0;
      extent[2 * a + 1] = int(std::lround((grid[2 * a + 1] - grid[2 * a]) / spacing[a]));
    }
  }
  const double step = this->SpacingAdjustedSampleDistance(spacing, extent);
  t.unitDistance =
    step > 0 && std::isfinite(step) ? step : 0.5 * std::min({ spacing[0], spacing[1], spacing[2] });
  in.T2DTime = time;
  f.TFTime = time;
  in.TF = t.MaxOverY();
  in.Tables = TableKey(); // the 1-D tables are made again when TF_2D is left
  in.ImageValid = false;
  return true;
}

//------------------------------------------------------------------------------
bool vtkOctreeVolumeMapper::UpdateOctree()
{
  vtkInternals& in = *this->Internals;
  const bool packed = in.Frame.Packed;
  const ov::TransferFunction* tf = packed ? nullptr : &in.TF;
  bool changed = false; // the octree or the step field: blocks may need their figures
  if (!in.OctreeValid)
  {
    changed = true;
    this->UpdateProgress(0.0);
    const std::string built = BuildOctree(in.Octree, in.Volume, tf, this->NumberOfThreads,
      [this](double fraction) { this->UpdateProgress(fraction); });
    if (!built.empty())
    {
      this->ReportError(built);
      return false;
    }
    ++this->NumberOfOctreeBuilds;
    in.OctreeValid = true;
    in.Steps.Clear(); // made again below when needed
    in.PendingEdits.clear();
    if (!packed)
    {
      in.OctreeTF = in.TF;
    }
    this->UpdateProgress(1.0);
  }
  else if (!in.PendingEdits.empty())
  {
    if (!this->ApplyVoxelEdits())
    {
      return this->UpdateOctree(); // too many edits: rebuilt instead
    }
    changed = true;
  }
  // Under a sample grid (a piece or leaf of a larger dataset) the volume's own figures are never
  // used (its steps are the whole's, from SetCombinedPieceSteps, or fixed): none are made.
  const double* grid = this->SampleGridBounds;
  const bool anchored = grid[0] <= grid[1] && grid[2] <= grid[3] && grid[4] <= grid[5];
  if (anchored && in.Steps.IsBuilt())
  {
    in.Steps = ov::StepField(); // its memory too
  }
  if (!anchored && !packed && this->AdaptiveSteps && !in.Steps.Matches(in.Volume))
  {
    // Sized only (point data only: false for cells); the figures come lazily below.
    in.Steps.Allocate(in.Volume);
    changed = true;
  }
  if (!packed && !in.TF.SameVisibility(in.OctreeTF))
  {
    // Where the opacity is zero changed: re-derive emptiness. (A change of colours or of
    // non-zero opacities leaves every cell's emptiness, hence the octree, as it is.)
    in.Octree.Reclassify(in.Volume, in.TF, this->NumberOfThreads);
    ++this->NumberOfOctreeReclassifications;
    in.OctreeTF = in.TF;
    // Only a cell that became non-empty can ask for step figures not computed yet: an edit that
    // only emptied cells (the opacity starts higher) leaves them all there.
    changed = changed || in.Octree.LastReclassifyGained();
  }
  if (changed && in.Steps.IsBuilt() && !in.Steps.IsComplete())
  {
    // The adaptive-step figures of the blocks the octree marks non-empty now, the only ones a
    // ray takes a step from (ovRenderer.cxx, PrepareAdaptiveSteps): blocks that are empty under
    // this transfer function are computed when an edit makes them non-empty (bit-identical to
    // computing all at once, StepField::Ensure). Without the octree's level of the blocks
    // (tiny volumes) every block.
    const ov::Octree& tree = in.Octree;
    const int level = ov::StepField::Level;
    const bool treeOk = tree.IsBuilt() && tree.NumberOfLevels() > level &&
      tree.Dimensions(level) == in.Steps.BlockDims();
    in.Steps.Ensure(
      in.Volume,
      [&tree, treeOk, level](std::int64_t i, std::int64_t j, std::int64_t k)
      { return !treeOk || tree.Count(level, i, j, k) != 0; },
      this->NumberOfThreads);
  }
  return true;
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeMapper::VoxelsModified(const int extent[6])
{
  if (extent[0] > extent[1] || extent[2] > extent[3] || extent[4] > extent[5])
  {
    return;
  }
  this->Internals->PendingEdits.push_back(
    { { extent[0], extent[1], extent[2], extent[3], extent[4], extent[5] } });
  this->Modified(); // the image depends on the voxels: cast again
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeMapper::VoxelsModified(
  int imin, int imax, int jmin, int jmax, int kmin, int kmax)
{
  const int extent[6] = { imin, imax, jmin, jmax, kmin, kmax };
  this->VoxelsModified(extent);
}

//------------------------------------------------------------------------------
bool vtkOctreeVolumeMapper::ApplyVoxelEdits()
{
  vtkInternals& in = *this->Internals;
  vtkInternals::FrameState& f = in.Frame;
  // The edits in kernel indices ((0,0,0) = the first point or cell of the input's extent),
  // clipped to the volume.
  const int* e = f.Input->GetExtent();
  std::vector<std::array<std::int64_t, 6>> boxes;
  double voxels = 0;
  for (const std::array<int, 6>& edit : in.PendingEdits)
  {
    std::array<std::int64_t, 6> b;
    bool empty = false;
    for (int a = 0; a < 3; ++a)
    {
      b[2 * a] = std::max<std::int64_t>(std::int64_t(edit[2 * a]) - e[2 * a], 0);
      b[2 * a + 1] =
        std::min<std::int64_t>(std::int64_t(edit[2 * a + 1]) - e[2 * a], in.Volume.dims[a] - 1);
      empty = empty || b[2 * a] > b[2 * a + 1];
    }
    if (!empty)
    {
      boxes.push_back(b);
      voxels += double(b[1] - b[0] + 1) * double(b[3] - b[2] + 1) * double(b[5] - b[4] + 1);
    }
  }
  in.PendingEdits.clear();
  // An update costs about 100 times a voxel's share of a build (ovCoreBenchmark: 1.0-2.2 us
  // against 11-13 ns per voxel), so beyond 1/64 of the voxels a rebuild is as fast.
  if (voxels > double(in.Volume.NumberOfValues()) / 64)
  {
    if (!in.Converted.empty())
    {
      // Types the kernel reads through a double copy: the whole copy again.
      Input::View(f.Scalars, in.Data.Reading, in.Volume, in.Converted);
    }
    in.OctreeValid = false;
    return false;
  }
  const ov::TransferFunction* tf = in.Frame.Packed ? nullptr : &in.TF;
  for (const auto& b : boxes)
  {
    for (std::int64_t k = b[4]; k <= b[5]; ++k)
    {
      for (std::int64_t j = b[2]; j <= b[3]; ++j)
      {
        for (std::int64_t i = b[0]; i <= b[1]; ++i)
        {
          if (!in.Converted.empty())
          {
            // Types the kernel reads through a double copy: refresh the copy first.
            const std::size_t index = in.Volume.Index(i, j, k);
            in.Converted[index] = f.Scalars->GetComponent(vtkIdType(index), 0);
          }
          in.Octree.UpdateVoxel(in.Volume, tf, i, j, k);
        }
      }
    }
    in.Steps.Update(in.Volume, b, this->NumberOfThreads);
  }
  ++this->NumberOfOctreeUpdates;
  this->NumberOfUpdatedVoxels += vtkIdType(voxels);
  in.ImageValid = false;
  return true;
}

//------------------------------------------------------------------------------
bool vtkOctreeVolumeMapper::UpdateSettings()
{
  vtkInternals& in = *this->Internals;
  vtkInternals::FrameState& f = in.Frame;
  vtkRenderer* ren = f.Renderer;

  // ---- Viewport: this renderer's, within this tile (tiled displays, IceT).
  ren->GetTiledSizeAndOrigin(&f.Width, &f.Height, &f.X0, &f.Y0);
  if (f.Width < 1 || f.Height < 1)
  {
    // Outside this tile (tiled displays) is nothing to draw; an empty viewport is a mistake.
    const int* size = ren->GetSize();
    if (size[0] < 1 || size[1] < 1)
    {
      this->ReportError("the renderer's viewport is empty (" + std::to_string(size[0]) + " x " +
        std::to_string(size[1]) + " pixels)");
    }
    return false;
  }

  // ---- Matrices: world -> clip for this viewport (the camera's projection as given: explicit
  // under IceT, each stereo eye), and data -> world.
  vtkCamera* cam = ren->GetActiveCamera();
  vtkNew<vtkMatrix4x4> viewProj;
  vtkMatrix4x4::Multiply4x4(cam->GetProjectionTransformMatrix(ren->GetTiledAspectRatio(), -1, 1),
    cam->GetViewTransformMatrix(), viewProj);
  DataToWorldMatrix(f.Volume, f.Input, f.DataToWorld);
  vtkMatrix4x4::Multiply4x4(viewProj, f.DataToWorld, f.DataToClip);
  const std::string badCamera = Input::CheckMatrices(viewProj, f.DataToWorld, cam);
  if (!badCamera.empty())
  {
    this->ReportError(badCamera);
    return false;
  }

  // ---- What this mapper does not do, said once each (none is silently ignored).
  // Blend modes: composite (after CompositingMode), or the maximum / minimum intensity
  // projection of one-component scalars (also a vector's magnitude or component).
  const bool projection = this->BlendMode == vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND ||
    this->BlendMode == vtkVolumeMapper::MINIMUM_INTENSITY_BLEND;
  const bool projectable =
    in.Volume.color == ov::DependentColor::None && !ov::IsPackedRGBA(in.Volume.type);
  if (projection && !projectable)
  {
    this->ReportUnsupported("maximum and minimum intensity projections take one-component "
                            "scalars (or a vector's magnitude or component); this input is "
                            "composited (COMPOSITE_BLEND)");
  }
  else if (!projection && this->BlendMode != vtkVolumeMapper::COMPOSITE_BLEND)
  {
    this->ReportUnsupported("BlendMode " + std::to_string(this->BlendMode) +
      " (isosurface, slice, average intensity, additive) is not supported: the volume is "
      "composited (COMPOSITE_BLEND); CompositingMode chooses front to back, back to front or "
      "first hit");
  }
  if (f.Property->GetTransferFunctionMode() == vtkVolumeProperty::TF_2D && !in.Use2D)
  {
    this->ReportUnsupported("2-D transfer functions (TF_2D) are drawn for one-component point "
                            "scalars with a 4-component table (vtkVolumeProperty::"
                            "SetTransferFunction2D) only: the 1-D colour and opacity functions "
                            "are used");
  }
  if (!f.Packed && in.Data.Reading.independent)
  {
    vtkVolumeProperty* p = f.Property;
    auto gradientOpacity = [p](int c)
    { return p->HasGradientOpacity(c) && !p->GetDisableGradientOpacity(c); };
    for (int c = 1; c < in.Volume.components; ++c)
    {
      if (gradientOpacity(0) || gradientOpacity(c) ||
        f.Property->GetShade(c) != f.Property->GetShade(0) ||
        (f.Property->GetShade(0) &&
          (f.Property->GetAmbient(c) != f.Property->GetAmbient(0) ||
            f.Property->GetDiffuse(c) != f.Property->GetDiffuse(0) ||
            f.Property->GetSpecular(c) != f.Property->GetSpecular(0) ||
            f.Property->GetSpecularPower(c) != f.Property->GetSpecularPower(0))))
      {
        this->ReportUnsupported("independent components: shading follows component 0's settings "
                                "(Shade(0), Ambient(0), ...) and gradient opacity component 0's "
                                "function, for every component; component " +
          std::to_string(c) + "'s own are not used");
        break;
      }
    }
  }
  if (f.Property->GetScatteringAnisotropy() != 0)
  {
    this->ReportUnsupported("volumetric scattering (ScatteringAnisotropy) is not supported: "
                            "the volume is lit by the Shade settings alone");
  }

  // ---- The kernel's settings.
  ov::RenderSettings& rs = f.Settings;
  rs = ov::RenderSettings();
  vtkVolumeProperty* prop = f.Property;
  const double minSpacing =
    std::min({ in.Volume.spacing[0], in.Volume.spacing[1], in.Volume.spacing[2] });
  // vtkSetClampMacro lets NaN through; the kernel replaces non-finite values by its defaults.
  rs.sampleDistance = this->SampleDistance * minSpacing;
  rs.mode = static_cast<ov::CompositingMode>(this->CompositingMode);
  if (projection && projectable)
  {
    rs.mode = this->BlendMode == vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND
      ? ov::CompositingMode::MaximumIntensity
      : ov::CompositingMode::MinimumIntensity;
  }
  in.ProjectingIntensity = ov::IsIntensityMode(rs.mode);
  rs.earlyTerminationOpacity = this->EarlyTerminationOpacity;
  rs.firstHitOpacityThreshold = this->FirstHitOpacityThreshold;
  rs.numberOfThreads = this->NumberOfThreads;
  rs.tileSize = CastTileSize;
  rs.imageParts = this->NumberOfImageParts;
  rs.imagePart = std::min(this->ImagePart, this->NumberOfImageParts - 1);
  rs.useOctree = this->UseOctree;
  rs.preIntegration = this->PreIntegration;
  rs.adaptiveSteps = this->AdaptiveSteps && in.Steps.Matches(in.Volume) ? &in.Steps : nullptr;
  this->LastUsedPieceSteps = false;
  if (this->AdaptiveSteps && !this->PreIntegration && this->UsePieceSteps())
  {
    // A piece of a larger dataset with the whole's figures: its shortened steps are the
    // whole's (ovRenderer.cxx, PreparePieceFineSteps).
    rs.adaptiveSteps = &in.PieceSteps;
    this->LastUsedPieceSteps = true;
  }
  rs.interpolation = prop->GetInterpolationType() == VTK_NEAREST_INTERPOLATION
    ? ov::Interpolation::Nearest
    : ov::Interpolation::Linear;
  const double unit = prop->GetScalarOpacityUnitDistance(0);
  rs.voxelUnitDistance = unit > 0 ? unit : 1.0;
  if (in.Volume.color == ov::DependentColor::OneComponent)
  {
    rs.dependentColors = &in.ColorTF;
  }
  const double* grid = this->SampleGridBounds;
  if (grid[0] <= grid[1] && grid[2] <= grid[3] && grid[4] <= grid[5])
  {
    rs.sampleAnchor.enabled = true;
    std::copy(grid, grid + 6, rs.sampleAnchor.bounds.begin());
  }
  if (this->Cropping)
  {
    rs.cropping.enabled = true;
    std::copy(
      this->CroppingRegionPlanes, this->CroppingRegionPlanes + 6, rs.cropping.planes.begin());
    rs.cropping.flags = this->CroppingRegionFlags;
  }
  if (const double* pb = this->PieceBounds; pb[0] <= pb[1] && pb[2] <= pb[3] && pb[4] <= pb[5])
  {
    // Ghost layers beyond the piece supply neighbours only; steps across a face shared with a
    // neighbouring piece are taken whole by the piece holding their midpoint.
    rs.piece.enabled = true;
    std::copy(pb, pb + 6, rs.piece.bounds.begin());
  }
  rs.clipPlanes = ClipPlanesInData(this->ClippingPlanes, f.DataToWorld);
  rs.shading = ShadingInData(prop, ren, f.DataToWorld);
  if (in.Use2D)
  {
    rs.transfer2D = &in.T2D;
    f.TFTime = std::max(f.TFTime, in.T2DTime);
  }
  else if (!f.Packed)
  {
    rs.gradientOpacity = GradientOpacityTable(prop);
    if (rs.gradientOpacity.enabled)
    {
      f.TFTime = std::max(f.TFTime, prop->GetGradientOpacity(0)->GetMTime());
    }
  }

  // ---- Image size: coarser while the user interacts (the window asks for more than one frame
  // a second: VTK's interactors and ParaView's interactive renders do; still renders ask for far
  // less).
  const bool interactive =
    this->AutoAdjustImageSampleDistance && f.Window->GetDesiredUpdateRate() > 1.0;
  double isd = interactive ? this->InteractiveImageSampleDistance : this->ImageSampleDistance;
  isd = std::isfinite(isd) ? std::min(std::max(isd, 1.0), 16.0) : 1.0; // NaN passes the clamp
  f.CastWidth = std::max(1, int(std::lround(f.Width / isd)));
  f.CastHeight = std::max(1, int(std::lround(f.Height / isd)));
  // A magnified image part interpolates across its border: cast a pixel more around it.
  rs.imagePartMargin = f.CastWidth != f.Width || f.CastHeight != f.Height ? 1 : 0;

  // ---- Cache signature: everything the image depends on, except the opaque depth (compared on
  // its own after the read-back).
  std::vector<double>& sig = f.Signature;
  sig.clear();
  for (int i = 0; i < 4; ++i)
  {
    for (int j = 0; j < 4; ++j)
    {
      sig.push_back(f.DataToClip->GetElement(i, j));
    }
  }
  for (double v : { double(f.CastWidth), double(f.CastHeight), double(f.Width), double(f.Height),
         double(f.X0), double(f.Y0), double(in.Data.ScalarsTime), double(in.Data.InputTime),
         double(f.TFTime), double(this->GetMTime()), double(f.Volume->GetMTime()) })
  {
    sig.push_back(v);
  }
  for (const ov::Light& l : rs.shading.lights)
  {
    sig.insert(sig.end(),
      { l.direction[0], l.direction[1], l.direction[2], double(l.color[0]), double(l.color[1]),
        double(l.color[2]), double(l.intensity) });
  }
  // A vtkPlane moved inside the collection changes neither the collection nor the mapper.
  for (const ov::ClipPlane& p : rs.clipPlanes)
  {
    sig.insert(sig.end(), { p.normal[0], p.normal[1], p.normal[2], p.offset });
  }
  return true;
}

//------------------------------------------------------------------------------
bool vtkOctreeVolumeMapper::ReadOpaqueDepth()
{
  vtkInternals& in = *this->Internals;
  vtkInternals::FrameState& f = in.Frame;
  vtkOpenGLState* state = f.Window->GetState();
  const int w = f.Width, h = f.Height;
  in.Depth.resize(std::size_t(w) * std::size_t(h));

  // The depth of the framebuffer being drawn into now. Under IceT that is IceT's own buffer, not
  // the window's render framebuffer (which then holds the previous composited frame, with every
  // rank's geometry in it), so read the bound one directly when it is single-sampled and has a
  // depth buffer. Both are asked first: a read that fails would leave a GL error behind.
  unsigned int drawBinding = 0, drawBuffer = 0;
  state->GetCurrentDrawFramebufferState(drawBinding, drawBuffer);
  GLint samples = 0;
  state->vtkglGetIntegerv(GL_SAMPLES, &samples);
  bool read = false;
  if (samples <= 1)
  {
    state->PushReadFramebufferBinding();
    state->vtkglBindFramebuffer(GL_READ_FRAMEBUFFER, drawBinding);
    GLint depthType = GL_NONE;
    glGetFramebufferAttachmentParameteriv(GL_READ_FRAMEBUFFER,
      drawBinding == 0 ? GL_DEPTH : GL_DEPTH_ATTACHMENT, GL_FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE,
      &depthType);
    if (depthType != GL_NONE)
    {
      state->vtkglPixelStorei(GL_PACK_ALIGNMENT, 1);
      glReadPixels(f.X0, f.Y0, w, h, GL_DEPTH_COMPONENT, GL_FLOAT, in.Depth.data());
      read = true;
    }
    state->PopReadFramebufferBinding();
  }
  if (!read)
  {
    // Multisampled: GetZbufferData resolves it (from the window's render framebuffer) and leaves
    // the scissor test off; keep the caller's scissor state.
    vtkOpenGLState::ScopedglEnableDisable scissor(state, GL_SCISSOR_TEST);
    if (!f.Window->GetZbufferData(f.X0, f.Y0, f.X0 + w - 1, f.Y0 + h - 1, in.Depth.data()))
    {
      std::fill(in.Depth.begin(), in.Depth.end(), 1.f);
    }
  }

  // At the cast resolution: the depth at each cast pixel's centre.
  const int cw = f.CastWidth, ch = f.CastHeight;
  in.DepthSmall.resize(std::size_t(cw) * std::size_t(ch));
  if (cw == w && ch == h)
  {
    std::copy(in.Depth.begin(), in.Depth.end(), in.DepthSmall.begin());
    return true;
  }
  for (int y = 0; y < ch; ++y)
  {
    const int sy = std::min(h - 1, int((y + 0.5) * h / ch));
    for (int x = 0; x < cw; ++x)
    {
      const int sx = std::min(w - 1, int((x + 0.5) * w / cw));
      in.DepthSmall[std::size_t(y) * cw + x] = in.Depth[std::size_t(sy) * w + sx];
    }
  }
  return true;
}

//------------------------------------------------------------------------------
bool vtkOctreeVolumeMapper::Cast()
{
  vtkInternals& in = *this->Internals;
  vtkInternals::FrameState& f = in.Frame;
  // Unless nothing the image depends on has changed, opaque geometry included (it may have moved
  // without anything in the signature changing).
  f.Cached = in.ImageValid && f.Signature == in.Signature && in.Image.width == f.CastWidth &&
    in.Image.height == f.CastHeight && in.DepthSmall == in.CastDepth;
  this->LastFrameWasCached = f.Cached;
  this->LastImageSize[0] = f.CastWidth;
  this->LastImageSize[1] = f.CastHeight;
  if (f.Cached)
  {
    return true;
  }
  ov::Camera camera;
  camera.viewProjection = RowMajor(f.DataToClip);
  camera.width = f.CastWidth;
  camera.height = f.CastHeight;
  camera.depthLimit = in.DepthSmall.data();
  const double t0 = vtkTimerLog::GetUniversalTime();
  const ov::FrameStats stats =
    ov::Render(in.Volume, in.Octree, f.Packed ? nullptr : &in.TF, camera, f.Settings, in.Image);
  this->LastCastTime = vtkTimerLog::GetUniversalTime() - t0;
  in.TexturesHoldImage = false;
  if (!stats.error.empty())
  {
    in.ImageValid = false;
    this->ReportError("cannot render: " + stats.error);
    return false;
  }
  in.LastError.clear();
  this->LastRaysCast = vtkIdType(stats.raysCast);
  this->LastSamples = vtkIdType(stats.samples);
  in.Signature = f.Signature;
  in.CastDepth = in.DepthSmall;
  in.ImageValid = true;
  return true;
}

//------------------------------------------------------------------------------
bool vtkOctreeVolumeMapper::Draw()
{
  vtkInternals& in = *this->Internals;
  vtkInternals::FrameState& f = in.Frame;
  vtkOpenGLRenderWindow* win = f.Window;
  vtkOpenGLState* state = win->GetState();

  // ---- GL objects of this window's context: made here, once (again after a release, or in a
  // new window, whose predecessor's objects are released in their own context first).
  if (in.GLWindow.GetPointer() != win)
  {
    in.ReleaseGL();
    in.GLWindow = win;
  }
  if (in.Quad && !in.Quad->Program)
  {
    in.Quad.reset(); // the window's shader cache was released under it
  }
  if (!in.Quad)
  {
    in.Quad.reset(new vtkOpenGLQuadHelper(win, nullptr, vtkOctreeVolumeImageFS, ""));
    if (!in.Quad->Program)
    {
      in.Quad.reset();
      this->ReportError("could not compile the image shader");
      return false;
    }
  }
  else
  {
    win->GetShaderCache()->ReadyShaderProgram(in.Quad->Program);
  }
  for (vtkSmartPointer<vtkTextureObject>* t :
    { &in.ColorTexture, &in.DepthTexture, &in.PartTexture })
  {
    if (!*t)
    {
      *t = vtkSmartPointer<vtkTextureObject>::New();
      (*t)->SetContext(win);
      in.TexturesHoldImage = false;
    }
  }

  // ---- Upload: the image when it changed; the part mask (one texel per tile, 1 = this
  // mapper's part: ov::ImagePartOfTile is the one rule) when the split or the size changed.
  const int cw = f.CastWidth, ch = f.CastHeight;
  if (!in.TexturesHoldImage || int(in.ColorTexture->GetWidth()) != cw ||
    int(in.ColorTexture->GetHeight()) != ch)
  {
    in.ColorTexture->Create2DFromRaw(
      unsigned(cw), unsigned(ch), 4, VTK_FLOAT, static_cast<void*>(in.Image.rgba.data()));
    in.DepthTexture->Create2DFromRaw(
      unsigned(cw), unsigned(ch), 1, VTK_FLOAT, static_cast<void*>(in.Image.depth.data()));
    in.TexturesHoldImage = true;
  }
  const ov::RenderSettings& rs = f.Settings;
  const int tiles[2] = { (cw + CastTileSize - 1) / CastTileSize,
    (ch + CastTileSize - 1) / CastTileSize };
  const int partKey[4] = { tiles[0], tiles[1], rs.imageParts, rs.imagePart };
  if (!std::equal(partKey, partKey + 4, in.PartMaskKey))
  {
    in.PartMask.resize(std::size_t(tiles[0]) * std::size_t(tiles[1]));
    for (int ty = 0; ty < tiles[1]; ++ty)
    {
      for (int tx = 0; tx < tiles[0]; ++tx)
      {
        in.PartMask[std::size_t(ty) * tiles[0] + tx] =
          ov::ImagePartOfTile(tx, ty, rs.imageParts) == rs.imagePart ? 1.f : 0.f;
      }
    }
    in.PartTexture->Create2DFromRaw(
      unsigned(tiles[0]), unsigned(tiles[1]), 1, VTK_FLOAT, static_cast<void*>(in.PartMask.data()));
    std::copy(partKey, partKey + 4, in.PartMaskKey);
  }
  const bool magnify = cw != f.Width || ch != f.Height;
  in.ColorTexture->SetMinificationFilter(
    magnify ? vtkTextureObject::Linear : vtkTextureObject::Nearest);
  in.ColorTexture->SetMagnificationFilter(
    magnify ? vtkTextureObject::Linear : vtkTextureObject::Nearest);
  for (vtkTextureObject* t : { in.DepthTexture.GetPointer(), in.PartTexture.GetPointer() })
  {
    t->SetMinificationFilter(vtkTextureObject::Nearest);
    t->SetMagnificationFilter(vtkTextureObject::Nearest);
  }

  // ---- The quad, with every state it changes restored on the way out.
  in.ColorTexture->Activate();
  in.DepthTexture->Activate();
  in.PartTexture->Activate();
  vtkShaderProgram* program = in.Quad->Program;
  program->SetUniformi("colorTexture", in.ColorTexture->GetTextureUnit());
  program->SetUniformi("depthTexture", in.DepthTexture->GetTextureUnit());
  program->SetUniformi("partTexture", in.PartTexture->GetTextureUnit());
  const bool firstHit =
    this->CompositingMode == FirstHit && !in.ProjectingIntensity && !in.DrawingOtherImage;
  program->SetUniformi("writeDepth", firstHit ? 1 : 0);
  const float tileCount[2] = { float(cw) / CastTileSize, float(ch) / CastTileSize };
  program->SetUniform2f("tileCount", tileCount);
  {
    vtkOpenGLState::ScopedglViewport viewport(state);
    vtkOpenGLState::ScopedglEnableDisable blend(state, GL_BLEND);
    vtkOpenGLState::ScopedglEnableDisable depthTest(state, GL_DEPTH_TEST);
    vtkOpenGLState::ScopedglBlendFuncSeparate blendFunc(state);
    vtkOpenGLState::ScopedglDepthMask depthMask(state);
    vtkOpenGLState::ScopedglDepthFunc depthFunc(state);
    state->vtkglViewport(f.X0, f.Y0, f.Width, f.Height);
    if (rs.imageParts > 1 && this->ClearOtherImageParts)
    {
      // Other geometry this rank drew in the other parts' pixels: the rank casting them has it
      // too, so it is counted once when the group's images are blended.
      state->vtkglDisable(GL_BLEND);
      state->vtkglDisable(GL_DEPTH_TEST);
      state->vtkglDepthMask(GL_FALSE);
      program->SetUniformi("clearPass", 1);
      in.Quad->Render();
    }
    program->SetUniformi("clearPass", 0);
    state->vtkglEnable(GL_BLEND);
    state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    if (firstHit)
    {
      // Opaque voxels with their true depth: tested and written like any surface.
      state->vtkglEnable(GL_DEPTH_TEST);
      state->vtkglDepthFunc(GL_LEQUAL);
      state->vtkglDepthMask(GL_TRUE);
    }
    else
    {
      // The rays already stopped at opaque geometry; translucent results write no depth.
      state->vtkglDisable(GL_DEPTH_TEST);
      state->vtkglDepthMask(GL_FALSE);
    }
    in.Quad->Render();
  }
  in.PartTexture->Deactivate();
  in.DepthTexture->Deactivate();
  in.ColorTexture->Deactivate();
  return true;
}

//------------------------------------------------------------------------------
vtkIdType vtkOctreeVolumeMapper::CountNonEmptyCells(
  vtkImageData* image, vtkVolumeProperty* property)
{
  if (!image || !property || Input::HasNoExtentAtAll(image) || !Input::CheckGeometry(image).empty())
  {
    return -1;
  }
  int cellFlag = 0;
  vtkDataArray* scalars = vtkAbstractMapper::GetScalars(
    image, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
  const Input::Reading reading = Input::Classify(scalars, property->GetIndependentComponents() != 0,
    cellFlag != 0, this->VectorMode, this->VectorComponent);
  if (reading.kind == Input::Kind::Invalid)
  {
    return -1;
  }
  ov::Volume volume = Input::Grid(image, cellFlag != 0, reading);
  std::vector<double> converted;
  if (!Input::CheckTupleCount(scalars, volume, cellFlag != 0).empty() ||
    !Input::View(scalars, reading, volume, converted).empty() || !volume.Validate().empty())
  {
    return -1;
  }
  ov::TransferFunction tf;
  const bool packed = reading.kind != Input::Kind::Scalars;
  if (!packed)
  {
    const int functions = reading.independent ? volume.components : 1;
    if (!Input::CheckTransferFunctions(property, functions).empty())
    {
      return -1;
    }
    TableKey key;
    MakeTables(property, scalars, volume, reading.independent, this->TransferFunctionResolution, tf,
      nullptr, key);
  }
  ov::Octree octree;
  if (!BuildOctree(octree, volume, packed ? nullptr : &tf, this->NumberOfThreads, {}).empty())
  {
    return -1;
  }
  return vtkIdType(octree.NumberOfNonEmptyCells());
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeMapper::ClearPieceSteps()
{
  vtkInternals& in = *this->Internals;
  in.PieceSteps.Clear();
  in.PieceFrom = vtkInternals::PieceKey();
  in.PieceStepsCombined = false;
}

//------------------------------------------------------------------------------
bool vtkOctreeVolumeMapper::ComputePieceSteps(vtkImageData* image, vtkVolumeProperty* property,
  const double wholeOrigin[3], const int wholeCells[3], std::vector<float>& packed)
{
  vtkInternals& in = *this->Internals;
  this->ClearPieceSteps();
  // The identity of the element-wise maximum on the whole's block grid (the layout of
  // ov::StepField::PackForMax: minus the minima, the maxima, curvatures, slopes).
  std::array<std::int64_t, 3> cells;
  std::size_t blocks = 1;
  const std::int64_t B = std::int64_t(1) << ov::StepField::Level;
  for (int a = 0; a < 3; ++a)
  {
    cells[a] = std::max(wholeCells[a], 1);
    blocks *= std::size_t((cells[a] + B - 1) / B);
  }
  packed.assign(4 * blocks, 0.f);
  std::fill(packed.begin(), packed.begin() + 2 * blocks, -std::numeric_limits<float>::infinity());
  if (!image || !property || Input::HasNoExtentAtAll(image) || !Input::CheckGeometry(image).empty())
  {
    return false;
  }
  int cellFlag = 0;
  vtkDataArray* scalars = vtkAbstractMapper::GetScalars(
    image, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
  DataKey key;
  key.Reading = Input::Classify(scalars, property->GetIndependentComponents() != 0, cellFlag != 0,
    this->VectorMode, this->VectorComponent);
  if (key.Reading.kind != Input::Kind::Scalars)
  {
    return false; // invalid, or packed colours (no steps to shorten)
  }
  ov::Volume volume = Input::Grid(image, cellFlag != 0, key.Reading);
  std::vector<double> converted; // read at once, below
  if (!Input::CheckTupleCount(scalars, volume, cellFlag != 0).empty() ||
    !Input::View(scalars, key.Reading, volume, converted).empty() || !volume.Validate().empty())
  {
    return false;
  }
  std::array<std::int64_t, 3> offset;
  for (int a = 0; a < 3; ++a)
  {
    const double o = (volume.origin[a] - wholeOrigin[a]) / volume.spacing[a];
    const double ro = std::round(o);
    if (!(std::fabs(o - ro) <= 1e-6 * std::max(1.0, std::fabs(o))))
    {
      return false; // off the whole's grid
    }
    offset[a] = std::int64_t(ro);
  }
  if (!in.PieceSteps.BuildPart(volume, offset, cells, this->NumberOfThreads))
  {
    return false; // cell data, or a piece outside the whole
  }
  packed = in.PieceSteps.PackForMax();
  key.Scalars = scalars;
  key.ScalarsTime = scalars->GetMTime();
  key.Pointer = scalars->GetVoidPointer(0);
  key.Cells = cellFlag != 0;
  vtkInternals::PieceKey& from = in.PieceFrom;
  from.Data = key;
  from.Dims = volume.dims;
  from.Origin = volume.origin;
  from.Spacing = volume.spacing;
  std::copy(wholeOrigin, wholeOrigin + 3, from.WholeOrigin.begin());
  from.WholeCells = cells;
  return true;
}

//------------------------------------------------------------------------------
bool vtkOctreeVolumeMapper::SetCombinedPieceSteps(const std::vector<float>& packed)
{
  vtkInternals& in = *this->Internals;
  in.PieceStepsCombined = in.PieceSteps.IsBuilt() && in.PieceSteps.UnpackMax(packed);
  if (!in.PieceStepsCombined)
  {
    this->ClearPieceSteps();
  }
  this->Modified(); // the cached image may have other steps
  return in.PieceStepsCombined;
}

//------------------------------------------------------------------------------
bool vtkOctreeVolumeMapper::UsePieceSteps()
{
  vtkInternals& in = *this->Internals;
  const double* grid = this->SampleGridBounds;
  if (!in.PieceStepsCombined || !(grid[0] <= grid[1] && grid[2] <= grid[3] && grid[4] <= grid[5]))
  {
    return false;
  }
  const vtkInternals::PieceKey& from = in.PieceFrom;
  const DataKey& d = in.Data;
  if (from.Data.Scalars != d.Scalars || from.Data.ScalarsTime != d.ScalarsTime ||
    from.Data.Pointer != d.Pointer || !(from.Data.Reading == d.Reading) ||
    from.Data.Cells != d.Cells || from.Dims != in.Volume.dims || from.Origin != in.Volume.origin ||
    from.Spacing != in.Volume.spacing)
  {
    return false; // the data changed since: fixed steps until figures for it come
  }
  for (int a = 0; a < 3; ++a)
  {
    const double h = in.Volume.spacing[a];
    if (std::fabs(grid[2 * a] - from.WholeOrigin[a]) > 1e-6 * h ||
      std::llround((grid[2 * a + 1] - grid[2 * a]) / h) !=
        std::max<long long>(from.WholeCells[a], 1))
    {
      return false; // another whole
    }
  }
  return true;
}

//------------------------------------------------------------------------------
std::string vtkOctreeVolumeMapper::DescribeInputProblem(
  vtkImageData* image, const char* arrayName, int association)
{
  if (!image || Input::HasNoExtentAtAll(image))
  {
    return std::string(); // "no data here": the client, a rank without a piece
  }
  const int* e = image->GetExtent();
  if (e[0] > e[1] || e[2] > e[3] || e[4] > e[5])
  {
    return Input::CheckGeometry(image);
  }
  if (!arrayName || !arrayName[0])
  {
    return std::string();
  }
  vtkDataSetAttributes* data = association == vtkDataObject::FIELD_ASSOCIATION_CELLS
    ? static_cast<vtkDataSetAttributes*>(image->GetCellData())
    : static_cast<vtkDataSetAttributes*>(image->GetPointData());
  vtkAbstractArray* array = data->GetAbstractArray(arrayName);
  if (!array || vtkArrayDownCast<vtkDataArray>(array))
  {
    return std::string(); // absent (ParaView hides the volume then) or numeric: Render's job
  }
  return Input::DescribeMissingScalars(image,
    association == vtkDataObject::FIELD_ASSOCIATION_CELLS ? VTK_SCALAR_MODE_USE_CELL_FIELD_DATA
                                                          : VTK_SCALAR_MODE_USE_POINT_FIELD_DATA,
    VTK_GET_ARRAY_BY_NAME, -1, arrayName);
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeMapper::RecordDeferredFrame()
{
  vtkInternals& in = *this->Internals;
  vtkInternals::FrameState& f = in.Frame;
  vtkInternals::DeferredFrame& d = in.Deferred;
  // World -> clip as UpdateSettings() made it (the camera as given: IceT's explicit projection).
  vtkRenderer* ren = f.Renderer;
  vtkCamera* cam = ren->GetActiveCamera();
  vtkNew<vtkMatrix4x4> viewProj;
  vtkMatrix4x4::Multiply4x4(cam->GetProjectionTransformMatrix(ren->GetTiledAspectRatio(), -1, 1),
    cam->GetViewTransformMatrix(), viewProj);
  for (int i = 0; i < 16; ++i)
  {
    d.WorldToClip[i] = viewProj->GetElement(i / 4, i % 4);
  }
  d.Viewport[0] = f.Width;
  d.Viewport[1] = f.Height;
  d.CastSize[0] = f.CastWidth;
  d.CastSize[1] = f.CastHeight;
  d.ImageSampleDistance = double(f.Width) / f.CastWidth;
  d.DataToWorld->DeepCopy(f.DataToWorld);
  d.Settings = f.Settings;
  d.Packed = f.Packed;
  d.Prepared = true;
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeMapper::ClearDeferredFrame()
{
  this->Internals->Deferred.Prepared = false;
  this->Internals->DeferredLeaves.clear();
}

//------------------------------------------------------------------------------
bool vtkOctreeVolumeMapper::GetDeferredFrame(double worldToClip[16], int viewportSize[2])
{
  const vtkInternals::DeferredFrame& d = this->Internals->Deferred;
  if (!d.Prepared)
  {
    return false;
  }
  std::copy(d.WorldToClip, d.WorldToClip + 16, worldToClip);
  viewportSize[0] = d.Viewport[0];
  viewportSize[1] = d.Viewport[1];
  return true;
}

//------------------------------------------------------------------------------
bool vtkOctreeVolumeMapper::CastDeferredFrame(const double worldToClip[16], int viewportWidth,
  int viewportHeight, int tileWidth, int tileHeight, const float* opaqueDepth, CastImage& image)
{
  vtkInternals& in = *this->Internals;
  vtkInternals::DeferredFrame& d = in.Deferred;
  if (!d.Prepared || tileWidth < 1 || tileHeight < 1 || viewportWidth < 1 || viewportHeight < 1)
  {
    return false;
  }
  if (!in.DeferredLeaves.empty())
  {
    return this->CastLeaves(
      worldToClip, viewportWidth, viewportHeight, tileWidth, tileHeight, opaqueDepth, image);
  }
  // The frame's image sample distance applies to the tile: the frame's own cast size when the
  // tile is the whole viewport (IceT did not reduce it).
  const bool whole = tileWidth == d.Viewport[0] && tileHeight == d.Viewport[1];
  const int castW =
    whole ? d.CastSize[0] : std::max(1, int(std::lround(tileWidth / d.ImageSampleDistance)));
  const int castH =
    whole ? d.CastSize[1] : std::max(1, int(std::lround(tileHeight / d.ImageSampleDistance)));
  // The tile is the lower left tileWidth x tileHeight pixels of the viewport the frame was drawn
  // in (IceT renders a reduced image there): map that corner onto the whole clip square.
  vtkNew<vtkMatrix4x4> tile;
  const double ax = double(viewportWidth) / tileWidth, ay = double(viewportHeight) / tileHeight;
  tile->SetElement(0, 0, ax);
  tile->SetElement(0, 3, ax - 1.0);
  tile->SetElement(1, 1, ay);
  tile->SetElement(1, 3, ay - 1.0);
  vtkNew<vtkMatrix4x4> dataToClip;
  dataToClip->DeepCopy(worldToClip);
  vtkMatrix4x4::Multiply4x4(tile, dataToClip, dataToClip);
  vtkMatrix4x4::Multiply4x4(dataToClip, d.DataToWorld, dataToClip);
  // The opaque depth at each cast pixel's centre, as ReadOpaqueDepth() samples it.
  std::vector<float> depth;
  if (opaqueDepth)
  {
    depth.resize(std::size_t(castW) * std::size_t(castH));
    for (int y = 0; y < castH; ++y)
    {
      const int sy = std::min(tileHeight - 1, int((y + 0.5) * tileHeight / castH));
      for (int x = 0; x < castW; ++x)
      {
        const int sx = std::min(tileWidth - 1, int((x + 0.5) * tileWidth / castW));
        depth[std::size_t(y) * castW + x] = opaqueDepth[std::size_t(sy) * tileWidth + sx];
      }
    }
  }
  ov::Camera camera;
  camera.viewProjection = RowMajor(dataToClip);
  camera.width = castW;
  camera.height = castH;
  camera.depthLimit = opaqueDepth ? depth.data() : nullptr;
  d.Settings.imagePartMargin = castW != tileWidth || castH != tileHeight ? 1 : 0;
  ov::Image cast;
  const double t0 = vtkTimerLog::GetUniversalTime();
  const ov::FrameStats stats =
    ov::Render(in.Volume, in.Octree, d.Packed ? nullptr : &in.TF, camera, d.Settings, cast);
  this->LastCastTime = vtkTimerLog::GetUniversalTime() - t0;
  if (!stats.error.empty())
  {
    this->ReportError("cannot render: " + stats.error);
    return false;
  }
  this->LastRaysCast = vtkIdType(stats.raysCast);
  this->LastSamples = vtkIdType(stats.samples);
  this->LastImageSize[0] = castW;
  this->LastImageSize[1] = castH;
  image.width = castW;
  image.height = castH;
  image.rgba.swap(cast.rgba);
  image.depth.swap(cast.depth);
  image.value.swap(cast.value);
  return true;
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeMapper::DrawImage(vtkRenderer* ren, int width, int height, const float* rgba)
{
  vtkInternals& in = *this->Internals;
  vtkInternals::FrameState& f = in.Frame;
  f.Renderer = ren;
  f.Window = ren ? vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow()) : nullptr;
  if (!f.Window || !rgba || width < 1 || height < 1)
  {
    return;
  }
  ren->GetTiledSizeAndOrigin(&f.Width, &f.Height, &f.X0, &f.Y0);
  f.CastWidth = width;
  f.CastHeight = height;
  f.Settings.imageParts = 1;
  f.Settings.imagePart = 0;
  const std::size_t n = std::size_t(width) * std::size_t(height);
  in.Image.width = width;
  in.Image.height = height;
  in.Image.rgba.assign(rgba, rgba + 4 * n);
  in.Image.depth.assign(n, 1.f);
  in.ImageValid = false; // Image is not this mapper's cast any more
  in.TexturesHoldImage = false;
  in.DrawingOtherImage = true;
  this->Draw();
  in.DrawingOtherImage = false;
  in.TexturesHoldImage = false;
}

//------------------------------------------------------------------------------
int vtkOctreeVolumeMapper::FillInputPortInformation(int port, vtkInformation* info)
{
  if (!this->Superclass::FillInputPortInformation(port, info))
  {
    return 0;
  }
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataObjectTree");
  return 1;
}

namespace
{
// The leaves of a composite dataset the mapper renders: image data with points, by flat index.
// Leaves of other types are named in `others` (once per type); empty ones are left out silently.
std::vector<std::pair<unsigned int, vtkImageData*>> ImageLeaves(
  vtkDataObjectTree* tree, std::set<std::string>* others)
{
  std::vector<std::pair<unsigned int, vtkImageData*>> leaves;
  vtkSmartPointer<vtkDataObjectTreeIterator> it;
  it.TakeReference(tree->NewTreeIterator());
  it->VisitOnlyLeavesOn();
  it->SkipEmptyNodesOn();
  for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
  {
    vtkDataObject* leaf = it->GetCurrentDataObject();
    vtkImageData* image = vtkImageData::SafeDownCast(leaf);
    if (image && !Input::HasNoExtentAtAll(image))
    {
      leaves.emplace_back(it->GetCurrentFlatIndex(), image);
    }
    else if (!image && leaf && others && leaf->GetNumberOfElements(vtkDataObject::POINT) > 0)
    {
      others->insert(leaf->GetClassName());
    }
  }
  return leaves;
}

// Widens [range[0], range[1]] (empty: minimum above maximum) by the array's finite range.
void UniteFiniteRange(vtkDataArray* array, int component, double range[2])
{
  if (!array || component >= array->GetNumberOfComponents() || array->GetNumberOfTuples() == 0)
  {
    return;
  }
  double r[2];
  array->GetFiniteRange(r, component);
  if (!(r[0] <= r[1]))
  {
    return; // no finite value
  }
  const bool empty = !(range[0] <= range[1]);
  range[0] = empty ? r[0] : std::min(range[0], r[0]);
  range[1] = empty ? r[1] : std::max(range[1], r[1]);
}

// An image's box in its data coordinates (origin + spacing x extent, before the direction matrix).
std::array<double, 6> DataBox(vtkImageData* image)
{
  const int* e = image->GetExtent();
  const double* o = image->GetOrigin();
  const double* sp = image->GetSpacing();
  std::array<double, 6> box;
  for (int q = 0; q < 6; ++q)
  {
    box[q] = o[q / 2] + sp[q / 2] * e[q];
  }
  return box;
}

// Shading needs central differences across a face two leaves share, which a leaf alone cannot
// take, and the whole's adaptive-step figures need the terms across it (one layer unlit, two
// shaded: ov::StepField::BuildPart). A copy of `leaf` grown by `layers` point layers on each face
// beyond which another leaf (of the same spacing, on the same point lattice) has points, filled
// from it (points of the layers no leaf has repeat the leaf's own boundary), holding only the
// array `scalars` as its point scalars; nullptr when no face is shared or the array is not point
// data of one type.
vtkSmartPointer<vtkImageData> GhostedLeaf(vtkImageData* leaf, vtkDataArray* scalars,
  const std::vector<std::pair<vtkImageData*, vtkDataArray*>>& all, int layers)
{
  const int* e = leaf->GetExtent();
  const double* o = leaf->GetOrigin();
  const double* sp = leaf->GetSpacing();
  // The leaf and tuple holding lattice point (i, j, k) of `leaf`'s index space, or none.
  const auto find = [&](int i, int j, int k, vtkDataArray*& array) -> vtkIdType
  {
    const int p[3] = { i, j, k };
    for (const auto& other : all)
    {
      vtkImageData* n = other.first;
      if (n == leaf || !other.second ||
        other.second->GetNumberOfComponents() != scalars->GetNumberOfComponents() ||
        other.second->GetDataType() != scalars->GetDataType() ||
        !std::equal(sp, sp + 3, n->GetSpacing()))
      {
        continue;
      }
      const int* ne = n->GetExtent();
      int q[3];
      bool inside = true;
      for (int a = 0; a < 3 && inside; ++a)
      {
        const double x = (o[a] + sp[a] * p[a] - n->GetOrigin()[a]) / sp[a];
        q[a] = int(std::lround(x));
        inside = std::fabs(x - q[a]) < 1e-6 && q[a] >= ne[2 * a] && q[a] <= ne[2 * a + 1];
      }
      if (inside)
      {
        array = other.second;
        return (vtkIdType(q[2] - ne[4]) * (ne[3] - ne[2] + 1) + (q[1] - ne[2])) *
          (ne[1] - ne[0] + 1) +
          (q[0] - ne[0]);
      }
    }
    return -1;
  };
  // Grown where the point beyond the middle of a face belongs to another leaf.
  int g[6];
  std::copy(e, e + 6, g);
  bool grown = false;
  for (int q = 0; q < 6; ++q)
  {
    int p[3] = { (e[0] + e[1]) / 2, (e[2] + e[3]) / 2, (e[4] + e[5]) / 2 };
    p[q / 2] = q % 2 ? e[q] + 1 : e[q] - 1;
    vtkDataArray* unused = nullptr;
    if (e[q / 2 * 2] < e[q / 2 * 2 + 1] && find(p[0], p[1], p[2], unused) >= 0)
    {
      g[q] += q % 2 ? layers : -layers;
      grown = true;
    }
  }
  if (!grown)
  {
    return nullptr;
  }
  vtkNew<vtkImageData> out;
  out->SetExtent(g);
  out->SetOrigin(leaf->GetOrigin());
  out->SetSpacing(leaf->GetSpacing());
  out->SetDirectionMatrix(leaf->GetDirectionMatrix());
  vtkSmartPointer<vtkDataArray> values = vtk::TakeSmartPointer(scalars->NewInstance());
  values->SetName(scalars->GetName());
  values->SetNumberOfComponents(scalars->GetNumberOfComponents());
  values->SetNumberOfTuples(out->GetNumberOfPoints());
  // The leaf's own rows are copied whole where both arrays lay their tuples out contiguously.
  const bool rows = scalars->HasStandardMemoryLayout() && values->HasStandardMemoryLayout();
  const std::size_t tupleBytes =
    std::size_t(scalars->GetNumberOfComponents()) * std::size_t(scalars->GetDataTypeSize());
  vtkIdType id = 0;
  for (int k = g[4]; k <= g[5]; ++k)
  {
    for (int j = g[2]; j <= g[3]; ++j)
    {
      for (int i = g[0]; i <= g[1]; ++i, ++id)
      {
        const bool own = i >= e[0] && i <= e[1] && j >= e[2] && j <= e[3] && k >= e[4] && k <= e[5];
        if (own && rows && i == e[0])
        {
          const vtkIdType row =
            (vtkIdType(k - e[4]) * (e[3] - e[2] + 1) + (j - e[2])) * (e[1] - e[0] + 1);
          const int n = e[1] - e[0] + 1;
          std::memcpy(static_cast<char*>(values->GetVoidPointer(0)) + std::size_t(id) * tupleBytes,
            static_cast<const char*>(scalars->GetVoidPointer(0)) + std::size_t(row) * tupleBytes,
            std::size_t(n) * tupleBytes);
          i += n - 1;
          id += n - 1;
          continue;
        }
        vtkDataArray* from = scalars;
        vtkIdType t = -1;
        if (!own)
        {
          t = find(i, j, k, from);
        }
        if (t < 0)
        {
          from = scalars;
          const int c[3] = { std::min(std::max(i, e[0]), e[1]), std::min(std::max(j, e[2]), e[3]),
            std::min(std::max(k, e[4]), e[5]) };
          t = (vtkIdType(c[2] - e[4]) * (e[3] - e[2] + 1) + (c[1] - e[2])) * (e[1] - e[0] + 1) +
            (c[0] - e[0]);
        }
        values->SetTuple(id, t, from);
      }
    }
  }
  out->GetPointData()->SetScalars(values);
  return out;
}

// Whether two ghosted copies (GhostedLeaf) hold the same points and values.
bool SameImage(vtkImageData* a, vtkImageData* b)
{
  if (!a || !b)
  {
    return false;
  }
  vtkPointData* pa = a->GetPointData();
  vtkPointData* pb = b->GetPointData();
  if (!pa->GetScalars() || !pb->GetScalars() ||
    pa->GetNumberOfArrays() != pb->GetNumberOfArrays() ||
    !std::equal(a->GetExtent(), a->GetExtent() + 6, b->GetExtent()) ||
    !std::equal(a->GetOrigin(), a->GetOrigin() + 3, b->GetOrigin()) ||
    !std::equal(a->GetSpacing(), a->GetSpacing() + 3, b->GetSpacing()))
  {
    return false;
  }
  // The scalars and the 2-D transfer function's second array, when the copy holds one.
  for (int q = 0; q < pa->GetNumberOfArrays(); ++q)
  {
    vtkDataArray* va = pa->GetArray(q);
    vtkDataArray* vb = pb->GetArray(q);
    if (!va || !vb || va->GetDataType() != vb->GetDataType() ||
      va->GetNumberOfComponents() != vb->GetNumberOfComponents() ||
      va->GetNumberOfTuples() != vb->GetNumberOfTuples() ||
      (va->GetName() ? std::string(va->GetName()) : std::string()) !=
        (vb->GetName() ? std::string(vb->GetName()) : std::string()))
    {
      return false;
    }
    const std::size_t bytes =
      std::size_t(va->GetNumberOfValues()) * std::size_t(va->GetDataTypeSize());
    if (std::memcmp(va->GetVoidPointer(0), vb->GetVoidPointer(0), bytes) != 0)
    {
      return false;
    }
  }
  return true;
}
} // namespace

//------------------------------------------------------------------------------
vtkDataSet* vtkOctreeVolumeMapper::GetInput()
{
  vtkDataObject* object =
    this->GetNumberOfInputConnections(0) ? this->GetInputDataObject(0, 0) : nullptr;
  if (vtkDataObjectTree* tree = vtkDataObjectTree::SafeDownCast(object))
  {
    const auto leaves = ImageLeaves(tree, nullptr);
    return leaves.empty() ? nullptr : leaves.front().second;
  }
  return this->Superclass::GetInput();
}

//------------------------------------------------------------------------------
double* vtkOctreeVolumeMapper::GetBounds()
{
  vtkDataObjectTree* tree = this->GetNumberOfInputConnections(0)
    ? vtkDataObjectTree::SafeDownCast(this->GetInputDataObject(0, 0))
    : nullptr;
  if (!tree)
  {
    return this->Superclass::GetBounds();
  }
  this->Update(); // as the superclass does for vtkDataSet input
  tree = vtkDataObjectTree::SafeDownCast(this->GetInputDataObject(0, 0));
  vtkBoundingBox box;
  for (const auto& leaf :
    tree ? ImageLeaves(tree, nullptr) : std::vector<std::pair<unsigned int, vtkImageData*>>())
  {
    box.AddBounds(leaf.second->GetBounds());
  }
  if (box.IsValid())
  {
    box.GetBounds(this->Bounds);
  }
  else
  {
    vtkMath::UninitializeBounds(this->Bounds);
  }
  return this->Bounds;
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeMapper::GetTransfer2DRanges(vtkDataObject* input, const char* scalars,
  const char* yArray, int yComponent, double x[2], double y[2])
{
  x[0] = y[0] = 0.0;
  x[1] = y[1] = -1.0;
  std::vector<vtkImageData*> images;
  if (vtkImageData* image = vtkImageData::SafeDownCast(input))
  {
    images.push_back(image);
  }
  else if (vtkDataObjectTree* tree = vtkDataObjectTree::SafeDownCast(input))
  {
    for (const auto& leaf : ImageLeaves(tree, nullptr))
    {
      images.push_back(leaf.second);
    }
  }
  for (vtkImageData* image : images)
  {
    vtkPointData* pd = image->GetPointData();
    vtkDataArray* s = scalars && *scalars ? pd->GetArray(scalars) : pd->GetScalars();
    if (s && s->GetNumberOfComponents() == 1)
    {
      UniteFiniteRange(s, 0, x);
    }
    if (yArray && *yArray)
    {
      UniteFiniteRange(pd->GetArray(yArray), std::max(yComponent, 0), y);
    }
  }
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeMapper::RenderLeaves(vtkRenderer* ren, vtkVolume* vol, vtkDataObjectTree* tree)
{
  vtkInternals& in = *this->Internals;
  vtkInternals::FrameState& f = in.Frame;
  this->LastRaysCast = 0;
  this->LastSamples = 0;
  this->LastFrameWasCached = false;
  this->LastCastTime = 0.0;
  this->TimeToDraw = 0.0;
  f.Cached = false;
  f.Renderer = ren;
  f.Volume = vol;
  f.Input = nullptr;
  f.Property = vol ? vol->GetProperty() : nullptr;
  f.Window = ren ? vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow()) : nullptr;

  std::set<std::string> others;
  const auto leaves = ImageLeaves(tree, &others);
  for (const std::string& type : others)
  {
    this->ReportUnsupported(std::string("the composite input has leaves of type ") + type +
      ": only its vtkImageData leaves are rendered");
  }
  if (leaves.empty())
  {
    in.Leaves.clear();
    return; // an empty composite (ParaView's client, a rank without data): nothing to draw
  }
  if (!f.Property || !f.Window)
  {
    this->ReportError(!f.Property ? "volume has no property" : "needs an OpenGL render window");
    return;
  }
  if (this->RepeatedPeelingPass(ren, vol))
  {
    return;
  }

  // One sample grid for all leaves: steps of the smallest spacing, laid from the ray's entry into
  // their common box (the representation's whole-dataset box when it set one), so that a volume
  // split into leaves samples where the unsplit one does. Leaves with differing direction
  // matrices share no data coordinates: each then keeps its own grid.
  double grid[6];
  std::copy(this->SampleGridBounds, this->SampleGridBounds + 6, grid);
  const bool gridGiven = grid[0] <= grid[1] && grid[2] <= grid[3] && grid[4] <= grid[5];
  bool sameDirection = true;
  double minSpacing = std::numeric_limits<double>::infinity();
  vtkBoundingBox all;
  for (const auto& leaf : leaves)
  {
    const std::array<double, 6> box = DataBox(leaf.second);
    all.AddBounds(box.data());
    const double* sp = leaf.second->GetSpacing();
    minSpacing = std::min({ minSpacing, sp[0], sp[1], sp[2] });
    const double* d0 = leaves.front().second->GetDirectionMatrix()->GetData();
    const double* d = leaf.second->GetDirectionMatrix()->GetData();
    sameDirection = sameDirection && std::equal(d, d + 9, d0);
  }
  if (!gridGiven)
  {
    all.GetBounds(grid);
  }
  const bool shareGrid = sameDirection && (gridGiven || leaves.size() > 1);
  const double noGrid[6] = { 0, -1, 0, -1, 0, -1 };

  // The selected array of each leaf (nullptr: cell data or none).
  std::vector<std::pair<vtkImageData*, vtkDataArray*>> arrays;
  vtkMTimeType time = 0;
  for (const auto& leaf : leaves)
  {
    int cells = 0;
    vtkDataArray* a = vtkAbstractMapper::GetScalars(
      leaf.second, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cells);
    arrays.emplace_back(leaf.second, cells ? nullptr : a);
    time = std::max({ time, leaf.second->GetMTime(), a ? a->GetMTime() : 0 });
  }
  // The 2-D transfer function's second point array of each leaf (none: the gradient is the y
  // axis, or no 2-D function): the ghosted copies carry it too, grown the same way.
  const bool yNamed = f.Property->GetTransferFunctionMode() == vtkVolumeProperty::TF_2D &&
    this->Transfer2DYAxisArray && *this->Transfer2DYAxisArray;
  std::vector<std::pair<vtkImageData*, vtkDataArray*>> yArrays;
  for (const auto& leaf : leaves)
  {
    vtkDataArray* y =
      yNamed ? leaf.second->GetPointData()->GetArray(this->Transfer2DYAxisArray) : nullptr;
    yArrays.emplace_back(leaf.second, y);
    time = std::max(time, y ? y->GetMTime() : 0);
  }

  // Adaptive steps: the leaves take the whole's shortened and lengthened steps, as the pieces of
  // an MPI dataset do (ComputePieceSteps / SetCombinedPieceSteps, joined here by a maximum over
  // the leaves instead of over the ranks). Needs point data on one lattice (one spacing, origins
  // on the whole's grid; ComputePieceSteps checks the latter) and the whole here: under MPI the
  // representation's grid is larger than this rank's leaves, whose figures alone are not the
  // whole's, and they keep fixed steps.
  // A 2-D transfer function samples on the reference path, at the nominal step.
  bool leafSteps = shareGrid && leaves.size() > 1 && this->AdaptiveSteps &&
    this->LeafAdaptiveSteps && !this->PreIntegration &&
    f.Property->GetTransferFunctionMode() != vtkVolumeProperty::TF_2D &&
    this->CompositingMode != FirstHit && this->BlendMode == vtkVolumeMapper::COMPOSITE_BLEND;
  const double* sp0 = leaves.front().second->GetSpacing();
  for (std::size_t i = 0; i < leaves.size() && leafSteps; ++i)
  {
    leafSteps = arrays[i].second && std::equal(sp0, sp0 + 3, leaves[i].second->GetSpacing());
  }
  if (leafSteps)
  {
    double box[6];
    all.GetBounds(box);
    for (int q = 0; q < 6 && leafSteps; ++q)
    {
      leafSteps = std::fabs(box[q] - grid[q]) <= 1e-6 * sp0[q / 2];
    }
  }

  // Shading: the leaves get ghost layers from their neighbours (a copy of the selected point
  // array, made again when any leaf changes) and render their own box only, so that gradients
  // at shared faces are central differences as in the uncut volume. Adaptive steps: the same
  // (two layers shaded, one unlit), so that the leaves' step figures are the whole's and each
  // step across a shared face is taken whole by one leaf, as the whole volume takes it, its
  // shortened samples up to half a step beyond the face shaded from central differences there.
  // (Rendering the leaves themselves unlit, with the figures from grown copies, measured 0.6/255
  // RMSE, max 56/255, and -0.7 to +6 % of the whole's samples: partial steps at the faces.)
  const int layers = f.Property->GetShade(0) ? (leafSteps ? 2 : 1) : (leafSteps ? 1 : 0);
  std::map<unsigned int, vtkInternals::Ghosted> ghosted;
  if (shareGrid && leaves.size() > 1 && layers > 0)
  {
    for (std::size_t i = 0; i < leaves.size(); ++i)
    {
      auto found = in.GhostedLeaves.find(leaves[i].first);
      if (found != in.GhostedLeaves.end() && found->second.Leaf == leaves[i].second &&
        found->second.Array == arrays[i].second && found->second.Time == time &&
        found->second.Layers == layers)
      {
        ghosted[leaves[i].first] = found->second;
        continue;
      }
      vtkInternals::Ghosted& gl = ghosted[leaves[i].first];
      gl.Leaf = leaves[i].second;
      gl.Array = arrays[i].second;
      gl.Time = time;
      gl.Layers = layers;
      if (arrays[i].second)
      {
        gl.Image = GhostedLeaf(leaves[i].second, arrays[i].second, arrays, layers);
        vtkSmartPointer<vtkImageData> y = gl.Image && yArrays[i].second
          ? GhostedLeaf(leaves[i].second, yArrays[i].second, yArrays, layers)
          : nullptr;
        if (y && std::equal(y->GetExtent(), y->GetExtent() + 6, gl.Image->GetExtent()))
        {
          gl.Image->GetPointData()->AddArray(y->GetPointData()->GetScalars());
        }
      }
      // A copy equal to the one kept (another leaf changed, not this one's points or ghost
      // layers) keeps the kept one, and with it the leaf's octree and figures.
      if (found != in.GhostedLeaves.end() && found->second.Leaf == gl.Leaf &&
        found->second.Array == gl.Array && found->second.Layers == gl.Layers &&
        SameImage(found->second.Image, gl.Image))
      {
        gl.Image = found->second.Image;
      }
    }
  }
  in.GhostedLeaves.swap(ghosted);

  // The 2-D transfer function's axes span the whole input's ranges (unless given), so that the
  // leaves read the table as the unsplit volume would.
  double xRange[2], yRange[2];
  std::copy(this->Transfer2DXRange, this->Transfer2DXRange + 2, xRange);
  std::copy(this->Transfer2DYRange, this->Transfer2DYRange + 2, yRange);
  if (f.Property->GetTransferFunctionMode() == vtkVolumeProperty::TF_2D &&
    (!(xRange[0] <= xRange[1]) || !(yRange[0] <= yRange[1])))
  {
    double x[2], y[2];
    vtkOctreeVolumeMapper::GetTransfer2DRanges(tree,
      this->ArrayAccessMode == VTK_GET_ARRAY_BY_NAME ? this->ArrayName : nullptr,
      this->Transfer2DYAxisArray, this->Transfer2DYAxisComponent, x, y);
    if (!(xRange[0] <= xRange[1]))
    {
      std::copy(x, x + 2, xRange);
    }
    if (!(yRange[0] <= yRange[1]))
    {
      std::copy(y, y + 2, yRange);
    }
  }

  // Each leaf's mapper prepares its frame (volume view, tables, octree, settings) without casting.
  std::map<unsigned int, vtkSmartPointer<vtkOctreeVolumeMapper>> kept;
  std::vector<vtkOctreeVolumeMapper*> prepared;
  std::vector<std::pair<vtkOctreeVolumeMapper*, vtkImageData*>> order; // with its input
  int builds = 0, reclassifications = 0, updates = 0;
  for (const auto& leaf : leaves)
  {
    vtkSmartPointer<vtkOctreeVolumeMapper>& m = kept[leaf.first];
    auto found = in.Leaves.find(leaf.first);
    m = found != in.Leaves.end() ? found->second : vtkSmartPointer<vtkOctreeVolumeMapper>::New();
    m->Internals->WarnedAboutPeeling = true; // said once, by this mapper
    auto ghost = in.GhostedLeaves.find(leaf.first);
    vtkImageData* input = ghost != in.GhostedLeaves.end() && ghost->second.Image
      ? ghost->second.Image.GetPointer()
      : leaf.second;
    if (m->GetInput() != input)
    {
      m->SetInputData(input);
    }
    const std::array<double, 6> own = DataBox(leaf.second);
    const double noPiece[6] = { 0, -1, 0, -1, 0, -1 };
    m->SetPieceBounds(input != leaf.second ? own.data() : noPiece);
    // This mapper's settings (Set macros modify only on change, which keeps the leaf's caches).
    const double* sp = leaf.second->GetSpacing();
    const double leafMin = std::min({ sp[0], sp[1], sp[2] });
    m->SetSampleDistance(this->SampleDistance * minSpacing / leafMin); // one step for all
    m->SetCompositingMode(this->CompositingMode);
    m->SetEarlyTerminationOpacity(this->EarlyTerminationOpacity);
    m->SetFirstHitOpacityThreshold(this->FirstHitOpacityThreshold);
    m->SetNumberOfThreads(this->NumberOfThreads);
    m->SetImageSampleDistance(this->ImageSampleDistance);
    m->SetInteractiveImageSampleDistance(this->InteractiveImageSampleDistance);
    m->SetAutoAdjustImageSampleDistance(this->AutoAdjustImageSampleDistance);
    m->SetUseOctree(this->UseOctree);
    m->SetPreIntegration(this->PreIntegration);
    m->SetAdaptiveSteps(this->AdaptiveSteps);
    m->SetTransferFunctionResolution(this->TransferFunctionResolution);
    m->SetVectorMode(this->VectorMode);
    m->SetVectorComponent(this->VectorComponent);
    m->SetTransfer2DYAxisArray(this->Transfer2DYAxisArray);
    m->SetTransfer2DYAxisComponent(this->Transfer2DYAxisComponent);
    m->SetTransfer2DXRange(xRange);
    m->SetTransfer2DYRange(yRange);
    m->SetNumberOfImageParts(this->NumberOfImageParts);
    m->SetImagePart(this->ImagePart);
    m->SetBlendMode(this->BlendMode);
    m->SetScalarMode(this->ScalarMode);
    const std::string name = this->ArrayName ? this->ArrayName : "";
    const std::string leafName = m->GetArrayName() ? m->GetArrayName() : "";
    if (m->GetArrayAccessMode() != this->ArrayAccessMode || name != leafName ||
      m->GetArrayId() != this->ArrayId)
    {
      if (this->ArrayAccessMode == VTK_GET_ARRAY_BY_NAME)
      {
        m->SelectScalarArray(this->ArrayName);
      }
      else
      {
        m->SelectScalarArray(this->ArrayId);
      }
    }
    m->SetCropping(this->Cropping);
    m->SetCroppingRegionPlanes(this->CroppingRegionPlanes);
    m->SetCroppingRegionFlags(this->CroppingRegionFlags);
    m->SetClippingPlanes(this->ClippingPlanes);
    m->SetSampleGridBounds(shareGrid ? grid : noGrid);
    order.emplace_back(m, input);
  }
  this->CombineLeafSteps(leafSteps, grid, order);
  for (const auto& mi : order)
  {
    vtkOctreeVolumeMapper* m = mi.first;
    const int b0 = m->NumberOfOctreeBuilds, r0 = m->NumberOfOctreeReclassifications,
              u0 = m->NumberOfOctreeUpdates;
    m->ClearDeferredFrame();
    m->SetDeferCasting(true);
    m->Render(ren, vol);
    builds += m->NumberOfOctreeBuilds - b0;
    reclassifications += m->NumberOfOctreeReclassifications - r0;
    updates += m->NumberOfOctreeUpdates - u0;
    if (m->Internals->Deferred.Prepared)
    {
      prepared.push_back(m);
    }
  }
  in.Leaves.swap(kept);
  this->NumberOfOctreeBuilds += builds;
  this->NumberOfOctreeReclassifications += reclassifications;
  this->NumberOfOctreeUpdates += updates;
  this->LastNumberOfLeaves = int(prepared.size());
  if (prepared.empty())
  {
    return; // every leaf reported its problem, or none is in view
  }

  // The frame, as the leaves saw it (they share renderer, camera and settings).
  const vtkInternals::FrameState& lf = prepared.front()->Internals->Frame;
  const vtkInternals::DeferredFrame& ld = prepared.front()->Internals->Deferred;
  f.Width = lf.Width;
  f.Height = lf.Height;
  f.X0 = lf.X0;
  f.Y0 = lf.Y0;
  f.CastWidth = lf.CastWidth;
  f.CastHeight = lf.CastHeight;
  f.Settings = lf.Settings;
  if (this->DeferCasting)
  {
    // CastDeferredFrame() casts and composites the leaves (exact parallel compositing).
    vtkInternals::DeferredFrame& d = in.Deferred;
    std::copy(ld.WorldToClip, ld.WorldToClip + 16, d.WorldToClip);
    std::copy(ld.Viewport, ld.Viewport + 2, d.Viewport);
    std::copy(ld.CastSize, ld.CastSize + 2, d.CastSize);
    d.ImageSampleDistance = ld.ImageSampleDistance;
    d.Settings = ld.Settings;
    d.Prepared = true;
    in.DeferredLeaves = prepared;
    return;
  }

  double t0 = vtkTimerLog::GetUniversalTime();
  this->ReadOpaqueDepth();
  in.StageTime[DepthStage] = vtkTimerLog::GetUniversalTime() - t0;

  // Drawn again from the cache when no leaf's image would change (each leaf's signature holds its
  // camera, data, property, settings and lights) and the opaque depth is as it was.
  std::vector<double> sig{ -1.0, double(leaves.size()) };
  for (std::size_t i = 0; i < prepared.size(); ++i)
  {
    const std::vector<double>& ls = prepared[i]->Internals->Frame.Signature;
    sig.push_back(double(ls.size()));
    sig.insert(sig.end(), ls.begin(), ls.end());
  }
  for (const auto& leaf : leaves)
  {
    sig.push_back(double(leaf.first));
  }
  f.Cached = in.ImageValid && sig == in.Signature && in.Image.width == f.CastWidth &&
    in.Image.height == f.CastHeight && in.DepthSmall == in.CastDepth;
  this->LastFrameWasCached = f.Cached;
  this->LastImageSize[0] = f.CastWidth;
  this->LastImageSize[1] = f.CastHeight;
  t0 = vtkTimerLog::GetUniversalTime();
  if (!f.Cached)
  {
    in.DeferredLeaves = prepared;
    CastImage image;
    const bool cast = this->CastLeaves(
      ld.WorldToClip, f.Width, f.Height, f.Width, f.Height, in.Depth.data(), image);
    in.DeferredLeaves.clear();
    in.TexturesHoldImage = false;
    if (!cast)
    {
      in.ImageValid = false;
      return;
    }
    in.Image.width = image.width;
    in.Image.height = image.height;
    in.Image.rgba.swap(image.rgba);
    in.Image.depth.swap(image.depth);
    in.Signature.swap(sig);
    in.CastDepth = in.DepthSmall;
    in.ImageValid = true;
    in.LastError.clear();
  }
  in.StageTime[CastStage] = vtkTimerLog::GetUniversalTime() - t0;
  t0 = vtkTimerLog::GetUniversalTime();
  const bool drawn = this->Draw();
  in.StageTime[DrawStage] = vtkTimerLog::GetUniversalTime() - t0;
  if (drawn)
  {
    in.DrawnFrame = in.FrameNumber;
  }
  this->TimeToDraw = in.StageTime[CastStage] + in.StageTime[DrawStage];
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeMapper::CombineLeafSteps(bool use, const double grid[6],
  const std::vector<std::pair<vtkOctreeVolumeMapper*, vtkImageData*>>& leaves)
{
  vtkInternals& in = *this->Internals;
  vtkVolumeProperty* prop = in.Frame.Property;
  if (!use || !prop)
  {
    if (!in.LeafStepsKey.empty())
    {
      for (const auto& leaf : leaves)
      {
        leaf.first->ClearPieceSteps();
        leaf.first->Modified(); // a cached image may hold the whole's steps
      }
      in.LeafStepsKey.clear();
    }
    return;
  }
  // What the figures depend on: the whole's grid, the array selection and how it is read, and
  // every leaf's rendered input (the leaf or its ghosted copy) and selected array, with times.
  std::vector<double> key(grid, grid + 6);
  const auto addPointer = [&key](const void* p)
  {
    const auto v = reinterpret_cast<std::uintptr_t>(p);
    key.push_back(double(v & 0xffffffffu));
    key.push_back(double(std::uint64_t(v) >> 32));
  };
  key.insert(key.end(),
    { double(this->ScalarMode), double(this->ArrayAccessMode), double(this->ArrayId),
      double(this->VectorMode), double(this->VectorComponent),
      double(prop->GetIndependentComponents()) });
  for (const char* c = this->ArrayName ? this->ArrayName : ""; *c; ++c)
  {
    key.push_back(double(*c));
  }
  for (const auto& leaf : leaves)
  {
    vtkOctreeVolumeMapper* m = leaf.first;
    int cells = 0;
    vtkDataArray* a = vtkAbstractMapper::GetScalars(
      leaf.second, m->ScalarMode, m->ArrayAccessMode, m->ArrayId, m->ArrayName, cells);
    addPointer(m);
    addPointer(leaf.second);
    addPointer(a);
    key.push_back(double(leaf.second->GetMTime()));
    key.push_back(double(a ? a->GetMTime() : 0));
    key.push_back(double(cells));
  }
  if (key == in.LeafStepsKey)
  {
    return; // the leaves hold the figures (or, where they could not be made, fixed steps)
  }
  in.LeafStepsKey = key;
  ++this->NumberOfLeafStepComputations;
  // Each leaf's part on the whole's block grid, joined by an element-wise maximum. The terms
  // across a shared face need the neighbours' points beyond it (one layer unlit, two shaded:
  // ov::StepField::BuildPart): the leaves' ghosted copies (RenderLeaves) hold them.
  const double* sp = leaves.front().second->GetSpacing();
  const double origin[3] = { grid[0], grid[2], grid[4] };
  int cells[3];
  for (int a = 0; a < 3; ++a)
  {
    cells[a] = std::max(int(std::llround((grid[2 * a + 1] - grid[2 * a]) / sp[a])), 1);
  }
  std::vector<float> combined, part;
  bool all = true;
  for (std::size_t i = 0; i < leaves.size(); ++i)
  {
    all = leaves[i].first->ComputePieceSteps(leaves[i].second, prop, origin, cells, part) && all;
    if (combined.empty())
    {
      combined.swap(part);
      continue;
    }
    all = all && part.size() == combined.size();
    for (std::size_t j = 0; all && j < part.size(); ++j)
    {
      combined[j] = std::max(combined[j], part[j]);
    }
  }
  for (const auto& leaf : leaves)
  {
    // Every leaf or none: leaves of fixed steps beside leaves of the whole's would not split
    // the steps across their faces alike.
    if (!all || !leaf.first->SetCombinedPieceSteps(combined))
    {
      all = false;
    }
  }
  if (!all)
  {
    for (const auto& leaf : leaves)
    {
      leaf.first->ClearPieceSteps();
      leaf.first->Modified();
    }
  }
}

//------------------------------------------------------------------------------
bool vtkOctreeVolumeMapper::CastLeaves(const double worldToClip[16], int viewportWidth,
  int viewportHeight, int tileWidth, int tileHeight, const float* opaqueDepth, CastImage& image)
{
  vtkInternals& in = *this->Internals;
  const std::size_t n = in.DeferredLeaves.size();
  std::vector<CastImage> casts(n);
  std::vector<char> cast(n, 0);
  // Many leaves: one thread per leaf, the leaves in parallel (a team per leaf and frame costs
  // more than the leaf's rays when leaves are small); few: each leaf's tiles in parallel, which
  // balances uneven leaves. Each leaf's image is the same for any thread count.
  const int threads = ov::ResolveThreadCount(this->NumberOfThreads);
  const bool acrossLeaves = n > 1 && n >= 2 * std::size_t(threads);
  const auto castLeaf = [&](std::int64_t i)
  {
    vtkOctreeVolumeMapper* m = in.DeferredLeaves[std::size_t(i)];
    int& leafThreads = m->Internals->Deferred.Settings.numberOfThreads;
    const int own = leafThreads;
    leafThreads = acrossLeaves ? 1 : own;
    cast[std::size_t(i)] = m->CastDeferredFrame(worldToClip, viewportWidth, viewportHeight,
      tileWidth, tileHeight, opaqueDepth, casts[std::size_t(i)]);
    leafThreads = own;
  };
  const double start = vtkTimerLog::GetUniversalTime();
  if (acrossLeaves)
  {
    ov::ParallelFor(std::int64_t(n), threads, castLeaf);
  }
  else
  {
    for (std::size_t i = 0; i < n; ++i)
    {
      castLeaf(std::int64_t(i));
    }
  }
  const double castTime = vtkTimerLog::GetUniversalTime() - start;
  std::vector<ov::ImageLayer> layers;
  vtkIdType rays = 0, samples = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    vtkOctreeVolumeMapper* m = in.DeferredLeaves[i];
    if (!cast[i])
    {
      continue; // the leaf reported why
    }
    rays += m->LastRaysCast;
    samples += m->LastSamples;
    ov::ImageLayer l;
    l.width = casts[i].width;
    l.height = casts[i].height;
    l.rgba = casts[i].rgba.data();
    l.depth = casts[i].depth.data();
    l.value = casts[i].value.empty() ? nullptr : casts[i].value.data();
    l.order = int(i);
    layers.push_back(l);
  }
  if (layers.empty())
  {
    return false;
  }
  const double t0 = vtkTimerLog::GetUniversalTime();
  image.width = layers.front().width;
  image.height = layers.front().height;
  if (layers.front().value) // the leaves projected intensities (one-component scalars)
  {
    // The projections combine by the leaves' extremes, not by blending their colours.
    ov::SelectExtremeLayers(layers, image.width, image.height,
      this->BlendMode == vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND, this->NumberOfThreads,
      image.rgba, &image.depth, &image.value);
  }
  else
  {
    // Front to back stops where one ray through all the leaves would; back to front never
    // stops.
    const double termination =
      this->CompositingMode == FrontToBack ? this->EarlyTerminationOpacity : 2.0;
    ov::CompositeLayers(layers, image.width, image.height, termination,
      this->CompositingMode == FirstHit, this->NumberOfThreads, image.rgba, &image.depth);
  }
  this->LastRaysCast = rays;
  this->LastSamples = samples;
  this->LastCastTime = castTime + (vtkTimerLog::GetUniversalTime() - t0);
  this->LastImageSize[0] = image.width;
  this->LastImageSize[1] = image.height;
  return true;
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "SampleDistance: " << this->SampleDistance << "\n";
  os << indent << "Transfer2DYAxisArray: "
     << (this->Transfer2DYAxisArray ? this->Transfer2DYAxisArray : "(none)") << "\n";
  os << indent << "Transfer2DYAxisComponent: " << this->Transfer2DYAxisComponent << "\n";
  os << indent << "Transfer2DXRange: " << this->Transfer2DXRange[0] << ", "
     << this->Transfer2DXRange[1] << "\n";
  os << indent << "Transfer2DYRange: " << this->Transfer2DYRange[0] << ", "
     << this->Transfer2DYRange[1] << "\n";
  os << indent << "LastNumberOfLeaves: " << this->LastNumberOfLeaves << "\n";
  os << indent << "CompositingMode: "
     << (this->CompositingMode == FrontToBack
            ? "FrontToBack"
            : (this->CompositingMode == BackToFront ? "BackToFront" : "FirstHit"))
     << "\n";
  os << indent << "EarlyTerminationOpacity: " << this->EarlyTerminationOpacity << "\n";
  os << indent << "FirstHitOpacityThreshold: " << this->FirstHitOpacityThreshold << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "ImageSampleDistance: " << this->ImageSampleDistance << "\n";
  os << indent << "InteractiveImageSampleDistance: " << this->InteractiveImageSampleDistance
     << "\n";
  os << indent << "AutoAdjustImageSampleDistance: " << this->AutoAdjustImageSampleDistance << "\n";
  os << indent << "UseOctree: " << this->UseOctree << "\n";
  os << indent << "PreIntegration: " << this->PreIntegration << "\n";
  os << indent << "AdaptiveSteps: " << this->AdaptiveSteps << "\n";
  os << indent << "LeafAdaptiveSteps: " << this->LeafAdaptiveSteps << "\n";
  os << indent << "LastUsedPieceSteps: " << this->LastUsedPieceSteps << "\n";
  os << indent << "TransferFunctionResolution: " << this->TransferFunctionResolution << "\n";
  os << indent << "VectorMode: " << this->VectorMode
     << " VectorComponent: " << this->VectorComponent << "\n";
  os << indent << "SampleGridBounds: " << this->SampleGridBounds[0] << " "
     << this->SampleGridBounds[1] << " " << this->SampleGridBounds[2] << " "
     << this->SampleGridBounds[3] << " " << this->SampleGridBounds[4] << " "
     << this->SampleGridBounds[5] << "\n";
  os << indent << "NumberOfImageParts: " << this->NumberOfImageParts << "\n";
  os << indent << "ImagePart: " << this->ImagePart << "\n";
  os << indent << "ClearOtherImageParts: " << this->ClearOtherImageParts << "\n";
  os << indent << "PieceBounds: " << this->PieceBounds[0] << " " << this->PieceBounds[1] << " "
     << this->PieceBounds[2] << " " << this->PieceBounds[3] << " " << this->PieceBounds[4] << " "
     << this->PieceBounds[5] << "\n";
  os << indent << "DeferCasting: " << this->DeferCasting << "\n";
  os << indent << "NumberOfOctreeBuilds: " << this->NumberOfOctreeBuilds << "\n";
  os << indent << "NumberOfOctreeReclassifications: " << this->NumberOfOctreeReclassifications
     << "\n";
  for (int s = 0; s < NumberOfStages; ++s)
  {
    os << indent << "LastStageTime[" << GetStageName(s) << "]: " << this->Internals->StageTime[s]
       << "\n";
  }
}
