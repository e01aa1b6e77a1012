// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file ovTraversal.h
 * @brief Walks a ray through the non-empty cells of a volume, leaping over empty octree cells.
 *
 * Usage:
 * @code
 *   ov::CellIterator it(&octree, cellDims, origin, dir, 0.0, length);
 *   while (auto seg = it.Next())
 *   {
 *     // seg->cell is a non-empty cell, [seg->t0, seg->t1) the ray's stretch inside it.
 *   }
 * @endcode
 *
 * The ray lives in grid coordinates (one unit per cell, cell (i,j,k) spans [i,i+1]x[j,j+1]x
 * [k,k+1]) and must already be clipped to the grid box. The walk is an Amanatides-Woo DDA whose
 * state is a pure function of the cell index: the exit distance through a cell on axis a is
 * (boundary - origin[a]) / dir[a], recomputed from the index rather than accumulated. An empty
 * cell makes the iterator climb to the coarsest empty octree cell containing it and jump to that
 * block's exit, where the index is found again by the same exit-distance function. The leap
 * therefore lands on exactly the cell that a cell-by-cell walk would reach: every non-empty cell
 * the ray crosses (with positive length) comes out exactly once, in order, and segments of
 * consecutive cells share their boundary distance bit for bit. Zero-length touches of an edge or
 * corner are not reported. All axes whose boundaries coincide step together.
 *
 * With a leaf level L > 0 the same walk runs over the blocks of 2^L cells per axis of octree
 * level L: a segment then covers a non-empty block, and seg->cell is the block's index in that
 * level. Renderers that sample point data use this to take fewer, longer steps.
 */
#pragma once

#include "ovOctree.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

namespace ov
{

/**
 * What a CellIterator at one leaf level would climb the octree to learn, per leaf, in one byte:
 * 0x80 | s for a non-empty leaf whose coarsest fully non-empty ancestor is s levels up
 * (BlockShift(true)), s for an empty leaf whose coarsest empty ancestor is s levels up
 * (BlockShift(false)). A frame builds it once for its leaf level (a pure function of the
 * octree's counts, so a walk with it is the walk without it, bit for bit); the walk then reads
 * one byte per leaf instead of the pyramid's counts at every level above it.
 */
class LeafCodes
{
public:
  /// Codes of every leaf of `level` (clamped to the octree's top, as CellIterator clamps it);
  /// false (and empty) when the octree is not built or has more than maxLeaves leaves there.
  bool Build(const Octree& tree, int level, std::int64_t maxLeaves, int threads);
  bool Matches(const Octree* tree, int level) const
  {
    return tree == this->Tree && level == this->Level && !this->Codes.empty();
  }
  /// The level of the leaves coded (-1 when not built).
  int LeafLevel() const { return this->Codes.empty() ? -1 : this->Level; }
  const Octree* Of() const { return this->Codes.empty() ? nullptr : this->Tree; }
  std::uint8_t At(const std::array<std::int64_t, 3>& i) const
  {
    return this->Codes[std::size_t((i[2] * this->Dims[1] + i[1]) * this->Dims[0] + i[0])];
  }
  static constexpr std::uint8_t NonEmpty = 0x80;

private:
  const Octree* Tree = nullptr;
  int Level = -1;
  std::array<std::int64_t, 3> Dims{ 0, 0, 0 };
  std::vector<std::uint8_t> Codes;
};

struct Segment
{
  std::array<std::int64_t, 3> cell;
  double t0; ///< where the ray enters the cell (forward distance, also for a reversed walk)
  double t1; ///< where it leaves (t0 < t1)
  /// The stretch's length as the walk measured it: t1 - t0 forward; a reversed walk measures
  /// from its own start, so its length can differ from t1 - t0 in the last bit.
  double length;
};

class CellIterator
{
public:
  /**
   * @param octree    pyramid to leap with; nullptr visits every cell (the reference walk).
   * @param cellDims  cells per axis (the octree's level-0 dimensions).
   * @param origin    ray origin in grid coordinates.
   * @param dir       ray direction in grid coordinates (any length, components may be 0).
   * @param tMin,tMax the clipped parameter range.
   * @param leafLevel the octree level whose cells the segments cover (0 = single cells).
   * @param mergeFull one segment for each fully non-empty octree block the ray crosses (its
   *                  `cell` is then the first leaf of it): for callers that need the non-empty
   *                  stretches of the ray, not the cells (point sampling).
   * @param codes     the octree's LeafCodes of this leaf level, or nullptr; ignored if they are
   *                  another octree's or level's. Same segments either way, found cheaper.
   *                  NextCell() also reads the codes of a coarser level of the same octree.
   */
  CellIterator(const Octree* octree, const std::array<std::int64_t, 3>& cellDims,
    const std::array<double, 3>& origin, const std::array<double, 3>& dir, double tMin, double tMax,
    int leafLevel = 0, bool mergeFull = false, const LeafCodes* codes = nullptr);

  /**
   * The same ray walked the other way: from tMax back to tMin, the cells in reverse order.
   * Segments keep forward distances (t0 < t1 along the ray as given); internally the walk starts
   * at origin + tMax * dir with direction -dir, so it is exactly the forward walk of that ray.
   */
  static CellIterator Reversed(const Octree* octree, const std::array<std::int64_t, 3>& cellDims,
    const std::array<double, 3>& origin, const std::array<double, 3>& dir, double tMin, double tMax,
    int leafLevel = 0, bool mergeFull = false, const LeafCodes* codes = nullptr);

  /// The next non-empty cell (or leaf block) along the ray, or nothing once the ray has left.
  std::optional<Segment> Next()
  {
    while (!this->Done)
    {
      if (!(this->T < this->TMax))
      {
        this->Done = true;
        break;
      }
      ++this->StepCount;
      if (!this->LeafIsNonEmpty())
      {
        this->JumpOver(this->BlockShift(false));
        continue;
      }
      const auto& idx = this->Index;
      if (this->MergeFull)
      {
        const int shift = this->BlockShift(true);
        if (shift > 0)
        {
          // A fully non-empty block: one segment to its exit, no per-leaf bookkeeping.
          const std::array<std::int64_t, 3> first = idx;
          const double s0 = this->T;
          this->JumpOver(shift);
          const double s1 = this->T < this->TMax ? this->T : this->TMax;
          if (s1 > s0)
          {
            return this->Flip ? Segment{ first, this->FlipAt - s1, this->FlipAt - s0, s1 - s0 }
                              : Segment{ first, s0, s1, s1 - s0 };
          }
          continue;
        }
      }
      const double tExit = std::min({ this->NextExit[0], this->NextExit[1], this->NextExit[2] });
      const double s0 = this->T, s1 = tExit < this->TMax ? tExit : this->TMax;
      const Segment seg = this->Flip ? Segment{ idx, this->FlipAt - s1, this->FlipAt - s0, s1 - s0 }
                                     : Segment{ idx, s0, s1, s1 - s0 };
      for (int a = 0; a < 3; ++a)
      {
        if (this->NextExit[a] <= tExit && !this->Advance(a, tExit))
        {
          this->Done = true;
        }
      }
      this->T = tExit;
      if (s1 > s0)
      {
        return seg;
      }
    }
    return std::nullopt;
  }

  /**
   * Next() of a walk over single cells (leaf level 0, mergeFull off): the same segments and the
   * same steps, found cheaper. An empty cell whose level-1 parent is not empty is left by one
   * plain step (what JumpOver(0) does: Locate's answer is unique, so the next cell's own exit
   * test settles it as Locate would), and the climb over empty parents reads the mask byte once
   * and then the coarser level's LeafCodes (levels 1 .. C-1 by their counts, C by its code)
   * instead of every count up to the top. Any other walk (a ray without a finite exit) is
   * handed to Next(); the two may be mixed on one walk.
   */
  std::optional<Segment> NextCell()
  {
    while (!this->Done)
    {
      const double tExit = std::min({ this->NextExit[0], this->NextExit[1], this->NextExit[2] });
      if (this->Level != 0 || this->MergeFull || !std::isfinite(tExit))
      {
        return this->Next();
      }
      if (!(this->T < this->TMax))
      {
        this->Done = true;
        break;
      }
      ++this->StepCount;
      const int shift = this->Tree ? this->CellShift() : -1;
      if (shift > 0)
      {
        this->JumpCells(shift);
        continue;
      }
      const std::array<std::int64_t, 3> cell = this->Index;
      // Every axis stepped here has a finite exit, so a non-zero direction: CellExit applies.
      for (int a = 0; a < 3; ++a)
      {
        if (this->NextExit[a] <= tExit && !this->AdvanceCell(a, tExit))
        {
          this->Done = true;
        }
      }
      const double s0 = this->T, s1 = tExit < this->TMax ? tExit : this->TMax;
      this->T = tExit;
      if (shift < 0 && s1 > s0)
      {
        return this->Flip ? Segment{ cell, this->FlipAt - s1, this->FlipAt - s0, s1 - s0 }
                          : Segment{ cell, s0, s1, s1 - s0 };
      }
    }
    return std::nullopt;
  }

  /// Cells (non-empty or leapt blocks) the walk has stepped through so far.
  std::uint64_t Steps() const { return this->StepCount; }

private:
  // Distance at which the ray leaves leaf index i on axis a (+inf if it never does).
  double ExitDistance(int a, std::int64_t i) const
  {
    if (this->Dir[a] > 0)
    {
      const std::int64_t b = (i + 1) << this->Level;
      return (double(b < this->CellDims[a] ? b : this->CellDims[a]) - this->Origin[a]) *
        this->InvDir[a];
    }
    if (this->Dir[a] < 0)
    {
      return (double(i << this->Level) - this->Origin[a]) * this->InvDir[a];
    }
    return this->Infinity;
  }
  bool LeafIsNonEmpty() const
  {
    if (!this->Tree)
    {
      return true;
    }
    const auto& i = this->Index;
    if (this->Codes)
    {
      return (this->Codes->At(i) & LeafCodes::NonEmpty) != 0;
    }
    return this->Level == 0 ? this->Tree->IsCellNonEmpty(i[0], i[1], i[2])
                            : this->Tree->Count(this->Level, i[0], i[1], i[2]) > 0;
  }
  // Leaves per axis (as a power of two) of the coarsest octree cell around the current leaf that
  // is empty (full = false) or fully non-empty (full = true); 0 if not even the parent is.
  int BlockShift(bool full) const
  {
    if (this->Codes)
    {
      return this->Codes->At(this->Index) & ~LeafCodes::NonEmpty;
    }
    return this->ClimbShift(full);
  }
  int ClimbShift(bool full) const;
  // For a walk over single cells: -1 if the current cell is non-empty, else BlockShift(false).
  int CellShift() const
  {
    const auto& i = this->Index;
    if (this->Codes)
    {
      const std::uint8_t code = this->Codes->At(i);
      return (code & LeafCodes::NonEmpty) ? -1 : code;
    }
    if (this->Tree->IsCellNonEmpty(i[0], i[1], i[2]))
    {
      return -1;
    }
    if (this->Tree->Count(1, i[0] >> 1, i[1] >> 1, i[2] >> 1) != 0)
    {
      return 0; // the mask byte just read
    }
    if (!this->Coarse)
    {
      return this->ClimbShift(false);
    }
    const int c = this->Coarse->LeafLevel();
    for (int level = 2; level < c; ++level)
    {
      if (this->Tree->Count(level, i[0] >> level, i[1] >> level, i[2] >> level) != 0)
      {
        return level - 1;
      }
    }
    const std::uint8_t code = this->Coarse->At({ i[0] >> c, i[1] >> c, i[2] >> c });
    return (code & LeafCodes::NonEmpty) ? c - 1 : c + code;
  }
  // ExitDistance at leaf level 0 for a non-zero direction (the bound never clamps there).
  double CellExit(int a, std::int64_t i) const
  {
    return (double(i + this->Off[a]) - this->Origin[a]) * this->InvDir[a];
  }
  // JumpOver at leaf level 0. Only Locate's starting estimates differ (its answer does not
  // depend on them): the face's neighbour for an axis that leaves through the block's face, the
  // truncated position, clamped to the block, for one that crosses cells inside it.
  void JumpCells(int shift)
  {
    const auto& idx = this->Index;
    double tExit = this->Infinity;
    std::array<std::int64_t, 3> lo, hi;
    std::array<double, 3> face;
    for (int a = 0; a < 3; ++a)
    {
      lo[a] = (idx[a] >> shift) << shift;
      hi[a] = std::min(lo[a] + (std::int64_t(1) << shift), this->Dims[a]) - 1;
      face[a] = this->Infinity;
      if (this->Dir[a] != 0)
      {
        face[a] = this->CellExit(a, this->Dir[a] > 0 ? hi[a] : lo[a]);
        tExit = std::min(tExit, face[a]);
      }
    }
    if (!std::isfinite(tExit))
    {
      this->Done = true;
      this->T = this->TMax;
      return;
    }
    for (int a = 0; a < 3; ++a)
    {
      if (this->NextExit[a] <= tExit)
      {
        const bool up = this->Dir[a] > 0;
        std::int64_t estimate = up ? hi[a] + 1 : lo[a] - 1;
        if (!(face[a] <= tExit))
        {
          const double first = up ? double(idx[a]) : double(lo[a] - 1);
          const double last = up ? double(hi[a] + 1) : double(idx[a]);
          estimate = static_cast<std::int64_t>(
            std::clamp(this->Origin[a] + tExit * this->Dir[a], first, last));
        }
        if (!this->LocateCell(a, tExit, estimate))
        {
          this->Done = true;
          break;
        }
      }
    }
    this->T = tExit;
  }
  // Locate at leaf level 0 for a non-zero direction, from an estimate inside [-1, Dims].
  bool LocateCell(int a, double t, std::int64_t i)
  {
    const std::int64_t n = this->Dims[a];
    if (this->Dir[a] > 0)
    {
      while (i < n && this->CellExit(a, i) <= t)
      {
        ++i;
      }
      while (i > 0 && this->CellExit(a, i - 1) > t)
      {
        --i;
      }
    }
    else
    {
      while (i >= 0 && this->CellExit(a, i) <= t)
      {
        --i;
      }
      while (i < n - 1 && this->CellExit(a, i + 1) > t)
      {
        ++i;
      }
    }
    this->Index[a] = i;
    const bool inside = i >= 0 && i < n;
    this->NextExit[a] = inside ? this->CellExit(a, i) : this->Infinity;
    return inside;
  }
  // Advance at leaf level 0 for a non-zero direction.
  bool AdvanceCell(int a, double t)
  {
    const std::int64_t i = this->Index[a] + this->Step[a];
    if (i < 0 || i >= this->Dims[a])
    {
      return this->Locate(a, t, i);
    }
    const double e = this->CellExit(a, i);
    if (!(e > t))
    {
      return this->Locate(a, t, i);
    }
    this->Index[a] = i;
    this->NextExit[a] = e;
    return true;
  }
  // Locate(a, t, Index[a] + Step[a]) for an axis whose exit NextExit[a] is t: the next leaf,
  // whose own exit lies beyond t unless the rounding of a degenerate ray says otherwise (then
  // Locate settles it). Locate's search from that estimate stops at once in the first case (its
  // backward test reads the exit of the leaf just left, which is t), so the result is the same.
  bool Advance(int a, double t)
  {
    const std::int64_t i = this->Index[a] + this->Step[a];
    if (i < 0 || i >= this->Dims[a])
    {
      return this->Locate(a, t, i);
    }
    const double e = this->ExitDistance(a, i);
    if (!(e > t))
    {
      return this->Locate(a, t, i);
    }
    this->Index[a] = i;
    this->NextExit[a] = e;
    return true;
  }
  // Moves to where the ray leaves the block of 2^shift leaves per axis around the current leaf.
  void JumpOver(int shift);
  // Moves the index on axis a to the cell the ray occupies just after distance t.
  // Returns false if that is outside the grid.
  bool Locate(int a, double t, std::int64_t estimate);

  const Octree* Tree;
  const LeafCodes* Codes = nullptr;  // this octree's codes of Level, or nullptr
  const LeafCodes* Coarse = nullptr; // its codes of a level above 0 (NextCell), or nullptr
  int Level = 0;
  double LeafSize = 1;                  // 2^Level
  std::array<std::int64_t, 3> CellDims; // level-0 cells
  std::array<std::int64_t, 3> Dims;     // leaves
  std::array<std::int64_t, 3> Step{};
  std::array<std::int64_t, 3> Off{}; // 1 where Step is 1: the exit boundary of leaf i is i + Off
  std::array<double, 3> Origin;
  std::array<double, 3> Dir;
  std::array<double, 3> InvDir;
  std::array<std::int64_t, 3> Index{};
  std::array<double, 3> NextExit{};
  double T;
  double TMax;
  double Infinity;
  bool Done = false;
  bool MergeFull = false;
  bool Flip = false;   // reversed: report forward distances FlipAt - s
  double FlipAt = 0.0; // the forward tMax of a reversed walk
  std::uint64_t StepCount = 0;
};

} // namespace ov
