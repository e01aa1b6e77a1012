// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file ovFastPath.h
 * @brief The SIMD single-precision sampling path for point data (Precision::Auto).
 *
 * FastPathApplies decides per frame whether float arithmetic is provably enough (see its
 * criteria) and fills Frame::Fast; CastTilesFast then casts the frame's tiles with a classifier
 * that casts a packet of rays, one per lane (Highway, dispatched at run time to the best of
 * SSE4, AVX2 and AVX-512), taking the samples the reference walker takes (one stretch per ray:
 * clip planes and an MPI piece's box narrow it, whole steps at shared piece faces) and blending
 * them by the same compositing rules; gradients (shading, gradient opacity) by central
 * differences as PointField takes them. Partial steps (a stretch's first and last sample) stay on
 * the reference classifier.
 */
#pragma once

#include "ovOctree.h"
#include "ovRenderFrame.h"
#include "ovTiles.h"

#include <vector>

namespace ov
{

/// True (and Frame::Fast prepared) if the frame can take the SIMD path.
bool FastPathApplies(Frame& f, const Octree& tree);

/// Casts the tiles with the SIMD path; false (nothing cast) if this processor has no SIMD
/// target for it.
bool CastTilesFast(
  const Frame& f, const TileGrid& g, Image& image, std::vector<FrameStats>& tileStats);

/// Name of the SIMD target CastTilesFast runs on ("AVX3", "AVX2", "SSE4"; "none").
const char* FastPathTarget();

} // namespace ov
