// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file ovLayers.h
 * @brief Per-pixel compositing of premultiplied images of disjoint pieces in visibility order.
 *
 * Pieces of a volume that do not overlap (MPI ranks' pieces, the image leaves of a multiblock
 * dataset) are cast one by one; along any ray their stretches are disjoint, so sorting each
 * pixel's contributions by the depth of their first contribution and adding them front to back
 * gives exactly the image of one cast through all of them. One function for both users: the
 * mapper's multiblock path and the MPI compositor.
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

} // namespace ov
