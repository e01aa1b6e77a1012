// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file ovSegmentWalk.h
 * @brief Pre-integrated classification of point data: the classifier and its walk over pieces.
 *
 * With RenderSettings::preIntegration the unit of point data is a piece of the ray between two
 * samples, not a sample: the classifier (PreIntegratedClassifier) evaluates the scalar at both
 * ends of the piece and integrates the transfer function exactly along the line between them
 * (ovPreIntegration.h); the walker (WalkSegments) hands out the pieces.
 *
 * Pieces. Fixed steps: the pieces of the stretch's SampleGrid, [Boundary(k), Boundary(k + 1)]
 * (the first and last partial, on the anchor's grid). A piece is offered when it overlaps a
 * non-empty octree block, once, in the compositor's order; a piece that touches only empty
 * cells adds exactly nothing (the scalars along a run of empty cells stay in a range of zero
 * opacity), so skipping it changes no bit. Adaptive steps (RenderSettings::adaptiveSteps): per
 * block of 2^StepField::Level cells a step h0 2^m (StepField::ShiftFor); the ray's blocks form
 * runs of equal step, and a run's pieces are its grid points A + j h (A the anchor) plus its two
 * ends, so a piece never spans two steps. Runs are cut at every change of step and at empty
 * blocks; emptiness comes from the octree when it is built (with UseOctree on or off) so the
 * cuts, and the image, are the same with and without leaping.
 *
 * Shading and gradient opacity: a piece is lit with the gradient at its middle (as a point
 * sample is lit at its own position), its mean colour C / alpha taking the lighting; gradient
 * opacity scales the piece's mean opacity per unit distance, 1 - (1 - alpha)^(u / L), which is
 * VTK's rule for a constant material and reduces to the point-sampled one for short pieces.
 * First hit keeps point samples (it looks for a sample, not an integral).
 */
#pragma once

#include "ovClassify.h"
#include "ovCompositors.h"
#include "ovPreIntegration.h"
#include "ovRenderFrame.h"
#include "ovSampling.h"
#include "ovStepField.h"
#include "ovTraversal.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

namespace ov
{

/// True for classifiers that integrate pieces (a `static constexpr bool Segments = true`).
template <class C, class = void>
struct WantsSegments : std::false_type
{
};
template <class C>
struct WantsSegments<C, std::void_t<decltype(C::Segments)>> : std::bool_constant<C::Segments>
{
};

/// Pre-integrated classification (see the file comment).
template <class Field>
class PreIntegratedClassifier
{
public:
  static constexpr bool Cells = false;
  static constexpr bool Segments = true;

  PreIntegratedClassifier(const Frame& f, Field& field)
    : F(f)
    , Fld(field)
    , PI(f.TF->PreIntegrated())
    , Lit(f.NeedGradient)
  {
  }

  /**
   * Colour (not premultiplied) and opacity of the ray's piece from distance ta to tb (ta < tb,
   * forward), `length` long; false if it adds nothing. tPrev and tNext: the ends of the equal
   * pieces before and after it (NaN where there are none), for the cubic midpoint.
   */
  OV_HOT bool Piece(double ta, double tb, double tPrev, double tNext, double length, float rgba[4])
  {
    const int sa = this->Scalar(ta), sb = this->Scalar(tb, sa);
    const double va = this->V[sa], vb = this->V[sb];
    double c[4];
    bool split = false;
    double vm = 0;
    if (tPrev == tPrev && tNext == tNext)
    {
      // The scalar between two samples is cubic through the samples around it, not linear:
      // its middle moves by delta. Halve the piece at the cubic's middle where that could cost
      // more than CubicTolerance in optical depth (Sensitivity bounds d(tau)/ds per length;
      // the parabola between the ends averages 2/3 of delta).
      const int sp = this->Scalar(tPrev, sa, sb), sn = this->Scalar(tNext, sa, sb, sp);
      vm = (9 * (va + vb) - this->V[sp] - this->V[sn]) / 16;
      const double delta = vm - 0.5 * (va + vb);
      if (delta == delta && delta != 0)
      {
        const double lo = std::min({ va, vb, vm }), hi = std::max({ va, vb, vm });
        split =
          (2.0 / 3.0) * length * std::fabs(delta) * this->PI.Sensitivity(lo, hi) > CubicTolerance();
      }
    }
    const PreIntegration::Point& a = this->Located(sa);
    const PreIntegration::Point& b = this->Located(sb);
    if (split)
    {
      PreIntegration::Point m;
      this->PI.LocateScalarInto(vm, m);
      double front[4], back[4];
      this->PI.Segment(a, m, 0.5 * length, front);
      this->PI.Segment(m, b, 0.5 * length, back);
      for (int q = 0; q < 4; ++q)
      {
        c[q] = front[q] + (1 - front[3]) * back[q];
      }
    }
    else
    {
      this->PI.Segment(a, b, length, c);
    }
    if (!(c[3] > 0))
    {
      return false;
    }
    const double inv = 1 / c[3];
    for (int q = 0; q < 3; ++q)
    {
      const double v = c[q] * inv;
      rgba[q] = float(v < 1 ? v : 1.0);
    }
    rgba[3] = float(c[3]);
    if (this->Lit)
    {
      float op = 1.f;
      const bool scaled = this->F.Settings.gradientOpacity.enabled;
      if (scaled)
      {
        // The piece's mean opacity per unit distance, 1 - (1 - alpha)^(u / L).
        op = float(-std::expm1(std::log1p(-std::min(c[3], 1.0)) * this->F.UnitDistance / length));
      }
      const auto p = this->Fld.Position(0.5 * (ta + tb));
      ApplyLighting(this->F, this->Fld.GetRay(), this->Fld.Gradient(p), rgba, op);
      if (scaled)
      {
        rgba[3] = PathAlpha(op, length, this->F.UnitDistance);
      }
    }
    return rgba[3] > 0;
  }

  /// Colour and opacity per unit distance at t (first hit), as post-classification.
  OV_HOT bool Raw(double t, float rgb[3], float& opacity)
  {
    return PointRaw(this->F, this->Fld, this->Lit, t, rgb, opacity);
  }

  /// Unused by WalkSegments; present so that the point walker's interface is complete.
  bool Step(const SampleGrid&, std::int64_t, double, float*) { return false; }

  /// Optical depth a piece's cubic correction may leave out (see Piece): 1e-4, under 0.03/255.
  static constexpr double CubicTolerance() { return 1e-4; }

private:
  // The scalar at distance t in one of four slots (consecutive pieces share three of their four
  // points, in either walking order); `keep`: slots in use by the caller, not to be evicted.
  OV_HOT int Scalar(double t, int keep0 = -1, int keep1 = -1, int keep2 = -1)
  {
    for (int q = 0; q < 4; ++q)
    {
      if (this->Used[q] && this->T[q] == t)
      {
        return q;
      }
    }
    int slot = this->Next;
    while (slot == keep0 || slot == keep1 || slot == keep2)
    {
      slot = (slot + 1) & 3;
    }
    this->Next = (slot + 1) & 3;
    this->T[slot] = t;
    this->Used[slot] = true;
    this->HasPoint[slot] = false;
    this->V[slot] = double(this->Fld.Value(this->Fld.Position(t)));
    return slot;
  }
  OV_HOT const PreIntegration::Point& Located(int slot)
  {
    if (!this->HasPoint[slot])
    {
      this->PI.LocateScalarInto(this->V[slot], this->P[slot]);
      this->HasPoint[slot] = true;
    }
    return this->P[slot];
  }

  const Frame& F;
  Field& Fld;
  const PreIntegration& PI;
  bool Lit;
  double T[4] = { 0, 0, 0, 0 };
  double V[4] = { 0, 0, 0, 0 };
  bool Used[4] = { false, false, false, false };
  bool HasPoint[4] = { false, false, false, false };
  PreIntegration::Point P[4];
  int Next = 0;
};

/// Piece k of `grid` to the classifier and, if it adds something, to the compositor; true when
/// the ray is done. The cubic midpoint takes the samples one piece length before and after the
/// piece: the grid's own boundaries where pieces k - 1, k and k + 1 are whole (shared with the
/// neighbours), else ta - L and tb + L; none where those leave the box (values clamp there).
template <class Compositor, class Classifier>
OV_HOT bool OfferPiece(const SampleGrid& g, std::int64_t k, const GridRay& r, Classifier& cls,
  Compositor& comp, RayCounters& n)
{
  ++n.samples;
  const double ta = g.Boundary(k), tb = g.Boundary(k + 1), length = tb - ta;
  const bool inner = k >= 2 && k + 3 <= g.Count;
  double tPrev = inner ? g.Boundary(k - 1) : ta - length;
  double tNext = inner ? g.Boundary(k + 2) : tb + length;
  if (!(tPrev >= 0) || !(tNext <= r.length))
  {
    tPrev = tNext = std::numeric_limits<double>::quiet_NaN();
  }
  float rgba[4];
  return cls.Piece(ta, tb, tPrev, tNext, length, rgba) && comp.Add(rgba, AccumReal(rgba[3]), ta);
}

namespace detail
{

// First piece index >= k that ends after t (Count if none).
inline std::int64_t FirstPieceEndingAfter(const SampleGrid& g, double t, std::int64_t k)
{
  if (k + 1 < g.Count && g.Boundary(k + 1) < t - 2 * g.H)
  {
    const double e = std::floor((t - g.A) / g.H) - double(g.J0);
    k = std::int64_t(std::clamp(e, double(k), double(g.Count - 1)));
    while (k > 0 && g.Boundary(k) > t)
    {
      --k;
    }
  }
  while (k < g.Count && !(g.Boundary(k + 1) > t))
  {
    ++k;
  }
  return k;
}

// Last piece index <= k that starts before t (-1 if none).
inline std::int64_t LastPieceStartingBefore(const SampleGrid& g, double t, std::int64_t k)
{
  if (k > 0 && g.Boundary(k) > t + 2 * g.H)
  {
    const double e = std::ceil((t - g.A) / g.H) - double(g.J0) + 1;
    k = std::int64_t(std::clamp(e, 0.0, double(k)));
    while (k + 1 < g.Count && g.Boundary(k + 1) < t)
    {
      ++k;
    }
  }
  while (k >= 0 && !(g.Boundary(k) < t))
  {
    --k;
  }
  return k;
}

// The pieces of `grid` that overlap non-empty octree leaves between t0 and t1, in the
// compositor's order; true when the ray is done.
template <class Compositor, class Classifier>
bool WalkGridOverlaps(const Frame& f, const GridRay& r, const SampleGrid& grid, double t0,
  double t1, Classifier& cls, Compositor& comp, RayCounters& n)
{
  constexpr bool rev = Compositor::Reverse;
  CellIterator it = rev
    ? CellIterator::Reversed(f.Tree, f.CellDims, r.o, r.d, t0, t1, f.LeafLevel, false, &f.Leaves)
    : CellIterator(f.Tree, f.CellDims, r.o, r.d, t0, t1, f.LeafLevel, false, &f.Leaves);
  std::int64_t k = rev ? grid.Count - 1 : 0;
  bool done = false;
  while (!done)
  {
    const auto seg = it.Next();
    if (!seg)
    {
      break;
    }
    ++n.segments;
    if constexpr (rev)
    {
      k = LastPieceStartingBefore(grid, seg->t1, k);
      for (; k >= 0 && grid.Boundary(k + 1) > seg->t0 && !done; --k)
      {
        done = OfferPiece(grid, k, r, cls, comp, n);
      }
      if (k < 0)
      {
        break;
      }
    }
    else
    {
      k = FirstPieceEndingAfter(grid, seg->t0, k);
      for (; k < grid.Count && grid.Boundary(k) < seg->t1 && !done; ++k)
      {
        done = OfferPiece(grid, k, r, cls, comp, n);
      }
      if (k >= grid.Count)
      {
        break;
      }
    }
  }
  n.steps += it.Steps();
  return done;
}

// Fixed steps: the pieces of the stretch's SampleGrid that overlap non-empty blocks.
template <class Compositor, class Classifier>
void WalkGridPieces(const Frame& f, const GridRay& r, double t0, double t1, Classifier& cls,
  Compositor& comp, RayCounters& n)
{
  const SampleGrid grid(t0, t1, f.Settings.sampleDistance, r.anchor);
  WalkGridOverlaps(f, r, grid, t0, t1, cls, comp, n);
}

// Adaptive steps: the ray's blocks (2^StepLevel cells) form runs of one step each, ended by a
// change of step or an empty block; each run is a SampleGrid of its own, whose pieces are
// offered where they overlap non-empty octree leaves, as with fixed steps.
template <class Compositor, class Classifier>
void WalkAdaptivePieces(const Frame& f, const GridRay& r, double t0, double t1, Classifier& cls,
  Compositor& comp, RayCounters& n)
{
  constexpr bool rev = Compositor::Reverse;
  const int level = f.StepLevel;
  CellIterator it = rev ? CellIterator::Reversed(f.Tree, f.CellDims, r.o, r.d, t0, t1, level)
                        : CellIterator(f.Tree, f.CellDims, r.o, r.d, t0, t1, level);
  const double anchor = std::min(r.anchor, t0);
  const double h0 = f.Settings.sampleDistance;
  bool open = false;
  double lo = 0, hi = 0, h = 0; // the open run [lo, hi] and its step
  auto flush = [&]
  {
    if (!open)
    {
      return false;
    }
    open = false;
    return WalkGridOverlaps(f, r, SampleGrid(lo, hi, h, anchor), lo, hi, cls, comp, n);
  };
  while (!comp.Done())
  {
    const auto seg = it.Next();
    if (!seg)
    {
      break;
    }
    ++n.segments;
    const auto& c = seg->cell;
    const std::size_t b = std::size_t((c[2] * f.BlockDims[1] + c[1]) * f.BlockDims[0] + c[0]);
    const int shift = f.BlockShift[b];
    if (shift == Frame::EmptyBlock)
    {
      if (flush())
      {
        break;
      }
      continue;
    }
    const double step = std::ldexp(h0, shift);
    // Consecutive blocks share their boundary exactly (the walk computes it once).
    const bool continues = open && step == h && (rev ? seg->t1 == lo : seg->t0 == hi);
    if (!continues)
    {
      if (flush())
      {
        break;
      }
      open = true;
      h = step;
      lo = seg->t0;
      hi = seg->t1;
    }
    else if (rev)
    {
      lo = seg->t0;
    }
    else
    {
      hi = seg->t1;
    }
  }
  if (!comp.Done())
  {
    flush();
  }
  n.steps += it.Steps();
}

} // namespace detail

/// The pieces of point data on [t0, t1], pre-integrated.
template <class Compositor, class Classifier>
void WalkSegments(const Frame& f, const GridRay& r, double t0, double t1, Classifier& cls,
  Compositor& comp, RayCounters& n)
{
  if (!WholeStepsAtPieceFaces(f, r, t0, t1)) // pieces of an MPI dataset: as WalkSamples
  {
    return;
  }
  if (f.BlockShift.empty())
  {
    detail::WalkGridPieces(f, r, t0, t1, cls, comp, n);
  }
  else
  {
    detail::WalkAdaptivePieces(f, r, t0, t1, cls, comp, n);
  }
}

} // namespace ov
