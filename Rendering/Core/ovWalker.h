// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file ovWalker.h
 * @brief The one walker over a ray's stretches, segments and samples.
 *
 * WalkRay<Compositor, Classifier> visits the stretches that clipping and cropping leave, in the
 * compositor's order; inside each it walks the octree (CellIterator, reversed for a reversed
 * compositor) and hands every non-empty cell (cell data) or every sample of the sample grid
 * inside a non-empty block (point data) to the classifier, and what that returns to the
 * compositor. Both policies are template parameters, so the sample loop holds no mode test and
 * each compositing rule (ovCompositors.h) and classification (ovClassify.h) is written once.
 * Model: pbrt-v4's SampleT_maj, which walks majorant segments and calls back per sample.
 */
#pragma once

#include "ovClassify.h"
#include "ovCompositors.h"
#include "ovRenderFrame.h"
#include "ovSampling.h"
#include "ovSegmentWalk.h"
#include "ovTraversal.h"

#include <array>
#include <cmath>
#include <cstdint>

namespace ov
{

/// Stretches [t0, t1] of a ray (rebased distances), at most 7 from clipping and cropping.
using RayStretches = std::array<std::array<double, 2>, 8>;

/// One sample offered to the classifier and, if it adds something, to the compositor.
template <class Compositor, class Classifier>
OV_HOT bool OfferSample(
  const SampleGrid& g, std::int64_t k, double t, Classifier& cls, Compositor& comp)
{
  if constexpr (Compositor::RawOpacity)
  {
    float rgb[3], op;
    return cls.Raw(t, rgb, op) && comp.Add(rgb, op, t);
  }
  else
  {
    float rgba[4];
    return cls.Step(g, k, t, rgba) && comp.Add(rgba, AccumReal(rgba[3]), t);
  }
}

/// The samples of point data on [t0, t1] that lie in non-empty octree blocks.
template <class Compositor, class Classifier>
void WalkSamples(const Frame& f, const GridRay& r, double t0, double t1, Classifier& cls,
  Compositor& comp, RayCounters& n)
{
  constexpr bool rev = Compositor::Reverse;
  const SampleGrid grid(t0, t1, f.Settings.sampleDistance, r.anchor, Compositor::MidpointGrid);
  CellIterator it = rev ? CellIterator::Reversed(f.Tree, f.CellDims, r.o, r.d, t0, t1, f.LeafLevel)
                        : CellIterator(f.Tree, f.CellDims, r.o, r.d, t0, t1, f.LeafLevel);
  std::int64_t k = rev ? grid.Count - 1 : 0;
  while (!comp.Done())
  {
    const auto seg = it.Next();
    if (!seg)
    {
      break;
    }
    ++n.segments;
    k = rev ? grid.LastAtOrBefore(seg->t1, k) : grid.FirstAtOrAfter(seg->t0, k);
    for (; rev ? k >= 0 : k < grid.Count; k += rev ? -1 : 1)
    {
      const double t = grid.At(k);
      if (rev ? !(t > seg->t0) : !(t < seg->t1))
      {
        break;
      }
      ++n.samples;
      if (OfferSample(grid, k, t, cls, comp))
      {
        break;
      }
    }
    if (rev ? k < 0 : k >= grid.Count)
    {
      break;
    }
  }
  n.steps += it.Steps();
}

/// The non-empty cells of cell data on [t0, t1], each integrated exactly over its stretch.
template <class Compositor, class Classifier>
void WalkCells(const Frame& f, const GridRay& r, double t0, double t1, Classifier& cls,
  Compositor& comp, RayCounters& n)
{
  CellIterator it = Compositor::Reverse
    ? CellIterator::Reversed(f.Tree, f.CellDims, r.o, r.d, t0, t1)
    : CellIterator(f.Tree, f.CellDims, r.o, r.d, t0, t1);
  while (!comp.Done())
  {
    const auto seg = it.Next();
    if (!seg)
    {
      break;
    }
    ++n.segments;
    float rgb[3];
    double a, logT;
    if (!cls.Cell(seg->cell, rgb, a, logT))
    {
      continue;
    }
    ++n.samples;
    const bool stop = Compositor::RawOpacity
      ? comp.Add(rgb, a, seg->t0)
      : comp.Add(rgb, AccumReal(-std::expm1(seg->length * logT)), seg->t0);
    if (stop)
    {
      break;
    }
  }
  n.steps += it.Steps();
}

/// Every stretch of the ray, in the compositor's order.
template <class Compositor, class Classifier>
void WalkRay(const Frame& f, const GridRay& r, const RayStretches& stretches, int count,
  Classifier& cls, Compositor& comp, RayCounters& n)
{
  for (int q = 0; q < count && !comp.Done(); ++q)
  {
    const auto& s = stretches[Compositor::Reverse ? count - 1 - q : q];
    if constexpr (Classifier::Cells)
    {
      WalkCells(f, r, s[0], s[1], cls, comp, n);
    }
    else if constexpr (WantsSegments<Classifier>::value && !Compositor::RawOpacity)
    {
      WalkSegments(f, r, s[0], s[1], cls, comp, n); // pre-integration: pieces, not samples
    }
    else
    {
      WalkSamples(f, r, s[0], s[1], cls, comp, n);
    }
  }
}

} // namespace ov
