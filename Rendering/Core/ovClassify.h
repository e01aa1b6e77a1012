// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file ovClassify.h
 * @brief Classification: what colour and opacity a sample (point data) or a cell (cell data,
 * packed RGBA) contributes. The walker (ovWalker.h) calls these policies; compositors
 * (ovCompositors.h) blend what they return.
 *
 * A point classifier answers two questions for the walker:
 * - Step(grid, k, t, rgba): colour (not premultiplied) and opacity of step k of `grid`, sampled
 *   at ray distance t = grid.At(k); false when it adds nothing (NaN, zero opacity). Used by the
 *   translucent compositors.
 * - Raw(t, rgb, opacity): colour and opacity per unit distance at t, no step correction; false
 *   for NaN only. Used by FirstHit.
 * It reads values through its field (PointField: Position, Value, Gradient), so a
 * classification that needs more than the sample's own scalar (pre-integration: the scalars at
 * both ends of the step, grid.Boundary(k) and grid.Boundary(k + 1), or the previous sample's
 * scalar, which it may keep itself between calls) evaluates the field where it needs to. Calls
 * come in walking order (k rising; falling for a reversed compositor) within a stretch; samples
 * in empty octree blocks are not offered, so k can jump (grid.IsFull and k say where).
 *
 * A cell classifier answers Cell(cell, rgb, a, logT): colour, opacity per unit distance and
 * ln(1 - a) / unit distance of one cell; false if it is transparent.
 */
#pragma once

#include "ovRenderFrame.h"
#include "ovSampling.h"
#include "ovVoxels.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace ov
{

/// Opacity of a path of `length` through material of opacity `a` per unit distance.
inline float PathAlpha(double a, double length, double unit)
{
  return float(-std::expm1(length / unit * std::log1p(-std::min(a, 1.0))));
}

/// Applies gradient opacity and Phong shading to a sample with gradient g (scalar units per
/// world unit). Scales `opacity`; rewrites rgb.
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

/// Colour and opacity per unit distance of scalar s from the step table; false for NaN.
inline bool RawColor(const StepTable& t, double s, float rgb[3], float& opacity)
{
  std::size_t i;
  float w;
  if (!t.Lookup(s, i, w))
  {
    return false;
  }
  const float* a = &t.RGBA[4 * i];
  for (int q = 0; q < 3; ++q)
  {
    rgb[q] = a[q] + w * (a[q + 4] - a[q]);
  }
  opacity = t.Opacity[i] + w * (t.Opacity[i + 1] - t.Opacity[i]);
  return true;
}

/// Colour and opacity per unit distance of a point field at distance t, lit if `lit`: the
/// post-classified sample that First Hit reads (PostClassifier and PreIntegratedClassifier).
template <class Field>
OV_HOT bool PointRaw(const Frame& f, Field& field, bool lit, double t, float rgb[3], float& opacity)
{
  const auto p = field.Position(t);
  if (!RawColor(f.Steps, double(field.Value(p)), rgb, opacity))
  {
    return false;
  }
  if (lit)
  {
    ApplyLighting(f, field.GetRay(), field.Gradient(p), rgb, opacity);
  }
  return true;
}

/**
 * Post-classification (the default for point data): the transfer function at the sample's
 * interpolated value. Whole steps take the step table's corrected opacity, partial steps (a
 * stretch's first and last) and lit samples an exact correction for their length.
 */
template <class Field>
class PostClassifier
{
public:
  static constexpr bool Cells = false;

  PostClassifier(const Frame& f, Field& field)
    : F(f)
    , Fld(field)
    , Lit(f.NeedGradient)
  {
  }

  OV_HOT bool Step(const SampleGrid& g, std::int64_t k, double t, float rgba[4])
  {
    const auto p = this->Fld.Position(t);
    const double v = double(this->Fld.Value(p));
    if (!this->Lit)
    {
      std::size_t i;
      float w;
      const StepTable& st = this->F.Steps;
      if (!st.Lookup(v, i, w))
      {
        return false;
      }
      const float* a = &st.RGBA[4 * i];
      for (int q = 0; q < 4; ++q)
      {
        rgba[q] = a[q] + w * (a[q + 4] - a[q]);
      }
      if (!g.IsFull(k))
      {
        const double op = st.Opacity[i] + w * (st.Opacity[i + 1] - st.Opacity[i]);
        rgba[3] =
          float(-std::expm1(g.StepLength(k) / st.UnitDistance * std::log1p(-std::min(op, 1.0))));
      }
      return rgba[3] > 0;
    }
    float op;
    if (!RawColor(this->F.Steps, v, rgba, op) || !(op > 0))
    {
      return false;
    }
    ApplyLighting(this->F, this->Fld.GetRay(), this->Fld.Gradient(p), rgba, op);
    rgba[3] = PathAlpha(op, g.StepLength(k), this->F.UnitDistance);
    return rgba[3] > 0;
  }

  OV_HOT bool Raw(double t, float rgb[3], float& opacity)
  {
    return PointRaw(this->F, this->Fld, this->Lit, t, rgb, opacity);
  }

  /// The interpolated scalar at distance t (the intensity projections).
  OV_HOT double Value(double t) { return double(this->Fld.Value(this->Fld.Position(t))); }

private:
  const Frame& F;
  Field& Fld;
  bool Lit;
};

/**
 * The 2-D transfer function (Frame::T2D, ovTransfer2D.h): colour and opacity per unit distance
 * from the table at (scalar, y), y the gradient magnitude or the second array at the sample;
 * shading with the scalar's gradient after the lookup (no gradient opacity); every step's
 * opacity corrected for its length from the table's unit distance.
 */
template <class Field>
class Transfer2DClassifier
{
public:
  static constexpr bool Cells = false;

  Transfer2DClassifier(const Frame& f, Field& field)
    : F(f)
    , Fld(field)
  {
  }

  OV_HOT bool Step(const SampleGrid& g, std::int64_t k, double t, float rgba[4])
  {
    float op;
    if (!this->Raw(t, rgba, op) || !(op > 0))
    {
      return false;
    }
    rgba[3] = PathAlpha(op, g.StepLength(k), this->F.T2D->unitDistance);
    return rgba[3] > 0;
  }

  OV_HOT bool Raw(double t, float rgb[3], float& opacity)
  {
    const Transfer2D& t2 = *this->F.T2D;
    const auto p = this->Fld.Position(t);
    const double v = double(this->Fld.Value(p));
    if (v != v)
    {
      return false;
    }
    const bool gradientY = t2.yAxis == Transfer2D::YAxis::Gradient;
    Vec3 g{ 0, 0, 0 };
    if (gradientY || this->F.NeedGradient)
    {
      g = this->Fld.Gradient(p);
    }
    const double y = gradientY
      ? std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2])
      : t2.YArrayValue(p, this->F.Settings.interpolation == Interpolation::Nearest);
    if (!t2.Lookup(v, y, rgb, opacity))
    {
      return false;
    }
    if (this->F.NeedGradient && opacity > 0)
    {
      ApplyLighting(this->F, this->Fld.GetRay(), g, rgb, opacity);
    }
    return true;
  }

  /// The interpolated scalar at distance t (unused: the projections keep the 1-D tables).
  OV_HOT double Value(double t) { return double(this->Fld.Value(this->Fld.Position(t))); }

private:
  const Frame& F;
  Field& Fld;
};

/// The colour of a multi-component sample whose colour does not come from its scalar
/// (Volume::color, VTK's IndependentComponents off): the transfer function at component `c0`
/// (DependentColor::OneComponent), or components c0..c0+2 / 255 (DependentColor::RGB); `at(c)`
/// gives component c at the sample.
template <class At>
inline bool DependentRGB(const Frame& f, At&& at, float rgb[3])
{
  if (f.Vol->color == DependentColor::RGB)
  {
    for (int q = 0; q < 3; ++q)
    {
      const double v = at(q) / 255.0;
      rgb[q] = float(v > 0 ? (v < 1 ? v : 1) : 0);
    }
    return true;
  }
  if (const TransferFunction* colors = f.Settings.dependentColors)
  {
    const double s = at(0);
    if (s != s)
    {
      return false;
    }
    const std::array<float, 3> c = colors->ColorAt(s);
    std::copy(c.begin(), c.end(), rgb);
    return true;
  }
  float opacity;
  return RawColor(f.Steps, at(0), rgb, opacity);
}

/**
 * Dependent components (Volume::color != None): opacity from the transfer function at the
 * voxel's scalar, exactly as PostClassifier takes it (whole and partial steps alike), colour from
 * the other components (DependentRGB); lighting with the scalar's gradient.
 */
template <class Field>
class DependentClassifier
{
public:
  static constexpr bool Cells = false;

  DependentClassifier(const Frame& f, Field& field)
    : F(f)
    , Fld(field)
  {
  }

  OV_HOT bool Step(const SampleGrid& g, std::int64_t k, double t, float rgba[4])
  {
    const auto p = this->Fld.Position(t);
    float rgb[3], op;
    if (!RawColor(this->F.Steps, double(this->Fld.Value(p)), rgb, op) || !(op > 0) ||
      !this->Color(p, rgba))
    {
      return false;
    }
    if (this->F.NeedGradient)
    {
      ApplyLighting(this->F, this->Fld.GetRay(), this->Fld.Gradient(p), rgba, op);
    }
    rgba[3] = PathAlpha(op, g.StepLength(k), this->F.UnitDistance);
    return rgba[3] > 0;
  }

  OV_HOT bool Raw(double t, float rgb[3], float& opacity)
  {
    const auto p = this->Fld.Position(t);
    float unused[3];
    if (!RawColor(this->F.Steps, double(this->Fld.Value(p)), unused, opacity) ||
      !this->Color(p, rgb))
    {
      return false;
    }
    if (this->F.NeedGradient)
    {
      ApplyLighting(this->F, this->Fld.GetRay(), this->Fld.Gradient(p), rgb, opacity);
    }
    return true;
  }

private:
  bool Color(const std::array<double, 3>& p, float rgb[3]) const
  {
    return DependentRGB(
      this->F, [&](int c) { return double(this->Fld.ComponentValue(p, c)); }, rgb);
  }

  const Frame& F;
  Field& Fld;
};

/**
 * Independent components combined as VTK's GPU ray cast mapper combines them per sample
 * (vtkVolumeShaderComposer.h, composite blend): with a_c the opacity and c_c the colour of
 * component c through its own functions (a_c step-corrected with the component's own unit
 * distance), w_c its weight and A = sum of w_c a_c over the components, the sample contributes
 * the premultiplied colour sum(w_c a_c c_c) and the opacity sum(a_c^2) / A, both over the
 * components with w_c > 0; nothing where A = 0. With weights 0 or 1 this is also
 * vtkFixedPointVolumeRayCastMapper's rule (which weighs the opacities inside the squares:
 * sum((w_c a_c)^2) / A). The opacity is clamped to 1 (VTK's GPU mapper lets it exceed 1 for
 * small weights, the fixed-point mapper clamps it). `combine` is called with (c, rgb, a) for
 * every component of positive weight and returns false to leave the component out (NaN, zero
 * opacity); the result is a colour (not premultiplied) and an opacity.
 */
template <class PerComponent>
OV_HOT bool CombineComponents(const Frame& f, PerComponent&& component, float rgba[4])
{
  const int n = int(f.ComponentSteps.size());
  float total = 0.f, squares = 0.f, premult[3] = { 0.f, 0.f, 0.f };
  int contributing = 0;
  bool unitWeight = false; // the first contributing component has weight 1
  std::fill(rgba, rgba + 4, 0.f);
  for (int c = 0; c < n; ++c)
  {
    const float w = f.ComponentWeights[std::size_t(c)];
    float rgb[3] = { 0.f, 0.f, 0.f }, a = 0.f;
    if (!(w > 0.f) || !component(c, rgb, a) || !(a > 0.f))
    {
      continue;
    }
    if (++contributing == 1 && w == 1.f)
    {
      unitWeight = true;
      std::copy(rgb, rgb + 3, rgba);
      rgba[3] = a; // kept while it is the only one: a^2 / a, without the rounding
    }
    total += w * a;
    squares += a * a;
    for (int q = 0; q < 3; ++q)
    {
      premult[q] += w * a * rgb[q];
    }
  }
  if (!(total > 0.f))
  {
    return false;
  }
  if (contributing == 1 && unitWeight)
  {
    return true; // one component of weight 1: its own colour and opacity
  }
  const float alpha = std::min(squares / total, 1.f);
  for (int q = 0; q < 3; ++q)
  {
    rgba[q] = premult[q] / alpha;
  }
  rgba[3] = alpha;
  return true;
}

/**
 * Independent components (Frame::ComponentSteps, point data): each component interpolated at
 * the sample, in place, classified by its own table (and lit with its own gradient), then
 * combined by CombineComponents. Whole steps take each table's corrected opacity, partial
 * steps and lit samples an exact correction for their length, as PostClassifier does.
 */
template <class Field>
class IndependentClassifier
{
public:
  static constexpr bool Cells = false;

  IndependentClassifier(const Frame& f, Field& field)
    : F(f)
    , Fld(field)
    , Lit(f.NeedGradient)
  {
  }

  OV_HOT bool Step(const SampleGrid& g, std::int64_t k, double t, float rgba[4])
  {
    const auto p = this->Fld.Position(t);
    const bool full = g.IsFull(k);
    const double length = g.StepLength(k);
    return CombineComponents(
      this->F,
      [&](int c, float rgb[3], float& a)
      {
        const StepTable& st = this->F.ComponentSteps[std::size_t(c)];
        const double v = double(this->Fld.ComponentValue(p, c));
        if (this->Lit)
        {
          float op;
          if (!RawColor(st, v, rgb, op) || !(op > 0))
          {
            return false;
          }
          ApplyLighting(this->F, this->Fld.GetRay(), this->Fld.ComponentGradient(p, c), rgb, op);
          a = PathAlpha(op, length, st.UnitDistance);
          return true;
        }
        std::size_t i;
        float w;
        if (!st.Lookup(v, i, w))
        {
          return false;
        }
        const float* e = &st.RGBA[4 * i];
        for (int q = 0; q < 3; ++q)
        {
          rgb[q] = e[q] + w * (e[q + 4] - e[q]);
        }
        if (full)
        {
          a = e[3] + w * (e[7] - e[3]);
        }
        else
        {
          const double op = st.Opacity[i] + w * (st.Opacity[i + 1] - st.Opacity[i]);
          a = PathAlpha(op, length, st.UnitDistance);
        }
        return true;
      },
      rgba);
  }

  /// Colour and opacity per unit distance (First Hit): the components' uncorrected opacities
  /// combined as the step opacities are.
  OV_HOT bool Raw(double t, float rgb[3], float& opacity)
  {
    const auto p = this->Fld.Position(t);
    float rgba[4] = { 0.f, 0.f, 0.f, 0.f };
    if (!CombineComponents(
          this->F,
          [&](int c, float crgb[3], float& a)
          {
            const double v = double(this->Fld.ComponentValue(p, c));
            if (!RawColor(this->F.ComponentSteps[std::size_t(c)], v, crgb, a))
            {
              return false;
            }
            if (this->Lit)
            {
              ApplyLighting(
                this->F, this->Fld.GetRay(), this->Fld.ComponentGradient(p, c), crgb, a);
            }
            return true;
          },
          rgba))
    {
      return false;
    }
    std::copy(rgba, rgba + 3, rgb);
    opacity = rgba[3];
    return true;
  }

private:
  const Frame& F;
  Field& Fld;
  bool Lit;
};

/// Cell-centred scalars and packed RGBA voxels: one constant material per cell.
template <typename T>
class CellClassifier
{
public:
  static constexpr bool Cells = true;

  CellClassifier(const Frame& f, const Voxels<T>& voxels, const GridRay& ray)
    : F(f)
    , Vox(voxels)
    , Ray(ray)
  {
  }

  /// The cell's scalar (the intensity projections); NaN for packed RGBA voxels.
  double CellValue(const std::array<std::int64_t, 3>& cell) const
  {
    if constexpr (IsPackedStorage<T>)
    {
      return std::numeric_limits<double>::quiet_NaN();
    }
    else
    {
      return double(this->Vox.Raw(cell[0], cell[1], cell[2]));
    }
  }

  OV_HOT bool Cell(
    const std::array<std::int64_t, 3>& cell, float rgb[3], double& a, double& logT) const
  {
    if constexpr (IsTuple<T>)
    {
      if (!this->F.ComponentSteps.empty())
      {
        return this->IndependentCell(cell, rgb, a, logT);
      }
    }
    const T v = this->Vox.Raw(cell[0], cell[1], cell[2]);
    float op = 0;
    double unit = this->F.UnitDistance;
    if constexpr (IsPackedStorage<T>)
    {
      const std::uint32_t w = RGBAWord(v);
      const std::uint8_t alpha = AlphaOf(w);
      if (alpha == 0)
      {
        return false;
      }
      rgb[0] = RedOf(w) / 255.f;
      rgb[1] = GreenOf(w) / 255.f;
      rgb[2] = BlueOf(w) / 255.f;
      op = alpha / 255.f;
      unit = this->F.Settings.voxelUnitDistance;
      if (!this->F.NeedGradient)
      {
        a = op;
        logT = this->F.LogTransmit[alpha];
        return true;
      }
    }
    else if (!RawColor(this->F.Steps, double(v), rgb, op) || !(op > 0))
    {
      return false;
    }
    if constexpr (IsTuple<T>)
    {
      // Dependent components: the colour from the others (the opacity stays the scalar's).
      if (this->F.Vol->color != DependentColor::None &&
        !DependentRGB(
          this->F, [&](int c) { return this->Vox.Component(cell[0], cell[1], cell[2], c); }, rgb))
      {
        return false;
      }
    }
    if (this->F.NeedGradient)
    {
      ApplyLighting(this->F, this->Ray,
        this->CellGradient(cell, [&](const auto& q) { return this->ShadingValue(q); }), rgb, op);
    }
    a = op;
    logT = std::log1p(-std::min(a, 1.0)) / unit;
    return a > 0;
  }

private:
  // Central differences of value(cell) one cell apart, one-sided at the box faces.
  template <class Value>
  Vec3 CellGradient(const std::array<std::int64_t, 3>& cell, Value&& value) const
  {
    Vec3 g{ 0, 0, 0 };
    const auto& n = this->Vox.Dims();
    for (int q = 0; q < 3; ++q)
    {
      auto lo = cell, hi = cell;
      lo[q] = std::max<std::int64_t>(cell[q] - 1, 0);
      hi[q] = std::min<std::int64_t>(cell[q] + 1, n[q] - 1);
      if (hi[q] > lo[q])
      {
        g[q] = (value(hi) - value(lo)) / (double(hi[q] - lo[q]) * this->F.Vol->spacing[q]);
      }
    }
    return g;
  }

  // Independent components of a cell: each component's opacity per unit distance brought to
  // component 0's unit distance, then combined as CombineComponents combines steps (a lone
  // component of weight 1 keeps its own opacity and unit distance).
  bool IndependentCell(
    const std::array<std::int64_t, 3>& cell, float rgb[3], double& a, double& logT) const
  {
    double unit = this->F.ComponentSteps[0].UnitDistance;
    float rgba[4] = { 0.f, 0.f, 0.f, 0.f };
    int contributing = 0, last = 0;
    float lastOpacity = 0.f; // per its own unit distance
    const bool any = CombineComponents(
      this->F,
      [&](int c, float crgb[3], float& op)
      {
        const StepTable& st = this->F.ComponentSteps[std::size_t(c)];
        if (!RawColor(st, this->Vox.Component(cell[0], cell[1], cell[2], c), crgb, op) || !(op > 0))
        {
          return false;
        }
        if (this->F.NeedGradient)
        {
          ApplyLighting(this->F, this->Ray,
            this->CellGradient(
              cell, [&](const auto& q) { return this->Vox.Component(q[0], q[1], q[2], c); }),
            crgb, op);
        }
        ++contributing;
        last = c;
        lastOpacity = op;
        op = PathAlpha(op, unit, st.UnitDistance);
        return op > 0;
      },
      rgba);
    if (!any)
    {
      return false;
    }
    std::copy(rgba, rgba + 3, rgb);
    a = rgba[3];
    if (contributing == 1 && this->F.ComponentWeights[std::size_t(last)] == 1.f)
    {
      // One component of weight 1: its own material, as a one-component volume has it.
      unit = this->F.ComponentSteps[std::size_t(last)].UnitDistance;
      a = lastOpacity;
    }
    logT = std::log1p(-std::min(a, 1.0)) / unit;
    return a > 0;
  }

  // The value a cell is shaded by: the scalar, or the alpha of a packed voxel.
  double ShadingValue(const std::array<std::int64_t, 3>& c) const
  {
    const T v = this->Vox.Raw(c[0], c[1], c[2]);
    if constexpr (IsPackedStorage<T>)
    {
      return double(AlphaOf(RGBAWord(v))) / 255.0;
    }
    else
    {
      return double(v);
    }
  }

  const Frame& F;
  Voxels<T> Vox;
  const GridRay& Ray;
};

} // namespace ov
