// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file ovVoxels.h
 * @brief The one accessor for voxel memory: every read of a volume's values goes through here.
 *
 * The renderer reads the eight corners of a cell (point data) or one value (cell data, shading
 * neighbours); the octree reads blocks of 3^3 points (or 2^3 cell values) and rows for its value
 * range. All of these are members of Voxels<T>, so how the values are stored is this file's
 * decision alone: today the caller's array as vtkImageData lays it out (x fastest, then y, then
 * z, no padding), viewed without a copy.
 */
#pragma once

#include "ovVolume.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace ov
{

/// True for the storage types of packed RGBA voxels (no scalar type uses them).
template <typename T>
constexpr bool IsPackedStorage =
  std::is_same_v<T, std::uint32_t> || std::is_same_v<T, std::uint64_t>;

/// The RGBA word of a packed voxel (the low half of a 64-bit one).
template <typename T>
constexpr std::uint32_t RGBAWord(T v)
{
  return std::uint32_t(std::uint64_t(v) & 0xffffffffu);
}

/// A stored value as a double; packed voxels give their RGBA word.
template <typename T>
constexpr double AsDouble(T v)
{
  if constexpr (std::is_same_v<T, std::uint64_t>)
  {
    return double(RGBAWord(v));
  }
  else
  {
    return double(v);
  }
}

template <typename T>
class Voxels
{
public:
  using Stored = T;

  explicit Voxels(const Volume& v)
    : Data(static_cast<const T*>(v.data))
    , N(v.dims)
    , SliceStride(std::size_t(v.dims[0] * v.dims[1]))
  {
  }

  /// Values per axis.
  const std::array<std::int64_t, 3>& Dims() const { return this->N; }

  /// The stored value at (i, j, k).
  T Raw(std::int64_t i, std::int64_t j, std::int64_t k) const
  {
    return this->Data[this->Offset(i, j, k)];
  }
  /// The value at (i, j, k) as a double (packed: the RGBA word).
  double Value(std::int64_t i, std::int64_t j, std::int64_t k) const
  {
    return AsDouble(this->Raw(i, j, k));
  }

  /**
   * The eight point values around cell (i, j, k) of point data, converted to R: corner
   * (dx, dy, dz) goes to v[dx + 2 dy + 4 dz]. 0 <= i < dims - 1 on each axis, except that an axis
   * one point thick (i = 0) repeats its only layer.
   */
  template <typename R>
  void Corners(std::int64_t i, std::int64_t j, std::int64_t k, R v[8]) const
  {
    const T* p = this->Data + this->Offset(i, j, k);
    const std::size_t dx = i + 1 < this->N[0] ? 1 : 0;
    const std::size_t dy = j + 1 < this->N[1] ? std::size_t(this->N[0]) : 0;
    const std::size_t dz = k + 1 < this->N[2] ? this->SliceStride : 0;
    v[0] = R(p[0]);
    v[1] = R(p[dx]);
    v[2] = R(p[dy]);
    v[3] = R(p[dy + dx]);
    v[4] = R(p[dz]);
    v[5] = R(p[dz + dx]);
    v[6] = R(p[dz + dy]);
    v[7] = R(p[dz + dy + dx]);
  }

  /**
   * Values (as doubles) of the Span^3 points starting at (x0, y0, z0), each index clamped to the
   * last point of its axis: v[dz][dy][dx]. The octree's 2^3-cell blocks read 3^3 points (point
   * data) or 2^3 values (cell data).
   */
  template <int Span>
  void Block(std::int64_t x0, std::int64_t y0, std::int64_t z0, double (&v)[3][3][3]) const
  {
    static_assert(Span >= 1 && Span <= 3, "blocks of at most 3^3 values");
    for (int dz = 0; dz < Span; ++dz)
    {
      const std::int64_t k = Clamp(z0 + dz, this->N[2]);
      for (int dy = 0; dy < Span; ++dy)
      {
        const std::int64_t j = Clamp(y0 + dy, this->N[1]);
        for (int dx = 0; dx < Span; ++dx)
        {
          v[dz][dy][dx] = this->Value(Clamp(x0 + dx, this->N[0]), j, k);
        }
      }
    }
  }

  /// The dims[0] values of row (j, k), consecutive in memory.
  const T* Row(std::int64_t j, std::int64_t k) const { return this->Data + this->Offset(0, j, k); }

private:
  static std::int64_t Clamp(std::int64_t i, std::int64_t n) { return i < n - 1 ? i : n - 1; }
  std::size_t Offset(std::int64_t i, std::int64_t j, std::int64_t k) const
  {
    return std::size_t(k) * this->SliceStride + std::size_t(j * this->N[0] + i);
  }

  const T* Data;
  std::array<std::int64_t, 3> N;
  std::size_t SliceStride;
};

/// Calls fn(Voxels<T>(v)) with T the storage type of v.type.
template <typename Fn>
decltype(auto) DispatchVoxels(const Volume& v, Fn&& fn)
{
  return DispatchVoxelType(v,
    [&](auto* p)
    {
      using T = std::remove_cv_t<std::remove_pointer_t<decltype(p)>>;
      return fn(Voxels<T>(v));
    });
}

} // namespace ov
