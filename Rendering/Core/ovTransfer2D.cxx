// SPDX-License-Identifier: BSD-3-Clause
#include "ovTransfer2D.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace ov
{

namespace
{

// Fractional texel position of v on an axis of n texels spanning [lo, hi], clamped to the
// outer centres: entry index i0 and weight w towards i0 + 1 (i0 + 1 < n unless n == 1).
void TexelPosition(double v, double lo, double hi, int n, int& i0, double& w)
{
  double u = hi > lo ? (v - lo) / (hi - lo) * n - 0.5 : 0.0;
  u = u > 0 ? (u < double(n - 1) ? u : double(n - 1)) : 0.0;
  i0 = std::min(int(u), std::max(n - 2, 0));
  w = n > 1 ? u - double(i0) : 0.0;
}

} // namespace

//------------------------------------------------------------------------------
std::string Transfer2D::Validate(const Volume& volume) const
{
  if (this->width < 1 || this->height < 1 ||
    this->rgba.size() != std::size_t(this->width) * std::size_t(this->height) * 4)
  {
    return "2-D transfer function: the table must hold width x height x 4 floats";
  }
  if (!(this->unitDistance > 0) || !std::isfinite(this->unitDistance))
  {
    return "2-D transfer function: unit distance must be positive";
  }
  if (!std::isfinite(this->xMin) || !std::isfinite(this->xMax) || !std::isfinite(this->yMin) ||
    !std::isfinite(this->yMax))
  {
    return "2-D transfer function: ranges must be finite";
  }
  if (volume.centering != Centering::Point || IsPackedRGBA(volume.type))
  {
    return "2-D transfer function: point data scalars only";
  }
  if (this->yAxis == YAxis::Array)
  {
    const std::string e = this->yArray.Validate();
    if (!e.empty())
    {
      return "2-D transfer function's y array: " + e;
    }
    if (this->yArray.dims != volume.dims || IsPackedRGBA(this->yArray.type))
    {
      return "2-D transfer function's y array: scalars of the volume's dimensions only";
    }
    if (this->yComponent < 0 || this->yComponent >= this->yArray.components)
    {
      return "2-D transfer function's y array: no such component";
    }
  }
  return {};
}

//------------------------------------------------------------------------------
bool Transfer2D::Lookup(double x, double y, float rgb[3], float& opacity) const
{
  if (x != x || y != y)
  {
    return false;
  }
  int i, j;
  double wx, wy;
  TexelPosition(x, this->xMin, this->xMax, this->width, i, wx);
  TexelPosition(y, this->yMin, this->yMax, this->height, j, wy);
  const int i1 = std::min(i + 1, this->width - 1), j1 = std::min(j + 1, this->height - 1);
  const float* t = this->rgba.data();
  const auto at = [&](int a, int b, int q)
  { return double(t[(std::size_t(b) * std::size_t(this->width) + std::size_t(a)) * 4 + q]); };
  double v[4];
  for (int q = 0; q < 4; ++q)
  {
    const double lo = at(i, j, q) + wx * (at(i1, j, q) - at(i, j, q));
    const double hi = at(i, j1, q) + wx * (at(i1, j1, q) - at(i, j1, q));
    const double s = lo + wy * (hi - lo);
    v[q] = s > 0 ? (s < 1 ? s : 1) : 0; // NaN -> 0
  }
  for (int q = 0; q < 3; ++q)
  {
    rgb[q] = float(v[q]);
  }
  opacity = float(v[3]);
  return true;
}

//------------------------------------------------------------------------------
TransferFunction Transfer2D::MaxOverY() const
{
  TransferFunction tf;
  const int n = std::max(this->width, 1);
  std::vector<float> op(std::size_t(n), 0.f);
  for (int j = 0; j < this->height; ++j)
  {
    for (int i = 0; i < this->width; ++i)
    {
      const float a =
        this->rgba[(std::size_t(j) * std::size_t(this->width) + std::size_t(i)) * 4 + 3];
      // Lookup clamps to [0,1] (NaN -> 0); a positive entry is what matters here.
      op[std::size_t(i)] = std::max(op[std::size_t(i)], a > 0.f ? std::min(a, 1.f) : 0.f);
    }
  }
  // Entry i on the centre of column i; beyond the outer centres TransferFunction clamps as the
  // texture does, and between centres both are linear in x, so MayBeVisible bounds Lookup.
  const double half = (this->xMax - this->xMin) / (2.0 * n);
  tf.SetTables(this->xMin + half, this->xMax - half, std::vector<float>(3 * std::size_t(n), 1.f),
    std::move(op), this->unitDistance);
  return tf;
}

//------------------------------------------------------------------------------
double Transfer2D::YArrayValue(const std::array<double, 3>& p, bool nearest) const
{
  const Volume& v = this->yArray;
  std::int64_t c[3];
  double w[3];
  for (int a = 0; a < 3; ++a)
  {
    const std::int64_t cells = std::max<std::int64_t>(v.dims[std::size_t(a)] - 1, 1);
    const double pa = std::clamp(p[std::size_t(a)], 0.0, double(cells));
    std::int64_t i = std::min(static_cast<std::int64_t>(pa), cells - 1);
    c[a] = i;
    w[a] = std::clamp(pa - double(i), 0.0, 1.0);
  }
  return DispatchVoxelType(v,
    [&](const auto* data)
    {
      const auto value = [&](std::int64_t di, std::int64_t dj, std::int64_t dk)
      {
        const std::int64_t i = std::min(c[0] + di, v.dims[0] - 1);
        const std::int64_t j = std::min(c[1] + dj, v.dims[1] - 1);
        const std::int64_t k = std::min(c[2] + dk, v.dims[2] - 1);
        return double(
          data[v.Index(i, j, k) * std::size_t(v.components) + std::size_t(this->yComponent)]);
      };
      if (nearest)
      {
        return value(w[0] >= 0.5, w[1] >= 0.5, w[2] >= 0.5);
      }
      double x[2][2];
      for (int dk = 0; dk < 2; ++dk)
      {
        for (int dj = 0; dj < 2; ++dj)
        {
          x[dk][dj] = value(0, dj, dk) + w[0] * (value(1, dj, dk) - value(0, dj, dk));
        }
      }
      const double y0 = x[0][0] + w[1] * (x[0][1] - x[0][0]);
      const double y1 = x[1][0] + w[1] * (x[1][1] - x[1][0]);
      return y0 + w[2] * (y1 - y0);
    });
}

} // namespace ov
