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

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <type_traits>
#include <utility>

namespace ov
{

/// Stretches [t0, t1] of a ray (rebased distances), at most 7 from clipping and cropping.
using RayStretches = std::array<std::array<double, 2>, 8>;

/// Classifier::Value(t), where the classifier has it (PostClassifier).
template <class C, class = void>
struct HasValue : std::false_type
{
};
template <class C>
struct HasValue<C, std::void_t<decltype(std::declval<C&>().Value(0.0))>> : std::true_type
{
};

/// One sample offered to the classifier and, if it adds something, to the compositor.
template <class Compositor, class Classifier>
OV_HOT bool OfferSample(
  const SampleGrid& g, std::int64_t k, double t, Classifier& cls, Compositor& comp)
{
  if constexpr (IsIntensity<Compositor>::value)
  {
    // Only one-component scalars (PostClassifier) are projected; the renderer sends nothing else.
    if constexpr (HasValue<Classifier>::value)
    {
      return comp.AddValue(cls.Value(t), t);
    }
    else
    {
      return true;
    }
  }
  else if constexpr (Compositor::RawOpacity)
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

/// Where the traversal of stretch [t0, t1] starts and ends: the ray's stretch that can meet a
/// non-empty block (GridRay::walkFrom/walkTo). A reversed walk keeps t1 as its start, since its
/// cell boundaries are measured from there.
inline double WalkFrom(const GridRay& r, double t0)
{
  return std::max(t0, r.walkFrom);
}
inline double WalkTo(const GridRay& r, double t1)
{
  return std::min(t1, r.walkTo);
}

/**
 * The index ranges [lo, hi) of a sample grid's samples that lie in non-empty octree blocks, in
 * walking order (reversed: ranges from the far end, each to be walked downwards). Consecutive
 * non-empty segments share their boundary distance bit for bit, so they are merged into runs (of
 * at most 64 steps, so the walk never runs far ahead of early termination) whose samples are
 * exactly the segments' samples.
 */
class SampleRuns
{
public:
  SampleRuns(const Frame& f, const GridRay& r, const SampleGrid& grid, bool reverse)
    : Grid(grid)
    , It(reverse ? CellIterator::Reversed(f.Tree, f.CellDims, r.o, r.d, WalkFrom(r, grid.T0),
                     grid.T1, f.LeafLevel, true, &f.Leaves)
                 : CellIterator(f.Tree, f.CellDims, r.o, r.d, WalkFrom(r, grid.T0),
                     WalkTo(r, grid.T1), f.LeafLevel, true, &f.Leaves))
    , Reverse(reverse)
    , RunLength(64 * grid.H)
    , Widen(f.FineWiden)
    , K(reverse ? grid.Count - 1 : 0)
  {
    this->Seg = this->It.Next();
  }

  /// The next range; false when the ray has no more samples in non-empty blocks.
  bool Next(std::int64_t& lo, std::int64_t& hi)
  {
    if (!this->Seg || (this->Reverse ? this->K < 0 : this->K >= this->Grid.Count))
    {
      return false;
    }
    double r0 = this->Seg->t0, r1 = this->Seg->t1;
    ++this->Segments;
    while ((this->Seg = this->It.Next()) &&
      (this->Reverse ? this->Seg->t1 == r0 : this->Seg->t0 == r1) && r1 - r0 < this->RunLength)
    {
      ++this->Segments;
      (this->Reverse ? r0 : r1) = this->Reverse ? this->Seg->t0 : this->Seg->t1;
    }
    if (this->Reverse)
    {
      // Samples with r0 < At(k) <= r1.
      hi = this->Grid.LastAtOrBefore(r1 + this->Widen, this->K) + 1;
      lo = this->Grid.LastAtOrBefore(r0 - this->Widen, hi - 1) + 1;
      this->K = lo - 1;
    }
    else
    {
      // Samples with r0 <= At(k) < r1.
      lo = this->Grid.FirstAtOrAfter(r0 - this->Widen, this->K);
      hi = this->Grid.FirstAtOrAfter(r1 + this->Widen, lo);
      this->K = hi;
    }
    return true;
  }

  std::uint64_t Segments = 0;
  std::uint64_t Steps() const { return this->It.Steps(); }

private:
  const SampleGrid& Grid;
  CellIterator It;
  bool Reverse;
  double RunLength;
  double Widen;   // Frame::FineWiden: runs reach this far beyond their non-empty blocks
  std::int64_t K; // where the next range starts looking
  std::optional<Segment> Seg;
};

/// The samples of point data on [t0, t1] that lie in non-empty octree blocks.
template <class Compositor, class Classifier>
void WalkSamples(const Frame& f, const GridRay& r, double t0, double t1, Classifier& cls,
  Compositor& comp, RayCounters& n)
{
  constexpr bool rev = Compositor::Reverse;
  const double h = f.Settings.sampleDistance;
  if (!Compositor::MidpointGrid && !WholeStepsAtPieceFaces(f, r, t0, t1))
  {
    return;
  }
  const SampleGrid grid(t0, t1, h, r.anchor, Compositor::MidpointGrid);
  SampleRuns runs(f, r, grid, rev);
  std::int64_t lo, hi;
  while (!comp.Done() && runs.Next(lo, hi))
  {
    for (std::int64_t k = rev ? hi - 1 : lo; rev ? k >= lo : k < hi; k += rev ? -1 : 1)
    {
      ++n.samples;
      if (OfferSample(grid, k, grid.At(k), cls, comp))
      {
        break;
      }
    }
  }
  n.segments += runs.Segments;
  n.steps += runs.Steps();
}

/// The non-empty cells of cell data on [t0, t1], each integrated exactly over its stretch.
template <class Compositor, class Classifier>
void WalkCells(const Frame& f, const GridRay& r, double t0, double t1, Classifier& cls,
  Compositor& comp, RayCounters& n)
{
  // Single cells (level 0); the frame's LeafCodes (of a coarser level) shorten the climbs.
  CellIterator it = Compositor::Reverse
    ? CellIterator::Reversed(f.Tree, f.CellDims, r.o, r.d, WalkFrom(r, t0), t1, 0, false, &f.Leaves)
    : CellIterator(
        f.Tree, f.CellDims, r.o, r.d, WalkFrom(r, t0), WalkTo(r, t1), 0, false, &f.Leaves);
  while (!comp.Done())
  {
    const auto seg = it.NextCell();
    if (!seg)
    {
      break;
    }
    ++n.segments;
    if constexpr (IsIntensity<Compositor>::value)
    {
      ++n.samples;
      if (comp.AddValue(cls.CellValue(seg->cell), seg->t0))
      {
        break;
      }
      continue;
    }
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
