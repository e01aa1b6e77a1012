// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file ovCompositors.h
 * @brief Compositing rules, each written once: FrontToBack, BackToFront, FirstHit.
 *
 * A compositor is a policy of the walker (ovWalker.h); it declares
 * - Reverse: the walker visits the ray from its far end (stretches, cells and samples in
 *   reverse order);
 * - RawOpacity: it wants the classification's opacity per unit distance (Raw), not the opacity
 *   of the step or cell (Step);
 * - MidpointGrid: point samples sit on the sample grid's step midpoints, unsplit by a
 *   stretch's ends (SampleGrid's midpoints mode);
 * and implements
 * - bool Add(rgb, alpha, tFront): blend a contribution of colour rgb (not premultiplied) and
 *   opacity alpha whose front is at ray distance tFront; true when the ray is done;
 * - bool Done(): the ray needs nothing more;
 * - Intensity (optional, default false): instead of Add, the walker calls AddValue(v, t) with
 *   the scalar of every cell or sample (IntensityProjection).
 * - bool NeedsDepth(): the next Add uses tFront (else a caller may pass anything).
 * The accumulated premultiplied colour, opacity and depth point are in `acc`.
 */
#pragma once

#include "ovRenderFrame.h"

#include <algorithm>
#include <limits>
#include <type_traits>

namespace ov
{

// Precision of what a ray accumulates (see Accum).
using AccumReal = double;

/**
 * What a ray has accumulated so far: premultiplied colour and opacity, in both orders. Front to
 * back adds w = (1 - alpha) * a to alpha and w * rgb to the colour rather than multiplying a
 * transmittance: alpha keeps its relative precision when small (1 - T cancels), and colour <=
 * alpha holds exactly whatever the rounding, as rgb <= 1. In double, because float sums over
 * thousands of samples drift (measured: 3e-4 of alpha after 16k faint steps in float).
 */
struct Accum
{
  AccumReal c[3] = { 0, 0, 0 };
  AccumReal alpha = 0;
  double t = std::numeric_limits<double>::quiet_NaN(); // depth point (rebased distance)
  bool done = false;
};

// The blending rules, each written once (BlendFrontToBack, BlendBackToFront): for one ray here
// (R = double), and included again by the SIMD path inside its per-target namespace, where R is
// a vector of a ray packet's lanes (ovFastPath.cxx).
#include "ovBlend.inl"

/// Front to back with early termination at RenderSettings::earlyTerminationOpacity.
struct FrontToBack
{
  static constexpr bool Reverse = false;
  static constexpr bool RawOpacity = false;
  static constexpr bool MidpointGrid = false;

  explicit FrontToBack(const Frame& f)
    : StopAt(AccumReal(f.Settings.earlyTerminationOpacity))
  {
  }
  bool Done() const { return this->acc.done; }
  bool NeedsDepth() const { return this->acc.t != this->acc.t; }

  OV_HOT bool Add(const float rgb[3], AccumReal a, double tFront)
  {
    BlendFrontToBack(this->acc.c, this->acc.alpha, rgb, a, AccumReal(1));
    if (this->acc.t != this->acc.t)
    {
      this->acc.t = tFront;
    }
    if (this->acc.alpha >= this->StopAt)
    {
      this->acc.done = true;
    }
    return this->acc.done;
  }

  Accum acc;
  AccumReal StopAt;
};

/// Back to front over the whole ray (no early termination); equal to FrontToBack up to rounding.
struct BackToFront
{
  static constexpr bool Reverse = true;
  static constexpr bool RawOpacity = false;
  static constexpr bool MidpointGrid = false;

  explicit BackToFront(const Frame&) {}
  bool Done() const { return false; }
  bool NeedsDepth() const { return true; }

  OV_HOT bool Add(const float rgb[3], AccumReal a, double tFront)
  {
    BlendBackToFront(this->acc.c, this->acc.alpha, rgb, a, AccumReal(1));
    this->acc.t = tFront;
    return false;
  }

  Accum acc;
};

/**
 * The first cell or sample whose opacity per unit distance is > 0 and >= the threshold, written
 * opaque with its colour and depth. Samples (float opacity) compare with the threshold rounded
 * to float, cells (double) with the threshold itself.
 */
struct FirstHit
{
  static constexpr bool Reverse = false;
  static constexpr bool RawOpacity = true;
  static constexpr bool MidpointGrid = true;

  explicit FirstHit(const Frame& f)
    : Threshold(f.Settings.firstHitOpacityThreshold)
    , ThresholdF(float(f.Settings.firstHitOpacityThreshold))
  {
  }
  bool Done() const { return this->acc.done; }
  bool NeedsDepth() const { return true; }

  OV_HOT bool Add(const float rgb[3], float opacity, double tFront)
  {
    return opacity > 0 && opacity >= this->ThresholdF && this->Hit(rgb, tFront);
  }
  OV_HOT bool Add(const float rgb[3], double opacity, double tFront)
  {
    return opacity > 0 && opacity >= this->Threshold && this->Hit(rgb, tFront);
  }

  Accum acc;
  double Threshold;
  float ThresholdF;

private:
  bool Hit(const float rgb[3], double t)
  {
    this->acc.c[0] = rgb[0];
    this->acc.c[1] = rgb[1];
    this->acc.c[2] = rgb[2];
    this->acc.alpha = 1;
    this->acc.t = t;
    this->acc.done = true;
    return true;
  }
};

/**
 * Maximum (Max true) or minimum intensity projection: the extreme scalar over every cell or
 * sample of the ray, then its colour c and opacity a from the frame's tables (the opacity
 * function's value itself, as VTK's mappers take it in these modes), written as (a c, a).
 * Depth: where the extreme was met.
 */
template <bool Max>
struct IntensityProjection
{
  static constexpr bool Reverse = false;
  static constexpr bool RawOpacity = true; // point samples on step midpoints, no segments
  static constexpr bool MidpointGrid = true;
  static constexpr bool Intensity = true;

  explicit IntensityProjection(const Frame& f)
    : Steps(f.Steps)
  {
  }
  bool Done() const { return false; }
  bool NeedsDepth() const { return true; }
  // Never called (Intensity); present so the walker's other branches compile.
  bool Add(const float[3], double, double) { return false; }

  OV_HOT bool AddValue(double v, double t)
  {
    if (v == v && (this->Extreme != this->Extreme || (Max ? v > this->Extreme : v < this->Extreme)))
    {
      this->Extreme = v;
      // The function's opacity per unit distance (StepTable::Opacity), uncorrected.
      std::size_t i;
      float w;
      if (this->Steps.Lookup(v, i, w))
      {
        const float* o = &this->Steps.Opacity[i];
        const float* c = &this->Steps.RGBA[4 * i];
        const double a = std::min(std::max(double(o[0] + w * (o[1] - o[0])), 0.0), 1.0);
        for (int q = 0; q < 3; ++q)
        {
          this->acc.c[q] = a * double(c[q] + w * (c[q + 4] - c[q]));
        }
        this->acc.alpha = a;
        this->acc.t = t;
      }
    }
    return false;
  }

  Accum acc;
  double Extreme = std::numeric_limits<double>::quiet_NaN();
  const StepTable& Steps;
};

using MaximumIntensity = IntensityProjection<true>;
using MinimumIntensity = IntensityProjection<false>;

/// Compositor::Intensity, false where a compositor does not declare it.
template <class C, class = void>
struct IsIntensity : std::false_type
{
};
template <class C>
struct IsIntensity<C, std::void_t<decltype(C::Intensity)>> : std::bool_constant<C::Intensity>
{
};

} // namespace ov
