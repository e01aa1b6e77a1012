// SPDX-License-Identifier: BSD-3-Clause
#include "ovRay.h"

#include <cmath>
#include <limits>

namespace ov
{

//------------------------------------------------------------------------------
bool Invert(const Mat4& m, Mat4& out)
{
  // Gauss-Jordan elimination with partial pivoting, in double.
  double a[4][8];
  for (int i = 0; i < 4; ++i)
  {
    for (int j = 0; j < 4; ++j)
    {
      a[i][j] = m[4 * i + j];
      a[i][j + 4] = i == j ? 1.0 : 0.0;
    }
  }
  for (int c = 0; c < 4; ++c)
  {
    int p = c;
    for (int r = c + 1; r < 4; ++r)
    {
      if (std::fabs(a[r][c]) > std::fabs(a[p][c]))
      {
        p = r;
      }
    }
    if (!(std::fabs(a[p][c]) > 0) || !std::isfinite(a[p][c]))
    {
      return false;
    }
    if (p != c)
    {
      for (int j = 0; j < 8; ++j)
      {
        std::swap(a[p][j], a[c][j]);
      }
    }
    const double inv = 1.0 / a[c][c];
    for (int j = 0; j < 8; ++j)
    {
      a[c][j] *= inv;
    }
    for (int r = 0; r < 4; ++r)
    {
      if (r != c && a[r][c] != 0.0)
      {
        const double f = a[r][c];
        for (int j = 0; j < 8; ++j)
        {
          a[r][j] -= f * a[c][j];
        }
      }
    }
  }
  for (int i = 0; i < 4; ++i)
  {
    for (int j = 0; j < 4; ++j)
    {
      out[4 * i + j] = a[i][j + 4];
    }
  }
  return true;
}

//------------------------------------------------------------------------------
bool TransformPoint(const Mat4& m, const Vec3& p, double w, Vec3& out)
{
  double r[4];
  for (int i = 0; i < 4; ++i)
  {
    r[i] = m[4 * i] * p[0] + m[4 * i + 1] * p[1] + m[4 * i + 2] * p[2] + m[4 * i + 3] * w;
  }
  if (!(r[3] != 0.0) || !std::isfinite(r[3]))
  {
    return false;
  }
  out = { r[0] / r[3], r[1] / r[3], r[2] / r[3] };
  return std::isfinite(out[0]) && std::isfinite(out[1]) && std::isfinite(out[2]);
}

//------------------------------------------------------------------------------
bool ClipRay(
  const Vec3& o, const Vec3& d, const Vec3& lo, const Vec3& hi, double& tMin, double& tMax)
{
  constexpr double eps = std::numeric_limits<double>::epsilon() * 0.5;
  constexpr double gamma3 = 3 * eps / (1 - 3 * eps);
  double t0 = tMin, t1 = tMax;
  for (int a = 0; a < 3; ++a)
  {
    const double inv = 1.0 / d[a]; // +-inf for an axis-parallel ray
    double tNear = (lo[a] - o[a]) * inv;
    double tFar = (hi[a] - o[a]) * inv;
    if (tNear != tNear || tFar != tFar)
    {
      // 0 * inf: the ray lies in this slab's boundary plane; the closed slab contains it.
      tNear = -std::numeric_limits<double>::infinity();
      tFar = std::numeric_limits<double>::infinity();
    }
    if (tNear > tFar)
    {
      std::swap(tNear, tFar);
    }
    tFar += std::fabs(tFar) * (2 * gamma3);
    t0 = tNear > t0 ? tNear : t0;
    t1 = tFar < t1 ? tFar : t1;
    if (t0 > t1)
    {
      return false;
    }
  }
  tMin = t0;
  tMax = t1;
  return true;
}

} // namespace ov
