// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file ovStepField.h
 * @brief Per-block figures of point data from which adaptive steps are chosen.
 *
 * Pre-integration (ovPreIntegration.h) takes the scalar as linear between two samples; its error
 * is then the data's departure from that line, delta <= h^2 |s''| / 8 for a step h, turned into
 * optical depth by how fast the classification changes there (PreIntegration::Sensitivity).
 * Per block of 2^Level cells this structure keeps, from the data alone (built when the data
 * changes):
 * - the value range of the block's points (its cells' corners), and
 * - its curvature: the largest absolute second difference of the points in the block, along each
 *   axis (the jumps of the trilinear field's slope at cell faces) and across each pair of axes
 *   (the twist of the trilinear field inside a cell), in scalar units per voxel^2.
 * - its slope: the largest absolute first difference of neighbouring points in the block along
 *   each axis (scalar units per voxel), how fast a ray can cross the block's values.
 * StepFor() combines them with the transfer function's sensitivity into a step for the block:
 * the nominal step times 2^m, m in [-2, 2], from the block's error figure
 *   e = Sensitivity(range) * 3 curvature / 8 * spacing_min
 * (optical depth per voxel of path at steps of one voxel; the error grows with the square of
 * the step): long steps where the classification is constant or linear over the block's values
 * or the data is nearly linear, short ones where both curve. Everything depends on the data and
 * the transfer function only, never on the ray, the octree or the thread, so the images stay
 * deterministic.
 *
 * Point sampling (no pre-integration) errs where the classification changes fast along the ray
 * (Bergner et al. 2006: the rate a sample needs is the transfer function's frequency times the
 * data's): FineShiftFor() shortens the step of a block, to the nominal step times 2^m with m in
 * [MinShift, 0], while the block's point-sampling figure
 *   p = Sensitivity(range) * slope * h^2 / spacing_min      (h the step in world units)
 * (the change of optical depth per step across one step) is over PointTolerance. The SIMD path
 * (ovFastPath.cxx) takes 2^-m samples of a nominal step's length / 2^-m in such blocks.
 * CoarseShiftFor() lengthens them the other way, to the nominal step times 2^m with m in
 * [0, MaxShift], while p * 4^m stays under CoarsePointTolerance: blocks whose values map to a
 * constant piece of the transfer function (p = 0) or that the data crosses slowly; the SIMD path
 * merges 2 or 4 consecutive whole steps whose samples all lie in such blocks into one sample at
 * their centre.
 */
#pragma once

#include "ovPreIntegration.h"
#include "ovVolume.h"

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

namespace ov
{

class StepField
{
public:
  /// Blocks of 2^Level cells per axis (the octree's level 3).
  static constexpr int Level = 3;
  /// Steps grow (m > 0) while the block's figure times the square of the step they would be
  /// (in voxels) stays under CoarseTolerance, and shrink (m < 0) while the figure times 4^m is
  /// over FineTolerance (relative to the nominal step, so SampleDistance scales them too);
  /// elsewhere the nominal step holds. Measured (README, Accuracy): the 256^3 dense field has
  /// figures near 3e-6 (4-voxel steps cost it 0.01/255), a 40^3 smooth field 3e-4 (steps of 4
  /// would cost 0.13/255, 8 cost 0.7), the blobs 0.006, the 256^3 shell 0.01-0.4 (1 voxel:
  /// 0.22/255) and the 64^3 shell 10-50 (a quarter voxel: 0.19/255).
  static constexpr double CoarseTolerance() { return 0.002; }
  static constexpr double FineTolerance() { return 0.4; }
  /// Steps range over nominal * 2^[MinShift, MaxShift].
  static constexpr int MinShift = -2;
  static constexpr int MaxShift = 2;

  /// Point sampling: steps are shortened while the block's figure p (see the file comment) is
  /// over PointTolerance. Measured (benchmark.py, 256^3 into 512^2, sample distance 1, RMSE in
  /// 8-bit units, samples against fixed half-voxel steps): tolerance 0.2: shell 0.22, MRI 0.16;
  /// 0.3: shell 0.26 (0.78x the samples), MRI 0.19 (1.06x); 0.5: shell 0.27 (0.75x), MRI 0.20
  /// (0.81x); 1: shell 0.66, MRI 0.33 (the fixed one-voxel steps' 0.68 and 0.58). Chosen 0.4:
  /// shell 0.27 (0.76x), MRI 0.20 (0.86x), with a margin to the 0.3 target on both.
  static constexpr double PointTolerance() { return 0.4; }
  /// Point sampling: steps are lengthened to 2^m nominal steps while p * 4^m (the figure at the
  /// step they would be) stays under CoarsePointTolerance. Measured (benchmark.py, 256^3 into
  /// 512^2, one view): 0.05 merges 4 steps in nearly every block of the dense field (sample
  /// distance 1: 9.1M samples instead of 33.7M at the same 0.259/255 RMSE) and none at sample
  /// distance 1 on the blobs, shell and MRI, whose visible blocks have p of 0.03-5; 0.2 cut the
  /// blobs' samples at distance 1 by 9 % for 0.067 -> 0.075 and the MRI's at 0.5 by 11 % for
  /// 0.170 -> 0.172. Chosen 0.05: no error change measured on the benchmark.
  static constexpr double CoarsePointTolerance() { return 0.05; }

  /// Computes the figures of a point-data volume (parallel, `threads` 0 = all); false (and not
  /// built) for cell data or packed voxels, which need no steps.
  bool Build(const Volume& volume, int threads = 0);
  /// Lazy figures: Allocate() sizes the field for `volume` (false, as Build, where no steps are
  /// needed) without computing a block; Ensure() then computes every block that `needed(i, j, k)`
  /// (block coordinates; called in parallel, so thread-safe) asks for and that is not computed
  /// yet, and returns how many it computed. A computed block's figures equal Build()'s bit for
  /// bit (the row passes of a sub-box read the same points), whatever the threads or the order
  /// of the calls. The mapper asks for the blocks its octree marks non-empty (the only ones a
  /// ray takes a step figure from) after each build, re-derivation or voxel edit.
  bool Allocate(const Volume& volume);
  std::int64_t Ensure(const Volume& volume,
    const std::function<bool(std::int64_t, std::int64_t, std::int64_t)>& needed, int threads = 0);
  /// Whether block b's figures are computed; every block after Build().
  bool Has(std::size_t b) const { return this->Done[b] != 0; }
  /// Whether every block's figures are computed.
  bool IsComplete() const { return this->IsBuilt() && this->Missing == 0; }
  /// Recomputes (computes, for a lazy field) the blocks that voxels in `box` (i0, i1, j0, j1, k0,
  /// k1, point indices, inclusive) take part in, after those voxels changed. O(box + blocks around
  /// it).
  void Update(const Volume& volume, const std::array<std::int64_t, 6>& box, int threads = 0);
  void Clear();

  /// Pieces of a larger volume (MPI ranks, multiblock leaves) with figures equal to the whole
  /// volume's: BuildPart() sizes the field for the WHOLE volume of `wholeCells` cells (its 8^3
  /// blocks on the whole's grid) and computes, for every block that the points of `piece` (whose
  /// point 0 is the whole's point `offset`) take part in, the figures of those of the block's
  /// terms whose points all lie in the piece (a term reaching beyond the piece is left to the
  /// neighbour that holds it). The figures are minima and maxima, so Combine() of every piece's
  /// field (or an all-reduce of PackForMax() with MAX, UnpackMax()) gives exactly Build() of the
  /// whole volume wherever each term lies whole in some piece: pieces sharing their face points
  /// plus one ghost layer on each shared face. False (and not built) where Allocate() would be
  /// false or the piece does not fit the whole.
  bool BuildPart(const Volume& piece, const std::array<std::int64_t, 3>& offset,
    const std::array<std::int64_t, 3>& wholeCells, int threads = 0);
  /// Folds another field of the same block grid into this one (minimum of the minima, maximum of
  /// the rest); false (unchanged) if the grids differ.
  bool Combine(const StepField& other);
  /// The figures as one array that an element-wise maximum combines (minus the minima, then the
  /// maxima, curvatures and slopes; a block not computed holds the maximum's identity), and back.
  /// UnpackMax() needs a field of the same grid (BuildPart) and an array of 4 values per block.
  std::vector<float> PackForMax() const;
  bool UnpackMax(const std::vector<float>& packed);

  bool IsBuilt() const { return !this->Lo.empty(); }
  /// True for a field made by BuildPart() (and combined): only such a field gives pieces
  /// (RenderSettings::sampleAnchor) shortened steps; with another one they keep fixed steps, as
  /// every piece of an MPI dataset must decide alike.
  bool ForPieces() const { return this->Pieces; }
  /// Cells of the volume the field's blocks cover (the whole volume's for BuildPart()).
  const std::array<std::int64_t, 3>& CellDims() const { return this->Cells; }
  /// True if built for a volume of these cells.
  bool Matches(const Volume& volume) const;

  const std::array<std::int64_t, 3>& BlockDims() const { return this->Blocks; }
  std::size_t Index(std::int64_t i, std::int64_t j, std::int64_t k) const
  {
    return std::size_t((k * this->Blocks[1] + j) * this->Blocks[0] + i);
  }
  float Min(std::size_t b) const { return this->Lo[b]; }
  float Max(std::size_t b) const { return this->Hi[b]; }
  float Curvature(std::size_t b) const { return this->Curv[b]; }
  float Slope(std::size_t b) const { return this->Slp[b]; }

  /// log2 of the step of block b relative to the nominal step `nominal` (world units), in
  /// [MinShift, MaxShift] (see CoarseTolerance); the figure is the block's error estimate in
  /// optical depth per voxel of path at steps of one voxel (`minSpacing`: the volume's
  /// smallest spacing, the unit of SampleDistance).
  int ShiftFor(std::size_t b, const PreIntegration& pi, double nominal, double minSpacing) const;

  /// log2 of the step of block b for point sampling, relative to the nominal step `nominal`
  /// (world units), in [MinShift, 0]: shortened while the block's point-sampling figure is over
  /// PointTolerance (see the file comment). 0 for a block whose classification is constant.
  int FineShiftFor(
    std::size_t b, const PreIntegration& pi, double nominal, double minSpacing) const;

  /// log2 of the lengthened step of block b for point sampling, relative to the nominal step, in
  /// [0, MaxShift]: the largest m with p * 4^m <= CoarsePointTolerance (p the point-sampling
  /// figure, see the file comment); MaxShift where the classification is constant over the
  /// block's values. 0 wherever FineShiftFor shortens.
  int CoarseShiftFor(
    std::size_t b, const PreIntegration& pi, double nominal, double minSpacing) const;

private:
  using Need = std::function<bool(std::int64_t, std::int64_t, std::int64_t)>;
  // Sizes the field for a volume of `cells` cells, every block not computed.
  void SizeFor(const std::array<std::int64_t, 3>& cells);
  // The blocks of `blocks` (bi0, bi1, bj0, bj1, bk0, bk1), all of them without `needed`, else
  // those it asks for that are not computed yet; returns how many it computed.
  std::int64_t Compute(const Volume& volume, const std::array<std::int64_t, 6>& blocks, int threads,
    const Need* needed);
  // The figures of blocks [bi0, bi1] x [bj0, bj1] of slab bk; with `store` (a flag per block
  // of the box, row by row), only those flagged are stored and marked computed.
  template <typename Vox>
  void ComputePartSlab(const Vox& vox, const std::array<std::int64_t, 3>& offset, std::int64_t bk);
  template <typename Vox>
  void ComputeBox(const Vox& vox, std::int64_t bk, std::int64_t bi0, std::int64_t bi1,
    std::int64_t bj0, std::int64_t bj1, const unsigned char* store = nullptr);

  std::array<std::int64_t, 3> Blocks{ 0, 0, 0 };
  std::array<std::int64_t, 3> Cells{ 0, 0, 0 };
  // Stored in float, widened outwards so that the range still holds every value.
  std::vector<float> Lo, Hi, Curv, Slp;
  std::vector<unsigned char> Done; // per block: figures computed
  std::int64_t Missing = 0;        // blocks not computed
  bool Pieces = false;             // made by BuildPart()
};

} // namespace ov
