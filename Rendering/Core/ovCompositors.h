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
 * - bool Done(): the ray needs nothing more.
 * The accumulated premultiplied colour, opacity and depth point are in `acc`.
 */
#pragma once

#include "ovRenderFrame.h"

#include <limits>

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

  OV_HOT bool Add(const float rgb[3], AccumReal a, double tFront)
  {
    const AccumReal w = (1 - this->acc.alpha) * a;
    for (int q = 0; q < 3; ++q)
    {
      this->acc.c[q] += w * rgb[q];
    }
    this->acc.alpha += w;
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

  OV_HOT bool Add(const float rgb[3], AccumReal a, double tFront)
  {
    for (int q = 0; q < 3; ++q)
    {
      this->acc.c[q] = a * rgb[q] + (1 - a) * this->acc.c[q];
    }
    this->acc.alpha = a + (1 - a) * this->acc.alpha;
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

} // namespace ov
