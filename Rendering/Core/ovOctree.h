// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file ovOctree.h
 * @brief The dense octree: a pyramid of occupancy counts over the cells of a volume.
 *
 * Level 0 is the grid of cells (see Volume::CellDims). Each next level halves every axis
 * (rounding up) until one cell remains; a cell of level L counts the non-empty level-0 cells
 * below it. Rays leap over the coarsest empty cell that contains them (see ovTraversal.h).
 *
 * "Non-empty" is decided per cell:
 * - packed RGBA voxels: alpha > 0;
 * - scalar voxels: the transfer function has opacity > 0 somewhere in the range of values the
 *   cell can produce (its eight corner values for point data, its value for cell data). Trilinear
 *   and nearest interpolation both stay inside that range, so skipping is conservative;
 * - independent components (TransferFunction::HasComponents): the same test per component,
 *   each over its own values with its own function; a cell is empty only if every component of
 *   positive weight is transparent there.
 *
 * Storage (per level-0 cell, n = number of cells):
 * - levels 0 and 1 together: one byte per level-1 cell, one bit per child (n/8 bytes); the
 *   level-1 count is that byte's population count;
 * - levels >= 2: counts of 1 byte (level 2), 2 bytes (levels 3..5) or 4 bytes, n/64 + ... bytes;
 * - scalar volumes only: the value range of every level-1 cell quantised to two bytes over the
 *   volume's value range (n/4 bytes), stored brick by brick: the level-1 cells of one coarse cell
 *   (below) lie together, so that Reclassify() reads a revisited coarse cell's codes as two
 *   short runs instead of 64 scattered rows. It lets Reclassify() decide most cells after a
 * transfer function change without reading the voxels: a block whose range is transparent is empty,
 * a block whose range lies where every table entry is visible is full; only blocks that straddle
 *   the edge of the visible part are classified from their voxels.
 * - scalar volumes only: per cell of level CoarseLevel (16^3 cells), the union of its level-1
 *   cells' range codes and a mark set by UpdateVoxel (3 bytes per 4096 cells), and a copy of the
 *   transfer function's positive-entry counts that the octree was last classified with
 *   (4 bytes per table entry). Reclassify() revisits only the coarse cells, then the level-1
 *   cells, whose range covers a table entry whose opacity became or stopped being zero: the
 *   others keep their cells' classification exactly (MayBeVisible of any interval inside them
 *   answers as before), so an edit that moves where the opacity starts touches only the blocks
 *   of values near the old and new edge.
 * In all about 0.145 bytes per cell for packed RGBA (3.6 % of 4-byte voxels) and 0.396 bytes per
 * cell for scalars (9.9 % of 4-byte voxels); MemoryBytes() reports the exact figure.
 */
#pragma once

#include "ovTransferFunction.h"
#include "ovVolume.h"

#include <array>
#include <cstdint>
#include <cstring>
#include <functional>
#include <vector>

namespace ov
{

class Octree
{
public:
  /// Builds the pyramid for `volume`; `tf` classifies scalar voxels and is ignored for packed
  /// RGBA. Runs on `threads` threads (0 = all). Returns false (and leaves the octree empty) if
  /// the volume is invalid or a scalar volume comes without a transfer function.
  /// `progress`, if given, is called on the calling thread with the fraction done (0..1), about
  /// twenty times per build, so a GUI can show a progress bar on big volumes.
  bool Build(const Volume& volume, const TransferFunction* tf, int threads = 0,
    const std::function<void(double)>& progress = {});

  /**
   * Re-derives emptiness after a transfer-function change, reusing every allocation. When the
   * new function has the range and table size of the one the octree was last classified with
   * (Build or Reclassify), only the coarse cells and then the level-1 cells whose stored value
   * range covers a table entry whose opacity changed between zero and positive are revisited,
   * and the counts above them recomputed; otherwise every level-1 cell is. A revisited cell whose
   * stored range is transparent is cleared and one visible throughout is filled without touching
   * voxel data; the others are classified exactly from the voxels. Cells UpdateVoxel() changed
   * since are always revisited. The result equals Build() with the new transfer function.
   * No-op for packed RGBA.
   */
  void Reclassify(const Volume& volume, const TransferFunction& tf, int threads = 0);

  /**
   * Updates the pyramid after the caller changed the voxel value at (i,j,k) in `volume`'s
   * memory. O(levels): re-classifies the (up to eight) cells that use the value and adjusts the
   * counts above them.
   */
  void UpdateVoxel(const Volume& volume, const TransferFunction* tf, std::int64_t i, std::int64_t j,
    std::int64_t k);

  bool IsBuilt() const { return this->NumberOfLevels() > 0; }
  void Clear();

  /// Levels including level 0; 0 when not built.
  int NumberOfLevels() const { return static_cast<int>(this->LevelDims.size()); }
  const std::array<std::int64_t, 3>& Dimensions(int level) const { return this->LevelDims[level]; }

  bool IsCellNonEmpty(std::int64_t x, std::int64_t y, std::int64_t z) const
  {
    const std::uint8_t m = this->Mask[this->MaskIndex(x >> 1, y >> 1, z >> 1)];
    return (m >> ((x & 1) | (y & 1) << 1 | (z & 1) << 2)) & 1u;
  }

  /// Non-empty level-0 cells under cell (x,y,z) of `level` (coordinates in that level).
  std::uint64_t Count(int level, std::int64_t x, std::int64_t y, std::int64_t z) const
  {
    if (level == 0)
    {
      return this->IsCellNonEmpty(x, y, z) ? 1 : 0;
    }
    if (level == 1)
    {
      return static_cast<std::uint64_t>(PopCount8(this->Mask[this->MaskIndex(x, y, z)]));
    }
    return this->Counts[level - 2].Get(LinearIndex(this->LevelDims[level], x, y, z));
  }

  std::uint64_t NumberOfNonEmptyCells() const;

  /// The range of the finite values of the scalar volume it was built for (false when not built
  /// or packed RGBA). A volume without finite values gives [0, 0].
  bool ValueRange(double& lo, double& hi) const
  {
    lo = this->ValueMin;
    hi = this->ValueMax;
    return this->IsBuilt() && !this->Packed;
  }

  /// Bytes held by the pyramid (all levels and value ranges).
  std::size_t MemoryBytes() const;

  /// The level whose cells Reclassify() judges first (16^3 level-0 cells; lower for a volume of
  /// fewer levels).
  static constexpr int CoarseLevel = 4;
  /// Level-1 cells Reclassify() revisited at its last call, and of those, read from the voxels.
  std::uint64_t LastRevisitedBlocks() const { return this->Revisited; }
  std::uint64_t LastReadBlocks() const { return this->ReadBlocks; }
  /// Whether Reclassify()'s last call made a level-0 cell non-empty that was empty before (false
  /// when it only emptied cells or changed none): only then can a cell of any level have become
  /// non-empty, so whatever was derived from the non-empty cells before (the mapper's step
  /// figures of non-empty blocks) covers them still. True if it was not built.
  bool LastReclassifyGained() const { return this->Gained; }

private:
  using ByteArray = std::vector<std::uint8_t>;
  struct CountLevel
  {
    int Width = 1; // bytes per count
    ByteArray Bytes;
    std::uint64_t Get(std::size_t i) const
    {
      const std::uint8_t* p = this->Bytes.data() + i * std::size_t(this->Width);
      if (this->Width == 1)
      {
        return *p;
      }
      if (this->Width == 2)
      {
        std::uint16_t v;
        std::memcpy(&v, p, 2);
        return v;
      }
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    void Set(std::size_t i, std::uint64_t v);
  };

  static int PopCount8(std::uint8_t m)
  {
    m = std::uint8_t(m - ((m >> 1) & 0x55u));
    m = std::uint8_t((m & 0x33u) + ((m >> 2) & 0x33u));
    return (m + (m >> 4)) & 0x0f;
  }

  std::size_t MaskIndex(std::int64_t x, std::int64_t y, std::int64_t z) const
  {
    const auto& d = this->LevelDims[1];
    return static_cast<std::size_t>((z * d[1] + y) * d[0] + x);
  }
  static std::size_t LinearIndex(
    const std::array<std::int64_t, 3>& d, std::int64_t x, std::int64_t y, std::int64_t z)
  {
    return static_cast<std::size_t>((z * d[1] + y) * d[0] + x);
  }

  void Allocate(const std::array<std::int64_t, 3>& cellDims, bool withRanges);
  // Counts of levels from..top from the level below.
  void BuildCounts(int threads, int from = 2);
  // Adds `delta` to the counts of levels 2..Coarse above level-1 cell (bx, by, bz).
  void AddToCoarseCounts(std::int64_t bx, std::int64_t by, std::int64_t bz, int delta);
  // The coarse cells' ranges (the union of their level-1 cells' codes), marks cleared.
  void BuildCoarse(int threads);
  std::size_t CoarseIndexOf(std::int64_t bx, std::int64_t by, std::int64_t bz) const
  {
    const int s = this->Coarse - 1;
    return LinearIndex(this->LevelDims[this->Coarse], bx >> s, by >> s, bz >> s);
  }
  // Where the range codes of level-1 cell (bx, by, bz) lie: brick by brick (one brick of
  // 2^(Coarse-1) cells per axis per coarse cell, x fastest inside), bricks in coarse-cell order.
  std::size_t RangeIndex(std::int64_t bx, std::int64_t by, std::int64_t bz) const
  {
    const int s = this->Coarse - 1;
    const std::int64_t m = (std::int64_t(1) << s) - 1;
    return (this->CoarseIndexOf(bx, by, bz) << (3 * s)) +
      std::size_t((((bz & m) << s | (by & m)) << s) | (bx & m));
  }
  // Remembers what `tf` makes visible, for the next Reclassify.
  void RememberClassification(const TransferFunction* tf);
  // Classifies the level-1 cell b (linear index) and, if storeRange, records its value range.
  // Sets *noValue when one of its cells has no value but NaN.
  std::uint8_t ClassifyBlock(const Volume& volume, const TransferFunction* tf, std::int64_t bx,
    std::int64_t by, std::int64_t bz, bool storeRange, bool* noValue = nullptr);
  // Build()'s streaming path for one-component scalar voxels: classifies and records the value
  // ranges of the level-1 cells of block row `row` from the volume's rows (each value read once
  // per cell row that uses it, no per-block gathers). Returns true when one of the row's cells
  // has no value but NaN.
  template <typename V>
  bool ClassifyRow(const V& vox, bool point, const TransferFunction* tf, std::int64_t row,
    const std::uint8_t* codeVisibility);
  // Integer voxels of up to 16 bits: per-value tables of what the range codes and the visibility
  // tests read for an interval that starts or ends at a value (ovOctree.cxx).
  struct ValueTables;
  // Build()'s path for such voxels: ClassifyRow's result from the volume's rows in the voxels'
  // own type and table lookups (no conversion, no per-cell floating-point test).
  template <typename V>
  void ClassifyRowInt(const V& vox, bool point, std::int64_t row, const ValueTables& t);
  // Reclassify()'s read of level-1 cell (bx, by, bz) of such voxels: ClassifyBlock's mask.
  template <typename V>
  std::uint8_t ClassifyBlockInt(const V& vox, bool point, std::int64_t bx, std::int64_t by,
    std::int64_t bz, const ValueTables& t) const;
  // TransferFunction::Visibility of every pair of quantised range codes (lo * 256 + hi), so that
  // a block's range is judged with one load; empty when the volume has too few blocks to repay
  // the 2^15 tests.
  std::vector<std::uint8_t> CodeVisibility(const TransferFunction* tf) const;
  // The window of table entries (TransferFunction::VisibilityWindow) of a range of quantised
  // codes [lo, hi] is [start[lo], end[hi]); false where the function has no window.
  bool CodeWindows(
    const TransferFunction& tf, std::uint32_t (&start)[256], std::uint32_t (&end)[256]) const;
  // The children of level-1 cell (bx, by, bz) inside the grid, as mask bits.
  std::uint8_t ChildrenInside(std::int64_t bx, std::int64_t by, std::int64_t bz) const;
  void QuantizeRange(double lo, double hi, std::uint8_t& qlo, std::uint8_t& qhi) const;
  void DequantizeRange(std::uint8_t qlo, std::uint8_t qhi, double& lo, double& hi) const;

  std::vector<std::array<std::int64_t, 3>> LevelDims; // [0] = cells
  ByteArray Mask;                                     // level-1 cells, one bit per child
  std::vector<CountLevel> Counts;                     // levels 2.. (index level-2)
  ByteArray RangeLo, RangeHi;                         // per level-1 cell (RangeIndex), scalars only
  // Per row of level-1 cells (scalars only): 1 if a cell of the row may have no value but NaN
  // (such a cell is empty whatever the transfer function, so its block's range cannot vouch for
  // it). Set by Build and UpdateVoxel, never cleared by an edit (conservative).
  std::vector<std::uint8_t> RowNoValue;
  int Coarse = 1; // CoarseLevel, or lower for small volumes (scalars only)
  std::vector<std::uint8_t> CoarseLo, CoarseHi; // per coarse cell: union of its cells' codes
  std::vector<std::uint8_t> CoarseDirty;        // per coarse cell: UpdateVoxel changed it
  // The function of the last classification (range, size, positive-entry counts); false when
  // unknown (independent components): then Reclassify revisits every cell.
  bool ClassifiedKnown = false;
  double ClassifiedMin = 0.0, ClassifiedMax = 0.0;
  std::vector<std::uint32_t> ClassifiedPrefix;
  std::uint64_t Revisited = 0, ReadBlocks = 0;
  bool Gained = false;
  double ValueMin = 0.0;
  double ValueMax = 0.0;
  double QuantInverse = 0.0; // 255 / (ValueMax - ValueMin), 0 when that is not finite and > 0
  bool Packed = false;
};

} // namespace ov
