// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file ovReference.h
 * @brief An independent float64 ground truth of the emission-absorption integral.
 *
 * Written apart from the kernel so that it cannot share the kernel's bugs: its own box clip,
 * its own trilinear interpolation and cell lookup, the transfer function evaluated exactly from
 * its nodes (no tables), and a fine, fixed substep with exact exponentials. Only the camera
 * matrix inversion (ov::Invert) is shared.
 *
 * For a ray, with extinction sigma(s) = -ln(1 - a(s)) / u for opacity a per unit distance u:
 *   T(t) = exp(-int_0^t sigma),  C = int sigma(s(t)) c(s(t)) T(t) dt,  alpha = 1 - T(end).
 * Each substep of length d treats sigma and c as constant at its midpoint and integrates
 * exactly: alpha_step = 1 - exp(-sigma d). The error is second order in d for point data; for
 * cell data the substeps are also cut at every cell face, which makes it exact. A transfer
 * function with steep pieces (a step or a narrow peak: a channel changing faster than 20 per
 * scalar range) would make point data converge only in the first order (a midpoint misplaces
 * the step by up to half a substep), so where such a piece exists every substep is also cut
 * at the cell faces and where the scalar crosses the piece's end values (found on the line
 * between the substep's end values, error O(d^2)), and a substep inside a steep piece is split
 * in 8.
 */
#pragma once

#include "ovRay.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace ovref
{

/// Scalar, r, g, b, opacity per unit distance; sorted by scalar; clamped outside.
using Node = std::array<double, 5>;

struct Scene
{
  std::array<long long, 3> dims; ///< point (or cell) counts
  std::array<double, 3> spacing, origin;
  bool cells = false;         ///< cell-centred constant voxels
  std::vector<double> values; ///< x fastest
  std::vector<Node> tf;
  double unitDistance = 1.0;
  /// Per cell (cells only): r, g, b, opacity per unit distance, not premultiplied. When set, it
  /// replaces values and tf (packed RGBA voxels).
  std::vector<std::array<double, 4>> colors;
  /// Phong shading of point data, as ov::Shading documents it: normal -grad/|grad| with the
  /// gradient by central differences of the trilinear field one voxel apart along each axis
  /// (one-sided where the box ends), lights given towards the light (normalised here), colour
  /// c * (ambient + diffuse * sum(max(n.l, 0) * light)) + specular * sum(max(n.h, 0)^power *
  /// light) clamped to [0, 1], h the unit halfway vector of the light and the direction to the
  /// eye (against the ray). A vanishing gradient lights the sample as if it faced each light.
  struct Light
  {
    ov::Vec3 direction{ 0, 0, 1 };
    std::array<double, 3> rgb{ 1, 1, 1 };
  };
  bool shade = false;
  double ambient = 0.1, diffuse = 0.7, specular = 0.2, specularPower = 10;
  std::vector<Light> lights;
};

inline std::array<double, 4> EvaluateTF(const Scene& s, double v)
{
  const auto& n = s.tf;
  if (v != v || n.empty())
  {
    return { 0, 0, 0, 0 };
  }
  if (v <= n.front()[0])
  {
    return { n.front()[1], n.front()[2], n.front()[3], n.front()[4] };
  }
  if (v >= n.back()[0])
  {
    return { n.back()[1], n.back()[2], n.back()[3], n.back()[4] };
  }
  std::size_t i = 0;
  while (i + 1 < n.size() && n[i + 1][0] < v)
  {
    ++i;
  }
  const double w = n[i + 1][0] > n[i][0] ? (v - n[i][0]) / (n[i + 1][0] - n[i][0]) : 0.0;
  std::array<double, 4> r;
  for (int c = 0; c < 4; ++c)
  {
    r[c] = n[i][1 + c] + w * (n[i + 1][1 + c] - n[i][1 + c]);
  }
  return r;
}

/// Scalar at world position p (trilinear between points, or the containing cell's value).
inline double Sample(const Scene& s, const ov::Vec3& p)
{
  double u[3];
  long long i0[3], i1[3];
  double w[3];
  for (int a = 0; a < 3; ++a)
  {
    u[a] = (p[a] - s.origin[a]) / s.spacing[a];
    const long long n = s.dims[a];
    if (s.cells)
    {
      long long c = (long long)std::floor(u[a]);
      c = c < 0 ? 0 : (c >= n ? n - 1 : c);
      i0[a] = i1[a] = c;
      w[a] = 0;
    }
    else
    {
      double x = u[a] < 0 ? 0 : (u[a] > double(n - 1) ? double(n - 1) : u[a]);
      long long c = (long long)std::floor(x);
      if (c >= n - 1)
      {
        c = n > 1 ? n - 2 : 0;
      }
      i0[a] = c;
      i1[a] = n > 1 ? c + 1 : c;
      w[a] = n > 1 ? x - double(c) : 0.0;
    }
  }
  auto at = [&](long long i, long long j, long long k)
  { return s.values[std::size_t((k * s.dims[1] + j) * s.dims[0] + i)]; };
  double r = 0;
  for (int q = 0; q < 8; ++q)
  {
    const long long i = (q & 1) ? i1[0] : i0[0], j = (q & 2) ? i1[1] : i0[1],
                    k = (q & 4) ? i1[2] : i0[2];
    const double wt =
      ((q & 1) ? w[0] : 1 - w[0]) * ((q & 2) ? w[1] : 1 - w[1]) * ((q & 4) ? w[2] : 1 - w[2]);
    if (wt != 0)
    {
      r += wt * at(i, j, k);
    }
  }
  return r;
}

/// The steep pieces [lo, hi] of the transfer function (see the file comment).
inline std::vector<std::array<double, 2>> SteepPieces(const Scene& s)
{
  std::vector<std::array<double, 2>> out;
  const auto& n = s.tf;
  if (n.size() < 2 || !s.colors.empty())
  {
    return out;
  }
  const double range = n.back()[0] - n.front()[0];
  for (std::size_t i = 0; i + 1 < n.size(); ++i)
  {
    double change = 0;
    for (int c = 1; c < 5; ++c)
    {
      change = std::max(change, std::fabs(n[i + 1][c] - n[i][c]));
    }
    const double width = n[i + 1][0] - n[i][0];
    if (change > 0 && range > 0 && change > 20 * width / range)
    {
      out.push_back({ n[i][0], n[i + 1][0] });
    }
  }
  return out;
}

/// Colour and opacity per unit distance at world position p.
inline std::array<double, 4> Classify(const Scene& s, const ov::Vec3& p)
{
  if (s.colors.empty())
  {
    return EvaluateTF(s, Sample(s, p));
  }
  long long c[3];
  for (int a = 0; a < 3; ++a)
  {
    c[a] = (long long)std::floor((p[a] - s.origin[a]) / s.spacing[a]);
    c[a] = c[a] < 0 ? 0 : (c[a] >= s.dims[a] ? s.dims[a] - 1 : c[a]);
  }
  return s.colors[std::size_t((c[2] * s.dims[1] + c[1]) * s.dims[0] + c[0])];
}

/// The gradient (scalar units per world unit) at world position p, see Scene::shade.
inline ov::Vec3 Gradient(const Scene& s, const ov::Vec3& p)
{
  ov::Vec3 g{ 0, 0, 0 };
  for (int a = 0; a < 3; ++a)
  {
    const double lo = s.origin[a], hi = s.origin[a] + double(s.dims[a] - 1) * s.spacing[a];
    ov::Vec3 pa = p, pb = p;
    pa[a] = std::max(p[a] - s.spacing[a], lo);
    pb[a] = std::min(p[a] + s.spacing[a], hi);
    if (pb[a] > pa[a])
    {
      g[a] = (Sample(s, pb) - Sample(s, pa)) / (pb[a] - pa[a]);
    }
  }
  return g;
}

/// Shades colour rgb at world position p seen along the unit ray direction dir (Scene::shade).
inline void Shade(const Scene& s, const ov::Vec3& p, const ov::Vec3& dir, double rgb[3])
{
  const ov::Vec3 g = Gradient(s, p);
  const double mag = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  const bool flat = !(mag > 0);
  const ov::Vec3 n{ flat ? 0 : -g[0] / mag, flat ? 0 : -g[1] / mag, flat ? 0 : -g[2] / mag };
  double dif[3] = { 0, 0, 0 }, spe[3] = { 0, 0, 0 };
  for (const Scene::Light& L : s.lights)
  {
    const ov::Vec3& d = L.direction;
    const double dl = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!(dl > 0))
    {
      continue;
    }
    const ov::Vec3 l{ d[0] / dl, d[1] / dl, d[2] / dl };
    const double nl = flat ? 1.0 : n[0] * l[0] + n[1] * l[1] + n[2] * l[2];
    if (nl <= 0)
    {
      continue;
    }
    double sp = 0;
    if (!flat && s.specular > 0)
    {
      const ov::Vec3 h{ l[0] - dir[0], l[1] - dir[1], l[2] - dir[2] };
      const double hl = std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
      const double nh = hl > 0 ? (n[0] * h[0] + n[1] * h[1] + n[2] * h[2]) / hl : 0.0;
      sp = nh > 0 ? std::pow(nh, s.specularPower) : 0.0;
    }
    for (int c = 0; c < 3; ++c)
    {
      dif[c] += nl * L.rgb[c];
      spe[c] += sp * L.rgb[c];
    }
  }
  for (int c = 0; c < 3; ++c)
  {
    const double v = rgb[c] * (s.ambient + s.diffuse * dif[c]) + s.specular * spe[c];
    rgb[c] = v > 0 ? (v < 1 ? v : 1) : 0;
  }
}

/// Rows [y0, y1) of the image of Render() into img (4 * width * height doubles).
inline void RenderRows(const Scene& s, const ov::Mat4& viewProj, int width, int height, double d,
  int y0, int y1, std::vector<double>& img)
{
  ov::Mat4 inv;
  if (!ov::Invert(viewProj, inv))
  {
    return;
  }
  const std::vector<std::array<double, 2>> steepPieces = SteepPieces(s);
  std::vector<double> breaks;
  for (const auto& q : steepPieces)
  {
    breaks.push_back(q[0]);
    breaks.push_back(q[1]);
  }
  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a)
  {
    const double extent = s.cells ? double(s.dims[a]) : double(s.dims[a] - 1);
    lo[a] = s.origin[a];
    hi[a] = s.origin[a] + extent * s.spacing[a];
  }
  for (int y = y0; y < y1; ++y)
  {
    for (int x = 0; x < width; ++x)
    {
      const double nx = 2.0 * (x + 0.5) / width - 1, ny = 2.0 * (y + 0.5) / height - 1;
      ov::Vec3 n, f;
      if (!ov::TransformPoint(inv, { nx, ny, -1 }, 1, n) ||
        !ov::TransformPoint(inv, { nx, ny, 1 }, 1, f))
      {
        continue;
      }
      ov::Vec3 dir{ f[0] - n[0], f[1] - n[1], f[2] - n[2] };
      const double len = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
      for (auto& c : dir)
      {
        c /= len;
      }
      // Slab clip in plain double; a ray parallel to a slab is inside if its origin is.
      double t0 = 0, t1 = len;
      bool hit = true;
      for (int a = 0; a < 3 && hit; ++a)
      {
        if (dir[a] == 0)
        {
          hit = n[a] >= lo[a] && n[a] <= hi[a];
          continue;
        }
        double ta = (lo[a] - n[a]) / dir[a], tb = (hi[a] - n[a]) / dir[a];
        if (ta > tb)
        {
          std::swap(ta, tb);
        }
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        hit = t0 < t1;
      }
      if (!hit)
      {
        continue;
      }
      double T = 1, C[3] = { 0, 0, 0 };
      // Substep boundaries: a uniform grid of about d; for cell data also every crossing of a
      // cell face (found by solving for each face plane, not by walking), so that no substep
      // straddles two voxels and each is integrated exactly.
      std::vector<double> cuts;
      const long long steps = (long long)std::ceil((t1 - t0) / d);
      for (long long k = 0; k <= steps; ++k)
      {
        cuts.push_back(t0 + (t1 - t0) * double(k) / double(steps));
      }
      // Point data with steep transfer-function pieces: also at the cell faces, where the
      // trilinear field's slope jumps, so that a crossing found on a substep's line lies
      // within O(d^2) of the true one.
      if (s.cells || !breaks.empty())
      {
        for (int a = 0; a < 3; ++a)
        {
          if (dir[a] == 0)
          {
            continue;
          }
          for (long long i = 1; i < s.dims[a]; ++i)
          {
            const double t = (s.origin[a] + double(i) * s.spacing[a] - n[a]) / dir[a];
            if (t > t0 && t < t1)
            {
              cuts.push_back(t);
            }
          }
        }
        std::sort(cuts.begin(), cuts.end());
      }
      auto integrate = [&](double ta, double tb)
      {
        const double h = tb - ta;
        if (!(h > 0))
        {
          return;
        }
        const double t = 0.5 * (ta + tb);
        const ov::Vec3 p{ n[0] + t * dir[0], n[1] + t * dir[1], n[2] + t * dir[2] };
        const auto m = Classify(s, p);
        const double a = m[3] >= 1 ? 1 : (m[3] <= 0 ? 0 : m[3]);
        if (a <= 0)
        {
          return;
        }
        const double stepAlpha = a >= 1 ? 1.0 : -std::expm1(std::log1p(-a) * h / s.unitDistance);
        double rgb[3] = { m[0], m[1], m[2] };
        if (s.shade && s.colors.empty() && !s.cells)
        {
          Shade(s, p, dir, rgb);
        }
        for (int c = 0; c < 3; ++c)
        {
          C[c] += T * stepAlpha * rgb[c];
        }
        T *= 1 - stepAlpha;
      };
      auto scalar = [&](double t) {
        return Sample(s, { n[0] + t * dir[0], n[1] + t * dir[1], n[2] + t * dir[2] });
      };
      double sa = breaks.empty() ? 0.0 : scalar(cuts.empty() ? 0.0 : cuts[0]);
      for (std::size_t k = 0; k + 1 < cuts.size() && T > 1e-9; ++k)
      {
        if (breaks.empty())
        {
          integrate(cuts[k], cuts[k + 1]);
          continue;
        }
        // Cut where the scalar crosses a steep piece's end; split substeps inside a steep piece.
        const double ta = cuts[k], tb = cuts[k + 1], sb = scalar(tb);
        double pieces[64];
        int count = 0;
        pieces[count++] = ta;
        for (double v : breaks)
        {
          if ((v - sa) * (v - sb) < 0 && count < 62)
          {
            pieces[count++] = ta + (tb - ta) * (v - sa) / (sb - sa);
          }
        }
        pieces[count++] = tb;
        std::sort(pieces, pieces + count);
        for (int q = 0; q + 1 < count; ++q)
        {
          const double pa = pieces[q], pb = pieces[q + 1];
          const double sm = sa + (sb - sa) * (0.5 * (pa + pb) - ta) / (tb - ta);
          bool steep = false;
          for (const auto& sp : steepPieces)
          {
            steep = steep || (sp[0] <= sm && sm <= sp[1]);
          }
          const int split = steep ? 8 : 1;
          for (int r = 0; r < split; ++r)
          {
            integrate(pa + (pb - pa) * r / split, pa + (pb - pa) * (r + 1) / split);
          }
        }
        sa = sb;
      }
      double* px = &img[4 * (std::size_t(y) * width + x)];
      px[0] = C[0];
      px[1] = C[1];
      px[2] = C[2];
      px[3] = 1 - T;
    }
  }
}

/// Premultiplied RGBA per pixel (row 0 at the bottom), substep `d` world units.
inline std::vector<double> Render(
  const Scene& s, const ov::Mat4& viewProj, int width, int height, double d)
{
  std::vector<double> img(4 * std::size_t(width) * height, 0.0);
  RenderRows(s, viewProj, width, height, d, 0, height, img);
  return img;
}

} // namespace ovref
