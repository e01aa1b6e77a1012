// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file ovVolume.h
 * @brief A non-owning view of a 3-D voxel array: shape, placement and element type.
 *
 * Memory layout follows vtkImageData: x varies fastest, then y, then z, no padding.
 *
 * Two centrings:
 * - Point: dims are point counts; values sit on grid points and are interpolated (trilinear or
 *   nearest) inside the cells between them. The box spans origin .. origin + (dims-1)*spacing.
 * - Cell: dims are cell counts; each value fills one constant cube. The box spans
 *   origin .. origin + dims*spacing. This is the voxel-graphics convention.
 *
 * Packed RGBA voxels (RGBA32, RGBA64) are always cell-centred. Their byte order matches VTK's
 * four-component unsigned char RGBA arrays on a little-endian machine: red is the least
 * significant byte, alpha the most significant,
 *   value = R | G << 8 | B << 16 | A << 24,
 * so a vtkUnsignedCharArray with 4 components can be viewed as RGBA32 without conversion.
 * A value with A == 0 is empty (in particular 0). RGBA64 keeps this RGBA word in its low 32 bits
 * and leaves the high 32 bits to the application (auxiliary data, ignored by rendering).
 * Alpha is the opacity of a path of TransferFunction::unitDistance (or
 * RenderSettings::voxelUnitDistance) through the voxel; colour is not premultiplied.
 */
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace ov
{

enum class VoxelType : int
{
  UInt8,
  Int8,
  UInt16,
  Int16,
  Int32,
  Float32,
  Float64,
  RGBA32, ///< packed RGBA in a 32-bit integer (uint32 or int32 storage)
  RGBA64  ///< packed RGBA in the low half of a 64-bit integer, auxiliary data in the high half
};

enum class Centering : int
{
  Point,
  Cell
};

/// True for the packed colour types, which carry their own colour and need no transfer function.
constexpr bool IsPackedRGBA(VoxelType t)
{
  return t == VoxelType::RGBA32 || t == VoxelType::RGBA64;
}

/// Bytes per voxel.
std::size_t VoxelSize(VoxelType t);

/// Human-readable type name ("float32", "rgba32", ...).
const char* VoxelTypeName(VoxelType t);

/// Colour channel accessors of a packed RGBA word (see the file comment for the byte order).
constexpr std::uint32_t PackRGBA(std::uint8_t r, std::uint8_t g, std::uint8_t b, std::uint8_t a)
{
  return std::uint32_t(r) | std::uint32_t(g) << 8 | std::uint32_t(b) << 16 | std::uint32_t(a) << 24;
}
constexpr std::uint8_t RedOf(std::uint32_t v)
{
  return std::uint8_t(v & 0xffu);
}
constexpr std::uint8_t GreenOf(std::uint32_t v)
{
  return std::uint8_t((v >> 8) & 0xffu);
}
constexpr std::uint8_t BlueOf(std::uint32_t v)
{
  return std::uint8_t((v >> 16) & 0xffu);
}
constexpr std::uint8_t AlphaOf(std::uint32_t v)
{
  return std::uint8_t(v >> 24);
}

/// Where the colour of a multi-component voxel comes from (VTK's IndependentComponents off).
enum class DependentColor : int
{
  None,         ///< from the transfer function at the voxel's scalar (the usual case)
  OneComponent, ///< from the transfer function at component 0 (two components: colour, opacity)
  RGB           ///< components 0..2 / 255 (four uint8 components: r, g, b, opacity)
};

struct Volume
{
  std::array<std::int64_t, 3> dims{ 1, 1, 1 }; ///< values per axis, each >= 1
  std::array<double, 3> spacing{ 1, 1, 1 };    ///< world size of one cell per axis, > 0
  std::array<double, 3> origin{ 0, 0, 0 };     ///< world position of value (0,0,0) / box corner
  VoxelType type = VoxelType::Float32;
  Centering centering = Centering::Point;
  const void* data = nullptr; ///< dims[0]*dims[1]*dims[2] values, not owned

  /// Multi-component arrays (scalar types only), read in place, never copied: `components`
  /// values of `type` per voxel, interleaved (VTK's layout). The voxel's scalar, which the
  /// opacity (and, without a dependent colour, the colour) transfer function and the octree
  /// read, is component `scalarComponent`, or with scalarComponent == Magnitude the Euclidean
  /// norm of all components (VTK's vector modes). See ovVoxels.h (Voxels<Tuple<S>>). With
  /// independent components (TransferFunction::HasComponents) each component goes through its
  /// own function instead, and scalarComponent is unused.
  static constexpr int Magnitude = -1;
  int components = 1;
  int scalarComponent = 0;
  DependentColor color = DependentColor::None;

  /// Number of cells per axis: dims-1 (at least 1) for point data, dims for cell data.
  std::array<std::int64_t, 3> CellDims() const;
  /// Size of the box in grid (cell) units: dims-1 for point data (may be 0), dims for cells.
  std::array<double, 3> GridExtent() const;
  /// World-space corners of the box.
  std::array<double, 3> BoundsMin() const { return origin; }
  std::array<double, 3> BoundsMax() const;
  std::int64_t NumberOfValues() const { return dims[0] * dims[1] * dims[2]; }
  std::size_t Index(std::int64_t i, std::int64_t j, std::int64_t k) const
  {
    return static_cast<std::size_t>((k * dims[1] + j) * dims[0] + i);
  }
  /// Empty string when the view is usable, else what is wrong with it.
  std::string Validate() const;
};

/// Value of voxel (i,j,k) as a double (scalars) or its RGBA word (packed types, as a double).
double ValueAt(const Volume& v, std::int64_t i, std::int64_t j, std::int64_t k);

/// Calls fn(static_cast<const T*>(data)) with T the storage type of v.type.
template <typename Fn>
decltype(auto) DispatchVoxelType(const Volume& v, Fn&& fn)
{
  switch (v.type)
  {
    case VoxelType::UInt8:
      return fn(static_cast<const std::uint8_t*>(v.data));
    case VoxelType::Int8:
      return fn(static_cast<const std::int8_t*>(v.data));
    case VoxelType::UInt16:
      return fn(static_cast<const std::uint16_t*>(v.data));
    case VoxelType::Int16:
      return fn(static_cast<const std::int16_t*>(v.data));
    case VoxelType::Int32:
      return fn(static_cast<const std::int32_t*>(v.data));
    case VoxelType::Float32:
      return fn(static_cast<const float*>(v.data));
    case VoxelType::Float64:
      return fn(static_cast<const double*>(v.data));
    case VoxelType::RGBA32:
      return fn(static_cast<const std::uint32_t*>(v.data));
    case VoxelType::RGBA64:
    default:
      return fn(static_cast<const std::uint64_t*>(v.data));
  }
}

} // namespace ov
