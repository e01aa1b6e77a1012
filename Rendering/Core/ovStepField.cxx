// SPDX-License-Identifier: BSD-3-Clause
#include "ovStepField.h"

#include "ovParallel.h"
#include "ovVoxels.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <type_traits>

namespace ov
{

namespace
{

// The next float below / above a double (ranges stored in float must still hold the values).
inline float Down(double v)
{
  const float f = float(v);
  return double(f) > v ? std::nextafter(f, -std::numeric_limits<float>::infinity()) : f;
}
inline float Up(double v)
{
  const float f = float(v);
  return double(f) < v ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
}

} // namespace

//------------------------------------------------------------------------------
void StepField::Clear()
{
  this->Lo.clear();
  this->Hi.clear();
  this->Curv.clear();
  this->Slp.clear();
  this->Done.clear();
  this->Missing = 0;
  this->Pieces = false;
  this->Blocks = { 0, 0, 0 };
  this->Cells = { 0, 0, 0 };
}

//------------------------------------------------------------------------------
bool StepField::Matches(const Volume& volume) const
{
  return this->IsBuilt() && this->Cells == volume.CellDims();
}

//------------------------------------------------------------------------------
bool StepField::Build(const Volume& volume, int threads)
{
  if (!this->Allocate(volume))
  {
    return false;
  }
  this->Compute(volume, { 0, this->Blocks[0] - 1, 0, this->Blocks[1] - 1, 0, this->Blocks[2] - 1 },
    threads, nullptr);
  return true;
}

//------------------------------------------------------------------------------
bool StepField::Allocate(const Volume& volume)
{
  this->Clear();
  if (volume.centering != Centering::Point || IsPackedRGBA(volume.type) ||
    !volume.Validate().empty())
  {
    return false;
  }
  this->SizeFor(volume.CellDims());
  return true;
}

//------------------------------------------------------------------------------
void StepField::SizeFor(const std::array<std::int64_t, 3>& cells)
{
  const std::int64_t B = std::int64_t(1) << Level;
  for (int a = 0; a < 3; ++a)
  {
    this->Blocks[a] = (cells[a] + B - 1) / B;
  }
  this->Cells = cells;
  const std::size_t count = std::size_t(this->Blocks[0] * this->Blocks[1] * this->Blocks[2]);
  this->Lo.assign(count, std::numeric_limits<float>::infinity());
  this->Hi.assign(count, -std::numeric_limits<float>::infinity());
  this->Curv.assign(count, 0.f);
  this->Slp.assign(count, 0.f);
  this->Done.assign(count, 0);
  this->Missing = std::int64_t(count);
}

//------------------------------------------------------------------------------
std::int64_t StepField::Ensure(const Volume& volume, const Need& needed, int threads)
{
  if (!this->Matches(volume) || this->Missing == 0)
  {
    return 0;
  }
  return this->Compute(volume,
    { 0, this->Blocks[0] - 1, 0, this->Blocks[1] - 1, 0, this->Blocks[2] - 1 }, threads, &needed);
}

//------------------------------------------------------------------------------
void StepField::Update(const Volume& volume, const std::array<std::int64_t, 6>& box, int threads)
{
  if (!this->Matches(volume))
  {
    return;
  }
  // A point's value enters the blocks holding it and, through second differences, those of its
  // neighbours: the blocks of the box widened by one point.
  const std::int64_t B = std::int64_t(1) << Level;
  std::array<std::int64_t, 6> blocks;
  for (int a = 0; a < 3; ++a)
  {
    blocks[2 * a] = std::clamp((box[2 * a] - 2) / B, std::int64_t(0), this->Blocks[a] - 1);
    blocks[2 * a + 1] = std::clamp((box[2 * a + 1] + 1) / B, std::int64_t(0), this->Blocks[a] - 1);
  }
  this->Compute(volume, blocks, threads, nullptr);
}

//------------------------------------------------------------------------------
std::int64_t StepField::Compute(
  const Volume& volume, const std::array<std::int64_t, 6>& blocks, int threads, const Need* needed)
{
  std::atomic<std::int64_t> computed{ 0 };
  DispatchVoxels(volume,
    [&](const auto& vox)
    {
      const std::int64_t bi0 = blocks[0], bi1 = blocks[1], bj0 = blocks[2], bj1 = blocks[3];
      // One slab of blocks per task: its points k in [B bk, B bk + B] update only its blocks.
      ParallelFor(blocks[5] - blocks[4] + 1, threads,
        [&](std::int64_t slab)
        {
          const std::int64_t bk = blocks[4] + slab;
          std::int64_t count = 0;
          if (!needed)
          {
            for (std::int64_t bj = bj0; bj <= bj1; ++bj)
            {
              for (std::int64_t bi = bi0; bi <= bi1; ++bi)
              {
                count += this->Done[this->Index(bi, bj, bk)] ? 0 : 1;
              }
            }
            this->ComputeBox(vox, bk, bi0, bi1, bj0, bj1);
            computed += count;
            return;
          }
          // Lazy: the blocks wanted (asked for, not computed yet), the whole slab in one box
          // where all of it is wanted, else each row's runs of wanted blocks (a run's figures
          // equal the whole box's: the row passes read the same points).
          const std::int64_t wi = bi1 - bi0 + 1, wj = bj1 - bj0 + 1;
          std::vector<unsigned char> want(std::size_t(wi * wj));
          for (std::int64_t bj = bj0; bj <= bj1; ++bj)
          {
            for (std::int64_t bi = bi0; bi <= bi1; ++bi)
            {
              const bool w = !this->Done[this->Index(bi, bj, bk)] && (*needed)(bi, bj, bk);
              want[std::size_t((bj - bj0) * wi + (bi - bi0))] = w ? 1 : 0;
              count += w ? 1 : 0;
            }
          }
          if (count == wi * wj)
          {
            this->ComputeBox(vox, bk, bi0, bi1, bj0, bj1);
          }
          else
          {
            for (std::int64_t bj = bj0; bj <= bj1; ++bj)
            {
              // Runs of wanted blocks, joined across gaps of up to MaxGap blocks (computed with
              // their neighbours, not stored): short runs cost the row passes' set-up more than
              // their points.
              constexpr std::int64_t MaxGap = 3;
              const unsigned char* w = want.data() + (bj - bj0) * wi;
              for (std::int64_t a = 0; a < wi;)
              {
                if (!w[a])
                {
                  ++a;
                  continue;
                }
                std::int64_t e = a;
                for (std::int64_t next = a + 1; next < wi && next <= e + MaxGap + 1; ++next)
                {
                  e = w[next] ? next : e;
                }
                this->ComputeBox(vox, bk, bi0 + a, bi0 + e, bj, bj, w + a);
                a = e + 1;
              }
            }
          }
          computed += count;
        });
    });
  this->Missing -= computed.load();
  return computed.load();
}

//------------------------------------------------------------------------------
template <typename Vox>
void StepField::ComputeBox(const Vox& vox, std::int64_t bk, std::int64_t bi0, std::int64_t bi1,
  std::int64_t bj0, std::int64_t bj1, const unsigned char* store)
{
  const std::int64_t B = std::int64_t(1) << Level;
  const auto& n = vox.Dims();
  const std::int64_t wi = bi1 - bi0 + 1, wj = bj1 - bj0 + 1;
  const std::int64_t k0 = bk * B, k1 = std::min(k0 + B, n[2] - 1);
  std::vector<double> lo(std::size_t(wi * wj), std::numeric_limits<double>::infinity());
  std::vector<double> hi(lo.size(), -std::numeric_limits<double>::infinity());
  std::vector<double> curv(lo.size(), 0.0);
  std::vector<double> slope(lo.size(), 0.0);
  // The point row's figures, term by term over the whole row (each loop free of
  // per-point branches), then reduced per block: v, its curvature c (second differences
  // along each axis, twists across each pair, forward cell) and slope g (first
  // differences to the forward neighbours). NaN fails every comparison: it widens
  // nothing, as before.
  const std::int64_t iBegin = bi0 * B, iEnd = std::min(bi1 * B + B, n[0] - 1);
  const std::int64_t xLast = n[0] - 1; // points i < xLast have a forward neighbour
  // Integers of up to 16 bits in single precision: their differences (at most four
  // terms) are exact in float, so the figures equal double's, at twice the vector width; those
  // of 8 bits in 16-bit integers (differences of at most 510), at twice the width again.
  using T = typename std::decay_t<decltype(vox)>::Stored;
  using R = std::conditional_t<std::is_integral_v<T> && sizeof(T) == 1, std::int16_t,
    std::conditional_t<std::is_integral_v<T> && sizeof(T) == 2, float, double>>;
  const std::size_t points = static_cast<std::size_t>(n[0]);
  // Every entry read is written first for this row (v over the box and a point beyond it, c and
  // g over the box): scratch kept per thread, not cleared.
  thread_local std::vector<R> rv, rc, rg;
  rv.resize(points);
  rc.resize(points);
  rg.resize(points);
  auto raise = [](auto& m, auto x) { m = x > m ? x : m; };
  // |x| as std::fabs gives it wherever raise() can tell (NaN stays NaN, -0 loses to 0).
  auto fabs = [](auto x) { return R(x < 0 ? -x : x); };
  auto d = [](T x)
  {
    if constexpr (std::is_arithmetic_v<T>)
    {
      return R(x);
    }
    else
    {
      return R(AsDouble(x));
    }
  };
  for (std::int64_t k = k0; k <= k1; ++k)
  {
    for (std::int64_t j = bj0 * B; j <= std::min(bj1 * B + B, n[1] - 1); ++j)
    {
      // The blocks this point row belongs to along y (two where j is on a boundary).
      const std::int64_t bjA = std::min(j / B, this->Blocks[1] - 1);
      const std::int64_t bjB = (j % B == 0 && j > 0) ? j / B - 1 : bjA;
      // This row and its neighbours (a pointer, or a view for multi-component data;
      // a neighbour beyond the box is the row itself and not read).
      const bool hasYm = j > 0, hasYp = j + 1 < n[1], hasZm = k > 0, hasZp = k + 1 < n[2];
      const auto r0 = vox.Row(j, k);
      const auto ym = vox.Row(hasYm ? j - 1 : j, k);
      const auto yp = vox.Row(hasYp ? j + 1 : j, k);
      const auto zm = vox.Row(j, hasZm ? k - 1 : k);
      const auto zp = vox.Row(j, hasZp ? k + 1 : k);
      const auto yzp = vox.Row(hasYp ? j + 1 : j, hasZp ? k + 1 : k);
      // Values from the point before the box (backward terms) to the one after it
      // (forward terms: i + 1 <= iEnd + 1 <= xLast).
      const std::int64_t fEnd = std::min(iEnd, xLast - 1);
      R* const v = rv.data();
      R* const c = rc.data();
      R* const g = rg.data();
      for (std::int64_t i = std::max<std::int64_t>(iBegin - 1, 0); i <= std::min(iEnd + 1, xLast);
           ++i)
      {
        v[i] = d(r0[i]);
      }
      for (std::int64_t i = iBegin; i <= iEnd; ++i)
      {
        c[i] = 0;
        g[i] = 0;
      }
      for (std::int64_t i = std::max<std::int64_t>(iBegin, 1); i <= fEnd; ++i)
      {
        raise(c[i], fabs(v[i + 1] - 2 * v[i] + v[i - 1]));
      }
      if (hasYm && hasYp)
      {
        for (std::int64_t i = iBegin; i <= iEnd; ++i)
        {
          raise(c[i], fabs(d(yp[i]) - 2 * v[i] + d(ym[i])));
        }
      }
      if (hasZm && hasZp)
      {
        for (std::int64_t i = iBegin; i <= iEnd; ++i)
        {
          raise(c[i], fabs(d(zp[i]) - 2 * v[i] + d(zm[i])));
        }
      }
      if (hasYp)
      {
        for (std::int64_t i = iBegin; i <= fEnd; ++i)
        {
          raise(c[i], fabs(d(yp[i + 1]) - v[i + 1] - d(yp[i]) + v[i]));
        }
      }
      if (hasYp && hasZp)
      {
        for (std::int64_t i = iBegin; i <= iEnd; ++i)
        {
          raise(c[i], fabs(d(yzp[i]) - d(yp[i]) - d(zp[i]) + v[i]));
        }
      }
      if (hasZp)
      {
        for (std::int64_t i = iBegin; i <= fEnd; ++i)
        {
          raise(c[i], fabs(d(zp[i + 1]) - v[i + 1] - d(zp[i]) + v[i]));
        }
      }
      for (std::int64_t i = iBegin; i <= fEnd; ++i)
      {
        raise(g[i], fabs(v[i + 1] - v[i]));
      }
      if (hasYp)
      {
        for (std::int64_t i = iBegin; i <= iEnd; ++i)
        {
          raise(g[i], fabs(d(yp[i]) - v[i]));
        }
      }
      if (hasZp)
      {
        for (std::int64_t i = iBegin; i <= iEnd; ++i)
        {
          raise(g[i], fabs(d(zp[i]) - v[i]));
        }
      }
      // Block bi holds points [bi B, bi B + B] (a boundary point belongs to both its
      // blocks), the last block up to the last point.
      for (std::int64_t bi = bi0; bi <= bi1; ++bi)
      {
        // In R (exact: every block has a point, and double(R) is monotonic).
        R ml = std::numeric_limits<R>::has_infinity ? std::numeric_limits<R>::infinity()
                                                    : std::numeric_limits<R>::max();
        R mh = std::numeric_limits<R>::has_infinity ? -std::numeric_limits<R>::infinity()
                                                    : std::numeric_limits<R>::lowest();
        R mc = 0, mg = 0;
        const std::int64_t iLast = std::min(bi * B + B, xLast);
        for (std::int64_t i = bi * B; i <= iLast; ++i)
        {
          ml = v[i] < ml ? v[i] : ml;
          mh = v[i] > mh ? v[i] : mh;
          raise(mc, c[i]);
          raise(mg, g[i]);
        }
        const double bl = double(ml), bh = double(mh), bc = double(mc), bg = double(mg);
        for (std::int64_t bj : { bjA, bjB })
        {
          if (bj < bj0 || bj > bj1)
          {
            continue;
          }
          const std::size_t b = std::size_t((bj - bj0) * wi + (bi - bi0));
          lo[b] = bl < lo[b] ? bl : lo[b];
          hi[b] = bh > hi[b] ? bh : hi[b];
          raise(curv[b], bc);
          raise(slope[b], bg);
        }
      }
    }
  }
  for (std::int64_t bj = bj0; bj <= bj1; ++bj)
  {
    for (std::int64_t bi = bi0; bi <= bi1; ++bi)
    {
      const std::size_t src = std::size_t((bj - bj0) * wi + (bi - bi0));
      if (store && !store[src])
      {
        continue;
      }
      const std::size_t dst = this->Index(bi, bj, bk);
      this->Lo[dst] = Down(lo[src]);
      this->Hi[dst] = Up(hi[src]);
      this->Curv[dst] = Up(curv[src]);
      this->Slp[dst] = Up(slope[src]);
      this->Done[dst] = 1;
    }
  }
}

//------------------------------------------------------------------------------
int StepField::ShiftFor(
  std::size_t b, const PreIntegration& pi, double nominal, double minSpacing) const
{
  const double g = pi.Sensitivity(this->Lo[b], this->Hi[b]);
  // Curvature along a ray: up to three axes' worth per voxel^2 (scalar units per voxel^2),
  // and the figure in optical depth per voxel of path at steps of one voxel.
  const double e = g * 3.0 * double(this->Curv[b]) / 8 * minSpacing;
  if (!(e > 0))
  {
    return MaxShift; // constant or linear classification, or linear data: any step is exact
  }
  // Longer steps only where clearly safe, judged at the step they would be (in voxels);
  // shorter ones where clearly needed, relative to the nominal step (so that SampleDistance
  // still scales the steps of curved regions).
  const double h = nominal / minSpacing;
  int m = 0;
  while (m < MaxShift && e * std::ldexp(h * h, 2 * (m + 1)) <= CoarseTolerance())
  {
    ++m;
  }
  while (m <= 0 && m > MinShift && e * std::ldexp(1.0, 2 * m) > FineTolerance())
  {
    --m;
  }
  return m;
}

//------------------------------------------------------------------------------
int StepField::FineShiftFor(
  std::size_t b, const PreIntegration& pi, double nominal, double minSpacing) const
{
  // Optical depth per world unit per scalar unit, times scalar units per voxel: how fast the
  // extinction changes along a voxel of path; times h^2 / spacing (h in world units).
  const double p = pi.Sensitivity(this->Lo[b], this->Hi[b]) * double(this->Slp[b]) * nominal *
    nominal / minSpacing;
  int m = 0;
  while (m > MinShift && p * std::ldexp(1.0, 2 * m) > PointTolerance())
  {
    --m;
  }
  return m;
}

//------------------------------------------------------------------------------
int StepField::CoarseShiftFor(
  std::size_t b, const PreIntegration& pi, double nominal, double minSpacing) const
{
  const double p = pi.Sensitivity(this->Lo[b], this->Hi[b]) * double(this->Slp[b]) * nominal *
    nominal / minSpacing;
  if (!(p >= 0))
  {
    return 0; // NaN figures: keep the nominal step
  }
  int m = 0;
  while (m < MaxShift && p * std::ldexp(1.0, 2 * (m + 1)) <= CoarsePointTolerance())
  {
    ++m;
  }
  return m;
}

//------------------------------------------------------------------------------
bool StepField::BuildPart(const Volume& piece, const std::array<std::int64_t, 3>& offset,
  const std::array<std::int64_t, 3>& wholeCells, int threads)
{
  this->Clear();
  const auto cells = piece.CellDims();
  for (int a = 0; a < 3; ++a)
  {
    if (offset[a] < 0 || wholeCells[a] < 1 || offset[a] + cells[a] > wholeCells[a])
    {
      return false;
    }
  }
  if (!this->Allocate(piece))
  {
    return false;
  }
  // The whole's block grid, no block computed yet.
  this->Clear();
  this->SizeFor(wholeCells);
  DispatchVoxels(piece,
    [&](const auto& vox)
    {
      ParallelFor(
        this->Blocks[2], threads, [&](std::int64_t bk) { this->ComputePartSlab(vox, offset, bk); });
    });
  std::int64_t done = 0;
  for (unsigned char d : this->Done)
  {
    done += d ? 1 : 0;
  }
  this->Missing = std::int64_t(this->Done.size()) - done;
  this->Pieces = true;
  return true;
}

//------------------------------------------------------------------------------
// The terms of every point of the piece whose stencil lies in the piece, exactly as ComputeBox
// forms them (the same expressions in the same precision), reduced into the whole's blocks of
// slab bk (whole points z in [B bk, B bk + B]).
template <typename Vox>
void StepField::ComputePartSlab(
  const Vox& vox, const std::array<std::int64_t, 3>& offset, std::int64_t bk)
{
  const std::int64_t B = std::int64_t(1) << Level;
  const auto& n = vox.Dims();
  const std::int64_t z0 = std::max(bk * B, offset[2]);
  const std::int64_t z1 = std::min({ bk * B + B, this->Cells[2], offset[2] + n[2] - 1 });
  if (z0 > z1)
  {
    return;
  }
  const std::int64_t nbx = this->Blocks[0], nby = this->Blocks[1];
  std::vector<double> lo(std::size_t(nbx * nby), std::numeric_limits<double>::infinity());
  std::vector<double> hi(lo.size(), -std::numeric_limits<double>::infinity());
  std::vector<double> curv(lo.size(), 0.0), slope(lo.size(), 0.0);
  std::vector<unsigned char> touched(lo.size(), 0);
  using T = typename std::decay_t<decltype(vox)>::Stored;
  using R = std::conditional_t<std::is_integral_v<T> && sizeof(T) <= 2, float, double>;
  const std::size_t points = static_cast<std::size_t>(n[0]);
  std::vector<R> rv(points), rc(points), rg(points);
  auto raise = [](auto& m, auto x) { m = x > m ? x : m; };
  auto d = [](T x)
  {
    if constexpr (std::is_arithmetic_v<T>)
    {
      return R(x);
    }
    else
    {
      return R(AsDouble(x));
    }
  };
  const std::int64_t xLast = n[0] - 1;
  for (std::int64_t k = z0 - offset[2]; k <= z1 - offset[2]; ++k)
  {
    for (std::int64_t j = 0; j < n[1]; ++j)
    {
      const std::int64_t J = j + offset[1];
      const std::int64_t bjA = std::min(J / B, nby - 1);
      const std::int64_t bjB = (J % B == 0 && J > 0) ? J / B - 1 : bjA;
      const bool hasYm = j > 0, hasYp = j + 1 < n[1], hasZm = k > 0, hasZp = k + 1 < n[2];
      const auto r0 = vox.Row(j, k);
      const auto ym = vox.Row(hasYm ? j - 1 : j, k);
      const auto yp = vox.Row(hasYp ? j + 1 : j, k);
      const auto zm = vox.Row(j, hasZm ? k - 1 : k);
      const auto zp = vox.Row(j, hasZp ? k + 1 : k);
      const auto yzp = vox.Row(hasYp ? j + 1 : j, hasZp ? k + 1 : k);
      R* const v = rv.data();
      R* const c = rc.data();
      R* const g = rg.data();
      for (std::int64_t i = 0; i <= xLast; ++i)
      {
        v[i] = d(r0[i]);
        c[i] = 0;
        g[i] = 0;
      }
      for (std::int64_t i = 1; i < xLast; ++i)
      {
        raise(c[i], std::fabs(v[i + 1] - 2 * v[i] + v[i - 1]));
      }
      if (hasYm && hasYp)
      {
        for (std::int64_t i = 0; i <= xLast; ++i)
        {
          raise(c[i], std::fabs(d(yp[i]) - 2 * v[i] + d(ym[i])));
        }
      }
      if (hasZm && hasZp)
      {
        for (std::int64_t i = 0; i <= xLast; ++i)
        {
          raise(c[i], std::fabs(d(zp[i]) - 2 * v[i] + d(zm[i])));
        }
      }
      if (hasYp)
      {
        for (std::int64_t i = 0; i < xLast; ++i)
        {
          raise(c[i], std::fabs(d(yp[i + 1]) - v[i + 1] - d(yp[i]) + v[i]));
        }
      }
      if (hasYp && hasZp)
      {
        for (std::int64_t i = 0; i <= xLast; ++i)
        {
          raise(c[i], std::fabs(d(yzp[i]) - d(yp[i]) - d(zp[i]) + v[i]));
        }
      }
      if (hasZp)
      {
        for (std::int64_t i = 0; i < xLast; ++i)
        {
          raise(c[i], std::fabs(d(zp[i + 1]) - v[i + 1] - d(zp[i]) + v[i]));
        }
      }
      for (std::int64_t i = 0; i < xLast; ++i)
      {
        raise(g[i], std::fabs(v[i + 1] - v[i]));
      }
      if (hasYp)
      {
        for (std::int64_t i = 0; i <= xLast; ++i)
        {
          raise(g[i], std::fabs(d(yp[i]) - v[i]));
        }
      }
      if (hasZp)
      {
        for (std::int64_t i = 0; i <= xLast; ++i)
        {
          raise(g[i], std::fabs(d(zp[i]) - v[i]));
        }
      }
      // Whole block bi holds whole points [bi B, bi B + B], the last one up to the last point.
      const std::int64_t bi0 = offset[0] > 0 ? (offset[0] - 1) / B : 0;
      const std::int64_t bi1 = std::min((offset[0] + xLast) / B, nbx - 1);
      for (std::int64_t bi = bi0; bi <= bi1; ++bi)
      {
        const std::int64_t i0 = std::max(bi * B - offset[0], std::int64_t(0));
        const std::int64_t i1 = std::min(bi * B + B - offset[0], xLast);
        if (i0 > i1)
        {
          continue;
        }
        double bl = std::numeric_limits<double>::infinity(), bh = -bl, bc = 0, bg = 0;
        for (std::int64_t i = i0; i <= i1; ++i)
        {
          bl = v[i] < bl ? v[i] : bl;
          bh = v[i] > bh ? v[i] : bh;
          raise(bc, double(c[i]));
          raise(bg, double(g[i]));
        }
        for (std::int64_t bj : { bjA, bjB })
        {
          const std::size_t b = std::size_t(bj * nbx + bi);
          lo[b] = bl < lo[b] ? bl : lo[b];
          hi[b] = bh > hi[b] ? bh : hi[b];
          raise(curv[b], bc);
          raise(slope[b], bg);
          touched[b] = 1;
        }
      }
    }
  }
  for (std::size_t b = 0; b < touched.size(); ++b)
  {
    if (!touched[b])
    {
      continue;
    }
    const std::size_t dst = std::size_t(bk) * touched.size() + b;
    this->Lo[dst] = Down(lo[b]);
    this->Hi[dst] = Up(hi[b]);
    this->Curv[dst] = Up(curv[b]);
    this->Slp[dst] = Up(slope[b]);
    this->Done[dst] = 1;
  }
}

//------------------------------------------------------------------------------
bool StepField::Combine(const StepField& other)
{
  if (!this->IsBuilt() || this->Blocks != other.Blocks || this->Cells != other.Cells ||
    this->Pieces != other.Pieces)
  {
    return false;
  }
  this->Missing = 0;
  for (std::size_t b = 0; b < this->Lo.size(); ++b)
  {
    this->Lo[b] = other.Lo[b] < this->Lo[b] ? other.Lo[b] : this->Lo[b];
    this->Hi[b] = other.Hi[b] > this->Hi[b] ? other.Hi[b] : this->Hi[b];
    this->Curv[b] = other.Curv[b] > this->Curv[b] ? other.Curv[b] : this->Curv[b];
    this->Slp[b] = other.Slp[b] > this->Slp[b] ? other.Slp[b] : this->Slp[b];
    this->Done[b] = (this->Done[b] || other.Done[b]) ? 1 : 0;
    this->Missing += this->Done[b] ? 0 : 1;
  }
  return true;
}

//------------------------------------------------------------------------------
std::vector<float> StepField::PackForMax() const
{
  const std::size_t m = this->Lo.size();
  std::vector<float> p(4 * m);
  for (std::size_t b = 0; b < m; ++b)
  {
    p[b] = -this->Lo[b];
    p[m + b] = this->Hi[b];
    p[2 * m + b] = this->Curv[b];
    p[3 * m + b] = this->Slp[b];
  }
  return p;
}

//------------------------------------------------------------------------------
bool StepField::UnpackMax(const std::vector<float>& p)
{
  const std::size_t m = this->Lo.size();
  if (!this->IsBuilt() || p.size() != 4 * m)
  {
    return false;
  }
  this->Missing = 0;
  for (std::size_t b = 0; b < m; ++b)
  {
    this->Lo[b] = -p[b];
    this->Hi[b] = p[m + b];
    this->Curv[b] = p[2 * m + b];
    this->Slp[b] = p[3 * m + b];
    // A block with a value somewhere has figures from the piece that holds it.
    this->Done[b] = this->Lo[b] <= this->Hi[b] || this->Curv[b] > 0 || this->Slp[b] > 0 ? 1 : 0;
    this->Missing += this->Done[b] ? 0 : 1;
  }
  return true;
}

} // namespace ov
