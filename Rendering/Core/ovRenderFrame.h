// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file ovRenderFrame.h
 * @brief What every ray of a frame shares (Frame), and one ray in grid coordinates (GridRay).
 *
 * Internal to the kernel: ovRenderer.cxx fills a Frame once per ov::Render call; the walker
 * (ovWalker.h), the classifiers (ovClassify.h) and the compositors (ovCompositors.h) read it.
 */
#pragma once

#include "ovOctree.h"
#include "ovRenderer.h"
#include "ovTransferFunction.h"
#include "ovTraversal.h"
#include "ovVolume.h"

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

// The per-sample helpers must inline into the ray loop; GCC's heuristics stop short of that.
#if defined(__GNUC__) || defined(__clang__)
#define OV_HOT inline __attribute__((always_inline))
#else
#define OV_HOT inline
#endif

namespace ov
{

/// The SIMD path's per-frame tables (ovFastPath.cxx): the step table in single precision, one
/// array per channel (A: opacity of a whole step, O: opacity per unit distance), each holding the
/// pair (entry i, entry i + 1) at [2i], [2i + 1] so that one 64-bit load reads both.
struct FastTables
{
  std::vector<float> R, G, B, A, O;
  // A holds the pairs for steps of h, then (with Frame::FineSteps) of h / 2, h / 4, 2 h, 4 h.
  std::int32_t PairsPerStep = 0;
  float Min = 0, Scale = 0, Last = 0;
  int LastPair = 0;
};

struct Frame
{
  const Volume* Vol = nullptr;
  const Octree* Tree = nullptr; // nullptr: walk every cell
  const TransferFunction* TF = nullptr;
  RenderSettings Settings;
  Mat4 ViewProj{};
  Mat4 InvViewProj{};
  int Width = 0, Height = 0;
  const float* DepthLimit = nullptr;
  Vec3 InvSpacing{};
  double MinSpacing = 1.0;
  Vec3 Extent{};
  std::array<std::int64_t, 3> CellDims{};
  /// Scalar classification for steps of Settings.sampleDistance (TransferFunction::Steps).
  StepTable Steps;
  double UnitDistance = 1;
  /// Independent components (TransferFunction::HasComponents): the step table of each
  /// component's function (its own unit distance) and its weight; empty otherwise.
  std::vector<StepTable> ComponentSteps;
  std::vector<float> ComponentWeights;
  /// The 2-D transfer function in use (Settings.transfer2D where it applies), or nullptr.
  const Transfer2D* T2D = nullptr;
  int LeafLevel = 0; // octree level of the segments for point data
  /// The octree's LeafCodes of LeafLevel (empty where the level has too many leaves): the point
  /// walks' CellIterators read them instead of climbing the pyramid.
  LeafCodes Leaves;
  // Packed RGBA: ln(1 - alpha/255) / voxelUnitDistance per alpha byte.
  std::array<double, 256> LogTransmit{};
  // Clip planes and cropping planes in grid coordinates.
  std::vector<ClipPlane> GridPlanes;
  std::array<double, 6> GridCrop{};
  Vec3 GridAnchorLo{ 0, 0, 0 }, GridAnchorHi{ 0, 0, 0 };
  // The piece box in grid coordinates, and which of its faces a neighbouring piece continues.
  bool Piece = false;
  Vec3 GridPieceLo{ 0, 0, 0 }, GridPieceHi{ 0, 0, 0 };
  std::array<bool, 6> PieceFaceShared{};
  // Shading and gradient opacity.
  bool NeedGradient = false;
  struct PreparedLight
  {
    Vec3 dir;
    float rgb[3];
  };
  std::vector<PreparedLight> Lights;
  std::vector<float> GradientTable;
  double GradientScale = 0;
  double FlatGradient = 0;
  // The SIMD single-precision path (Settings.precision Auto and FastPathApplies).
  bool UseFast = false;
  FastTables Fast;
  // Rays that meet nothing: Covered[py * Width + px] is 0 for a pixel whose ray crosses no
  // non-empty octree block, TileCovered[tile] is 0 for a tile without such a pixel (all null:
  // every pixel is cast). CoverBlocks (ovRenderer.cxx) projects the blocks into CoverRects, each
  // listed under every row of tiles it reaches (CoverRowRects[CoverRowStart[ty] ..
  // CoverRowStart[ty + 1]]); the arrays are left unset and each tile's task fills its own pixels
  // and its own flag before casting them (CoverTile, in the frame's one parallel pass: the pointers
  // are const, what they point to is written per tile).
  struct CoverRect
  {
    int x0, y0, x1, y1;
    float zNear, zFar;
  };
  std::vector<CoverRect> CoverRects;
  std::vector<std::int32_t> CoverRowStart, CoverRowRects;
  std::unique_ptr<std::uint8_t[]> Covered;
  std::unique_ptr<std::uint8_t[]> TileCovered;
  // Per covered pixel: the smallest and largest clip-space depth z/w of the blocks covering it.
  std::unique_ptr<float[]> CoverNear, CoverFar;
  bool PixelCovered(int px, int py) const
  {
    return !this->Covered || this->Covered[std::size_t(py) * this->Width + px];
  }
  // Adaptive steps of pre-integrated point data (ovSegmentWalk.h): per block of 2^StepLevel
  // cells the log2 of its step relative to Settings.sampleDistance, EmptyBlock where the block
  // is empty; empty vector: fixed steps.
  static constexpr signed char EmptyBlock = -128;
  std::vector<signed char> BlockShift;
  // Shortened steps of point sampling on the SIMD path (ovFastPath.cxx): per block of
  // 2^StepLevel cells the number of samples (1, 2 or 4) a nominal step takes there, each a
  // step of sampleDistance / that number; lengthened steps: -2 or -4 where 2 or 4 consecutive
  // whole steps whose samples all lie in such blocks merge into one sample of 2 or 4 steps'
  // length; 1 in empty blocks. Empty: every step nominal.
  std::vector<std::int32_t> FineSteps;
  std::array<std::int64_t, 3> BlockDims{ 0, 0, 0 };
  int StepLevel = 0;
  // A piece of a larger volume with shortened steps from the whole's figures (a step field of the
  // whole's blocks, StepField::BuildPart): FineSteps covers the whole's blocks and the piece's
  // cell 0 is the whole's cell BlockOffset. The piece's own octree does not align with those
  // blocks, so its runs of samples are widened by FineWiden (world units, half a nominal step) on
  // either side: a sample whose parts reach a non-empty cell is never skipped. 0 otherwise.
  std::array<std::int32_t, 3> BlockOffset{ 0, 0, 0 };
  double FineWiden = 0;
  // Cells the blocks of FineSteps cover (the whole's in a piece): a step's cell, offset by
  // BlockOffset, is clamped to them, so a lengthened group's step beyond the piece finds the
  // whole's block.
  std::array<std::int32_t, 3> BlockCells{ 0, 0, 0 };
};

/// A ray in grid coordinates, clipped to the box and re-based to its entry point.
struct GridRay
{
  std::array<double, 3> o; ///< entry point
  std::array<double, 3> d; ///< direction per unit of world distance
  double tEntry;           ///< world distance from the near plane to the entry
  double length;           ///< world length inside the box
  Vec3 toEye;              ///< unit direction towards the eye, data coordinates
  double anchor;           ///< where the sample grid starts (<= 0: at or before the entry)
  /// The stretch [walkFrom, walkTo] of [0, length] outside which the ray meets only empty
  /// octree blocks (from the rasterised blocks, CoverBlocks): the traversal starts and ends
  /// there; sample positions stay on the grid of the whole ray.
  double walkFrom = 0.0;
  double walkTo = 0.0;
  // Piece faces shared with a neighbouring piece: a stretch starting at pieceStart or ending at
  // pieceEnd (exactly) takes whole steps there, limited by freeStart / freeEnd, the ends the ray
  // would have without the piece box. -inf / +inf: no such face.
  double pieceStart = -std::numeric_limits<double>::infinity();
  double pieceEnd = std::numeric_limits<double>::infinity();
  double freeStart = 0;
  double freeEnd = 0;
  // Where the anchor box ends along the ray (the opaque depth included; the box's own end without
  // sampleAnchor), and the stretch the whole dataset's ray has (that box and the clip planes): a
  // piece's lengthened steps (ovFastPath.cxx) treat the whole's first and last steps, which are
  // partial there, as the whole volume does.
  double anchorEnd = 0;
  double wholeStart = 0;
  double wholeEnd = 0;

  std::array<double, 3> At(double t) const
  {
    return { this->o[0] + t * this->d[0], this->o[1] + t * this->d[1],
      this->o[2] + t * this->d[2] };
  }
};

/// Work counters of one ray.
struct RayCounters
{
  std::uint64_t samples = 0;  ///< samples taken (point data) or cells composited
  std::uint64_t segments = 0; ///< non-empty cells or blocks handed out by the traversal
  std::uint64_t steps = 0;    ///< traversal steps
};

} // namespace ov
