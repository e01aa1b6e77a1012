// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file ovSampling.h
 * @brief Where point data is sampled along a ray (SampleGrid) and what it reads there
 * (PointField: trilinear or nearest values and central-difference gradients).
 *
 * Internal to the kernel. A sample's value depends on its position alone, never on how the ray
 * got there (octree or not, leaf level, direction), so skipping changes no bit of the image.
 */
#pragma once

#include "ovRenderFrame.h"
#include "ovVoxels.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace ov
{

// The first step index j of the grid A + jH whose midpoint A + (j + 1/2) H is at or after t.
inline std::int64_t FirstMidpointAtOrAfter(double a, double h, double t)
{
  double j = std::ceil((t - a) / h - 0.5);
  while (a + (j - 0.5) * h >= t)
  {
    j -= 1;
  }
  while (a + (j + 0.5) * h < t)
  {
    j += 1;
  }
  return static_cast<std::int64_t>(j);
}

/// A stretch [t0, t1] of ray r that starts or ends on a face shared with a neighbouring piece
/// (RenderSettings::piece): moves that end to the grid point that gives this piece the whole
/// steps whose midpoints it holds (the step across the face is not split between two pieces),
/// within the ray's other limits. For walkers on the step grid (not midpoint grids): the point
/// walker and the pre-integrated one. False if nothing of the stretch is left.
inline bool WholeStepsAtPieceFaces(const Frame& f, const GridRay& r, double& t0, double& t1)
{
  if (!(t0 == r.pieceStart || t1 == r.pieceEnd))
  {
    return true;
  }
  const double h = f.Settings.sampleDistance;
  const double a = std::min(r.anchor, t0);
  if (t0 == r.pieceStart)
  {
    t0 = std::max(a + h * double(FirstMidpointAtOrAfter(a, h, t0)), r.freeStart);
  }
  if (t1 == r.pieceEnd)
  {
    t1 = std::min(a + h * double(FirstMidpointAtOrAfter(a, h, t1)), r.freeEnd);
  }
  return t1 > t0;
}

// Sample positions over one stretch [T0, T1] of a ray, on a grid of steps H laid from an
// anchor A <= T0 (grid points A + jH): the stretch is cut at every grid point inside it, and
// each piece gets one sample at its midpoint. Inner pieces are full steps; the first and last
// may be partial and get their own opacity correction, so the error stays second order. With
// A = T0 the first step is full. An anchor shared by several stretches (pieces of a volume on
// different ranks, or the stretches that clipping leaves) puts their samples on one grid.
struct SampleGrid
{
  double T0, T1, A, H;
  std::int64_t J0;    // first grid index with A + J0 H > T0
  std::int64_t Count; // pieces

  // Midpoints mode: the samples are the grid's step midpoints A + (j + 1/2) H inside [T0, T1),
  // unsplit by the stretch's ends. First hits use it: a hit needs positions, not step lengths,
  // and then pieces of a volume find exactly the hits the whole volume would.
  bool Midpoints = false;

  SampleGrid(double t0, double t1, double h, double anchor, bool midpoints = false)
    : T0(t0)
    , T1(t1)
    , A(std::min(anchor, t0))
    , H(h)
    , Midpoints(midpoints)
  {
    if (midpoints)
    {
      double j = std::ceil((t0 - this->A) / h - 0.5);
      while (j > 0 && this->A + (j - 0.5) * h >= t0)
      {
        j -= 1;
      }
      while (this->A + (j + 0.5) * h < t0)
      {
        j += 1;
      }
      this->J0 = static_cast<std::int64_t>(j);
      std::int64_t n = 0;
      if (this->A + (j + 0.5) * h < t1)
      {
        n = static_cast<std::int64_t>(std::ceil((t1 - this->A) / h - 0.5 - j));
        while (n > 0 && this->A + (j + double(n - 1) + 0.5) * h >= t1)
        {
          --n;
        }
        while (this->A + (j + double(n) + 0.5) * h < t1)
        {
          ++n;
        }
      }
      this->Count = n;
      return;
    }
    double j0 = std::floor((t0 - this->A) / h) + 1;
    while (j0 > 1 && this->A + (j0 - 1) * h > t0)
    {
      j0 -= 1;
    }
    while (this->A + j0 * h <= t0)
    {
      j0 += 1;
    }
    this->J0 = static_cast<std::int64_t>(j0);
    // Grid points inside (T0, T1), ignoring one that would leave a sliver under 1e-9 H.
    std::int64_t inner = 0;
    const double limit = t1 - 1e-9 * h;
    if (this->Grid(this->J0) < limit)
    {
      inner = static_cast<std::int64_t>(std::ceil((limit - this->Grid(this->J0)) / h));
      while (inner > 0 && this->Grid(this->J0 + inner - 1) >= limit)
      {
        --inner;
      }
      while (this->Grid(this->J0 + inner) < limit)
      {
        ++inner;
      }
    }
    this->Count = (t1 > t0) ? inner + 1 : 0;
  }

  double Grid(std::int64_t j) const { return this->A + double(j) * this->H; }
  // Boundary b of the pieces: T0, the inner grid points, T1.
  double Boundary(std::int64_t b) const
  {
    return b <= 0 ? this->T0 : (b >= this->Count ? this->T1 : this->Grid(this->J0 + b - 1));
  }
  // Sample k: for whole steps the grid midpoint A + (j + 1/2) H with j the global step index
  // (the same number in every stretch that shares the anchor), else the midpoint of the piece.
  OV_HOT double At(std::int64_t k) const
  {
    if (this->Midpoints)
    {
      return this->A + (double(this->J0 + k) + 0.5) * this->H;
    }
    if (k > 0 && k + 1 < this->Count)
    {
      return this->A + (double(this->J0 + k - 1) + 0.5) * this->H;
    }
    return 0.5 * (this->Boundary(k) + this->Boundary(k + 1));
  }
  double StepLength(std::int64_t k) const { return this->Boundary(k + 1) - this->Boundary(k); }
  OV_HOT bool IsFull(std::int64_t k) const { return k > 0 && k + 1 < this->Count; }

  // First sample index >= k with At() >= t (Count if none); k is a lower bound to search from.
  OV_HOT std::int64_t FirstAtOrAfter(double t, std::int64_t k = 0) const
  {
    if (k < this->Count && this->At(k) < t - 2 * this->H)
    {
      const double e = std::clamp(
        std::floor((t - this->Grid(this->J0)) / this->H), double(k), double(this->Count));
      k = static_cast<std::int64_t>(e);
      while (k > 0 && this->At(k - 1) >= t)
      {
        --k;
      }
    }
    while (k < this->Count && this->At(k) < t)
    {
      ++k;
    }
    return k;
  }

  // Last sample index <= k with At() <= t (-1 if none); k is an upper bound to search from.
  std::int64_t LastAtOrBefore(double t, std::int64_t k) const
  {
    if (k >= 0 && this->At(k) > t + 2 * this->H)
    {
      const double e =
        std::clamp(std::floor((t - this->Grid(this->J0)) / this->H) + 1, -1.0, double(k));
      k = static_cast<std::int64_t>(e);
      while (k + 1 < this->Count && this->At(k + 1) <= t)
      {
        ++k;
      }
    }
    while (k >= 0 && this->At(k) > t)
    {
      --k;
    }
    return k;
  }
};

/// Trilinear interpolation of the corners v[dx + 2 dy + 4 dz] with weights f (x first).
template <typename R>
OV_HOT R Trilinear(const R v[8], const R f[3])
{
  const R a = v[0] + f[0] * (v[1] - v[0]), b = v[2] + f[0] * (v[3] - v[2]);
  const R c = v[4] + f[0] * (v[5] - v[4]), d = v[6] + f[0] * (v[7] - v[6]);
  const R ab = a + f[1] * (b - a), cd = c + f[1] * (d - c);
  return ab + f[2] * (cd - ab);
}

// Interpolation runs in double for every type: float cannot hold int32 values apart above
// 2^24 (a transfer function a few units wide near 2^31 saw steps of 128) and overflows on
// differences of opposite float32 extremes (FLT_MAX - -FLT_MAX = inf, then inf - inf = NaN).
// Measured cost within the benchmark's noise: x86-64 does scalar double as fast as float.
template <typename T>
using RealFor = double;

/**
 * Point data along one ray: values at grid positions (trilinear or nearest), caching the eight
 * corners of the last cell used, and gradients. The cell comes from the position alone.
 */
template <typename T>
class PointField
{
public:
  using Real = RealFor<T>;

  PointField(const Frame& f, const Voxels<T>& voxels, const GridRay& ray)
    : F(f)
    , Vox(voxels)
    , Ray(ray)
    , Nearest(f.Settings.interpolation == Interpolation::Nearest)
  {
  }

  const GridRay& GetRay() const { return this->Ray; }

  /// Grid position of ray distance t.
  std::array<double, 3> Position(double t) const { return this->Ray.At(t); }

  /// Interpolated value at grid position p.
  OV_HOT Real Value(const std::array<double, 3>& p)
  {
    std::int64_t c[3];
    Real w[3];
    this->Locate(p, c, w);
    if (c[0] != this->Cached[0] || c[1] != this->Cached[1] || c[2] != this->Cached[2])
    {
      this->Vox.Corners(c[0], c[1], c[2], this->V);
      this->Cached = { c[0], c[1], c[2] };
    }
    return this->Interpolate(this->V, w);
  }

  /// Component `component` of multi-component voxels (Voxels<Tuple<S>>), interpolated at grid
  /// position p as Value() interpolates the scalar; for the dependent colours.
  Real ComponentValue(const std::array<double, 3>& p, int component) const
  {
    std::int64_t c[3];
    Real w[3];
    this->Locate(p, c, w);
    Real v[8];
    this->Vox.ComponentCorners(component, c[0], c[1], c[2], v);
    return this->Interpolate(v, w);
  }

  /// Gradient (scalar units per world unit) at grid position p: central differences one voxel
  /// apart, one-sided where the box ends.
  Vec3 Gradient(const std::array<double, 3>& p) const { return this->GradientOf(p, -1); }

  /// As Gradient, of component `component` of multi-component voxels (independent components
  /// are lit each with its own gradient, as VTK's GPU mapper lights them).
  Vec3 ComponentGradient(const std::array<double, 3>& p, int component) const
  {
    return this->GradientOf(p, component);
  }

private:
  // The gradient of the scalar (component < 0) or of one component.
  Vec3 GradientOf(const std::array<double, 3>& p, int component) const
  {
    Vec3 g{ 0, 0, 0 };
    for (int a = 0; a < 3; ++a)
    {
      auto lo = p, hi = p;
      lo[a] = std::max(p[a] - 1.0, 0.0);
      hi[a] = std::min(p[a] + 1.0, this->F.Extent[a]);
      const double span = hi[a] - lo[a];
      if (span > 0)
      {
        g[a] = (this->Uncached(hi, component) - this->Uncached(lo, component)) /
          (span * this->F.Vol->spacing[a]);
      }
    }
    return g;
  }

  // The cell of grid position p and the weights inside it.
  OV_HOT void Locate(const std::array<double, 3>& p, std::int64_t c[3], Real w[3]) const
  {
    for (int a = 0; a < 3; ++a)
    {
      // Positions are finite and within a rounding error of the box, so a truncation with a
      // correction is floor(); std::floor costs ~18 instructions without SSE4.1.
      const double pa = p[a];
      std::int64_t i = static_cast<std::int64_t>(pa);
      i -= pa < double(i) ? 1 : 0;
      i = i < 0 ? 0 : i;
      i = i >= this->F.CellDims[a] ? this->F.CellDims[a] - 1 : i;
      c[a] = i;
      const double u = pa - double(i);
      w[a] = Real(u < 0 ? 0 : (u > 1 ? 1 : u));
    }
  }

  // Trilinear or nearest, after the property's interpolation type.
  OV_HOT Real Interpolate(const Real v[8], const Real w[3]) const
  {
    if (this->Nearest)
    {
      const int q =
        (w[0] >= Real(0.5) ? 1 : 0) | (w[1] >= Real(0.5) ? 2 : 0) | (w[2] >= Real(0.5) ? 4 : 0);
      return v[q];
    }
    return Trilinear(v, w);
  }

  // Trilinear value (of the scalar, or of `component` >= 0) at any grid position, clamped to the
  // box, without the cache.
  double Uncached(std::array<double, 3> p, int component) const
  {
    std::int64_t c[3];
    double w[3];
    for (int a = 0; a < 3; ++a)
    {
      const double pa = std::clamp(p[a], 0.0, this->F.Extent[a]);
      std::int64_t i = static_cast<std::int64_t>(pa);
      i = std::min(i, this->F.CellDims[a] - 1);
      c[a] = i;
      w[a] = std::clamp(pa - double(i), 0.0, 1.0);
    }
    double v[8];
    if constexpr (IsTuple<T>)
    {
      if (component >= 0)
      {
        this->Vox.ComponentCorners(component, c[0], c[1], c[2], v);
        return Trilinear(v, w);
      }
    }
    this->Vox.Corners(c[0], c[1], c[2], v);
    return Trilinear(v, w);
  }

  const Frame& F;
  Voxels<T> Vox;
  const GridRay& Ray;
  bool Nearest;
  std::array<std::int64_t, 3> Cached{ -1, -1, -1 };
  Real V[8];
};

} // namespace ov
