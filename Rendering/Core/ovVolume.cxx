// SPDX-License-Identifier: BSD-3-Clause
#include "ovVolume.h"

#include "ovVoxels.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <type_traits>

namespace ov
{

//------------------------------------------------------------------------------
std::size_t VoxelSize(VoxelType t)
{
  switch (t)
  {
    case VoxelType::UInt8:
    case VoxelType::Int8:
      return 1;
    case VoxelType::UInt16:
    case VoxelType::Int16:
      return 2;
    case VoxelType::Int32:
    case VoxelType::Float32:
    case VoxelType::RGBA32:
      return 4;
    case VoxelType::Float64:
    case VoxelType::RGBA64:
      return 8;
  }
  return 0;
}

//------------------------------------------------------------------------------
const char* VoxelTypeName(VoxelType t)
{
  switch (t)
  {
    case VoxelType::UInt8:
      return "uint8";
    case VoxelType::Int8:
      return "int8";
    case VoxelType::UInt16:
      return "uint16";
    case VoxelType::Int16:
      return "int16";
    case VoxelType::Int32:
      return "int32";
    case VoxelType::Float32:
      return "float32";
    case VoxelType::Float64:
      return "float64";
    case VoxelType::RGBA32:
      return "rgba32";
    case VoxelType::RGBA64:
      return "rgba64";
  }
  return "unknown";
}

//------------------------------------------------------------------------------
std::array<std::int64_t, 3> Volume::CellDims() const
{
  std::array<std::int64_t, 3> c{};
  for (int a = 0; a < 3; ++a)
  {
    c[a] = this->centering == Centering::Cell ? this->dims[a]
                                              : (this->dims[a] > 1 ? this->dims[a] - 1 : 1);
  }
  return c;
}

//------------------------------------------------------------------------------
std::array<double, 3> Volume::GridExtent() const
{
  std::array<double, 3> e{};
  for (int a = 0; a < 3; ++a)
  {
    e[a] = this->centering == Centering::Cell ? double(this->dims[a]) : double(this->dims[a] - 1);
  }
  return e;
}

//------------------------------------------------------------------------------
std::array<double, 3> Volume::BoundsMax() const
{
  const auto e = this->GridExtent();
  return { this->origin[0] + e[0] * this->spacing[0], this->origin[1] + e[1] * this->spacing[1],
    this->origin[2] + e[2] * this->spacing[2] };
}

//------------------------------------------------------------------------------
std::string Volume::Validate() const
{
  std::ostringstream err;
  // Voxel counts beyond 2^62 overflow index arithmetic; far below any memory that exists.
  const double limit = std::ldexp(1.0, 62);
  double count = 1;
  for (int a = 0; a < 3; ++a)
  {
    if (this->dims[a] < 1)
    {
      err << "dimension " << a << " is " << this->dims[a] << " (must be >= 1); ";
    }
    count *= double(this->dims[a]);
    if (!(this->spacing[a] > 0) || !std::isfinite(this->spacing[a]))
    {
      err << "spacing " << a << " is " << this->spacing[a] << " (must be finite and > 0); ";
    }
    if (!std::isfinite(this->origin[a]))
    {
      err << "origin " << a << " is not finite; ";
    }
  }
  if (count > limit)
  {
    err << "too many voxels; ";
  }
  if (!this->data)
  {
    err << "no voxel data; ";
  }
  if (IsPackedRGBA(this->type) && this->centering != Centering::Cell)
  {
    err << "packed RGBA voxels must be cell-centred; ";
  }
  return err.str();
}

//------------------------------------------------------------------------------
double ValueAt(const Volume& v, std::int64_t i, std::int64_t j, std::int64_t k)
{
  return DispatchVoxels(v, [&](const auto& vox) { return vox.Value(i, j, k); });
}

} // namespace ov
