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

#include <algorithm>
#include <array>
#include <cmath>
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
    , Slice(std::size_t(v.dims[0] * v.dims[1]))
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
    const std::size_t dz = k + 1 < this->N[2] ? this->Slice : 0;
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

  /// The layout for vector gathers (ovFastPath.cxx): value (i, j, k) is
  /// Base()[i + j * RowStride() + k * SliceStride()], Count() values in all.
  const T* Base() const { return this->Data; }
  std::int64_t RowStride() const { return this->N[0]; }
  std::int64_t SliceStride() const { return std::int64_t(this->Slice); }
  std::size_t Count() const { return this->Slice * std::size_t(this->N[2]); }

private:
  static std::int64_t Clamp(std::int64_t i, std::int64_t n) { return i < n - 1 ? i : n - 1; }
  std::size_t Offset(std::int64_t i, std::int64_t j, std::int64_t k) const
  {
    return std::size_t(k) * this->Slice + std::size_t(j * this->N[0] + i);
  }

  const T* Data;
  std::array<std::int64_t, 3> N;
  std::size_t Slice; // values per z slice
};

/**
 * A voxel of a multi-component array (Volume::components > 1, values of type S interleaved) as
 * the kernel reads it: its scalar, one component or the magnitude of all (Volume::
 * scalarComponent), as a double. The storage "type" Voxels<Tuple<S>> hands out, so that code
 * written for Voxels<T> (the octree, the fields, the cell classifier) reads vectors unchanged.
 */
template <typename S>
struct Tuple
{
  double value;
  constexpr explicit operator double() const { return this->value; }
};

template <typename T>
constexpr bool IsTuple = false;
template <typename S>
constexpr bool IsTuple<Tuple<S>> = true;

/**
 * Multi-component voxels, read in place: the same interface as Voxels<T> with T = Tuple<S>
 * (Value, Raw, Corners, Block, Row give the voxel's scalar), plus Component() and
 * ComponentCorners() for the dependent colours (VTK's IndependentComponents off).
 */
template <typename S>
class Voxels<Tuple<S>>
{
public:
  using Stored = Tuple<S>;

  explicit Voxels(const Volume& v)
    : Data(static_cast<const S*>(v.data))
    , N(v.dims)
    , C(std::size_t(v.components))
    , Scalar(v.scalarComponent)
  {
  }

  const std::array<std::int64_t, 3>& Dims() const { return this->N; }

  Tuple<S> Raw(std::int64_t i, std::int64_t j, std::int64_t k) const
  {
    return Tuple<S>{ this->Value(i, j, k) };
  }
  double Value(std::int64_t i, std::int64_t j, std::int64_t k) const
  {
    return this->ScalarAt(this->Tuple0(i, j, k));
  }
  /// Component c of voxel (i, j, k).
  double Component(std::int64_t i, std::int64_t j, std::int64_t k, int c) const
  {
    return double(this->Data[this->Tuple0(i, j, k) + std::size_t(c)]);
  }

  /// As Voxels<T>::Corners, of the scalar.
  template <typename R>
  void Corners(std::int64_t i, std::int64_t j, std::int64_t k, R v[8]) const
  {
    std::size_t o[8];
    this->CornerTuples(i, j, k, o);
    for (int q = 0; q < 8; ++q)
    {
      v[q] = R(this->ScalarAt(o[q]));
    }
  }
  /// As Corners, of component c.
  template <typename R>
  void ComponentCorners(int c, std::int64_t i, std::int64_t j, std::int64_t k, R v[8]) const
  {
    std::size_t o[8];
    this->CornerTuples(i, j, k, o);
    for (int q = 0; q < 8; ++q)
    {
      v[q] = R(this->Data[o[q] + std::size_t(c)]);
    }
  }

  /// As Voxels<T>::Block, of the scalar.
  template <int Span>
  void Block(std::int64_t x0, std::int64_t y0, std::int64_t z0, double (&v)[3][3][3]) const
  {
    this->BlockOf<Span>([this](std::size_t first) { return this->ScalarAt(first); }, x0, y0, z0, v);
  }
  /// As Block, of component c (independent components: the octree classifies each).
  template <int Span>
  void ComponentBlock(
    int c, std::int64_t x0, std::int64_t y0, std::int64_t z0, double (&v)[3][3][3]) const
  {
    this->BlockOf<Span>([this, c](std::size_t first)
      { return double(this->Data[first + std::size_t(c)]); },
      x0, y0, z0, v);
  }

  /// Values per voxel.
  int Components() const { return int(this->C); }

  /// Row (j, k): not consecutive scalars here, a view whose [i] is voxel (i, j, k).
  struct RowView
  {
    const Voxels* V;
    std::int64_t J, K;
    Tuple<S> operator[](std::int64_t i) const { return this->V->Raw(i, this->J, this->K); }
  };
  RowView Row(std::int64_t j, std::int64_t k) const { return RowView{ this, j, k }; }

private:
  template <int Span, class Read>
  void BlockOf(
    Read&& read, std::int64_t x0, std::int64_t y0, std::int64_t z0, double (&v)[3][3][3]) const
  {
    static_assert(Span >= 1 && Span <= 3, "blocks of at most 3^3 values");
    for (int dz = 0; dz < Span; ++dz)
    {
      for (int dy = 0; dy < Span; ++dy)
      {
        for (int dx = 0; dx < Span; ++dx)
        {
          v[dz][dy][dx] = read(this->Tuple0(std::min(x0 + dx, this->N[0] - 1),
            std::min(y0 + dy, this->N[1] - 1), std::min(z0 + dz, this->N[2] - 1)));
        }
      }
    }
  }

  // Index of the first value of voxel (i, j, k).
  std::size_t Tuple0(std::int64_t i, std::int64_t j, std::int64_t k) const
  {
    return std::size_t((k * this->N[1] + j) * this->N[0] + i) * this->C;
  }
  // The first values of the eight voxels around cell (i, j, k) (thin axes repeat).
  void CornerTuples(std::int64_t i, std::int64_t j, std::int64_t k, std::size_t o[8]) const
  {
    const std::size_t base = this->Tuple0(i, j, k);
    const std::size_t dx = i + 1 < this->N[0] ? this->C : 0;
    const std::size_t dy = j + 1 < this->N[1] ? std::size_t(this->N[0]) * this->C : 0;
    const std::size_t dz = k + 1 < this->N[2] ? std::size_t(this->N[0] * this->N[1]) * this->C : 0;
    for (int q = 0; q < 8; ++q)
    {
      o[q] = base + ((q & 1) ? dx : 0) + ((q & 2) ? dy : 0) + ((q & 4) ? dz : 0);
    }
  }
  double ScalarAt(std::size_t first) const
  {
    const S* p = this->Data + first;
    if (this->Scalar >= 0)
    {
      return double(p[this->Scalar]);
    }
    double sum = 0;
    for (std::size_t c = 0; c < this->C; ++c)
    {
      sum += double(p[c]) * double(p[c]);
    }
    return std::sqrt(sum);
  }

  const S* Data;
  std::array<std::int64_t, 3> N;
  std::size_t C;
  int Scalar;
};

/// Calls fn(Voxels<T>(v)) with T the storage type of v.type, or with T = Tuple<storage type> for
/// multi-component volumes.
template <typename Fn>
decltype(auto) DispatchVoxels(const Volume& v, Fn&& fn)
{
  return DispatchVoxelType(v,
    [&](auto* p)
    {
      using T = std::remove_cv_t<std::remove_pointer_t<decltype(p)>>;
      if constexpr (!IsPackedStorage<T>)
      {
        if (v.components > 1 || v.scalarComponent != 0)
        {
          return fn(Voxels<Tuple<T>>(v));
        }
      }
      return fn(Voxels<T>(v));
    });
}

} // namespace ov
