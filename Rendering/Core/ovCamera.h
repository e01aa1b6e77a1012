// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file ovCamera.h
 * @brief OpenGL-convention view and projection matrices, for callers without a VTK camera
 * (tests, benchmarks, the default scene). Clip-space z spans [-1, 1], as in vtkCamera.
 */
#pragma once

#include "ovRay.h"

namespace ov
{

/// a * b (row-major).
Mat4 Multiply(const Mat4& a, const Mat4& b);

/// World -> eye: the eye at `eye`, looking at `target`, with `up` roughly up.
Mat4 LookAt(const Vec3& eye, const Vec3& target, const Vec3& up);

/// Eye -> clip, perspective: vertical field of view in degrees, width/height aspect.
Mat4 Perspective(double fovyDegrees, double aspect, double zNear, double zFar);

/// Eye -> clip, parallel: half the visible height is `parallelScale` (vtkCamera's meaning).
Mat4 Orthographic(double parallelScale, double aspect, double zNear, double zFar);

} // namespace ov
