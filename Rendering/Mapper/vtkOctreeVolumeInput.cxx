// SPDX-License-Identifier: BSD-3-Clause
#include "vtkOctreeVolumeInput.h"

#include "vtkAbstractMapper.h"
#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkMatrix3x3.h"
#include "vtkMatrix4x4.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <new>
#include <sstream>

namespace
{
bool IsIntegerType(int t)
{
  return t == VTK_INT || t == VTK_UNSIGNED_INT || t == VTK_LONG || t == VTK_UNSIGNED_LONG ||
    t == VTK_LONG_LONG || t == VTK_UNSIGNED_LONG_LONG || t == VTK_ID_TYPE;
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

std::string Triple(const double v[3])
{
  std::ostringstream s;
  s << "(" << v[0] << ", " << v[1] << ", " << v[2] << ")";
  return s.str();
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
} // namespace

//------------------------------------------------------------------------------
vtkOctreeVolumeInput::Reading vtkOctreeVolumeInput::Classify(
  vtkDataArray* a, bool independent, bool cells, int vectorMode, int vectorComponent)
{
  Reading r;
  if (!a)
  {
    return r;
  }
  const int nc = a->GetNumberOfComponents();
  const int type = a->GetDataType();
  ov::VoxelType kernelType;
  const bool readable = KernelScalarType(type, kernelType);
  if (nc == 1)
  {
    if (!independent && a->GetDataTypeSize() == 4 && IsIntegerType(type))
    {
      r.kind = Kind::PackedRGBA32;
    }
    else if (!independent && a->GetDataTypeSize() == 8 && IsIntegerType(type))
    {
      r.kind = Kind::PackedRGBA64;
    }
    else
    {
      r.kind = Kind::Scalars;
    }
    return r;
  }
  if (!readable)
  {
    return r; // multi-component arrays are read in place, never converted
  }
  if (independent)
  {
    if (vectorMode == 0 || vectorMode == 1)
    {
      r.kind = Kind::Scalars;
      r.components = nc;
      r.scalarComponent =
        vectorMode == 0 ? ov::Volume::Magnitude : std::min(std::max(vectorComponent, 0), nc - 1);
    }
    else if (nc <= 4) // vtkVolumeProperty holds functions for 4 components (VTK_MAX_VRCOMP)
    {
      r.kind = Kind::Scalars;
      r.components = nc;
      r.independent = true;
    }
    return r;
  }
  if (nc == 2)
  {
    r.kind = Kind::Scalars;
    r.components = 2;
    r.scalarComponent = 1;
    r.color = ov::DependentColor::OneComponent;
  }
  else if (nc == 4 && type == VTK_UNSIGNED_CHAR)
  {
    if (cells)
    {
      r.kind = Kind::RGBA8; // voxels: colour and alpha as they are
    }
    else
    {
      r.kind = Kind::Scalars;
      r.components = 4;
      r.scalarComponent = 3;
      r.color = ov::DependentColor::RGB;
    }
  }
  return r;
}

//------------------------------------------------------------------------------
bool vtkOctreeVolumeInput::HasNoExtentAtAll(vtkImageData* image)
{
  const int* e = image->GetExtent();
  return e[0] > e[1] && e[2] > e[3] && e[4] > e[5];
}

//------------------------------------------------------------------------------
ov::Volume vtkOctreeVolumeInput::Grid(vtkImageData* image, bool cells, const Reading& reading)
{
  ov::Volume v;
  int dims[3], extent[6];
  double spacing[3], origin[3];
  image->GetDimensions(dims);
  image->GetSpacing(spacing);
  image->GetOrigin(origin);
  image->GetExtent(extent);
  for (int a = 0; a < 3; ++a)
  {
    v.dims[a] = cells ? std::max(dims[a] - 1, 1) : dims[a];
    v.spacing[a] = spacing[a];
    // Index (0,0,0) of the kernel is the first point of the extent. (The direction matrix
    // rotates about the image origin; the mapper applies it in data -> world.)
    v.origin[a] = origin[a] + spacing[a] * extent[2 * a];
  }
  v.centering = cells ? ov::Centering::Cell : ov::Centering::Point;
  if (reading.kind != Kind::Scalars && !cells)
  {
    // Packed colours per point: voxels centred on the points.
    v.centering = ov::Centering::Cell;
    for (int a = 0; a < 3; ++a)
    {
      v.origin[a] -= 0.5 * spacing[a];
    }
  }
  return v;
}

//------------------------------------------------------------------------------
std::string vtkOctreeVolumeInput::View(
  vtkDataArray* array, const Reading& reading, ov::Volume& v, std::vector<double>& converted)
{
  converted.clear();
  const Kind kind = reading.kind;
  v.components = reading.components;
  v.scalarComponent = reading.scalarComponent;
  v.color = reading.color;
  if (kind == Kind::RGBA8 || kind == Kind::PackedRGBA32)
  {
    v.type = ov::VoxelType::RGBA32;
    v.data = array->GetVoidPointer(0);
    return std::string();
  }
  if (kind == Kind::PackedRGBA64)
  {
    v.type = ov::VoxelType::RGBA64;
    v.data = array->GetVoidPointer(0);
    return std::string();
  }
  if (KernelScalarType(array->GetDataType(), v.type))
  {
    v.data = array->GetVoidPointer(0);
    return std::string();
  }
  // unsigned int, 64-bit integers, ...: a double copy, refreshed only when the data changes.
  const vtkIdType n = array->GetNumberOfTuples();
  try
  {
    converted.resize(std::size_t(n));
  }
  catch (const std::bad_alloc&)
  {
    converted = std::vector<double>();
    return "out of memory: no room for a double copy of the " + std::to_string(n) + " values of " +
      array->GetDataTypeAsString() + " scalars";
  }
  for (vtkIdType i = 0; i < n; ++i)
  {
    converted[std::size_t(i)] = array->GetComponent(i, 0);
  }
  v.type = ov::VoxelType::Float64;
  v.data = converted.data();
  return std::string();
}

//------------------------------------------------------------------------------
std::string vtkOctreeVolumeInput::CheckGeometry(vtkImageData* image)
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

//------------------------------------------------------------------------------
std::string vtkOctreeVolumeInput::DescribeMissingScalars(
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

//------------------------------------------------------------------------------
std::string vtkOctreeVolumeInput::DescribeUnsupportedArray(
  vtkDataArray* a, bool independent, int vectorMode)
{
  std::ostringstream s;
  s << "array '" << (a->GetName() ? a->GetName() : "") << "' has " << a->GetNumberOfComponents()
    << " components of type " << a->GetDataTypeAsString()
    << ": supported are 1 component of a numeric type; with IndependentComponents on, 2 to 4 "
       "components each through its own functions, or the magnitude or one component of 2 or "
       "more (SetVectorMode); with IndependentComponents off, "
       "2 components (colour, opacity) or 4 unsigned char components (RGBA); several "
       "components of char, short, int, float or double only";
  if (a->GetNumberOfComponents() > 1)
  {
    s << " (IndependentComponents is " << (independent ? "on" : "off");
    if (independent)
    {
      s << ", VectorMode "
        << (vectorMode == 0 ? "MAGNITUDE" : (vectorMode == 1 ? "COMPONENT" : "DISABLED"));
    }
    s << ")";
  }
  return s.str();
}

//------------------------------------------------------------------------------
std::string vtkOctreeVolumeInput::CheckTupleCount(vtkDataArray* a, const ov::Volume& v, bool cells)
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

//------------------------------------------------------------------------------
std::string vtkOctreeVolumeInput::CheckTransferFunctions(vtkVolumeProperty* prop, int functions)
{
  for (int c = 0; c < functions; ++c)
  {
    const std::string of = c == 0 ? std::string() : " of component " + std::to_string(c);
    if (prop->GetScalarOpacity(c)->GetSize() == 0)
    {
      return "the scalar opacity function" + of + " has no points";
    }
    if (prop->GetColorChannels(c) == 1)
    {
      if (prop->GetGrayTransferFunction(c)->GetSize() == 0)
      {
        return "the gray transfer function" + of + " has no points";
      }
    }
    else if (prop->GetRGBTransferFunction(c)->GetSize() == 0)
    {
      return "the colour transfer function" + of + " has no points";
    }
  }
  return std::string();
}

//------------------------------------------------------------------------------
std::string vtkOctreeVolumeInput::CheckMatrices(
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
