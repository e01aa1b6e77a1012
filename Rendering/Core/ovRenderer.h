// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file ovRenderer.h
 * @brief Casts one ray per pixel through a volume and composites what it crosses.
 *
 * Optical model: emission-absorption. For scalar voxels the transfer function gives colour c(s)
 * and an opacity a(s) per unitDistance, i.e. an extinction -ln(1 - a)/unitDistance.
 * - Cell-centred voxels (scalars or packed RGBA) are constant over each cell, so each stretch of
 *   length L through a cell is integrated exactly: alpha = 1 - (1 - a)^(L / unitDistance).
 * - Point-centred scalars are interpolated (trilinear or nearest) and sampled at the midpoints of
 *   steps of sampleDistance laid from the ray's entry into the box; the last, partial step gets a
 *   midpoint sample and an opacity corrected for its own length, so the error is second order in
 *   the step. Full-step opacities come from a table corrected once per frame.
 * Sample positions depend only on the ray, never on the octree, so skipping empty space changes
 * no bit of the image.
 *
 * Modes: FrontToBack (early termination at earlyTerminationOpacity), BackToFront (walks from the
 * far intersection towards the eye, no early termination; equal to FrontToBack up to rounding),
 * FirstHit (colour of the first cell or sample whose uncorrected opacity is > 0 and >=
 * firstHitOpacityThreshold, written opaque, with its depth).
 *
 * Output: premultiplied RGBA floats and a window-space depth in [0,1] (the GL default depth
 * range, computed through the given view-projection) per pixel, row 0 at the bottom. Depth is
 * that of the first hit in FirstHit mode and of the first point with non-zero opacity in the
 * translucent modes; 1 where the ray contributes nothing. Pixels outside the projected box are
 * not cast at all.
 *
 * Rays start at the near plane (a camera inside the volume sees from its near plane on) and end
 * at the far plane, the box, or the optional opaque-geometry depth, whichever comes first.
 */
#pragma once

#include "ovOctree.h"
#include "ovRay.h"
#include "ovTransferFunction.h"
#include "ovVolume.h"

#include <cstdint>
#include <string>
#include <vector>

namespace ov
{

enum class CompositingMode : int
{
  FrontToBack,
  BackToFront,
  FirstHit
};

enum class Interpolation : int
{
  Linear,
  Nearest
};

struct RenderSettings
{
  CompositingMode mode = CompositingMode::FrontToBack;
  /// Step between samples of point data, world units, > 0.
  double sampleDistance = 1.0;
  /// Front-to-back stops once accumulated opacity reaches this, in (0, 1].
  double earlyTerminationOpacity = 0.99;
  /// FirstHit: minimum (uncorrected) opacity of the first cell/sample, in [0, 1].
  double firstHitOpacityThreshold = 0.0;
  /// Packed RGBA voxels: path length (world units) over which a voxel's alpha applies, > 0.
  double voxelUnitDistance = 1.0;
  Interpolation interpolation = Interpolation::Linear;
  /// Threads; 0 = all available.
  int numberOfThreads = 0;
  /// Square image tile edge in pixels; the unit of parallel work.
  int tileSize = 16;
  /// False walks every cell (the reference for the octree's correctness).
  bool useOctree = true;
  /// Octree level whose cells bound the sampled stretches of point data (0 = single cells;
  /// samples in empty cells of a non-empty block cost time but add nothing); -1 = automatic.
  int leafLevel = -1;
};

struct Camera
{
  /// World -> clip (row-major), e.g. vtkCamera::GetCompositeProjectionTransformMatrix.
  Mat4 viewProjection{ 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
  int width = 0;
  int height = 0;
  /// Optional window depth [0,1] of opaque geometry per pixel (row 0 at the bottom); rays stop
  /// there. width*height values, or nullptr.
  const float* depthLimit = nullptr;
};

struct Image
{
  int width = 0;
  int height = 0;
  std::vector<float> rgba;  ///< premultiplied, 4 per pixel
  std::vector<float> depth; ///< window depth, 1 = nothing

  void Resize(int w, int h);
};

struct FrameStats
{
  std::uint64_t raysCast = 0; ///< rays that entered the box
  std::uint64_t samples = 0;  ///< interpolated samples (point data) or cells composited
  std::uint64_t segments = 0; ///< non-empty cells handed out by the traversal
  std::uint64_t steps = 0;    ///< traversal steps (cells visited plus empty blocks leapt)
  std::int64_t tilesCast = 0;
  std::string error; ///< empty on success
};

/**
 * Renders `volume` into `image` (resized to the camera's size). `octree` must have been built for
 * this volume (and, for scalars, this transfer function); `tf` may be null for packed RGBA.
 */
FrameStats Render(const Volume& volume, const Octree& octree, const TransferFunction* tf,
  const Camera& camera, const RenderSettings& settings, Image& image);

} // namespace ov
