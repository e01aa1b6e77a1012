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
 */
#pragma once

#include "ovOctree.h"

#include <array>
#include <cstdint>
#include <optional>

namespace ov
{

struct Segment
{
  std::array<std::int64_t, 3> cell;
  double t0;
  double t1;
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
   */
  CellIterator(const Octree* octree, const std::array<std::int64_t, 3>& cellDims,
    const std::array<double, 3>& origin, const std::array<double, 3>& dir, double tMin,
    double tMax);

  /// The next non-empty cell along the ray, or nothing once the ray has left the volume.
  std::optional<Segment> Next();

  /// Cells (non-empty or leapt blocks) the walk has stepped through so far.
  std::uint64_t Steps() const { return this->StepCount; }

private:
  // Distance at which the ray leaves index i on axis a (+inf if it never does).
  double ExitDistance(int a, std::int64_t i) const
  {
    return this->Dir[a] > 0 ? (double(i + 1) - this->Origin[a]) * this->InvDir[a]
                            : (this->Dir[a] < 0 ? (double(i) - this->Origin[a]) * this->InvDir[a]
                                                : this->Infinity);
  }
  // Moves the index on axis a to the cell the ray occupies just after distance t.
  // Returns false if that is outside the grid.
  bool Locate(int a, double t, std::int64_t estimate);

  const Octree* Tree;
  std::array<std::int64_t, 3> Dims;
  std::array<double, 3> Origin;
  std::array<double, 3> Dir;
  std::array<double, 3> InvDir;
  std::array<std::int64_t, 3> Index{};
  std::array<double, 3> NextExit{};
  double T;
  double TMax;
  double Infinity;
  bool Done = false;
  std::uint64_t StepCount = 0;
};

} // namespace ov
