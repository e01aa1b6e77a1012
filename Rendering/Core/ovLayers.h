// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file ovLayers.h
 * @brief Per-pixel compositing of premultiplied images of disjoint pieces in visibility order.
 *
 * Pieces of a volume that do not overlap (MPI ranks' pieces, the image leaves of a multiblock
 * dataset) are cast one by one; along any ray their stretches are disjoint, so sorting each
 * pixel's contributions by the depth of their first contribution and adding them front to back
 * gives exactly the image of one cast through all of them. The intensity projections combine
 * instead by their per-pixel extreme scalar (SelectExtremeLayers). One function each for both
 * users: the mapper's multiblock path and the MPI compositor.
 */
#pragma once

#include <cstddef>
#include <vector>

namespace ov
{

/// One piece's image, a window of the output: pixel (x, y) of the output is pixel
/// (x - x0, y - y0) of the layer, rows from the bottom. Pixel i's premultiplied RGBA is at
/// rgba + i * rgbaStride, its window depth (of the first contribution) at depth + i * depthStride.
struct ImageLayer
{
  int x0 = 0, y0 = 0;
  int width = 0, height = 0;
  const float* rgba = nullptr;
  std::size_t rgbaStride = 4;
  const float* depth = nullptr;
  std::size_t depthStride = 1;
  int order = 0; ///< ties of depth: lower first (deterministic)
  /// Intensity projections (SelectExtremeLayers): pixel i's extreme scalar at
  /// value + i * valueStride, NaN where the piece's stretch of the ray met none.
  const double* value = nullptr;
  std::size_t valueStride = 1;
};

/**
 * Composites `layers` over a width x height image: per pixel the layers' non-empty pixels
 * (alpha > 0) in order of depth, front to back in double precision, stopping once the opacity
 * reaches terminationOpacity (> 1: never). firstOnly: the nearest contribution alone (first-hit
 * images). rgba gets 4 floats per pixel; depth (when not null) the nearest contribution's depth,
 * 1 where there is none. Rows in parallel over `threads` (0 = all).
 */
void CompositeLayers(const std::vector<ImageLayer>& layers, int width, int height,
  double terminationOpacity, bool firstOnly, int threads, std::vector<float>& rgba,
  std::vector<float>* depth);

/**
 * Combines the maximum (`maximum` true) or minimum intensity projections of disjoint pieces:
 * per pixel the layer whose value is the largest (smallest), ties to the nearer depth, then the
 * lower order, as the one ray keeps the first extreme it meets. That layer's RGBA and depth are
 * taken as they are: every piece classified its own extreme with the same tables, so they are
 * the classification of the whole ray's extreme, exactly (a transparent extreme stays
 * transparent, whatever the other pieces hold). rgba: 4 floats per pixel; depth and value (when
 * not null): the chosen layer's (1 and NaN where no layer has a value). Layers without values
 * are ignored. Rows in parallel over `threads` (0 = all).
 */
void SelectExtremeLayers(const std::vector<ImageLayer>& layers, int width, int height, bool maximum,
  int threads, std::vector<float>& rgba, std::vector<float>* depth, std::vector<double>* value);

} // namespace ov
