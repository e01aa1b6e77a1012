// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file ovTransfer2D.h
 * @brief A 2-D transfer function: an RGBA table over (scalar, y), y being the gradient magnitude
 * of the scalar or a second point array, with the semantics of VTK 9.2's GPU ray cast mapper in
 * vtkVolumeProperty's TF_2D mode (which ParaView 5.11's "Volume" uses).
 *
 * The table has width x height entries, x fastest (vtkImageData's layout), 4 floats each:
 * non-premultiplied r, g, b in [0,1] and the opacity of a path of unitDistance (world units).
 * It spans [xMin, xMax] x [yMin, yMax] like a texture: entry (i, j) sits at the centre of its
 * texel, x = xMin + (i + 0.5) (xMax - xMin) / width; between centres the table is bilinear,
 * beyond the outer centres it is clamped (a GL texture with linear filtering and clamp to edge).
 *
 * The y value of a sample:
 * - YAxis::Gradient: the magnitude of the scalar's gradient (scalar units per world unit, the
 *   kernel's central differences one voxel apart, ovSampling.h);
 * - YAxis::Array: component `yComponent` of the point array `yArray` (same dimensions as the
 *   volume, any scalar voxel type, read in place), interpolated at the sample as the scalar is.
 *
 * Colour and opacity come from the table alone (the 1-D functions are not used); shading applies
 * to the table's colour with the scalar's gradient, gradient opacity does not (as in VTK). For the
 * octree the classification is MaxOverY(): the largest opacity of each column over the whole y
 * axis, a 1-D function whose interpolant bounds the bilinear table at every y, so a cell that it
 * calls empty is transparent under the 2-D function too (exact-conservative).
 */
#pragma once

#include "ovTransferFunction.h"
#include "ovVolume.h"

#include <array>
#include <string>
#include <vector>

namespace ov
{

struct Transfer2D
{
  enum class YAxis : int
  {
    Gradient,
    Array
  };

  int width = 0;
  int height = 0;
  std::vector<float> rgba; ///< width * height * 4, x fastest
  double xMin = 0.0, xMax = 1.0;
  double yMin = 0.0, yMax = 1.0;
  double unitDistance = 1.0; ///< world length over which a table opacity applies, > 0
  YAxis yAxis = YAxis::Gradient;
  Volume yArray;      ///< YAxis::Array: the second array (point data, the volume's dims)
  int yComponent = 0; ///< its component, in [0, yArray.components)

  /// Empty string when usable with `volume`, else what is wrong.
  std::string Validate(const Volume& volume) const;

  /// Bilinear colour and opacity (per unitDistance) at (x, y); false for a NaN x or y.
  bool Lookup(double x, double y, float rgb[3], float& opacity) const;

  /// The 1-D function (opacity only, white colour) whose entry i is the largest opacity of
  /// column i over all rows, laid on the columns' centres: for the octree's classification.
  TransferFunction MaxOverY() const;

  /// Component yComponent of yArray interpolated at grid position p (trilinear, or nearest).
  double YArrayValue(const std::array<double, 3>& p, bool nearest) const;
};

} // namespace ov
