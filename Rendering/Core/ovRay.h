// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file ovRay.h
 * @brief Rays: generation from an inverse view-projection matrix, and robust box clipping.
 */
#pragma once

#include <array>

namespace ov
{

using Vec3 = std::array<double, 3>;
/// Row-major 4x4 matrix: out_i = sum_j m[4*i+j] * in_j.
using Mat4 = std::array<double, 16>;

/// Inverse of a 4x4 matrix; returns false (and leaves `out` unspecified) if it is singular.
bool Invert(const Mat4& m, Mat4& out);

/// Applies m to (p, w) and divides by the resulting w. Returns false if that w is 0 or not finite.
bool TransformPoint(const Mat4& m, const Vec3& p, double w, Vec3& out);

/**
 * Clips the ray o + t*d, t in [tMin, tMax], to the closed box [lo, hi]. Axis-parallel rays are
 * handled by IEEE infinities (1/0); a ray lying in a face plane counts as inside. The far
 * distance is widened by 1 + 2*gamma(3) (Ize, "Robust BVH Ray Traversal") so that no ray slips
 * through an edge or corner by rounding. Returns false if the ray misses.
 */
bool ClipRay(
  const Vec3& o, const Vec3& d, const Vec3& lo, const Vec3& hi, double& tMin, double& tMax);

} // namespace ov
