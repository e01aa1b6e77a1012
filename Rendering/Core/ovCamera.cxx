// SPDX-License-Identifier: BSD-3-Clause
#include "ovCamera.h"

#include <cmath>

namespace ov
{

namespace
{
Vec3 Sub(const Vec3& a, const Vec3& b)
{
  return { a[0] - b[0], a[1] - b[1], a[2] - b[2] };
}
Vec3 Cross(const Vec3& a, const Vec3& b)
{
  return { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
}
double Dot(const Vec3& a, const Vec3& b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
Vec3 Normalized(const Vec3& a)
{
  const double n = std::sqrt(Dot(a, a));
  return n > 0 ? Vec3{ a[0] / n, a[1] / n, a[2] / n } : a;
}
} // namespace

//------------------------------------------------------------------------------
Mat4 Multiply(const Mat4& a, const Mat4& b)
{
  Mat4 r{};
  for (int i = 0; i < 4; ++i)
  {
    for (int j = 0; j < 4; ++j)
    {
      double s = 0;
      for (int k = 0; k < 4; ++k)
      {
        s += a[4 * i + k] * b[4 * k + j];
      }
      r[4 * i + j] = s;
    }
  }
  return r;
}

//------------------------------------------------------------------------------
Mat4 LookAt(const Vec3& eye, const Vec3& target, const Vec3& up)
{
  const Vec3 f = Normalized(Sub(target, eye));
  const Vec3 s = Normalized(Cross(f, up));
  const Vec3 u = Cross(s, f);
  return { s[0], s[1], s[2], -Dot(s, eye), u[0], u[1], u[2], -Dot(u, eye), -f[0], -f[1], -f[2],
    Dot(f, eye), 0, 0, 0, 1 };
}

//------------------------------------------------------------------------------
Mat4 Perspective(double fovyDegrees, double aspect, double zNear, double zFar)
{
  const double f = 1.0 / std::tan(fovyDegrees * M_PI / 360.0);
  return { f / aspect, 0, 0, 0, 0, f, 0, 0, 0, 0, (zFar + zNear) / (zNear - zFar),
    2 * zFar * zNear / (zNear - zFar), 0, 0, -1, 0 };
}

//------------------------------------------------------------------------------
Mat4 Orthographic(double parallelScale, double aspect, double zNear, double zFar)
{
  const double h = parallelScale, w = parallelScale * aspect;
  return { 1 / w, 0, 0, 0, 0, 1 / h, 0, 0, 0, 0, -2 / (zFar - zNear),
    -(zFar + zNear) / (zFar - zNear), 0, 0, 0, 1 };
}

} // namespace ov
