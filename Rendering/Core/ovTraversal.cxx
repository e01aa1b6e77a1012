// SPDX-License-Identifier: BSD-3-Clause
#include "ovTraversal.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ov
{

//------------------------------------------------------------------------------
CellIterator::CellIterator(const Octree* octree, const std::array<std::int64_t, 3>& cellDims,
  const std::array<double, 3>& origin, const std::array<double, 3>& dir, double tMin, double tMax,
  int leafLevel)
  : Tree(octree)
  , Level(std::max(leafLevel, 0))
  , CellDims(cellDims)
  , Origin(origin)
  , Dir(dir)
  , T(tMin)
  , TMax(tMax)
  , Infinity(std::numeric_limits<double>::infinity())
{
  if (this->Tree)
  {
    if (!this->Tree->IsBuilt())
    {
      this->Done = true;
      return;
    }
    this->Level = std::min(this->Level, this->Tree->NumberOfLevels() - 1);
  }
  for (int a = 0; a < 3; ++a)
  {
    this->Dims[a] = ((cellDims[a] - 1) >> this->Level) + 1;
  }
  if (!(tMin < tMax) || !std::isfinite(tMin) || !std::isfinite(tMax))
  {
    this->Done = true;
    return;
  }
  const double leafSize = std::ldexp(1.0, this->Level);
  for (int a = 0; a < 3; ++a)
  {
    this->InvDir[a] = 1.0 / dir[a];
    this->Step[a] = dir[a] > 0 ? 1 : -1;
    if (!std::isfinite(origin[a]) || dir[a] != dir[a] || cellDims[a] < 1)
    {
      this->Done = true;
      return;
    }
    const double p = (origin[a] + tMin * dir[a]) / leafSize;
    const std::int64_t last = this->Dims[a] - 1;
    const double clamped = std::clamp(std::floor(p), -1.0, double(this->Dims[a]));
    const auto estimate = static_cast<std::int64_t>(clamped);
    if (dir[a] == 0)
    {
      // Never changes leaf on this axis. A ray in the box's boundary plane uses the edge leaf.
      this->Index[a] = std::clamp<std::int64_t>(estimate, 0, last);
      this->NextExit[a] = this->Infinity;
      continue;
    }
    this->Locate(a, tMin, estimate);
    // The clip may place the entry a rounding error outside the grid; the ray is entering, so
    // it starts in the first leaf on its side.
    if (dir[a] > 0 && this->Index[a] < 0)
    {
      this->Index[a] = 0;
    }
    if (dir[a] < 0 && this->Index[a] > last)
    {
      this->Index[a] = last;
    }
    if (this->Index[a] < 0 || this->Index[a] > last)
    {
      this->Done = true;
      return;
    }
    this->NextExit[a] = this->ExitDistance(a, this->Index[a]);
  }
}

//------------------------------------------------------------------------------
CellIterator CellIterator::Reversed(const Octree* octree,
  const std::array<std::int64_t, 3>& cellDims, const std::array<double, 3>& origin,
  const std::array<double, 3>& dir, double tMin, double tMax, int leafLevel)
{
  std::array<double, 3> farO, backD;
  for (int a = 0; a < 3; ++a)
  {
    farO[a] = origin[a] + tMax * dir[a];
    backD[a] = -dir[a];
  }
  CellIterator it(octree, cellDims, farO, backD, 0.0, tMax - tMin, leafLevel);
  it.Flip = true;
  it.FlipAt = tMax;
  return it;
}

//------------------------------------------------------------------------------
bool CellIterator::Locate(int a, double t, std::int64_t i)
{
  const std::int64_t n = this->Dims[a];
  if (this->Dir[a] > 0)
  {
    while (i < n && this->ExitDistance(a, i) <= t)
    {
      ++i;
    }
    while (i > 0 && this->ExitDistance(a, i - 1) > t)
    {
      --i;
    }
  }
  else
  {
    while (i >= 0 && this->ExitDistance(a, i) <= t)
    {
      --i;
    }
    while (i < n - 1 && this->ExitDistance(a, i + 1) > t)
    {
      ++i;
    }
  }
  this->Index[a] = i;
  this->NextExit[a] = (i >= 0 && i < n) ? this->ExitDistance(a, i) : this->Infinity;
  return i >= 0 && i < n;
}

//------------------------------------------------------------------------------
void CellIterator::Leap()
{
  // Climb to the coarsest level whose cell around the ray is still empty.
  const auto& idx = this->Index;
  const int top = this->Tree->NumberOfLevels() - 1;
  int level = this->Level + 1;
  while (level <= top)
  {
    const int s = level - this->Level;
    if (this->Tree->Count(level, idx[0] >> s, idx[1] >> s, idx[2] >> s) != 0)
    {
      break;
    }
    ++level;
  }
  const int shift = level - 1 - this->Level; // leaves per empty block = 2^shift per axis
  double tExit = this->Infinity;
  std::array<std::int64_t, 3> lo{}, hi{};
  for (int a = 0; a < 3; ++a)
  {
    lo[a] = (idx[a] >> shift) << shift;
    hi[a] = std::min(lo[a] + (std::int64_t(1) << shift), this->Dims[a]) - 1;
    if (this->Dir[a] != 0)
    {
      tExit = std::min(tExit, this->ExitDistance(a, this->Dir[a] > 0 ? hi[a] : lo[a]));
    }
  }
  if (!std::isfinite(tExit))
  {
    this->Done = true;
    return;
  }
  const double leafSize = std::ldexp(1.0, this->Level);
  for (int a = 0; a < 3 && !this->Done; ++a)
  {
    if (this->NextExit[a] <= tExit)
    {
      // The ray's position gives the index to within a leaf; Locate settles it exactly.
      const double p = std::floor((this->Origin[a] + tExit * this->Dir[a]) / leafSize);
      const double first = this->Dir[a] > 0 ? double(idx[a]) : double(lo[a] - 1);
      const double last = this->Dir[a] > 0 ? double(hi[a] + 1) : double(idx[a]);
      const auto estimate = static_cast<std::int64_t>(std::clamp(p, first, last));
      this->Done = !this->Locate(a, tExit, estimate);
    }
  }
  this->T = tExit;
}

} // namespace ov
