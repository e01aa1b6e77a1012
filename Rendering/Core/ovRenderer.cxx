// SPDX-License-Identifier: BSD-3-Clause
#include "ovRenderer.h"

#include "ovParallel.h"
#include "ovTraversal.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

// The per-sample helpers must inline into the ray loop; GCC's heuristics stop short of that.
#if defined(__GNUC__) || defined(__clang__)
#define OV_HOT inline __attribute__((always_inline))
#else
#define OV_HOT inline
#endif

namespace ov
{

namespace
{

// Everything a ray needs that is the same for the whole frame.
struct Frame
{
  const Volume* Vol;
  const Octree* Tree; // nullptr: walk every cell
  const TransferFunction* TF;
  RenderSettings Settings;
  Mat4 ViewProj;
  Mat4 InvViewProj;
  int Width, Height;
  const float* DepthLimit;
  Vec3 InvSpacing;
  Vec3 Extent;
  std::array<std::int64_t, 3> CellDims;
  // Scalar lookups.
  double TFMin = 0, TFScale = 0, TFLast = 0;
  std::size_t LastPair = 0;   // last index i with an entry i + 1
  std::vector<float> Table;   // r, g, b, opacity of one full step; per entry (at least two)
  std::vector<float> Opacity; // opacity per unit distance; per entry (at least two)
  double UnitDistance = 1;
  int LeafLevel = 0; // octree level of the segments for point data
  // Packed RGBA: ln(1 - alpha/255) / voxelUnitDistance per alpha byte.
  std::array<double, 256> LogTransmit{};
  // Clip planes and cropping planes in grid coordinates.
  std::vector<ClipPlane> GridPlanes;
  std::array<double, 6> GridCrop{};
  Vec3 GridAnchorLo{ 0, 0, 0 }, GridAnchorHi{ 0, 0, 0 };
  // Shading and gradient opacity.
  bool NeedGradient = false;
  struct PreparedLight
  {
    Vec3 dir;
    float rgb[3];
  };
  std::vector<PreparedLight> Lights;
  std::vector<float> GradientTable;
  double GradientScale = 0;
  double FlatGradient = 0;
};

// Table position of scalar s; false for NaN (transparent).
inline bool Lookup(const Frame& f, double s, std::size_t& i, float& w)
{
  if (s != s)
  {
    return false;
  }
  double x = f.TFScale == 0 ? 0.0 : (s - f.TFMin) * f.TFScale;
  x = x < 0 ? 0 : (x > f.TFLast ? f.TFLast : x);
  i = static_cast<std::size_t>(x);
  if (i + 1 > f.LastPair)
  {
    i = f.LastPair; // tables have at least two entries; i + 1 stays inside
  }
  w = float(x - double(i));
  return true;
}

// Interpolation runs in double for every type: float cannot hold int32 values apart above
// 2^24 (a transfer function a few units wide near 2^31 saw steps of 128) and overflows on
// differences of opposite float32 extremes (FLT_MAX - -FLT_MAX = inf, then inf - inf = NaN).
// Measured cost within the benchmark's noise: x86-64 does scalar double as fast as float.
template <typename T>
using RealFor = double;

// Interpolates point data at grid positions, caching the eight corners of the last cell used.
// The cell comes from the position alone, so a sample's value never depends on how the ray got
// there (octree or not, leaf level, direction).
template <typename T>
class PointSampler
{
public:
  using Real = RealFor<T>;

  PointSampler(
    const Volume& vol, const T* data, const std::array<std::int64_t, 3>& cellDims, bool nearest)
    : Vol(vol)
    , Data(data)
    , Cells(cellDims)
    , Nearest(nearest)
  {
  }

  Real At(const std::array<double, 3>& p)
  {
    std::int64_t c[3];
    Real f[3];
    for (int a = 0; a < 3; ++a)
    {
      // Positions are finite and within a rounding error of the box, so a truncation with a
      // correction is floor(); std::floor costs ~18 instructions without SSE4.1.
      const double pa = p[a];
      std::int64_t i = static_cast<std::int64_t>(pa);
      i -= pa < double(i) ? 1 : 0;
      i = i < 0 ? 0 : i;
      i = i >= this->Cells[a] ? this->Cells[a] - 1 : i;
      c[a] = i;
      const double w = pa - double(i);
      f[a] = Real(w < 0 ? 0 : (w > 1 ? 1 : w));
    }
    if (c[0] != this->Cached[0] || c[1] != this->Cached[1] || c[2] != this->Cached[2])
    {
      this->Load(c);
    }
    if (this->Nearest)
    {
      const int q =
        (f[0] >= Real(0.5) ? 1 : 0) | (f[1] >= Real(0.5) ? 2 : 0) | (f[2] >= Real(0.5) ? 4 : 0);
      return this->V[q];
    }
    const Real* v = this->V;
    const Real a = v[0] + f[0] * (v[1] - v[0]), b = v[2] + f[0] * (v[3] - v[2]);
    const Real cc = v[4] + f[0] * (v[5] - v[4]), d = v[6] + f[0] * (v[7] - v[6]);
    const Real ab = a + f[1] * (b - a), cd = cc + f[1] * (d - cc);
    return ab + f[2] * (cd - ab);
  }

private:
  void Load(const std::int64_t c[3])
  {
    const auto& n = this->Vol.dims;
    const T* p = this->Data + this->Vol.Index(c[0], c[1], c[2]);
    // A volume one point thick on an axis repeats its only layer.
    const std::size_t dx = c[0] + 1 < n[0] ? 1 : 0;
    const std::size_t dy = c[1] + 1 < n[1] ? std::size_t(n[0]) : 0;
    const std::size_t dz = c[2] + 1 < n[2] ? std::size_t(n[0] * n[1]) : 0;
    this->V[0] = Real(p[0]);
    this->V[1] = Real(p[dx]);
    this->V[2] = Real(p[dy]);
    this->V[3] = Real(p[dy + dx]);
    this->V[4] = Real(p[dz]);
    this->V[5] = Real(p[dz + dx]);
    this->V[6] = Real(p[dz + dy]);
    this->V[7] = Real(p[dz + dy + dx]);
    this->Cached = { c[0], c[1], c[2] };
  }

  const Volume& Vol;
  const T* Data;
  std::array<std::int64_t, 3> Cells;
  bool Nearest;
  std::array<std::int64_t, 3> Cached{ -1, -1, -1 };
  Real V[8];
};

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

// Raw classification of a scalar: colour and opacity per unit distance; false for NaN.
inline bool RawColor(const Frame& f, double s, float rgb[3], float& opacity)
{
  std::size_t i;
  float w;
  if (!Lookup(f, s, i, w))
  {
    return false;
  }
  const float* a = &f.Table[4 * i];
  for (int q = 0; q < 3; ++q)
  {
    rgb[q] = a[q] + w * (a[q + 4] - a[q]);
  }
  opacity = f.Opacity[i] + w * (f.Opacity[i + 1] - f.Opacity[i]);
  return true;
}

// Colour and opacity of one step of sample k: the per-frame corrected table for full steps,
// exact correction for the partial last one. False for NaN (transparent).
OV_HOT bool StepColor(const Frame& f, const SampleGrid& g, std::int64_t k, double s, float rgba[4])
{
  std::size_t i;
  float w;
  if (!Lookup(f, s, i, w))
  {
    return false;
  }
  const float* a = &f.Table[4 * i];
  for (int q = 0; q < 4; ++q)
  {
    rgba[q] = a[q] + w * (a[q + 4] - a[q]);
  }
  if (!g.IsFull(k))
  {
    const double op = f.Opacity[i] + w * (f.Opacity[i + 1] - f.Opacity[i]);
    rgba[3] = float(-std::expm1(g.StepLength(k) / f.UnitDistance * std::log1p(-std::min(op, 1.0))));
  }
  return true;
}

// Opacity of a path of `length` through material of opacity `a` per unit distance.
inline float PathAlpha(double a, double length, double unit)
{
  return float(-std::expm1(length / unit * std::log1p(-std::min(a, 1.0))));
}

// Ray in grid coordinates, clipped to the box and re-based to its entry point.
struct GridRay
{
  std::array<double, 3> o; // entry point
  std::array<double, 3> d; // direction per unit of world distance
  double tEntry;           // world distance from the near plane to the entry
  double length;           // world length inside the box
  Vec3 toEye;              // unit direction towards the eye, data coordinates
  double anchor;           // where the sample grid starts (<= 0: at or before the entry)
};

// Precision of what a ray accumulates (see Accum).
using AccumReal = double;

// What a ray has accumulated so far: premultiplied colour and opacity, in both orders. Front to
// back adds w = (1 - alpha) * a to alpha and w * rgb to the colour rather than multiplying a
// transmittance: alpha keeps its relative precision when small (1 - T cancels), and colour <=
// alpha holds exactly whatever the rounding, as rgb <= 1. In double, because float sums over
// thousands of samples drift (measured: 3e-4 of alpha after 16k faint steps in float).
struct Accum
{
  AccumReal c[3] = { 0, 0, 0 };
  AccumReal alpha = 0;
  double t = std::numeric_limits<double>::quiet_NaN(); // depth point (rebased distance)
  bool done = false;
  std::uint64_t samples = 0, segments = 0, steps = 0;
};

// Applies gradient opacity and Phong shading to a sample with gradient g (scalar units per
// world unit). Scales `opacity`; rewrites rgb.
inline void ApplyLighting(
  const Frame& f, const GridRay& r, const Vec3& g, float rgb[3], float& opacity)
{
  const double mag2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
  const double mag = std::sqrt(mag2);
  const RenderSettings& s = f.Settings;
  if (s.gradientOpacity.enabled)
  {
    opacity *= f.GradientTable.empty() ? 1.f
                                       : [&]
    {
      // A NaN magnitude (inf - inf beside a non-finite voxel) reads the first entry, as a
      // vanishing gradient does; std::clamp would pass the NaN on to a size_t conversion.
      const double u = (mag - s.gradientOpacity.rangeMin) * f.GradientScale;
      const double x = u > 0 ? std::min(u, double(f.GradientTable.size() - 1)) : 0.0;
      const std::size_t i = std::min(std::size_t(x), f.GradientTable.size() - 2);
      const float w = float(x - double(i));
      return f.GradientTable[i] + w * (f.GradientTable[i + 1] - f.GradientTable[i]);
    }();
  }
  if (!s.shading.enabled)
  {
    return;
  }
  float diffuse[3] = { 0, 0, 0 }, specular[3] = { 0, 0, 0 };
  const bool flat = !(mag > f.FlatGradient);
  Vec3 n{ 0, 0, 0 };
  if (!flat)
  {
    n = { -g[0] / mag, -g[1] / mag, -g[2] / mag };
  }
  for (const auto& L : f.Lights)
  {
    const double nl = flat ? 1.0 : n[0] * L.dir[0] + n[1] * L.dir[1] + n[2] * L.dir[2];
    if (nl <= 0)
    {
      continue;
    }
    double spec = 0;
    if (!flat && s.shading.specular > 0)
    {
      Vec3 h{ L.dir[0] + r.toEye[0], L.dir[1] + r.toEye[1], L.dir[2] + r.toEye[2] };
      const double hn = std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
      const double nh = hn > 0 ? (n[0] * h[0] + n[1] * h[1] + n[2] * h[2]) / hn : 0.0;
      spec = nh > 0 ? std::pow(nh, double(s.shading.specularPower)) : 0.0;
    }
    for (int q = 0; q < 3; ++q)
    {
      diffuse[q] += float(nl) * L.rgb[q];
      specular[q] += float(spec) * L.rgb[q];
    }
  }
  for (int q = 0; q < 3; ++q)
  {
    const float v = rgb[q] * (s.shading.ambient + s.shading.diffuse * diffuse[q]) +
      s.shading.specular * specular[q];
    // Emission stays in [0,1] (bright lights or coefficients summing over 1 would push the
    // premultiplied colour above alpha); NaN (a NaN light) -> 0.
    rgb[q] = v > 0.f ? (v < 1.f ? v : 1.f) : 0.f;
  }
}

// Trilinear value at any grid position (no cache): the gradient's neighbours.
template <typename T>
double ValueAtGrid(const Frame& f, const T* data, std::array<double, 3> p)
{
  const Volume& vol = *f.Vol;
  std::int64_t c[3];
  double w[3];
  for (int a = 0; a < 3; ++a)
  {
    const double pa = std::clamp(p[a], 0.0, f.Extent[a]);
    std::int64_t i = static_cast<std::int64_t>(pa);
    i = std::min(i, f.CellDims[a] - 1);
    c[a] = i;
    w[a] = std::clamp(pa - double(i), 0.0, 1.0);
  }
  const std::int64_t i1 = std::min(c[0] + 1, vol.dims[0] - 1);
  const std::int64_t j1 = std::min(c[1] + 1, vol.dims[1] - 1);
  const std::int64_t k1 = std::min(c[2] + 1, vol.dims[2] - 1);
  auto v = [&](std::int64_t i, std::int64_t j, std::int64_t k)
  { return double(data[vol.Index(i, j, k)]); };
  const double x00 = v(c[0], c[1], c[2]) + w[0] * (v(i1, c[1], c[2]) - v(c[0], c[1], c[2]));
  const double x10 = v(c[0], j1, c[2]) + w[0] * (v(i1, j1, c[2]) - v(c[0], j1, c[2]));
  const double x01 = v(c[0], c[1], k1) + w[0] * (v(i1, c[1], k1) - v(c[0], c[1], k1));
  const double x11 = v(c[0], j1, k1) + w[0] * (v(i1, j1, k1) - v(c[0], j1, k1));
  const double y0 = x00 + w[1] * (x10 - x00), y1 = x01 + w[1] * (x11 - x01);
  return y0 + w[2] * (y1 - y0);
}

// Gradient (scalar units per world unit) of point data at grid position p, central differences
// one voxel apart, one-sided where the box ends.
template <typename T>
Vec3 PointGradient(const Frame& f, const T* data, const std::array<double, 3>& p)
{
  Vec3 g{ 0, 0, 0 };
  for (int a = 0; a < 3; ++a)
  {
    auto lo = p, hi = p;
    lo[a] = std::max(p[a] - 1.0, 0.0);
    hi[a] = std::min(p[a] + 1.0, f.Extent[a]);
    const double span = hi[a] - lo[a];
    if (span > 0)
    {
      g[a] = (ValueAtGrid(f, data, hi) - ValueAtGrid(f, data, lo)) / (span * f.Vol->spacing[a]);
    }
  }
  return g;
}

template <typename T>
void IntegratePoint(const Frame& f, const T* data, const GridRay& r, double t0, double t1,
  PointSampler<T>& sampler, Accum& acc)
{
  const RenderSettings& s = f.Settings;
  const SampleGrid grid(t0, t1, s.sampleDistance, r.anchor, s.mode == CompositingMode::FirstHit);
  const bool lit = f.NeedGradient;
  auto position = [&](double t) {
    return std::array<double, 3>{ r.o[0] + t * r.d[0], r.o[1] + t * r.d[1], r.o[2] + t * r.d[2] };
  };
  // Colour and step opacity of sample k at distance t; false if it adds nothing.
  auto sampleColor = [&](std::int64_t k, double t, float rgba[4])
  {
    const auto p = position(t);
    const double v = double(sampler.At(p));
    if (!lit)
    {
      return StepColor(f, grid, k, v, rgba) && rgba[3] > 0;
    }
    float op;
    if (!RawColor(f, v, rgba, op) || !(op > 0))
    {
      return false;
    }
    ApplyLighting(f, r, PointGradient(f, data, p), rgba, op);
    rgba[3] = PathAlpha(op, grid.StepLength(k), f.UnitDistance);
    return rgba[3] > 0;
  };
  float rgba[4];

  if (s.mode == CompositingMode::BackToFront)
  {
    // Walk from the stretch's far end towards the eye; sample k sits at forward distance At(k).
    std::array<double, 3> farO, backD;
    for (int a = 0; a < 3; ++a)
    {
      farO[a] = r.o[a] + t1 * r.d[a];
      backD[a] = -r.d[a];
    }
    CellIterator it(f.Tree, f.CellDims, farO, backD, 0.0, t1 - t0, f.LeafLevel);
    std::int64_t k = grid.Count - 1;
    while (auto seg = it.Next())
    {
      ++acc.segments;
      // Reverse stretch [s0, s1) is forward (t1 - s1, t1 - s0].
      const double fwdLo = t1 - seg->t1;
      k = grid.LastAtOrBefore(t1 - seg->t0, k);
      for (; k >= 0; --k)
      {
        const double t = grid.At(k);
        if (!(t > fwdLo))
        {
          break;
        }
        ++acc.samples;
        if (!sampleColor(k, t, rgba))
        {
          continue;
        }
        const AccumReal a = rgba[3];
        for (int q = 0; q < 3; ++q)
        {
          acc.c[q] = a * rgba[q] + (1 - a) * acc.c[q];
        }
        acc.alpha = a + (1 - a) * acc.alpha;
        acc.t = t;
      }
      if (k < 0)
      {
        break;
      }
    }
    acc.steps += it.Steps();
    return;
  }

  const bool firstHit = s.mode == CompositingMode::FirstHit;
  const float threshold = float(s.firstHitOpacityThreshold);
  const AccumReal stopAt = AccumReal(s.earlyTerminationOpacity);
  CellIterator it(f.Tree, f.CellDims, r.o, r.d, t0, t1, f.LeafLevel);
  std::int64_t k = 0;
  while (!acc.done)
  {
    auto seg = it.Next();
    if (!seg)
    {
      break;
    }
    ++acc.segments;
    k = grid.FirstAtOrAfter(seg->t0, k);
    for (; k < grid.Count; ++k)
    {
      const double t = grid.At(k);
      if (!(t < seg->t1))
      {
        break;
      }
      ++acc.samples;
      if (firstHit)
      {
        float op;
        const auto p = position(t);
        if (!RawColor(f, double(sampler.At(p)), rgba, op))
        {
          continue;
        }
        if (lit)
        {
          ApplyLighting(f, r, PointGradient(f, data, p), rgba, op);
        }
        if (op > 0 && op >= threshold)
        {
          acc.c[0] = rgba[0];
          acc.c[1] = rgba[1];
          acc.c[2] = rgba[2];
          acc.alpha = 1;
          acc.t = t;
          acc.done = true;
          break;
        }
        continue;
      }
      if (!sampleColor(k, t, rgba))
      {
        continue;
      }
      const AccumReal w = (1 - acc.alpha) * rgba[3];
      for (int q = 0; q < 3; ++q)
      {
        acc.c[q] += w * rgba[q];
      }
      acc.alpha += w;
      if (acc.t != acc.t)
      {
        acc.t = t;
      }
      if (acc.alpha >= stopAt)
      {
        acc.done = true;
        break;
      }
    }
    if (k >= grid.Count)
    {
      break;
    }
  }
  acc.steps += it.Steps();
}

// Value a cell-centred voxel is shaded by: the scalar, or the alpha of a packed voxel.
template <typename T>
inline double ShadingValue(
  const Volume& vol, const T* data, std::int64_t i, std::int64_t j, std::int64_t k)
{
  const T v = data[vol.Index(i, j, k)];
  if constexpr (std::is_same_v<T, std::uint32_t> || std::is_same_v<T, std::uint64_t>)
  {
    if (IsPackedRGBA(vol.type))
    {
      return double(AlphaOf(std::uint32_t(std::uint64_t(v) & 0xffffffffu))) / 255.0;
    }
  }
  return double(v);
}

// Colour and opacity per unit distance of one cell-centred voxel (shaded when asked);
// false if it is transparent. logT = ln(1 - opacity) / unit distance.
template <typename T>
inline bool CellMaterial(const Frame& f, const T* data, const GridRay& r,
  const std::array<std::int64_t, 3>& cell, float rgb[3], double& a, double& logT)
{
  const Volume& vol = *f.Vol;
  const T v = data[vol.Index(cell[0], cell[1], cell[2])];
  float op = 0;
  double unit = f.UnitDistance;
  bool packed = false;
  if constexpr (std::is_same_v<T, std::uint32_t> || std::is_same_v<T, std::uint64_t>)
  {
    if (IsPackedRGBA(vol.type))
    {
      packed = true;
      const std::uint32_t w = std::uint32_t(std::uint64_t(v) & 0xffffffffu);
      const std::uint8_t alpha = AlphaOf(w);
      if (alpha == 0)
      {
        return false;
      }
      rgb[0] = RedOf(w) / 255.f;
      rgb[1] = GreenOf(w) / 255.f;
      rgb[2] = BlueOf(w) / 255.f;
      op = alpha / 255.f;
      unit = f.Settings.voxelUnitDistance;
      if (!f.NeedGradient)
      {
        a = op;
        logT = f.LogTransmit[alpha];
        return true;
      }
    }
  }
  if (!packed && (!RawColor(f, double(v), rgb, op) || !(op > 0)))
  {
    return false;
  }
  if (f.NeedGradient)
  {
    Vec3 g{ 0, 0, 0 };
    for (int q = 0; q < 3; ++q)
    {
      auto lo = cell, hi = cell;
      lo[q] = std::max<std::int64_t>(cell[q] - 1, 0);
      hi[q] = std::min<std::int64_t>(cell[q] + 1, vol.dims[q] - 1);
      if (hi[q] > lo[q])
      {
        g[q] = (ShadingValue(vol, data, hi[0], hi[1], hi[2]) -
                 ShadingValue(vol, data, lo[0], lo[1], lo[2])) /
          (double(hi[q] - lo[q]) * vol.spacing[q]);
      }
    }
    ApplyLighting(f, r, g, rgb, op);
  }
  a = op;
  logT = std::log1p(-std::min(a, 1.0)) / unit;
  return a > 0;
}

template <typename T>
void IntegrateCells(
  const Frame& f, const T* data, const GridRay& r, double t0, double t1, Accum& acc)
{
  const RenderSettings& s = f.Settings;
  float rgb[3];
  double a, logT;
  if (s.mode == CompositingMode::BackToFront)
  {
    std::array<double, 3> farO, backD;
    for (int q = 0; q < 3; ++q)
    {
      farO[q] = r.o[q] + t1 * r.d[q];
      backD[q] = -r.d[q];
    }
    CellIterator it(f.Tree, f.CellDims, farO, backD, 0.0, t1 - t0);
    while (auto seg = it.Next())
    {
      ++acc.segments;
      if (!CellMaterial(f, data, r, seg->cell, rgb, a, logT))
      {
        continue;
      }
      ++acc.samples;
      const AccumReal al = AccumReal(-std::expm1((seg->t1 - seg->t0) * logT));
      for (int q = 0; q < 3; ++q)
      {
        acc.c[q] = al * rgb[q] + (1 - al) * acc.c[q];
      }
      acc.alpha = al + (1 - al) * acc.alpha;
      acc.t = t1 - seg->t1;
    }
    acc.steps += it.Steps();
    return;
  }
  const bool firstHit = s.mode == CompositingMode::FirstHit;
  const double threshold = s.firstHitOpacityThreshold;
  const AccumReal stopAt = AccumReal(s.earlyTerminationOpacity);
  CellIterator it(f.Tree, f.CellDims, r.o, r.d, t0, t1);
  while (auto seg = it.Next())
  {
    ++acc.segments;
    if (!CellMaterial(f, data, r, seg->cell, rgb, a, logT))
    {
      continue;
    }
    ++acc.samples;
    if (firstHit)
    {
      if (a >= threshold)
      {
        acc.c[0] = rgb[0];
        acc.c[1] = rgb[1];
        acc.c[2] = rgb[2];
        acc.alpha = 1;
        acc.t = seg->t0;
        acc.done = true;
        break;
      }
      continue;
    }
    const AccumReal al = AccumReal(-std::expm1((seg->t1 - seg->t0) * logT));
    const AccumReal w = (1 - acc.alpha) * al;
    for (int q = 0; q < 3; ++q)
    {
      acc.c[q] += w * rgb[q];
    }
    acc.alpha += w;
    if (acc.t != acc.t)
    {
      acc.t = seg->t0;
    }
    if (acc.alpha >= stopAt)
    {
      acc.done = true;
      break;
    }
  }
  acc.steps += it.Steps();
}

// Window depth of the world point at distance t from `from` along `dir`.
inline float WindowDepth(const Frame& f, const Vec3& from, const Vec3& dir, double t)
{
  const Vec3 p{ from[0] + t * dir[0], from[1] + t * dir[1], from[2] + t * dir[2] };
  Vec3 ndc;
  if (!TransformPoint(f.ViewProj, p, 1.0, ndc))
  {
    return 1.f;
  }
  return float(std::clamp(0.5 * ndc[2] + 0.5, 0.0, 1.0));
}

// The stretches of [0, len] that clip planes and cropping leave; returns how many (<= 7).
int RayIntervals(const Frame& f, const GridRay& r, std::array<std::array<double, 2>, 8>& out)
{
  double a = 0, b = r.length;
  for (const auto& p : f.GridPlanes)
  {
    const double s0 = p.normal[0] * r.o[0] + p.normal[1] * r.o[1] + p.normal[2] * r.o[2] + p.offset;
    const double s1 = p.normal[0] * r.d[0] + p.normal[1] * r.d[1] + p.normal[2] * r.d[2];
    if (s1 == 0)
    {
      if (s0 < 0)
      {
        return 0;
      }
      continue;
    }
    const double t = -s0 / s1;
    if (s1 > 0)
    {
      a = std::max(a, t);
    }
    else
    {
      b = std::min(b, t);
    }
  }
  if (!(b > a))
  {
    return 0;
  }
  if (!f.Settings.cropping.enabled)
  {
    out[0] = { a, b };
    return 1;
  }
  // Break at every cropping plane the ray crosses, keep the pieces whose region is flagged.
  double cuts[8];
  int n = 0;
  cuts[n++] = a;
  for (int q = 0; q < 6; ++q)
  {
    const int axis = q / 2;
    if (r.d[axis] != 0)
    {
      const double t = (f.GridCrop[q] - r.o[axis]) / r.d[axis];
      if (t > a && t < b)
      {
        cuts[n++] = t;
      }
    }
  }
  cuts[n++] = b;
  for (int q = 1; q < n; ++q) // insertion sort of at most 8 values
  {
    for (int j = q; j > 0 && cuts[j] < cuts[j - 1]; --j)
    {
      std::swap(cuts[j], cuts[j - 1]);
    }
  }
  int count = 0;
  for (int q = 0; q + 1 < n; ++q)
  {
    if (!(cuts[q + 1] > cuts[q]))
    {
      continue;
    }
    const double mid = 0.5 * (cuts[q] + cuts[q + 1]);
    int region = 0, scale = 1;
    for (int axis = 0; axis < 3; ++axis, scale *= 3)
    {
      const double x = r.o[axis] + mid * r.d[axis];
      const int i = x < f.GridCrop[2 * axis] ? 0 : (x <= f.GridCrop[2 * axis + 1] ? 1 : 2);
      region += i * scale;
    }
    if (!((f.Settings.cropping.flags >> region) & 1))
    {
      continue;
    }
    if (count > 0 && out[count - 1][1] == cuts[q])
    {
      out[count - 1][1] = cuts[q + 1];
    }
    else
    {
      out[count++] = { cuts[q], cuts[q + 1] };
    }
  }
  return count;
}

template <typename T>
void CastPixel(
  const Frame& f, const T* data, int px, int py, float* rgba, float* depth, FrameStats& stats)
{
  const double x = 2.0 * (px + 0.5) / f.Width - 1.0;
  const double y = 2.0 * (py + 0.5) / f.Height - 1.0;
  Vec3 nearP, farP;
  if (!TransformPoint(f.InvViewProj, { x, y, -1.0 }, 1.0, nearP) ||
    !TransformPoint(f.InvViewProj, { x, y, 1.0 }, 1.0, farP))
  {
    return;
  }
  Vec3 dir{ farP[0] - nearP[0], farP[1] - nearP[1], farP[2] - nearP[2] };
  const double worldLen = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
  if (!(worldLen > 0) || !std::isfinite(worldLen))
  {
    return;
  }
  for (auto& v : dir)
  {
    v /= worldLen;
  }
  double tEnd = worldLen;
  if (f.DepthLimit)
  {
    const double z = f.DepthLimit[std::size_t(py) * f.Width + px];
    Vec3 hit;
    if (z < 1.0 && TransformPoint(f.InvViewProj, { x, y, 2.0 * z - 1.0 }, 1.0, hit))
    {
      const double th =
        (hit[0] - nearP[0]) * dir[0] + (hit[1] - nearP[1]) * dir[1] + (hit[2] - nearP[2]) * dir[2];
      tEnd = std::min(tEnd, std::max(th, 0.0));
    }
  }
  GridRay r;
  Vec3 og, dg;
  for (int a = 0; a < 3; ++a)
  {
    og[a] = (nearP[a] - f.Vol->origin[a]) * f.InvSpacing[a];
    dg[a] = dir[a] * f.InvSpacing[a];
  }
  double t0 = 0.0, t1 = tEnd;
  if (!ClipRay(og, dg, { 0, 0, 0 }, f.Extent, t0, t1) || !(t1 > t0))
  {
    return;
  }
  t1 = std::min(t1, tEnd);
  if (!(t1 > t0))
  {
    return;
  }
  for (int a = 0; a < 3; ++a)
  {
    r.o[a] = og[a] + t0 * dg[a];
    r.d[a] = dg[a];
    r.toEye[a] = -dir[a];
    // A ray that moves less than 2^-40 of a cell on an axis over its whole length lies in a
    // lattice plane up to the rounding of the camera's inverse: make that exact, or the two
    // walking orders see the cells on opposite sides of the plane (front-to-back != back-to-front).
    if (std::fabs(dg[a]) * (t1 - t0) < 0x1p-40)
    {
      r.d[a] = 0.0;
    }
  }
  r.tEntry = t0;
  r.length = t1 - t0;
  r.anchor = 0.0;
  if (f.Settings.sampleAnchor.enabled)
  {
    // Samples on the grid of the anchor box (the whole dataset when this volume is one piece).
    double a0 = 0.0, a1 = worldLen;
    if (ClipRay(og, dg, f.GridAnchorLo, f.GridAnchorHi, a0, a1) && a0 <= t0)
    {
      r.anchor = a0 - t0;
    }
  }

  std::array<std::array<double, 2>, 8> spans;
  const int n = RayIntervals(f, r, spans);
  Accum acc;
  const bool backToFront = f.Settings.mode == CompositingMode::BackToFront;
  PointSampler<T> sampler(
    *f.Vol, data, f.CellDims, f.Settings.interpolation == Interpolation::Nearest);
  for (int q = 0; q < n && !acc.done; ++q)
  {
    const auto& span = spans[backToFront ? n - 1 - q : q];
    if (f.Vol->centering == Centering::Cell)
    {
      IntegrateCells(f, data, r, span[0], span[1], acc);
    }
    else
    {
      IntegratePoint(f, data, r, span[0], span[1], sampler, acc);
    }
  }
  ++stats.raysCast;
  stats.samples += acc.samples;
  stats.segments += acc.segments;
  stats.steps += acc.steps;
  // Rounding to float is monotone, so colour <= alpha survives it.
  rgba[0] = float(acc.c[0]);
  rgba[1] = float(acc.c[1]);
  rgba[2] = float(acc.c[2]);
  rgba[3] = float(acc.alpha);
  if (acc.t == acc.t && rgba[3] > 0)
  {
    *depth = WindowDepth(f, nearP, dir, r.tEntry + acc.t);
  }
}

// Pixel rectangle [x0,x1) x [y0,y1) that can see the box (the whole image if unsure).
void ProjectedRect(const Frame& f, int& x0, int& y0, int& x1, int& y1)
{
  x0 = 0;
  y0 = 0;
  x1 = f.Width;
  y1 = f.Height;
  const Vec3 lo = f.Vol->BoundsMin(), hi = f.Vol->BoundsMax();
  double minX = 1e300, minY = 1e300, maxX = -1e300, maxY = -1e300;
  for (int c = 0; c < 8; ++c)
  {
    const Vec3 p{ (c & 1) ? hi[0] : lo[0], (c & 2) ? hi[1] : lo[1], (c & 4) ? hi[2] : lo[2] };
    double clip[4];
    for (int i = 0; i < 4; ++i)
    {
      clip[i] = f.ViewProj[4 * i] * p[0] + f.ViewProj[4 * i + 1] * p[1] +
        f.ViewProj[4 * i + 2] * p[2] + f.ViewProj[4 * i + 3];
    }
    if (!(clip[3] > 0) || !std::isfinite(clip[3]))
    {
      return; // a corner behind the eye: the projection is not the corners' hull
    }
    const double sx = (clip[0] / clip[3] * 0.5 + 0.5) * f.Width;
    const double sy = (clip[1] / clip[3] * 0.5 + 0.5) * f.Height;
    minX = std::min(minX, sx);
    maxX = std::max(maxX, sx);
    minY = std::min(minY, sy);
    maxY = std::max(maxY, sy);
  }
  if (!std::isfinite(minX + maxX + minY + maxY))
  {
    return;
  }
  // One pixel of margin covers rounding; pixel p is cast when its centre may be inside.
  x0 = int(std::clamp(std::floor(minX) - 1, 0.0, double(f.Width)));
  y0 = int(std::clamp(std::floor(minY) - 1, 0.0, double(f.Height)));
  x1 = int(std::clamp(std::ceil(maxX) + 1, 0.0, double(f.Width)));
  y1 = int(std::clamp(std::ceil(maxY) + 1, 0.0, double(f.Height)));
}

RenderSettings Sanitized(RenderSettings s, const Volume& vol)
{
  const double minSpacing = std::min({ vol.spacing[0], vol.spacing[1], vol.spacing[2] });
  if (!(s.sampleDistance > 0) || !std::isfinite(s.sampleDistance))
  {
    s.sampleDistance = minSpacing;
  }
  // Steps far below a voxel only burn time; keep at least 1/1024 of the smallest spacing.
  s.sampleDistance = std::max(s.sampleDistance, minSpacing / 1024);
  s.earlyTerminationOpacity = std::isfinite(s.earlyTerminationOpacity)
    ? std::clamp(s.earlyTerminationOpacity, 1e-6, 1.0)
    : 0.99;
  s.firstHitOpacityThreshold = std::isfinite(s.firstHitOpacityThreshold)
    ? std::clamp(s.firstHitOpacityThreshold, 0.0, 1.0)
    : 0.0;
  if (!(s.voxelUnitDistance > 0) || !std::isfinite(s.voxelUnitDistance))
  {
    s.voxelUnitDistance = 1.0;
  }
  s.tileSize = std::clamp(s.tileSize, 1, 1024);
  s.imageParts = std::max(s.imageParts, 1);
  s.imagePart = std::clamp(s.imagePart, 0, s.imageParts - 1);
  s.imagePartMargin = std::clamp(s.imagePartMargin, 0, s.tileSize);
  // Planes that are not finite would make every ray NaN: drop them.
  std::vector<ClipPlane> planes;
  for (const ClipPlane& p : s.clipPlanes)
  {
    if (std::isfinite(p.normal[0] + p.normal[1] + p.normal[2] + p.offset))
    {
      planes.push_back(p);
    }
  }
  s.clipPlanes = planes;
  for (int a = 0; a < 3; ++a)
  {
    double& lo = s.cropping.planes[2 * a];
    double& hi = s.cropping.planes[2 * a + 1];
    if (!std::isfinite(lo) || !std::isfinite(hi))
    {
      s.cropping.enabled = false;
    }
    if (lo > hi)
    {
      std::swap(lo, hi);
    }
  }
  return s;
}

} // namespace

//------------------------------------------------------------------------------
void Image::Resize(int w, int h)
{
  this->width = std::max(w, 0);
  this->height = std::max(h, 0);
  const std::size_t n = std::size_t(this->width) * std::size_t(this->height);
  this->rgba.assign(4 * n, 0.f);
  this->depth.assign(n, 1.f);
}

//------------------------------------------------------------------------------
FrameStats Render(const Volume& volume, const Octree& octree, const TransferFunction* tf,
  const Camera& camera, const RenderSettings& settings, Image& image)
{
  FrameStats stats;
  image.Resize(camera.width, camera.height);
  if (camera.width <= 0 || camera.height <= 0)
  {
    stats.error = "empty viewport";
    return stats;
  }
  stats.error = volume.Validate();
  if (stats.error.empty() && !IsPackedRGBA(volume.type))
  {
    stats.error = tf ? tf->Validate() : std::string("scalar volume without transfer function");
  }
  if (stats.error.empty() && settings.useOctree &&
    (!octree.IsBuilt() || octree.Dimensions(0) != volume.CellDims()))
  {
    stats.error = "octree not built for this volume";
  }
  Frame f;
  f.ViewProj = camera.viewProjection;
  if (stats.error.empty() && !Invert(camera.viewProjection, f.InvViewProj))
  {
    stats.error = "view-projection matrix is singular or not finite";
  }
  if (!stats.error.empty())
  {
    return stats;
  }

  f.Vol = &volume;
  f.Tree = settings.useOctree ? &octree : nullptr;
  f.TF = tf;
  f.Settings = Sanitized(settings, volume);
  f.Width = camera.width;
  f.Height = camera.height;
  f.DepthLimit = camera.depthLimit;
  f.Extent = volume.GridExtent();
  f.CellDims = volume.CellDims();
  for (int a = 0; a < 3; ++a)
  {
    f.InvSpacing[a] = 1.0 / volume.spacing[a];
  }
  if (tf)
  {
    const std::size_t n = std::size_t(tf->Size());
    const std::size_t m = std::max<std::size_t>(n, 2); // a lone entry is repeated
    f.TFMin = tf->RangeMin();
    f.TFLast = double(n - 1);
    f.LastPair = m - 2;
    f.TFScale = (n > 1 && tf->RangeMax() > tf->RangeMin())
      ? double(n - 1) / (tf->RangeMax() - tf->RangeMin())
      : 0.0;
    if (!std::isfinite(f.TFScale))
    {
      f.TFScale = 0.0; // a range too narrow for a double (denormal): as TransferFunction does
    }
    f.UnitDistance = tf->UnitDistance();
    f.Table.resize(4 * m);
    f.Opacity.resize(m);
    const double ratio = f.Settings.sampleDistance / f.UnitDistance;
    for (std::size_t i = 0; i < m; ++i)
    {
      const std::size_t src = std::min(i, n - 1);
      const float op = tf->OpacityTable()[src];
      f.Opacity[i] = op;
      for (int q = 0; q < 3; ++q)
      {
        f.Table[4 * i + q] = tf->RGB()[3 * src + q];
      }
      f.Table[4 * i + 3] = float(-std::expm1(ratio * std::log1p(-double(op))));
    }
  }
  // Level 2 (4^3-cell blocks) measured fastest on sparse, shell and dense 128^3 scenes: fewer
  // traversal steps outweigh the samples taken in empty cells of non-empty blocks.
  f.LeafLevel = settings.leafLevel >= 0 ? settings.leafLevel : 2;
  for (int a = 0; a < 256; ++a)
  {
    f.LogTransmit[a] = std::log1p(-a / 255.0) / f.Settings.voxelUnitDistance;
  }

  // Clip and cropping planes move to grid coordinates: x = origin + spacing * u.
  for (const ClipPlane& p : f.Settings.clipPlanes)
  {
    ClipPlane g;
    g.offset = p.offset;
    for (int a = 0; a < 3; ++a)
    {
      g.normal[a] = p.normal[a] * volume.spacing[a];
      g.offset += p.normal[a] * volume.origin[a];
    }
    f.GridPlanes.push_back(g);
  }
  for (int q = 0; q < 6; ++q)
  {
    const int a = q / 2;
    f.GridCrop[q] = (f.Settings.cropping.planes[q] - volume.origin[a]) * f.InvSpacing[a];
    const double anchor = (f.Settings.sampleAnchor.bounds[q] - volume.origin[a]) * f.InvSpacing[a];
    (q % 2 == 0 ? f.GridAnchorLo : f.GridAnchorHi)[a] = anchor;
  }

  const Shading& sh = f.Settings.shading;
  const GradientOpacity& go = f.Settings.gradientOpacity;
  f.NeedGradient = sh.enabled || go.enabled;
  for (const Light& l : sh.lights)
  {
    const double n = std::sqrt(l.direction[0] * l.direction[0] + l.direction[1] * l.direction[1] +
      l.direction[2] * l.direction[2]);
    if (n > 0 && std::isfinite(n))
    {
      Frame::PreparedLight pl{ { l.direction[0] / n, l.direction[1] / n, l.direction[2] / n },
        { l.color[0] * l.intensity, l.color[1] * l.intensity, l.color[2] * l.intensity } };
      f.Lights.push_back(pl);
    }
  }
  if (go.enabled && !go.table.empty())
  {
    f.GradientTable = go.table;
    if (f.GradientTable.size() == 1)
    {
      f.GradientTable.push_back(f.GradientTable[0]);
    }
    const double span = go.rangeMax - go.rangeMin;
    f.GradientScale = span > 0 ? double(f.GradientTable.size() - 1) / span : 0.0;
  }
  const double minSpacing = std::min({ volume.spacing[0], volume.spacing[1], volume.spacing[2] });
  const double valueSpan =
    IsPackedRGBA(volume.type) || !tf ? 1.0 : std::max(tf->RangeMax() - tf->RangeMin(), 1e-300);
  f.FlatGradient = 1e-12 * valueSpan / minSpacing;

  int x0, y0, x1, y1;
  ProjectedRect(f, x0, y0, x1, y1);
  const int ts = f.Settings.tileSize;
  const int parts = f.Settings.imageParts;
  if (parts > 1)
  {
    // Tiles on the image's own grid, so every part agrees on which tile a pixel is in.
    x0 -= x0 % ts;
    y0 -= y0 % ts;
  }
  const int tilesX = (x1 - x0 + ts - 1) / ts;
  const int tilesY = (y1 - y0 + ts - 1) / ts;
  const std::int64_t tiles = std::int64_t(std::max(tilesX, 0)) * std::max(tilesY, 0);
  std::vector<FrameStats> tileStats(static_cast<std::size_t>(tiles));
  DispatchVoxelType(volume,
    [&](auto* data)
    {
      ParallelFor(tiles, f.Settings.numberOfThreads,
        [&](std::int64_t tile)
        {
          const int tx = int(tile % tilesX), ty = int(tile / tilesX);
          const int px0 = x0 + tx * ts, py0 = y0 + ty * ts;
          const int part = f.Settings.imagePart, margin = f.Settings.imagePartMargin;
          const bool own = parts <= 1 || ImagePartOfTile(px0 / ts, py0 / ts, parts) == part;
          if (!own && margin == 0)
          {
            return; // another renderer's part: left empty
          }
          // In another part's tile (margin > 0): only the pixels within `margin` of one of ours.
          auto nearOwn = [&](int px, int py)
          {
            for (int dy = -margin; dy <= margin; dy += margin)
            {
              for (int dx = -margin; dx <= margin; dx += margin)
              {
                const int qx = px + dx, qy = py + dy;
                if (qx >= 0 && qy >= 0 && ImagePartOfTile(qx / ts, qy / ts, parts) == part)
                {
                  return true;
                }
              }
            }
            return false;
          };
          const int px1 = std::min(px0 + ts, x1), py1 = std::min(py0 + ts, y1);
          FrameStats& st = tileStats[static_cast<std::size_t>(tile)];
          for (int py = py0; py < py1; ++py)
          {
            for (int px = px0; px < px1; ++px)
            {
              if (!own && !nearOwn(px, py))
              {
                continue;
              }
              const std::size_t p = std::size_t(py) * f.Width + px;
              CastPixel(f, data, px, py, &image.rgba[4 * p], &image.depth[p], st);
            }
          }
        });
    });
  for (const auto& st : tileStats)
  {
    stats.raysCast += st.raysCast;
    stats.samples += st.samples;
    stats.segments += st.segments;
    stats.steps += st.steps;
  }
  stats.tilesCast = 0;
  for (std::int64_t tile = 0; tile < tiles; ++tile)
  {
    const int tx = x0 / ts + int(tile % tilesX), ty = y0 / ts + int(tile / tilesX);
    stats.tilesCast += ImagePartOfTile(tx, ty, parts) == f.Settings.imagePart ? 1 : 0;
  }
  return stats;
}

} // namespace ov
