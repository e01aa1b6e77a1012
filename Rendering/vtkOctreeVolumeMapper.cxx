// SPDX-License-Identifier: BSD-3-Clause
#include "vtkOctreeVolumeMapper.h"

#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationObjectBaseVectorKey.h"
#include "vtkLight.h"
#include "vtkLightCollection.h"
#include "vtkMatrix3x3.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderPass.h"
#include "vtkOpenGLRenderUtilities.h"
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
#include "vtkTextureObject.h"
#include "vtkTimerLog.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkWeakPointer.h"
#include "vtk_glew.h"

#include "ovOctree.h"
#include "ovRenderer.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <new>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkOctreeVolumeMapper);

namespace
{
// Draws the premultiplied image; in first-hit mode also its depth. With image parts, only this
// mapper's tiles; the clearing pass instead writes transparent black over the other parts' tiles.
const char* QuadFragmentDecl = "uniform sampler2D colorTexture;\n"
                               "uniform sampler2D depthTexture;\n"
                               "uniform int writeDepth;\n"
                               "uniform int imageParts;\n"
                               "uniform int imagePart;\n"
                               "uniform int clearPass;\n"
                               "uniform vec2 tileCount;\n";
const char* QuadFragmentImpl =
  "  int part = 0;\n"
  "  if (imageParts > 1)\n"
  "  {\n"
  "    ivec2 tile = ivec2(floor(texCoord * tileCount));\n"
  "    part = (tile.x + tile.y) % imageParts;\n"
  "  }\n"
  "  if (clearPass != 0)\n"
  "  {\n"
  "    if (part == imagePart) { discard; }\n"
  "    gl_FragData[0] = vec4(0.0);\n"
  "    gl_FragDepth = gl_FragCoord.z;\n"
  "  }\n"
  "  else\n"
  "  {\n"
  "    vec4 color = texture(colorTexture, texCoord);\n"
  "    if (part != imagePart || color.a <= 0.0) { discard; }\n"
  "    gl_FragData[0] = color;\n"
  "    gl_FragDepth = writeDepth != 0 ? texture(depthTexture, texCoord).r"
  " : gl_FragCoord.z;\n"
  "  }\n";

// Edge of the kernel's image tiles, in cast pixels (the unit of image parts).
constexpr int CastTileSize = 16;

// What the input is, as far as the kernel is concerned.
enum class InputKind
{
  Invalid,
  Scalars,
  PackedRGBA32,
  PackedRGBA64,
  RGBA8
};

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
} // namespace

//------------------------------------------------------------------------------
class vtkOctreeVolumeMapper::vtkInternals
{
public:
  // Kernel view of the input, and what it was built from.
  ov::Volume Volume;
  InputKind Kind = InputKind::Invalid;
  std::vector<double> Converted; // scalars of types the kernel does not read directly
  vtkDataArray* Scalars = nullptr;
  vtkMTimeType ScalarsTime = 0;
  vtkMTimeType InputTime = 0;
  const void* ScalarsPointer = nullptr;
  bool CellData = false;

  ov::TransferFunction TF;
  vtkMTimeType TFTime = 0;
  double TFRange[2] = { 0, 0 };
  int TFResolution = 0;

  ov::Octree Octree;
  bool OctreeValid = false;
  vtkMTimeType OctreeTFTime = 0;

  // The last cast image and what it depended on.
  ov::Image Image;
  std::vector<double> Signature;
  std::vector<float> Depth;      // full-resolution opaque depth of the last cast
  std::vector<float> DepthSmall; // at the cast resolution
  std::vector<float> CastDepth;  // DepthSmall as it was for the cached image
  bool ImageValid = false;
  bool TextureHoldsCast = false; // the colour texture holds Image (not a DrawImage() image)

  // ---- Deferred casting (exact parallel compositing): what Render() prepared.
  struct DeferredFrame
  {
    bool Prepared = false;
    double WorldToClip[16];
    int Viewport[2] = { 0, 0 };
    double ImageSampleDistance = 1.0;
    vtkNew<vtkMatrix4x4> DataToWorld;
    ov::RenderSettings Settings;
    const ov::TransferFunction* TF = nullptr;
  };
  DeferredFrame Deferred;

  // Frame bookkeeping: several calls within one renderer frame (depth peeling passes).
  vtkWeakPointer<vtkRenderer> ObservedRenderer; // may die before the mapper
  unsigned long ObserverTag = 0;
  unsigned long Frame = 0;
  unsigned long DrawnFrame = ~0ul;
  bool WarnedAboutPeeling = false;
  std::string LastError;
  vtkMTimeType LastErrorInputTime = 0; // the input as it was when LastError was reported

  // OpenGL resources.
  vtkOpenGLQuadHelper* Quad = nullptr;
  vtkTextureObject* ColorTexture = nullptr;
  vtkTextureObject* DepthTexture = nullptr;

  ~vtkInternals() { this->StopObserving(); }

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

  void OnStart(vtkObject*, unsigned long, void*) { ++this->Frame; }

  void ReleaseGraphics(vtkWindow* w)
  {
    if (this->Quad)
    {
      this->Quad->ReleaseGraphicsResources(w);
      delete this->Quad;
      this->Quad = nullptr;
    }
    for (vtkTextureObject** t : { &this->ColorTexture, &this->DepthTexture })
    {
      if (*t)
      {
        (*t)->ReleaseGraphicsResources(w);
        (*t)->Delete();
        *t = nullptr;
      }
    }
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
  this->Internals->StopObserving();
  // GL resources must have been released with the window (ReleaseGraphicsResources); if not,
  // the context may be gone and only the memory is freed here.
  if (this->Internals->Quad)
  {
    delete this->Internals->Quad;
    this->Internals->Quad = nullptr;
  }
  for (vtkTextureObject* t : { this->Internals->ColorTexture, this->Internals->DepthTexture })
  {
    if (t)
    {
      t->Delete();
    }
  }
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeMapper::ReleaseGraphicsResources(vtkWindow* window)
{
  this->Internals->ReleaseGraphics(window);
  this->Internals->ImageValid = false;
}

namespace
{

bool IsIntegerType(int t)
{
  return t == VTK_INT || t == VTK_UNSIGNED_INT || t == VTK_LONG || t == VTK_UNSIGNED_LONG ||
    t == VTK_LONG_LONG || t == VTK_UNSIGNED_LONG_LONG || t == VTK_ID_TYPE;
}

// What the array is to the kernel: scalars, or colours carried by the voxels.
InputKind ClassifyArray(vtkDataArray* a, bool independent)
{
  if (!a)
  {
    return InputKind::Invalid;
  }
  const int nc = a->GetNumberOfComponents();
  const int type = a->GetDataType();
  if (nc == 4 && !independent && type == VTK_UNSIGNED_CHAR)
  {
    return InputKind::RGBA8;
  }
  if (nc != 1)
  {
    return InputKind::Invalid;
  }
  if (!independent && a->GetDataTypeSize() == 4 && IsIntegerType(type))
  {
    return InputKind::PackedRGBA32;
  }
  if (!independent && a->GetDataTypeSize() == 8 && IsIntegerType(type))
  {
    return InputKind::PackedRGBA64;
  }
  return InputKind::Scalars;
}

bool KernelScalarType(int vtkType, ov::VoxelType& t)
{
  switch (vtkType)
  {
    case VTK_UNSIGNED_CHAR:
      t = ov::VoxelType::UInt8;
      return true;
    case VTK_CHAR:
    case VTK_SIGNED_CHAR:
      t = ov::VoxelType::Int8;
      return true;
    case VTK_UNSIGNED_SHORT:
      t = ov::VoxelType::UInt16;
      return true;
    case VTK_SHORT:
      t = ov::VoxelType::Int16;
      return true;
    case VTK_INT:
      t = ov::VoxelType::Int32;
      return true;
    case VTK_FLOAT:
      t = ov::VoxelType::Float32;
      return true;
    case VTK_DOUBLE:
      t = ov::VoxelType::Float64;
      return true;
    default:
      return false;
  }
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

// ---- Bad input. Each check returns the one message that says what is wrong, or "" when the
// thing checked is usable. Render() reports a message once (again only after a good frame or a
// change of the input) and then draws nothing for the volume.

std::string Triple(const double v[3])
{
  std::ostringstream s;
  s << "(" << v[0] << ", " << v[1] << ", " << v[2] << ")";
  return s.str();
}

// True when the extent is empty along every axis: VTK's "no data here" (a fresh vtkImageData,
// ParaView's client, a rank without a piece), drawn as nothing without a message.
bool HasNoExtentAtAll(vtkImageData* image)
{
  const int* e = image->GetExtent();
  return e[0] > e[1] && e[2] > e[3] && e[4] > e[5];
}

// The image's own geometry: extent, spacing, origin, direction matrix.
std::string CheckImageGeometry(vtkImageData* image)
{
  const int* e = image->GetExtent();
  for (int a = 0; a < 3; ++a)
  {
    if (e[2 * a] > e[2 * a + 1])
    {
      std::ostringstream s;
      s << "the input image has no points: its extent (" << e[0] << ", " << e[1] << ", " << e[2]
        << ", " << e[3] << ", " << e[4] << ", " << e[5] << ") is empty along "
        << "xyz"[a];
      return s.str();
    }
  }
  const double* spacing = image->GetSpacing();
  for (int a = 0; a < 3; ++a)
  {
    if (!(spacing[a] > 0) || !std::isfinite(spacing[a]))
    {
      return "the input image's spacing " + Triple(spacing) +
        " is invalid: every spacing must be finite and > 0";
    }
  }
  const double* origin = image->GetOrigin();
  if (!std::isfinite(origin[0]) || !std::isfinite(origin[1]) || !std::isfinite(origin[2]))
  {
    return "the input image's origin " + Triple(origin) + " is not finite";
  }
  vtkMatrix3x3* d = image->GetDirectionMatrix();
  const double det = d->Determinant();
  if (!std::isfinite(det) || det == 0)
  {
    return "the input image's direction matrix is singular or not finite";
  }
  return std::string();
}

// Why vtkAbstractMapper::GetScalars found nothing to render: no array, or one that is not
// numeric (a vtkStringArray, ...).
std::string DescribeMissingScalars(
  vtkImageData* image, int scalarMode, int accessMode, int arrayId, const char* arrayName)
{
  vtkDataSetAttributes* data = nullptr;
  const char* where = "";
  if (scalarMode == VTK_SCALAR_MODE_USE_POINT_FIELD_DATA)
  {
    data = image->GetPointData();
    where = "point";
  }
  else if (scalarMode == VTK_SCALAR_MODE_USE_CELL_FIELD_DATA)
  {
    data = image->GetCellData();
    where = "cell";
  }
  else if (scalarMode == VTK_SCALAR_MODE_USE_FIELD_DATA)
  {
    return "field data (neither point nor cell data) cannot be rendered as a volume";
  }
  if (!data)
  {
    return "the input has no scalars to render (no active point or cell scalars)";
  }
  const bool byName = accessMode == VTK_GET_ARRAY_BY_NAME;
  vtkAbstractArray* a = byName ? (arrayName ? data->GetAbstractArray(arrayName) : nullptr)
                               : data->GetAbstractArray(arrayId);
  const std::string label = byName ? "'" + std::string(arrayName ? arrayName : "") + "'"
                                   : "number " + std::to_string(arrayId);
  if (!a)
  {
    return "the input has no " + std::string(where) + " array " + label + " to render";
  }
  return std::string(where) + " array " + label + " is a " + a->GetClassName() + " of " +
    a->GetDataTypeAsString() + ", not numeric: it cannot be rendered";
}

// Arrays of a shape the kernel does not read.
std::string DescribeUnsupportedArray(vtkDataArray* a, bool independent)
{
  std::ostringstream s;
  s << "array '" << (a->GetName() ? a->GetName() : "") << "' has " << a->GetNumberOfComponents()
    << " components of type " << a->GetDataTypeAsString()
    << ": supported are 1 component of a numeric type, or 4 unsigned char components (RGBA) "
       "with IndependentComponents off";
  if (a->GetNumberOfComponents() == 4 && independent)
  {
    s << " (IndependentComponents is on)";
  }
  return s.str();
}

// The array must hold one tuple per value of the grid (64-bit count: dims beyond 2^32 values).
std::string CheckTupleCount(vtkDataArray* a, const ov::Volume& v, bool cells)
{
  const std::int64_t need = v.dims[0] * v.dims[1] * v.dims[2];
  const std::int64_t have = std::int64_t(a->GetNumberOfTuples());
  if (need == have)
  {
    return std::string();
  }
  std::ostringstream s;
  s << "array '" << (a->GetName() ? a->GetName() : "") << "' has " << have
    << " tuples, but the image's " << v.dims[0] << " x " << v.dims[1] << " x " << v.dims[2]
    << (cells ? " cells" : " points") << " need " << need;
  return s.str();
}

// A transfer function without nodes maps everything to nothing (or black): say so.
std::string CheckTransferFunctions(vtkVolumeProperty* prop)
{
  if (prop->GetScalarOpacity(0)->GetSize() == 0)
  {
    return "the scalar opacity function has no points";
  }
  if (prop->GetColorChannels(0) == 1)
  {
    if (prop->GetGrayTransferFunction(0)->GetSize() == 0)
    {
      return "the gray transfer function has no points";
    }
  }
  else if (prop->GetRGBTransferFunction(0)->GetSize() == 0)
  {
    return "the colour transfer function has no points";
  }
  return std::string();
}

bool IsFinite(const vtkMatrix4x4* m)
{
  for (int i = 0; i < 4; ++i)
  {
    for (int j = 0; j < 4; ++j)
    {
      if (!std::isfinite(m->GetElement(i, j)))
      {
        return false;
      }
    }
  }
  return true;
}

// NaN or infinite matrices: from the camera (position, focal point, view up, view angle or
// clipping range) or from the vtkVolume (position, orientation, scale, user matrix).
std::string CheckCamera(
  const vtkMatrix4x4* viewProj, const vtkMatrix4x4* dataToWorld, vtkCamera* cam)
{
  if (!IsFinite(viewProj))
  {
    return "the camera is not usable: its view-projection matrix is not finite (position " +
      Triple(cam->GetPosition()) + ", focal point " + Triple(cam->GetFocalPoint()) + ", view up " +
      Triple(cam->GetViewUp()) + ")";
  }
  if (!IsFinite(dataToWorld))
  {
    return "the volume's matrix (position, orientation, scale or user matrix) is not finite";
  }
  return std::string();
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

} // namespace

//------------------------------------------------------------------------------
void vtkOctreeVolumeMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  vtkInternals& in = *this->Internals;
  this->LastRaysCast = 0;
  this->LastSamples = 0;
  this->LastFrameWasCached = false;
  this->TimeToDraw = 0.0;
  auto fail = [&](const std::string& message)
  {
    // One message per distinct problem, not one per frame: again only after a good frame (which
    // clears LastError) or once the input has changed.
    vtkDataObject* object = this->GetInputDataObject(0, 0);
    const vtkMTimeType inputTime = object ? object->GetMTime() : 0;
    if (message != in.LastError || inputTime != in.LastErrorInputTime)
    {
      vtkErrorMacro(<< message);
      in.LastError = message;
      in.LastErrorInputTime = inputTime;
    }
  };

  if (!this->GetNumberOfInputConnections(0) || !this->GetInputDataObject(0, 0))
  {
    return; // no input (the client, or a rank without data): nothing to draw, nothing to say
  }
  vtkImageData* input = vtkImageData::SafeDownCast(this->GetInputDataObject(0, 0));
  if (!input && vtkDataSet::SafeDownCast(this->GetInputDataObject(0, 0)) == nullptr &&
    this->GetInputDataObject(0, 0)->GetNumberOfElements(vtkDataObject::POINT) == 0)
  {
    return; // an empty placeholder (ParaView hands the client an empty partitioned dataset)
  }
  vtkVolumeProperty* prop = vol ? vol->GetProperty() : nullptr;
  vtkOpenGLRenderWindow* win =
    ren ? vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow()) : nullptr;
  if (!input || !prop || !win)
  {
    fail(!input ? std::string("the input is a ") + this->GetInputDataObject(0, 0)->GetClassName() +
          ": vtkOctreeVolumeMapper renders vtkImageData only"
                : (!prop ? "volume has no property" : "needs an OpenGL render window"));
    return;
  }
  if (HasNoExtentAtAll(input))
  {
    return; // an empty input renders nothing, silently (ranks without data)
  }
  {
    const std::string bad = CheckImageGeometry(input);
    if (!bad.empty())
    {
      fail(bad);
      return;
    }
  }
  int dims[3];
  input->GetDimensions(dims);

  // ---- Scalars and the kernel's view of them.
  int cellFlag = 0;
  vtkDataArray* scalars = vtkAbstractMapper::GetScalars(
    input, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
  const bool independent = prop->GetIndependentComponents() != 0;
  const InputKind kind = ClassifyArray(scalars, independent);
  if (kind == InputKind::Invalid)
  {
    fail(!scalars ? DescribeMissingScalars(input, this->ScalarMode, this->ArrayAccessMode,
                      this->ArrayId, this->ArrayName)
                  : DescribeUnsupportedArray(scalars, independent));
    return;
  }
  const bool packed = kind != InputKind::Scalars;
  const vtkMTimeType scalarsTime = scalars->GetMTime();
  const bool dataChanged = scalars != in.Scalars || scalarsTime != in.ScalarsTime ||
    input->GetMTime() != in.InputTime || kind != in.Kind || (cellFlag != 0) != in.CellData ||
    scalars->GetVoidPointer(0) != in.ScalarsPointer;
  if (dataChanged)
  {
    ov::Volume v;
    double spacing[3], origin[3];
    int extent[6];
    input->GetSpacing(spacing);
    input->GetOrigin(origin);
    input->GetExtent(extent);
    for (int a = 0; a < 3; ++a)
    {
      v.dims[a] = cellFlag ? std::max(dims[a] - 1, 1) : dims[a];
      v.spacing[a] = spacing[a];
      // Index (0,0,0) of the kernel is the first point of the extent. (The direction matrix
      // rotates about the image origin; it is applied in data -> world below.)
      v.origin[a] = origin[a] + spacing[a] * extent[2 * a];
    }
    v.centering = cellFlag ? ov::Centering::Cell : ov::Centering::Point;
    if (packed && !cellFlag)
    {
      // Colours per point: voxels centred on the points.
      v.centering = ov::Centering::Cell;
      for (int a = 0; a < 3; ++a)
      {
        v.origin[a] -= 0.5 * spacing[a];
      }
    }
    const std::string tuples = CheckTupleCount(scalars, v, cellFlag != 0);
    if (!tuples.empty())
    {
      fail(tuples);
      return;
    }
    in.Converted.clear();
    if (kind == InputKind::RGBA8 || kind == InputKind::PackedRGBA32)
    {
      v.type = ov::VoxelType::RGBA32;
      v.data = scalars->GetVoidPointer(0);
    }
    else if (kind == InputKind::PackedRGBA64)
    {
      v.type = ov::VoxelType::RGBA64;
      v.data = scalars->GetVoidPointer(0);
    }
    else if (KernelScalarType(scalars->GetDataType(), v.type))
    {
      v.data = scalars->GetVoidPointer(0);
    }
    else
    {
      // unsigned int, 64-bit integers, ...: a double copy, refreshed only when the data changes.
      const vtkIdType n = scalars->GetNumberOfTuples();
      try
      {
        in.Converted.resize(std::size_t(n));
      }
      catch (const std::bad_alloc&)
      {
        in.Converted = std::vector<double>();
        fail("out of memory: no room for a double copy of the " + std::to_string(n) +
          " values of " + scalars->GetDataTypeAsString() + " scalars");
        return;
      }
      for (vtkIdType i = 0; i < n; ++i)
      {
        in.Converted[std::size_t(i)] = scalars->GetComponent(i, 0);
      }
      v.type = ov::VoxelType::Float64;
      v.data = in.Converted.data();
    }
    const std::string err = v.Validate();
    if (!err.empty())
    {
      fail("invalid image: " + err.substr(0, err.size() >= 2 ? err.size() - 2 : 0)); // no "; "
      return;
    }
    in.Volume = v;
    in.Kind = kind;
    in.Scalars = scalars;
    in.ScalarsTime = scalarsTime;
    in.InputTime = input->GetMTime();
    in.ScalarsPointer = scalars->GetVoidPointer(0);
    in.CellData = cellFlag != 0;
    in.OctreeValid = false;
    in.ImageValid = false;
  }

  // ---- Transfer function tables (scalars only), sampled over the data range.
  vtkMTimeType tfTime = prop->GetMTime();
  if (!packed)
  {
    const std::string noNodes = CheckTransferFunctions(prop);
    if (!noNodes.empty())
    {
      fail(noNodes);
      return;
    }
    vtkPiecewiseFunction* opacity = prop->GetScalarOpacity(0);
    tfTime = std::max(tfTime, opacity->GetMTime());
    if (prop->GetColorChannels(0) == 1)
    {
      tfTime = std::max(tfTime, prop->GetGrayTransferFunction(0)->GetMTime());
    }
    else
    {
      tfTime = std::max(tfTime, prop->GetRGBTransferFunction(0)->GetMTime());
    }
    // Tables span the functions' own nodes (VTK's functions clamp outside them), not this
    // input's range: every piece of a distributed dataset then classifies identically.
    double range[2] = { 0, 0 };
    double colorRange[2], opacityRange[2];
    if (prop->GetColorChannels(0) == 1)
    {
      prop->GetGrayTransferFunction(0)->GetRange(colorRange);
    }
    else
    {
      prop->GetRGBTransferFunction(0)->GetRange(colorRange);
    }
    opacity->GetRange(opacityRange);
    range[0] = std::min(colorRange[0], opacityRange[0]);
    range[1] = std::max(colorRange[1], opacityRange[1]);
    if (!std::isfinite(range[0]) || !std::isfinite(range[1]) || !(range[1] > range[0]))
    {
      scalars->GetRange(range, 0);
    }
    if (!std::isfinite(range[0]) || !std::isfinite(range[1]))
    {
      range[0] = range[1] = 0;
    }
    if (!(range[1] > range[0]))
    {
      range[1] = range[0] + 1;
    }
    if (tfTime != in.TFTime || range[0] != in.TFRange[0] || range[1] != in.TFRange[1] ||
      this->TransferFunctionResolution != in.TFResolution || dataChanged)
    {
      const int n = this->TransferFunctionResolution;
      std::vector<float> rgb(3 * std::size_t(n));
      std::vector<float> op(static_cast<std::size_t>(n));
      if (prop->GetColorChannels(0) == 1)
      {
        std::vector<float> gray(static_cast<std::size_t>(n));
        prop->GetGrayTransferFunction(0)->GetTable(range[0], range[1], n, gray.data());
        for (int i = 0; i < n; ++i)
        {
          rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = gray[i];
        }
      }
      else
      {
        prop->GetRGBTransferFunction(0)->GetTable(range[0], range[1], n, rgb.data());
      }
      opacity->GetTable(range[0], range[1], n, op.data());
      const double unit = prop->GetScalarOpacityUnitDistance(0);
      in.TF.SetTables(range[0], range[1], std::move(rgb), std::move(op), unit > 0 ? unit : 1.0);
      in.TFTime = tfTime;
      in.TFRange[0] = range[0];
      in.TFRange[1] = range[1];
      in.TFResolution = n;
      in.ImageValid = false;
    }
  }

  // ---- Octree: built when the data changes, re-derived when only the classification does.
  const ov::TransferFunction* tf = packed ? nullptr : &in.TF;
  if (!in.OctreeValid)
  {
    this->UpdateProgress(0.0);
    const std::string built = BuildOctree(in.Octree, in.Volume, tf, this->NumberOfThreads,
      [this](double fraction) { this->UpdateProgress(fraction); });
    if (!built.empty())
    {
      fail(built);
      return;
    }
    ++this->NumberOfOctreeBuilds;
    in.OctreeValid = true;
    in.OctreeTFTime = in.TFTime;
    this->UpdateProgress(1.0);
  }
  else if (!packed && in.OctreeTFTime != in.TFTime)
  {
    in.Octree.Reclassify(in.Volume, in.TF, this->NumberOfThreads);
    ++this->NumberOfOctreeReclassifications;
    in.OctreeTFTime = in.TFTime;
  }

  // ---- Camera: world -> clip for this renderer's (tiled) viewport, and data -> world.
  int width, height, x0, y0;
  ren->GetTiledSizeAndOrigin(&width, &height, &x0, &y0);
  if (width < 1 || height < 1)
  {
    // Outside this tile (tiled displays) is nothing to draw; an empty viewport is a mistake.
    const int* size = ren->GetSize();
    if (size[0] < 1 || size[1] < 1)
    {
      fail("the renderer's viewport is empty (" + std::to_string(size[0]) + " x " +
        std::to_string(size[1]) + " pixels)");
    }
    return;
  }
  vtkCamera* cam = ren->GetActiveCamera();
  vtkNew<vtkMatrix4x4> viewProj;
  vtkMatrix4x4::Multiply4x4(cam->GetProjectionTransformMatrix(ren->GetTiledAspectRatio(), -1, 1),
    cam->GetViewTransformMatrix(), viewProj);
  vtkNew<vtkMatrix4x4> dataToWorld;
  vol->GetModelToWorldMatrix(dataToWorld);
  vtkMatrix3x3* direction = input->GetDirectionMatrix();
  if (!IsIdentity(direction))
  {
    // Index space is rotated about the origin: fold that into data -> world.
    double origin[3];
    input->GetOrigin(origin);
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
  vtkNew<vtkMatrix4x4> dataToClip;
  vtkMatrix4x4::Multiply4x4(viewProj, dataToWorld, dataToClip);
  {
    const std::string badCamera = CheckCamera(viewProj, dataToWorld, cam);
    if (!badCamera.empty())
    {
      fail(badCamera);
      return;
    }
  }

  // ---- Settings for the kernel.
  ov::RenderSettings rs;
  const double minSpacing =
    std::min({ in.Volume.spacing[0], in.Volume.spacing[1], in.Volume.spacing[2] });
  // vtkSetClampMacro lets NaN through; the kernel replaces non-finite values by its defaults.
  rs.sampleDistance = this->SampleDistance * minSpacing;
  rs.mode = static_cast<ov::CompositingMode>(this->CompositingMode);
  rs.earlyTerminationOpacity = this->EarlyTerminationOpacity;
  rs.firstHitOpacityThreshold = this->FirstHitOpacityThreshold;
  rs.numberOfThreads = this->NumberOfThreads;
  rs.tileSize = CastTileSize;
  rs.imageParts = this->NumberOfImageParts;
  rs.imagePart = std::min(this->ImagePart, this->NumberOfImageParts - 1);
  rs.useOctree = this->UseOctree;
  rs.interpolation = prop->GetInterpolationType() == VTK_NEAREST_INTERPOLATION
    ? ov::Interpolation::Nearest
    : ov::Interpolation::Linear;
  {
    const double unit = prop->GetScalarOpacityUnitDistance(0);
    rs.voxelUnitDistance = unit > 0 ? unit : 1.0;
  }
  const double* grid = this->SampleGridBounds;
  if (grid[0] <= grid[1] && grid[2] <= grid[3] && grid[4] <= grid[5])
  {
    rs.sampleAnchor.enabled = true;
    for (int q = 0; q < 6; ++q)
    {
      rs.sampleAnchor.bounds[q] = grid[q];
    }
  }
  if (this->Cropping)
  {
    rs.cropping.enabled = true;
    for (int q = 0; q < 6; ++q)
    {
      rs.cropping.planes[q] = this->CroppingRegionPlanes[q];
    }
    rs.cropping.flags = this->CroppingRegionFlags;
  }
  if (this->ClippingPlanes)
  {
    // World plane n . (x - o) >= 0 with x = A y + b becomes (A^T n) . y + n . (b - o) >= 0.
    this->ClippingPlanes->InitTraversal();
    while (vtkPlane* plane = this->ClippingPlanes->GetNextItem())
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
      rs.clipPlanes.push_back(p);
    }
  }
  if (const double* pb = this->PieceBounds; pb[0] <= pb[1] && pb[2] <= pb[3] && pb[4] <= pb[5])
  {
    // Ghost layers beyond the piece supply neighbours only; steps across a face shared with a
    // neighbouring piece are taken whole by the piece holding their midpoint.
    rs.piece.enabled = true;
    std::copy(pb, pb + 6, rs.piece.bounds.begin());
  }
  std::vector<double> lightSignature; // every light parameter that reaches the kernel
  if (prop->GetShade(0))
  {
    rs.shading.enabled = true;
    rs.shading.ambient = float(prop->GetAmbient(0));
    rs.shading.diffuse = float(prop->GetDiffuse(0));
    rs.shading.specular = float(prop->GetSpecular(0));
    rs.shading.specularPower = float(prop->GetSpecularPower(0));
    // Directions towards the lights, taken back from world to data coordinates (the inverse of
    // the linear part; exact for rotations and uniform scales).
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
      double p[3], f[3];
      light->GetTransformedPosition(p);
      light->GetTransformedFocalPoint(f);
      const double w[3] = { p[0] - f[0], p[1] - f[1], p[2] - f[2] };
      ov::Light l;
      for (int i = 0; i < 3; ++i)
      {
        l.direction[i] = worldToData->GetElement(i, 0) * w[0] +
          worldToData->GetElement(i, 1) * w[1] + worldToData->GetElement(i, 2) * w[2];
      }
      double c[3];
      light->GetDiffuseColor(c);
      l.color = { float(c[0]), float(c[1]), float(c[2]) };
      l.intensity = float(light->GetIntensity());
      rs.shading.lights.push_back(l);
      lightSignature.insert(
        lightSignature.end(), { w[0], w[1], w[2], c[0], c[1], c[2], double(l.intensity) });
    }
  }
  if (!packed && prop->HasGradientOpacity(0) && !prop->GetDisableGradientOpacity(0))
  {
    vtkPiecewiseFunction* go = prop->GetGradientOpacity(0);
    double range[2];
    go->GetRange(range);
    rs.gradientOpacity.enabled = true;
    rs.gradientOpacity.rangeMin = range[0];
    rs.gradientOpacity.rangeMax = range[1] > range[0] ? range[1] : range[0] + 1;
    rs.gradientOpacity.table.resize(256);
    go->GetTable(rs.gradientOpacity.rangeMin, rs.gradientOpacity.rangeMax, 256,
      rs.gradientOpacity.table.data());
    tfTime = std::max(tfTime, go->GetMTime());
  }

  // ---- Image size: coarser while the user interacts.
  // Interactive frames: the window asks for more than one frame a second (VTK's interactors and
  // ParaView's interactive renders do; still renders ask for far less).
  const bool interactive = this->AutoAdjustImageSampleDistance && win->GetDesiredUpdateRate() > 1.0;
  double isd = interactive ? this->InteractiveImageSampleDistance : this->ImageSampleDistance;
  isd = std::isfinite(isd) ? std::min(std::max(isd, 1.0), 16.0) : 1.0; // NaN passes the clamp macro
  const int castW = std::max(1, int(std::lround(width / isd)));
  const int castH = std::max(1, int(std::lround(height / isd)));
  // A magnified image part interpolates across its border: cast a pixel more around it.
  rs.imagePartMargin = castW != width || castH != height ? 1 : 0;

  // ---- Deferred casting: record the frame; CastDeferredFrame() casts it after compositing.
  if (this->DeferCasting)
  {
    vtkInternals::DeferredFrame& d = in.Deferred;
    for (int i = 0; i < 16; ++i)
    {
      d.WorldToClip[i] = viewProj->GetElement(i / 4, i % 4);
    }
    d.Viewport[0] = width;
    d.Viewport[1] = height;
    d.ImageSampleDistance = isd;
    d.DataToWorld->DeepCopy(dataToWorld);
    d.Settings = rs;
    d.TF = tf;
    d.Prepared = true;
    return;
  }

  // ---- Opaque geometry drawn so far: its depth stops the rays.
  vtkOpenGLState* state = win->GetState();
  in.Depth.resize(std::size_t(width) * std::size_t(height));
  {
    // The depth of the framebuffer being drawn into now. Under IceT that is IceT's own buffer,
    // not the window's render framebuffer (which then holds the previous composited frame, with
    // every rank's geometry in it), so read the bound one directly when it is single-sampled.
    unsigned int drawBinding = 0, drawBuffer = 0;
    state->GetCurrentDrawFramebufferState(drawBinding, drawBuffer);
    GLint samples = 0;
    glGetIntegerv(GL_SAMPLES, &samples);
    bool read = false;
    if (samples <= 1)
    {
      state->PushReadFramebufferBinding();
      state->vtkglBindFramebuffer(GL_READ_FRAMEBUFFER, drawBinding);
      glPixelStorei(GL_PACK_ALIGNMENT, 1);
      glReadPixels(x0, y0, width, height, GL_DEPTH_COMPONENT, GL_FLOAT, in.Depth.data());
      read = glGetError() == GL_NO_ERROR;
      state->PopReadFramebufferBinding();
    }
    if (!read)
    {
      // Multisampled: GetZbufferData resolves it (from the window's render framebuffer) and
      // leaves the scissor test off; keep the caller's scissor state.
      vtkOpenGLState::ScopedglEnableDisable scissor(state, GL_SCISSOR_TEST);
      if (!win->GetZbufferData(x0, y0, x0 + width - 1, y0 + height - 1, in.Depth.data()))
      {
        std::fill(in.Depth.begin(), in.Depth.end(), 1.f);
      }
    }
  }
  in.DepthSmall.resize(std::size_t(castW) * std::size_t(castH));
  for (int y = 0; y < castH; ++y)
  {
    const int sy = std::min(height - 1, int((y + 0.5) * height / castH));
    for (int x = 0; x < castW; ++x)
    {
      const int sx = std::min(width - 1, int((x + 0.5) * width / castW));
      in.DepthSmall[std::size_t(y) * castW + x] = in.Depth[std::size_t(sy) * width + sx];
    }
  }

  // ---- Depth peeling calls the volume pass several times per frame; cast and draw once.
  in.Observe(ren);
  vtkInformation* keys = vol->GetPropertyKeys();
  bool peeling = false;
  if (keys && keys->Has(vtkOpenGLRenderPass::RenderPasses()))
  {
    const int n = keys->Length(vtkOpenGLRenderPass::RenderPasses());
    for (int i = 0; i < n; ++i)
    {
      vtkObjectBase* pass = keys->Get(vtkOpenGLRenderPass::RenderPasses(), i);
      peeling = peeling || (pass && pass->IsA("vtkDualDepthPeelingPass"));
    }
  }
  if (peeling)
  {
    if (!in.WarnedAboutPeeling)
    {
      vtkWarningMacro("vtkOctreeVolumeMapper draws one image per frame and cannot take part in "
                      "depth peeling of volumes; turning UseDepthPeelingForVolumes off on the "
                      "renderer (the volume then composites after the translucent geometry).");
      in.WarnedAboutPeeling = true;
    }
    ren->SetUseDepthPeelingForVolumes(false);
    if (in.DrawnFrame == in.Frame)
    {
      return;
    }
  }

  // ---- Cast, unless nothing the image depends on has changed.
  std::vector<double> signature;
  signature.reserve(64);
  for (int i = 0; i < 4; ++i)
  {
    for (int j = 0; j < 4; ++j)
    {
      signature.push_back(dataToClip->GetElement(i, j));
    }
  }
  for (double v : { double(castW), double(castH), double(width), double(height), double(x0),
         double(y0), double(in.ScalarsTime), double(in.InputTime), double(tfTime),
         double(this->GetMTime()), double(vol->GetMTime()) })
  {
    signature.push_back(v);
  }
  signature.insert(signature.end(), lightSignature.begin(), lightSignature.end());
  // A vtkPlane moved inside the collection changes neither the collection nor the mapper.
  for (const ov::ClipPlane& p : rs.clipPlanes)
  {
    signature.insert(signature.end(), { p.normal[0], p.normal[1], p.normal[2], p.offset });
  }
  // Other geometry may have moved without any of these changing: compare its depth too.
  const bool cached = in.ImageValid && signature == in.Signature && in.Image.width == castW &&
    in.Image.height == castH && in.DepthSmall == in.CastDepth;
  if (!cached)
  {
    ov::Camera camera;
    camera.viewProjection = RowMajor(dataToClip);
    camera.width = castW;
    camera.height = castH;
    camera.depthLimit = in.DepthSmall.data();
    vtkNew<vtkTimerLog> timer;
    timer->StartTimer();
    const ov::FrameStats stats = ov::Render(in.Volume, in.Octree, tf, camera, rs, in.Image);
    timer->StopTimer();
    if (!stats.error.empty())
    {
      fail("cannot render: " + stats.error);
      in.ImageValid = false;
      return;
    }
    in.LastError.clear();
    this->LastRaysCast = vtkIdType(stats.raysCast);
    this->LastSamples = vtkIdType(stats.samples);
    this->LastCastTime = timer->GetElapsedTime();
    in.Signature = signature;
    in.CastDepth = in.DepthSmall;
    in.ImageValid = true;
  }
  this->LastFrameWasCached = cached;
  this->LastImageSize[0] = castW;
  this->LastImageSize[1] = castH;

  // ---- Draw the image over the viewport as one quad.
  vtkNew<vtkTimerLog> drawTimer;
  drawTimer->StartTimer();
  QuadDraw q;
  q.X0 = x0;
  q.Y0 = y0;
  q.Width = width;
  q.Height = height;
  q.ImageWidth = castW;
  q.ImageHeight = castH;
  q.Rgba = in.Image.rgba.data();
  q.Depth = in.Image.depth.data();
  q.Upload = !cached || !in.TextureHoldsCast;
  q.FirstHit = this->CompositingMode == FirstHit;
  q.Parts = rs.imageParts;
  q.Part = rs.imagePart;
  q.ClearOtherParts = rs.imageParts > 1 && this->ClearOtherImageParts;
  if (!this->DrawQuad(ren, q))
  {
    fail("could not compile the image shader");
    return;
  }
  in.TextureHoldsCast = true;
  drawTimer->StopTimer();
  in.DrawnFrame = in.Frame;
  this->TimeToDraw = (cached ? 0.0 : this->LastCastTime) + drawTimer->GetElapsedTime();
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeMapper::ClearDeferredFrame()
{
  this->Internals->Deferred.Prepared = false;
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
  const int castW = std::max(1, int(std::lround(tileWidth / d.ImageSampleDistance)));
  const int castH = std::max(1, int(std::lround(tileHeight / d.ImageSampleDistance)));
  // The tile is the lower left tileWidth x tileHeight pixels of the viewport the frame was
  // drawn in (IceT renders a reduced image there): map that corner onto the whole clip square.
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
  vtkNew<vtkTimerLog> timer;
  timer->StartTimer();
  ov::Image cast;
  const ov::FrameStats stats = ov::Render(in.Volume, in.Octree, d.TF, camera, d.Settings, cast);
  timer->StopTimer();
  if (!stats.error.empty())
  {
    vtkErrorMacro(<< "cannot render: " << stats.error);
    return false;
  }
  this->LastRaysCast = vtkIdType(stats.raysCast);
  this->LastSamples = vtkIdType(stats.samples);
  this->LastCastTime = timer->GetElapsedTime();
  this->LastImageSize[0] = castW;
  this->LastImageSize[1] = castH;
  image.width = castW;
  image.height = castH;
  image.rgba.swap(cast.rgba);
  image.depth.swap(cast.depth);
  return true;
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeMapper::DrawImage(vtkRenderer* ren, int width, int height, const float* rgba)
{
  if (!ren || !rgba || width < 1 || height < 1 ||
    !vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow()))
  {
    return;
  }
  QuadDraw q;
  ren->GetTiledSizeAndOrigin(&q.Width, &q.Height, &q.X0, &q.Y0);
  q.ImageWidth = width;
  q.ImageHeight = height;
  q.Rgba = rgba;
  q.Upload = true;
  if (!this->DrawQuad(ren, q))
  {
    vtkErrorMacro("could not compile the image shader");
  }
  this->Internals->TextureHoldsCast = false;
}

//------------------------------------------------------------------------------
bool vtkOctreeVolumeMapper::DrawQuad(vtkRenderer* ren, const QuadDraw& q)
{
  vtkInternals& in = *this->Internals;
  vtkOpenGLRenderWindow* win = vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow());
  vtkOpenGLState* state = win->GetState();
  const int x0 = q.X0, y0 = q.Y0, width = q.Width, height = q.Height;
  const int castW = q.ImageWidth, castH = q.ImageHeight;
  if (!in.Quad)
  {
    std::string fs = vtkOpenGLRenderUtilities::GetFullScreenQuadFragmentShaderTemplate();
    vtkShaderProgram::Substitute(fs, "//VTK::FSQ::Decl", QuadFragmentDecl);
    vtkShaderProgram::Substitute(fs, "//VTK::FSQ::Impl", QuadFragmentImpl);
    in.Quad = new vtkOpenGLQuadHelper(
      win, vtkOpenGLRenderUtilities::GetFullScreenQuadVertexShader().c_str(), fs.c_str(), "");
    if (!in.Quad->Program)
    {
      delete in.Quad;
      in.Quad = nullptr;
      return false;
    }
  }
  else
  {
    win->GetShaderCache()->ReadyShaderProgram(in.Quad->Program);
  }
  if (!in.ColorTexture)
  {
    in.ColorTexture = vtkTextureObject::New();
    in.DepthTexture = vtkTextureObject::New();
  }
  in.ColorTexture->SetContext(win);
  in.DepthTexture->SetContext(win);
  if (q.Upload || int(in.ColorTexture->GetWidth()) != castW ||
    int(in.ColorTexture->GetHeight()) != castH)
  {
    in.ColorTexture->Create2DFromRaw(
      unsigned(castW), unsigned(castH), 4, VTK_FLOAT, const_cast<float*>(q.Rgba));
    std::vector<float> far;
    if (!q.Depth)
    {
      far.assign(std::size_t(castW) * std::size_t(castH), 1.f);
    }
    in.DepthTexture->Create2DFromRaw(unsigned(castW), unsigned(castH), 1, VTK_FLOAT,
      const_cast<float*>(q.Depth ? q.Depth : far.data()));
  }
  const bool magnify = castW != width || castH != height;
  in.ColorTexture->SetMinificationFilter(
    magnify ? vtkTextureObject::Linear : vtkTextureObject::Nearest);
  in.ColorTexture->SetMagnificationFilter(
    magnify ? vtkTextureObject::Linear : vtkTextureObject::Nearest);
  in.DepthTexture->SetMinificationFilter(vtkTextureObject::Nearest);
  in.DepthTexture->SetMagnificationFilter(vtkTextureObject::Nearest);
  in.ColorTexture->Activate();
  in.DepthTexture->Activate();
  vtkShaderProgram* program = in.Quad->Program;
  program->SetUniformi("colorTexture", in.ColorTexture->GetTextureUnit());
  program->SetUniformi("depthTexture", in.DepthTexture->GetTextureUnit());
  const bool firstHit = q.FirstHit;
  program->SetUniformi("writeDepth", firstHit ? 1 : 0);
  program->SetUniformi("imageParts", q.Parts);
  program->SetUniformi("imagePart", q.Part);
  const float tileCount[2] = { float(castW) / CastTileSize, float(castH) / CastTileSize };
  program->SetUniform2f("tileCount", tileCount);
  if (q.ClearOtherParts)
  {
    // Other geometry this rank drew in the other parts' pixels: the rank casting them has it too.
    vtkOpenGLState::ScopedglViewport viewport(state);
    vtkOpenGLState::ScopedglEnableDisable blend(state, GL_BLEND);
    vtkOpenGLState::ScopedglEnableDisable depthTest(state, GL_DEPTH_TEST);
    vtkOpenGLState::ScopedglDepthMask depthMask(state);
    state->vtkglViewport(x0, y0, width, height);
    state->vtkglDisable(GL_BLEND);
    state->vtkglDisable(GL_DEPTH_TEST);
    state->vtkglDepthMask(GL_FALSE);
    program->SetUniformi("clearPass", 1);
    in.Quad->Render();
  }
  program->SetUniformi("clearPass", 0);
  {
    vtkOpenGLState::ScopedglViewport viewport(state);
    vtkOpenGLState::ScopedglEnableDisable blend(state, GL_BLEND);
    vtkOpenGLState::ScopedglEnableDisable depthTest(state, GL_DEPTH_TEST);
    vtkOpenGLState::ScopedglBlendFuncSeparate blendFunc(state);
    vtkOpenGLState::ScopedglDepthMask depthMask(state);
    vtkOpenGLState::ScopedglDepthFunc depthFunc(state);
    state->vtkglViewport(x0, y0, width, height);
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
  in.ColorTexture->Deactivate();
  in.DepthTexture->Deactivate();
  return true;
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "SampleDistance: " << this->SampleDistance << "\n";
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
  os << indent << "TransferFunctionResolution: " << this->TransferFunctionResolution << "\n";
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
  os << indent << "NumberOfOctreeBuilds: " << this->NumberOfOctreeBuilds << "\n";
  os << indent << "NumberOfOctreeReclassifications: " << this->NumberOfOctreeReclassifications
     << "\n";
}
