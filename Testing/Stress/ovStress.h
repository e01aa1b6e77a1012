// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file ovStress.h
 * @brief Helpers of the numerical stress suite: pixel invariants, self-comparisons (octree
 * on/off, front-to-back/back-to-front, thread counts), the float64 reference and cameras.
 */
#pragma once

#include "ovReference.h"

#include "ovCamera.h"
#include "ovOctree.h"
#include "ovRenderer.h"
#include "ovTestScenes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace ovstress
{

/// True when the suite runs in its long mode (`--long` or OV_STRESS_LONG=1): more rays.
bool LongMode();

/// A scene: a volume with its transfer function (and the nodes the reference evaluates).
struct Scene
{
  ovtest::OwnedVolume vol;
  ov::TransferFunction tf;
  std::vector<ovref::Node> nodes;
  double unitDistance = 1.0;
  bool Packed() const { return ov::IsPackedRGBA(this->vol.view.type); }
  const ov::TransferFunction* TF() const { return this->Packed() ? nullptr : &this->tf; }
};

inline Scene MakeScene(std::array<std::int64_t, 3> dims, ov::VoxelType type, ov::Centering c,
  const ovtest::ValueFn& fn, const std::vector<ovref::Node>& nodes, std::array<double, 3> spacing,
  std::array<double, 3> origin, double unitDistance = 1.0, int resolution = 4096)
{
  Scene s;
  s.vol = ovtest::MakeVolume(dims, type, c, fn, spacing, origin);
  s.nodes = nodes;
  s.unitDistance = unitDistance;
  if (!nodes.empty())
  {
    std::vector<ov::TransferFunction::Node> tn(nodes.begin(), nodes.end());
    s.tf = ov::TransferFunction::FromNodes(tn, resolution, unitDistance);
  }
  return s;
}

/// Colour ramp, transparent below `threshold` of [lo, hi], opacity up to `opacity` at hi.
inline std::vector<ovref::Node> Ramp(double lo, double hi, double threshold, double opacity)
{
  const double t = lo + threshold * (hi - lo);
  return { { lo, 0.1, 0.2, 0.9, 0 }, { t, 0.2, 0.5, 1.0, 0 },
    { 0.5 * (t + hi), 1.0, 0.8, 0.2, 0.5 * opacity }, { hi, 1.0, 0.2, 0.1, opacity } };
}

/// The scene as the reference sees it: every voxel as the double the kernel reads.
inline ovref::Scene ToReference(const Scene& s)
{
  ovref::Scene r;
  const ov::Volume& v = s.vol.view;
  r.dims = { v.dims[0], v.dims[1], v.dims[2] };
  r.spacing = v.spacing;
  r.origin = v.origin;
  r.cells = v.centering == ov::Centering::Cell;
  r.tf = s.nodes;
  r.unitDistance = s.unitDistance;
  for (std::int64_t k = 0; k < v.dims[2]; ++k)
    for (std::int64_t j = 0; j < v.dims[1]; ++j)
      for (std::int64_t i = 0; i < v.dims[0]; ++i)
        r.values.push_back(ov::ValueAt(v, i, j, k));
  return r;
}

/// Thread count of the suite's renders when a case names none: its frames are tiny, and an
/// OpenMP team per tiny frame costs more than the frame (a lot more on a loaded CI machine).
/// Thread counts are compared explicitly (CheckAll, StressThreads).
inline ov::RenderSettings Threads(ov::RenderSettings rs)
{
  rs.numberOfThreads = rs.numberOfThreads > 0 ? rs.numberOfThreads : 1;
  return rs;
}

/// Renders with a freshly built octree; checks that the kernel accepted the input.
inline ov::Image Render(const Scene& s, const ov::Camera& cam, const ov::RenderSettings& rs,
  ov::FrameStats* statsOut = nullptr)
{
  ov::Octree tree;
  EXPECT_TRUE(tree.Build(s.vol.view, s.TF(), 1));
  ov::Image img;
  const ov::FrameStats st = ov::Render(s.vol.view, tree, s.TF(), cam, Threads(rs), img);
  EXPECT_EQ(st.error, "");
  if (statsOut)
  {
    *statsOut = st;
  }
  return img;
}

/// The first pixel that breaks an invariant, described; empty if none does. Every value finite
/// and in [0,1], premultiplied colour <= alpha, depth in [0,1].
inline std::string CheckPixels(const ov::Image& img)
{
  for (std::size_t p = 0; 4 * p < img.rgba.size(); ++p)
  {
    const float* c = &img.rgba[4 * p];
    std::ostringstream why;
    for (int q = 0; q < 4; ++q)
    {
      if (!std::isfinite(c[q]) || c[q] < 0.f || c[q] > 1.f)
      {
        why << "channel " << q << " = " << c[q] << " not finite or outside [0,1]";
      }
      else if (q < 3 && c[q] > c[3])
      {
        why << "channel " << q << " = " << c[q] << " above alpha " << c[3] << " (excess "
            << c[q] - c[3] << ")";
      }
    }
    const float d = img.depth[p];
    if (!std::isfinite(d) || d < 0.f || d > 1.f)
    {
      why << "depth " << d;
    }
    if (!why.str().empty())
    {
      return "pixel " + std::to_string(p % std::size_t(img.width)) + "," +
        std::to_string(p / std::size_t(img.width)) + ": " + why.str();
    }
  }
  return std::string();
}

/// Largest channel difference between two images.
inline double MaxDiff(const ov::Image& a, const ov::Image& b)
{
  return ovtest::MaxDifference(a, b);
}

/**
 * Every self-consistency check on one scene and camera: the invariants in each mode; octree on
 * equal to octree off bit for bit (each mode); back-to-front within `btfTolerance` of
 * front-to-back (early termination off); optionally one and three threads bit-identical.
 * Returns the front-to-back image (early termination off). `what` names the case in failures.
 */
inline ov::Image CheckAll(const Scene& s, const ov::Camera& cam, ov::RenderSettings rs,
  const std::string& what, bool threads = false, double btfTolerance = 2e-5)
{
  ov::Octree tree;
  EXPECT_TRUE(tree.Build(s.vol.view, s.TF(), 1)) << what;
  rs = Threads(rs);
  ov::Image ftb;
  for (auto mode : { ov::CompositingMode::FrontToBack, ov::CompositingMode::BackToFront,
         ov::CompositingMode::FirstHit })
  {
    rs.mode = mode;
    rs.earlyTerminationOpacity = 1.0;
    rs.useOctree = true;
    ov::Image on, off;
    EXPECT_EQ(ov::Render(s.vol.view, tree, s.TF(), cam, rs, on).error, "") << what;
    rs.useOctree = false;
    EXPECT_EQ(ov::Render(s.vol.view, tree, s.TF(), cam, rs, off).error, "") << what;
    const std::string bad = CheckPixels(on);
    EXPECT_EQ(bad, "") << what << " mode " << int(mode);
    EXPECT_TRUE(on.rgba == off.rgba && on.depth == off.depth)
      << what << " mode " << int(mode) << ": octree on != off, max diff " << MaxDiff(on, off);
    if (mode == ov::CompositingMode::FrontToBack)
    {
      ftb = on;
    }
    else if (mode == ov::CompositingMode::BackToFront)
    {
      EXPECT_LE(MaxDiff(on, ftb), btfTolerance) << what << ": back-to-front != front-to-back";
    }
    if (threads)
    {
      rs.useOctree = true;
      rs.tileSize = 4;
      ov::Image t1, t3;
      rs.numberOfThreads = 1;
      ov::Render(s.vol.view, tree, s.TF(), cam, rs, t1);
      rs.numberOfThreads = 3;
      ov::Render(s.vol.view, tree, s.TF(), cam, rs, t3);
      rs.numberOfThreads = 1;
      rs.tileSize = 16;
      EXPECT_TRUE(
        t1.rgba == on.rgba && t3.rgba == on.rgba && t1.depth == on.depth && t3.depth == on.depth)
        << what << " mode " << int(mode) << ": thread counts differ";
    }
  }
  rs.mode = ov::CompositingMode::FrontToBack;
  rs.earlyTerminationOpacity = 0.99;
  rs.useOctree = true;
  ov::Image et;
  ov::Render(s.vol.view, tree, s.TF(), cam, rs, et);
  EXPECT_EQ(CheckPixels(et), "") << what << " early termination";
  return ftb;
}

/// RMSE and largest error against the reference, in 8-bit units over all channels.
inline std::pair<double, double> ErrorVsReference(
  const std::vector<double>& ref, const ov::Image& img)
{
  double sum = 0, worst = 0;
  for (std::size_t i = 0; i < ref.size(); ++i)
  {
    const double e = 255.0 * std::fabs(ref[i] - double(img.rgba[i]));
    sum += e * e;
    worst = std::max(worst, e);
  }
  return { std::sqrt(sum / double(std::max<std::size_t>(ref.size(), 1))), worst };
}

/// A camera at `eye` looking at `target`; perspective with vertical field of view `fovy`
/// degrees, or parallel with half-height `fovy` (world units) when !perspective.
inline ov::Camera LookCamera(const ov::Vec3& eye, const ov::Vec3& target, const ov::Vec3& up,
  bool perspective, double fovy, double zNear, double zFar, int w, int h)
{
  ov::Camera cam;
  const double aspect = double(w) / h;
  const ov::Mat4 proj = perspective ? ov::Perspective(fovy, aspect, zNear, zFar)
                                    : ov::Orthographic(fovy, aspect, zNear, zFar);
  cam.viewProjection = ov::Multiply(proj, ov::LookAt(eye, target, up));
  cam.width = w;
  cam.height = h;
  return cam;
}

/// Centre and diagonal of a volume's box.
inline void BoxOf(const ov::Volume& v, ov::Vec3& centre, double& diag)
{
  const auto lo = v.BoundsMin(), hi = v.BoundsMax();
  diag = 0;
  for (int a = 0; a < 3; ++a)
  {
    centre[a] = 0.5 * (lo[a] + hi[a]);
    diag += (hi[a] - lo[a]) * (hi[a] - lo[a]);
  }
  diag = std::sqrt(diag);
}

/// Up vector not parallel to the viewing direction d.
inline ov::Vec3 UpFor(const ov::Vec3& d)
{
  return std::fabs(d[1]) > 0.9 * std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
    ? ov::Vec3{ 1, 0, 0 }
    : ov::Vec3{ 0, 1, 0 };
}

/**
 * A random camera around (or inside) the volume: direction uniform on the sphere or, one time in
 * three, along an axis; distance from inside the box to 1e6 box diagonals; perspective or
 * parallel; the near plane sometimes inside the box. The box stays in view.
 */
inline ov::Camera RandomCamera(std::mt19937& rng, const ov::Volume& v, int w, int h)
{
  ov::Vec3 c;
  double diag;
  BoxOf(v, c, diag);
  diag = std::max(diag, std::max({ v.spacing[0], v.spacing[1], v.spacing[2] })); // 1x1x1 points
  std::uniform_real_distribution<double> U(0, 1);
  ov::Vec3 d;
  if (U(rng) < 1.0 / 3)
  {
    d = { 0, 0, 0 };
    d[std::size_t(rng() % 3)] = rng() % 2 ? 1.0 : -1.0;
  }
  else
  {
    const double z = 2 * U(rng) - 1, phi = 2 * M_PI * U(rng), r = std::sqrt(1 - z * z);
    d = { r * std::cos(phi), r * std::sin(phi), z };
  }
  const double distances[] = { 0.0, 0.2, 0.45, 0.8, 1.5, 3.0, 1e3, 1e6 };
  const double dist = distances[rng() % 8] * diag;
  const bool perspective = rng() % 3 != 0;
  ov::Vec3 target = c;
  if (dist < 0.5 * diag)
  {
    // Inside: look at a random point of the box, from its centre region.
    for (int a = 0; a < 3; ++a)
    {
      target[a] = c[a] + (U(rng) - 0.5) * 0.5 * diag;
    }
  }
  const ov::Vec3 eye{ target[0] + dist * d[0], target[1] + dist * d[1], target[2] + dist * d[2] };
  const ov::Vec3 dir{ target[0] - eye[0], target[1] - eye[1], target[2] - eye[2] };
  const ov::Vec3 look = dist > 0 ? dir : ov::Vec3{ -d[0], -d[1], -d[2] };
  const ov::Vec3 tgt = dist > 0 ? target : ov::Vec3{ eye[0] - d[0], eye[1] - d[1], eye[2] - d[2] };
  double zNear = std::max(dist - diag, 1e-3 * diag);
  if (rng() % 4 == 0)
  {
    zNear = dist * U(rng) + 1e-3 * diag; // the near plane may cut the box
  }
  const double zFar = dist + 2 * diag;
  const double fovy = perspective
    ? (dist > 2 * diag ? 2 * std::atan(0.7 * diag / dist) * 180 / M_PI : 30 + 60 * U(rng))
    : 0.3 * diag + 0.5 * diag * U(rng);
  return LookCamera(eye, tgt, UpFor(look), perspective, fovy, zNear, zFar, w, h);
}

/// Orthographic camera looking along -axis (axis 0, 1 or 2) at the box, whose pixel centres sit
/// on the lattice lines of the grid (so rays run along cell edges and in face planes),
/// `margin` lattice lines beyond the box on each side. For cell-centred or point-centred grids.
inline ov::Camera LatticeCamera(const ov::Volume& v, int axis, int margin, bool flip = false)
{
  const auto lo = v.BoundsMin(), hi = v.BoundsMax();
  const auto e = v.GridExtent();
  const int u = (axis + 1) % 3, w = (axis + 2) % 3;
  const int nu = int(e[u]) + 1 + 2 * margin, nw = int(e[w]) + 1 + 2 * margin;
  ov::Vec3 centre{ 0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2]) };
  // Pixel px centre at lo[u] + (px - margin) * spacing[u].
  centre[u] = lo[u] + (0.5 * (nu - 1) - margin) * v.spacing[u];
  centre[w] = lo[w] + (0.5 * (nw - 1) - margin) * v.spacing[w];
  ov::Vec3 eye = centre;
  const double depth = hi[axis] - lo[axis];
  eye[axis] = flip ? lo[axis] - depth - 1 : hi[axis] + depth + 1;
  ov::Vec3 up{ 0, 0, 0 };
  up[w] = 1;
  // LookAt gives screen x = cross(f, up); choose the view so that x runs along +u or -u.
  ov::Camera cam;
  const double halfH = 0.5 * nw * v.spacing[w];
  const double halfW = 0.5 * nu * v.spacing[u];
  const ov::Mat4 view = ov::LookAt(eye, centre, up);
  cam.viewProjection =
    ov::Multiply(ov::Orthographic(halfH, halfW / halfH, 0.5, 2 * depth + 4), view);
  cam.width = nu;
  cam.height = nw;
  return cam;
}

} // namespace ovstress
