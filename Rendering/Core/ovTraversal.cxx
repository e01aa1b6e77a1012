// SPDX-License-Identifier: BSD-3-Clause
#include "ovTraversal.h"

#include "ovParallel.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ov
{

//------------------------------------------------------------------------------
CellIterator::CellIterator(const Octree* octree, const std::array<std::int64_t, 3>& cellDims,
  const std::array<double, 3>& origin, const std::array<double, 3>& dir, double tMin, double tMax,
  int leafLevel, bool mergeFull, const LeafCodes* codes)
  : Tree(octree)
  , Level(std::max(leafLevel, 0))
  , CellDims(cellDims)
  , Origin(origin)
  , Dir(dir)
  , T(tMin)
  , TMax(tMax)
  , Infinity(std::numeric_limits<double>::infinity())
  , MergeFull(mergeFull && octree)
{
  if (this->Tree)
  {
    if (!this->Tree->IsBuilt())
    {
      this->Done = true;
      return;
    }
    this->Level = std::min(this->Level, this->Tree->NumberOfLevels() - 1);
    this->Codes = codes && codes->Matches(this->Tree, this->Level) ? codes : nullptr;
    this->Coarse = codes && this->Level == 0 && codes->Of() == this->Tree && codes->LeafLevel() > 0
      ? codes
      : nullptr;
  }
  this->LeafSize = std::ldexp(1.0, this->Level);
  for (int a = 0; a < 3; ++a)
  {
    this->Dims[a] = ((cellDims[a] - 1) >> this->Level) + 1;
  }
  if (!(tMin < tMax) || !std::isfinite(tMin) || !std::isfinite(tMax))
  {
    this->Done = true;
    return;
  }
  const double leafSize = this->LeafSize;
  for (int a = 0; a < 3; ++a)
  {
    this->InvDir[a] = 1.0 / dir[a];
    this->Step[a] = dir[a] > 0 ? 1 : -1;
    this->Off[a] = dir[a] > 0 ? 1 : 0;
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
  const std::array<double, 3>& dir, double tMin, double tMax, int leafLevel, bool mergeFull,
  const LeafCodes* codes)
{
  std::array<double, 3> farO, backD;
  for (int a = 0; a < 3; ++a)
  {
    farO[a] = origin[a] + tMax * dir[a];
    backD[a] = -dir[a];
  }
  CellIterator it(octree, cellDims, farO, backD, 0.0, tMax - tMin, leafLevel, mergeFull, codes);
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
int CellIterator::ClimbShift(bool full) const
{
  // Climb to the coarsest level whose cell around the ray is still empty (or still full).
  const auto& idx = this->Index;
  const int top = this->Tree->NumberOfLevels() - 1;
  int level = this->Level + 1;
  while (level <= top)
  {
    const std::uint64_t count = this->Tree->Count(level, idx[0] >> (level - this->Level),
      idx[1] >> (level - this->Level), idx[2] >> (level - this->Level));
    if (full)
    {
      // Level-0 cells of that block inside the grid.
      std::uint64_t cells = 1;
      for (int a = 0; a < 3; ++a)
      {
        const std::int64_t b = (idx[a] << this->Level) >> level;
        cells *= std::uint64_t(std::min((b + 1) << level, this->CellDims[a]) - (b << level));
      }
      if (count != cells)
      {
        break;
      }
    }
    else if (count != 0)
    {
      break;
    }
    ++level;
  }
  return level - 1 - this->Level;
}

//------------------------------------------------------------------------------
void CellIterator::JumpOver(int shift)
{
  const auto& idx = this->Index;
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
    this->T = this->TMax;
    return;
  }
  const double leafSize = this->LeafSize;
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

//------------------------------------------------------------------------------
bool LeafCodes::Build(const Octree& tree, int level, std::int64_t maxLeaves, int threads)
{
  this->Tree = nullptr;
  this->Level = -1;
  this->Codes.clear();
  if (!tree.IsBuilt())
  {
    return false;
  }
  const int top = tree.NumberOfLevels() - 1;
  const int leaf = std::clamp(level, 0, top);
  const auto& cells = tree.Dimensions(0);
  auto size = [&](int l)
  {
    const auto& d = tree.Dimensions(l);
    return double(d[0]) * double(d[1]) * double(d[2]);
  };
  if (size(leaf) > double(maxLeaves))
  {
    return false;
  }
  // From the top down: for each cell of level l the number of consecutive empty (e) and fully
  // non-empty (f) ancestors above it, as CellIterator::ClimbShift counts them, and whether the
  // cell itself is empty or full (for its children).
  std::vector<std::uint8_t> e, f, empty, full;
  for (int l = top; l >= leaf; --l)
  {
    const auto d = tree.Dimensions(l);
    const std::size_t n = std::size_t(d[0] * d[1] * d[2]);
    std::vector<std::uint8_t> ne(n), nf(n), nEmpty(n), nFull(n);
    const auto pd = l < top ? tree.Dimensions(l + 1) : d;
    ParallelFor(d[2], n > 32768 ? threads : 1,
      [&](std::int64_t z)
      {
        for (std::int64_t y = 0; y < d[1]; ++y)
        {
          for (std::int64_t x = 0; x < d[0]; ++x)
          {
            const std::size_t q = std::size_t((z * d[1] + y) * d[0] + x);
            const std::uint64_t count = tree.Count(l, x, y, z);
            std::uint64_t inside = 1;
            const std::int64_t b[3] = { x, y, z };
            for (int a = 0; a < 3; ++a)
            {
              inside *= std::uint64_t(std::min((b[a] + 1) << l, cells[a]) - (b[a] << l));
            }
            nEmpty[q] = count == 0 ? 1 : 0;
            nFull[q] = count == inside ? 1 : 0;
            if (l < top)
            {
              const std::size_t p = std::size_t(((z >> 1) * pd[1] + (y >> 1)) * pd[0] + (x >> 1));
              ne[q] = empty[p] ? std::uint8_t(e[p] + 1) : 0;
              nf[q] = full[p] ? std::uint8_t(f[p] + 1) : 0;
            }
          }
        }
      });
    e.swap(ne);
    f.swap(nf);
    empty.swap(nEmpty);
    full.swap(nFull);
  }
  this->Codes.resize(e.size());
  for (std::size_t q = 0; q < e.size(); ++q)
  {
    this->Codes[q] = empty[q] ? e[q] : std::uint8_t(NonEmpty | f[q]);
  }
  this->Tree = &tree;
  this->Level = leaf;
  this->Dims = tree.Dimensions(leaf);
  return true;
}

} // namespace ov
