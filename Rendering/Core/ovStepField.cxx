// SPDX-License-Identifier: BSD-3-Clause
#include "ovStepField.h"

#include "ovParallel.h"
#include "ovVoxels.h"

#include <algorithm>
#include <cmath>
#include <limits>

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
  this->Clear();
  if (volume.centering != Centering::Point || IsPackedRGBA(volume.type) ||
    !volume.Validate().empty())
  {
    return false;
  }
  const auto cells = volume.CellDims();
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
  DispatchVoxels(volume,
    [&](const auto& vox)
    {
      const auto& n = vox.Dims();
      // One slab of blocks per task: its points k in [B bk, B bk + B] update only its blocks.
      ParallelFor(this->Blocks[2], threads,
        [&](std::int64_t bk)
        {
          const std::int64_t k0 = bk * B, k1 = std::min(k0 + B, n[2] - 1);
          std::vector<double> lo(std::size_t(this->Blocks[0] * this->Blocks[1]),
            std::numeric_limits<double>::infinity());
          std::vector<double> hi(lo.size(), -std::numeric_limits<double>::infinity());
          std::vector<double> curv(lo.size(), 0.0);
          auto at = [&](std::int64_t i, std::int64_t j, std::int64_t k)
          { return vox.Value(i, j, k); };
          for (std::int64_t k = k0; k <= k1; ++k)
          {
            for (std::int64_t j = 0; j < n[1]; ++j)
            {
              // The blocks this point row belongs to along y (two where j is on a boundary).
              const std::int64_t bj0 = std::min(j / B, this->Blocks[1] - 1);
              const std::int64_t bj1 = (j % B == 0 && j > 0) ? j / B - 1 : bj0;
              for (std::int64_t i = 0; i < n[0]; ++i)
              {
                const double v = at(i, j, k);
                double c = 0;
                // Second differences along each axis, twists across each pair (forward cell).
                const bool xi = i > 0 && i + 1 < n[0], yi = j > 0 && j + 1 < n[1],
                           zi = k > 0 && k + 1 < n[2];
                if (xi)
                {
                  c = std::max(c, std::fabs(at(i + 1, j, k) - 2 * v + at(i - 1, j, k)));
                }
                if (yi)
                {
                  c = std::max(c, std::fabs(at(i, j + 1, k) - 2 * v + at(i, j - 1, k)));
                }
                if (zi)
                {
                  c = std::max(c, std::fabs(at(i, j, k + 1) - 2 * v + at(i, j, k - 1)));
                }
                const bool xf = i + 1 < n[0], yf = j + 1 < n[1], zf = k + 1 < n[2];
                if (xf && yf)
                {
                  c = std::max(
                    c, std::fabs(at(i + 1, j + 1, k) - at(i + 1, j, k) - at(i, j + 1, k) + v));
                }
                if (yf && zf)
                {
                  c = std::max(
                    c, std::fabs(at(i, j + 1, k + 1) - at(i, j + 1, k) - at(i, j, k + 1) + v));
                }
                if (xf && zf)
                {
                  c = std::max(
                    c, std::fabs(at(i + 1, j, k + 1) - at(i + 1, j, k) - at(i, j, k + 1) + v));
                }
                const std::int64_t bi0 = std::min(i / B, this->Blocks[0] - 1);
                const std::int64_t bi1 = (i % B == 0 && i > 0) ? i / B - 1 : bi0;
                for (std::int64_t bj : { bj0, bj1 })
                {
                  for (std::int64_t bi : { bi0, bi1 })
                  {
                    const std::size_t b = std::size_t(bj * this->Blocks[0] + bi);
                    // NaN fails every comparison: it widens nothing.
                    if (v < lo[b])
                    {
                      lo[b] = v;
                    }
                    if (v > hi[b])
                    {
                      hi[b] = v;
                    }
                    if (c > curv[b])
                    {
                      curv[b] = c;
                    }
                  }
                }
              }
            }
          }
          const std::size_t base = std::size_t(bk * this->Blocks[0] * this->Blocks[1]);
          for (std::size_t b = 0; b < lo.size(); ++b)
          {
            this->Lo[base + b] = Down(lo[b]);
            this->Hi[base + b] = Up(hi[b]);
            this->Curv[base + b] = Up(curv[b]);
          }
        });
    });
  return true;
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

} // namespace ov
