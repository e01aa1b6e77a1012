// SPDX-License-Identifier: BSD-3-Clause
// Invariants along rays and under transformations of the scene: opacity never decreases along
// a ray; the error against the float64 reference does not grow with the origin's offset or the
// spacing's scale; the long mode's million degenerate rays. Also the suite's main().
#include "ovStress.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <random>

namespace
{

bool LongFlag = false;

// Window depth of the point at eye distance s along the camera's viewing axis.
float DepthAt(const ov::Camera& cam, const ov::Vec3& eye, const ov::Vec3& look, double s)
{
  const double n = std::sqrt(look[0] * look[0] + look[1] * look[1] + look[2] * look[2]);
  const ov::Vec3 p{ eye[0] + s * look[0] / n, eye[1] + s * look[1] / n, eye[2] + s * look[2] / n };
  ov::Vec3 ndc;
  if (!ov::TransformPoint(cam.viewProjection, p, 1.0, ndc))
  {
    return 1.f;
  }
  return float(std::clamp(0.5 * ndc[2] + 0.5, 0.0, 1.0));
}

struct Sweep
{
  std::uint64_t pixels = 0;    // pixel-cut pairs compared
  std::uint64_t decreases = 0; // times the opacity fell
  double worst = 0;            // largest fall
  std::uint64_t increases = 0; // times it rose (the sweep must see the volume)
};

// Renders `s` with the opaque depth at `cuts` increasing planes across the box (then without a
// limit) and records, per pixel, how the opacity changes from one cut to the next.
Sweep CutSweep(
  const ovstress::Scene& s, std::mt19937& rng, int cameras, int cuts, ov::RenderSettings rs)
{
  Sweep out;
  ov::Octree tree;
  EXPECT_TRUE(tree.Build(s.vol.view, s.TF(), 1));
  rs = ovstress::Threads(rs);
  ov::Vec3 c;
  double diag;
  ovstress::BoxOf(s.vol.view, c, diag);
  std::uniform_real_distribution<double> U(0, 1);
  for (int q = 0; q < cameras; ++q)
  {
    const double z = 2 * U(rng) - 1, phi = 2 * M_PI * U(rng), r = std::sqrt(1 - z * z);
    const ov::Vec3 d{ r * std::cos(phi), r * std::sin(phi), z };
    const double dist = q % 3 == 0 ? 0.1 * diag : 2 * diag; // inside, or outside
    const ov::Vec3 eye{ c[0] + dist * d[0], c[1] + dist * d[1], c[2] + dist * d[2] };
    const ov::Vec3 look{ -d[0], -d[1], -d[2] };
    const ov::Vec3 target{ eye[0] + look[0], eye[1] + look[1], eye[2] + look[2] };
    const double zNear = q % 3 == 0 ? 1e-3 * diag : dist - diag;
    const bool persp = q % 2 == 0;
    ov::Camera cam = ovstress::LookCamera(eye, target, ovstress::UpFor(look), persp,
      persp ? 60.0 : 0.4 * diag, zNear, dist + diag, 8, 8);
    std::vector<float> prev(64, 0.f), limit(64);
    for (int k = 0; k <= cuts; ++k)
    {
      const double at = zNear + (dist + diag - zNear) * (k + U(rng) * 0.5) / cuts;
      std::fill(limit.begin(), limit.end(), k == cuts ? 1.f : DepthAt(cam, eye, look, at));
      cam.depthLimit = limit.data();
      ov::Image img;
      EXPECT_EQ(ov::Render(s.vol.view, tree, s.TF(), cam, rs, img).error, "");
      for (int p = 0; p < 64; ++p)
      {
        const float a = img.rgba[4 * p + 3];
        ++out.pixels;
        if (a < prev[p])
        {
          ++out.decreases;
          out.worst = std::max(out.worst, double(prev[p] - a));
        }
        out.increases += a > prev[p] ? 1 : 0;
        prev[p] = a;
      }
    }
  }
  return out;
}

} // namespace

namespace ovstress
{
bool LongMode()
{
  const char* env = std::getenv("OV_STRESS_LONG");
  return LongFlag || (env && std::strcmp(env, "0") != 0 && *env);
}
} // namespace ovstress

// Cell data is integrated exactly per cell, so the opacity of a ray cut at a later depth can
// never be lower, in front-to-back or back-to-front order, with early termination or without:
// checked bit for bit (no tolerance) on every pixel of cameras inside and outside the box.
TEST(StressMonotone, OpacityNeverDecreasesAlongCellRays)
{
  const std::array<std::int64_t, 3> d{ 9, 11, 10 };
  std::mt19937 rng(5);
  for (auto type : { ov::VoxelType::Float32, ov::VoxelType::RGBA32 })
  {
    const auto sc = ovstress::MakeScene(d, type, ov::Centering::Cell,
      [&](std::int64_t i, std::int64_t j, std::int64_t k)
      {
        const double v = ovtest::SmoothField(d)(i, j, k);
        return type == ov::VoxelType::RGBA32
          ? double(ov::PackRGBA(std::uint8_t(255 * v), 90, 200, std::uint8_t(v > 0.5 ? 60 * v : 0)))
          : v;
      },
      ovstress::Ramp(0, 1, 0.2, 0.4), { 1, 1.3, 0.8 }, { 2, 3, -1 });
    for (auto mode : { ov::CompositingMode::FrontToBack, ov::CompositingMode::BackToFront })
    {
      for (double et : { 1.0, 0.99 })
      {
        ov::RenderSettings rs;
        rs.mode = mode;
        rs.earlyTerminationOpacity = et;
        const Sweep sw = CutSweep(sc, rng, 24, 24, rs);
        EXPECT_EQ(sw.decreases, 0u)
          << ov::VoxelTypeName(type) << " mode " << int(mode) << ": worst fall " << sw.worst;
        EXPECT_GT(sw.increases, sw.pixels / 20) << "the cuts must cross the volume";
      }
    }
  }
}

// Point data with an opacity that does not depend on the value (colour does): every sample's
// opacity grows with its step length, so cutting later can never lower the opacity either.
TEST(StressMonotone, OpacityNeverDecreasesAlongPointRaysAtConstantExtinction)
{
  const std::array<std::int64_t, 3> d{ 10, 9, 11 };
  const auto sc =
    ovstress::MakeScene(d, ov::VoxelType::Float32, ov::Centering::Point, ovtest::SmoothField(d),
      { { 0, 0, 0, 1, 0.15 }, { 1, 1, 1, 0, 0.15 } }, { 1, 1, 1 }, { 0, 0, 0 });
  std::mt19937 rng(6);
  for (auto mode : { ov::CompositingMode::FrontToBack, ov::CompositingMode::BackToFront })
  {
    for (double step : { 1.0, 0.3 })
    {
      ov::RenderSettings rs;
      rs.mode = mode;
      rs.sampleDistance = step;
      rs.earlyTerminationOpacity = 1.0;
      const Sweep sw = CutSweep(sc, rng, 24, 24, rs);
      EXPECT_EQ(sw.decreases, 0u) << "mode " << int(mode) << " step " << step << ": worst fall "
                                  << sw.worst;
      EXPECT_GT(sw.increases, sw.pixels / 20);
    }
  }
}

// Point data with value-dependent opacity, growing the box one slice at a time (a prefix of the
// same array) under axis-parallel rays whose steps divide the slice spacing: each bigger box
// adds whole steps behind the old ones, so the opacity must not fall, bit for bit.
TEST(StressMonotone, OpacityNeverDecreasesAsTheBoxGrowsBehind)
{
  const std::array<std::int64_t, 3> d{ 7, 6, 24 };
  const auto full = ovstress::MakeScene(d, ov::VoxelType::Float32, ov::Centering::Point,
    ovtest::Blobs(d, 5, 2.5, 4), ovstress::Ramp(0, 1, 0.2, 0.6), { 1, 1, 1 }, { 0, 0, 0 });
  for (auto mode : { ov::CompositingMode::FrontToBack, ov::CompositingMode::BackToFront })
  {
    std::vector<float> prev;
    std::uint64_t rises = 0;
    for (std::int64_t nz = 2; nz <= d[2]; ++nz)
    {
      ovstress::Scene s = full;
      s.vol.view.dims[2] = nz; // the first nz slices: a prefix of the same memory
      // Rays along +z from below the box, entering at z = 0.
      const ov::Vec3 eye{ 3, 2.5, -10 }, target{ 3, 2.5, 0 };
      const ov::Camera cam =
        ovstress::LookCamera(eye, target, { 0, 1, 0 }, false, 2.0, 10, 60, 8, 8);
      ov::RenderSettings rs;
      rs.mode = mode;
      rs.sampleDistance = 0.25;
      rs.earlyTerminationOpacity = 1.0;
      const ov::Image img = ovstress::Render(s, cam, rs);
      ASSERT_EQ(ovstress::CheckPixels(img), "");
      if (!prev.empty())
      {
        for (int p = 0; p < 64; ++p)
        {
          ASSERT_GE(img.rgba[4 * p + 3], prev[p]) << "pixel " << p << " slices " << nz;
          rises += img.rgba[4 * p + 3] > prev[p] ? 1 : 0;
        }
      }
      prev.assign(64, 0.f);
      for (int p = 0; p < 64; ++p)
      {
        prev[p] = img.rgba[4 * p + 3];
      }
    }
    EXPECT_GT(rises, 100u);
  }
}

// Sampled point data with value-dependent opacity, cut anywhere: the midpoint rule of the
// last, partial step can fall below that of a shorter cut (it samples elsewhere). Measured and
// bounded here, as the size of that discretisation effect; it shrinks with the step.
TEST(StressMonotone, PointRaysCutAnywhereFallOnlyByTheSamplingError)
{
  const std::array<std::int64_t, 3> d{ 10, 9, 11 };
  const auto sc = ovstress::MakeScene(d, ov::VoxelType::Float32, ov::Centering::Point,
    ovtest::Blobs(d, 5, 2.0, 8), ovstress::Ramp(0, 1, 0.3, 0.8), { 1, 1, 1 }, { 0, 0, 0 });
  std::mt19937 rng(8);
  double worst[2] = { 0, 0 };
  int i = 0;
  for (double step : { 1.0, 0.25 })
  {
    ov::RenderSettings rs;
    rs.sampleDistance = step;
    rs.earlyTerminationOpacity = 1.0;
    const Sweep sw = CutSweep(sc, rng, 24, 24, rs);
    worst[i++] = sw.worst;
    std::printf("point data cut anywhere, step %.2f: %llu falls in %llu, worst %.2e\n", step,
      (unsigned long long)sw.decreases, (unsigned long long)sw.pixels, sw.worst);
  }
  // Measured: 2.5e-2 at step 1, 1.4e-3 at step 1/4 (second order: 18 times smaller).
  EXPECT_LT(worst[0], 0.04);
  EXPECT_LT(worst[1], 0.004);
}

// The same scene at origins 0 to 1e7 (the camera moved with it): the error against the
// float64 reference stays what it is at the origin. Rays are re-based at the box in double, so
// only the world position's own rounding (|origin| * 1.1e-16, i.e. 1e-9 voxel here) is left.
TEST(StressPrecision, ErrorVsReferenceDoesNotGrowWithOriginOffset)
{
  const std::array<std::int64_t, 3> d{ 16, 14, 12 };
  for (auto c : { ov::Centering::Cell, ov::Centering::Point })
  {
    double base[2] = { -1, -1 };
    for (double offset : { 0.0, 1e3, 1e5, 1e7, -1e7 })
    {
      const auto sc = ovstress::MakeScene(d, ov::VoxelType::Float32, c, ovtest::Blobs(d, 4, 3.5, 2),
        ovstress::Ramp(0, 1, 0.2, 0.6), { 1, 0.9, 1.1 }, { offset, -offset, 0.5 * offset });
      const ov::Camera cam = ovtest::OrbitCamera(sc.vol.view, 30, 25, 32, 32, true);
      ov::RenderSettings rs;
      rs.sampleDistance = 0.25;
      rs.earlyTerminationOpacity = 1;
      const ov::Image img = ovstress::CheckAll(sc, cam, rs, "origin " + std::to_string(offset));
      const auto ref = ovref::Render(
        ovstress::ToReference(sc), cam.viewProjection, cam.width, cam.height, 1.0 / 32);
      const auto [rmse, worst] = ovstress::ErrorVsReference(ref, img);
      std::printf("%s origin %9.0e: RMSE %.4f max %.4f (8-bit units)\n",
        c == ov::Centering::Cell ? "cells " : "points", offset, rmse, worst);
      if (offset == 0)
      {
        base[0] = rmse;
        base[1] = worst;
      }
      // Documented bounds: cells RMSE < 0.02, max < 0.25; points (step 1/4) RMSE < 0.1, max < 1.
      EXPECT_LT(rmse, c == ov::Centering::Cell ? 0.02 : 0.1) << offset;
      EXPECT_LT(worst, c == ov::Centering::Cell ? 0.25 : 1.0) << offset;
      // Not growing: within 10 % (+0.01) of the error at the origin.
      EXPECT_LE(rmse, 1.1 * base[0] + 0.01) << offset;
      EXPECT_LE(worst, 1.1 * base[1] + 0.01) << offset;
    }
  }
}

// Spacings from 1e-6 to 1e6 and anisotropy 1:1000, with the unit distance and step scaled
// along: the picture is scale-invariant, so the error against the reference is the same.
TEST(StressPrecision, ErrorVsReferenceIsScaleInvariant)
{
  const std::array<std::int64_t, 3> d{ 12, 10, 14 };
  for (auto c : { ov::Centering::Cell, ov::Centering::Point })
  {
    for (const std::array<double, 3>& sp : { std::array<double, 3>{ 1, 1, 1 },
           std::array<double, 3>{ 1e-6, 1e-6, 1e-6 }, std::array<double, 3>{ 1e6, 1e6, 1e6 },
           std::array<double, 3>{ 1e-3, 1, 1 }, std::array<double, 3>{ 1e-6, 1e-3, 1e-3 } })
    {
      const double unit = std::min({ sp[0], sp[1], sp[2] });
      const auto sc = ovstress::MakeScene(d, ov::VoxelType::Float32, c, ovtest::Blobs(d, 4, 3.0, 6),
        ovstress::Ramp(0, 1, 0.2, 0.6), sp, { 3 * sp[0], -2 * sp[1], sp[2] }, unit);
      // Anisotropic boxes are thin along x: look at them mostly from that side.
      const bool thin = sp[0] < sp[1];
      const ov::Camera cam = ovtest::OrbitCamera(sc.vol.view, thin ? 70 : 35, 20, 24, 24, true);
      ov::RenderSettings rs;
      rs.sampleDistance = 0.25 * unit;
      rs.earlyTerminationOpacity = 1;
      const std::string what = "spacing " + std::to_string(sp[0]) + "," + std::to_string(sp[1]);
      const ov::Image img = ovstress::CheckAll(sc, cam, rs, what);
      EXPECT_GT(ovtest::MaxAlpha(img), 0.1) << what;
      const auto ref = ovref::Render(
        ovstress::ToReference(sc), cam.viewProjection, cam.width, cam.height, unit / 32);
      const auto [rmse, worst] = ovstress::ErrorVsReference(ref, img);
      std::printf("%s spacing (%g, %g, %g): RMSE %.4f max %.4f\n",
        c == ov::Centering::Cell ? "cells " : "points", sp[0], sp[1], sp[2], rmse, worst);
      EXPECT_LT(rmse, c == ov::Centering::Cell ? 0.02 : 0.15) << what;
      EXPECT_LT(worst, c == ov::Centering::Cell ? 0.25 : 1.5) << what;
    }
  }
}

// Thread counts on a mid-size frame of every awkward setting at once: bit-identical.
TEST(StressThreads, BitIdenticalAcrossThreadCounts)
{
  const std::array<std::int64_t, 3> d{ 33, 17, 9 };
  const auto sc = ovstress::MakeScene(d, ov::VoxelType::Float32, ov::Centering::Point,
    ovtest::Blobs(d, 6, 3.0, 12), ovstress::Ramp(0, 1, 0.2, 0.7), { 1e-6, 1e-3, 1e-6 },
    { 1e7, -1e7, 3 });
  std::mt19937 rng(21);
  for (int q = 0; q < 12; ++q)
  {
    const ov::Camera cam = ovstress::RandomCamera(rng, sc.vol.view, 37, 29);
    for (auto mode : { ov::CompositingMode::FrontToBack, ov::CompositingMode::BackToFront,
           ov::CompositingMode::FirstHit })
    {
      ov::RenderSettings rs;
      rs.mode = mode;
      rs.sampleDistance = 0.5e-6;
      rs.tileSize = 3;
      rs.numberOfThreads = 1;
      const ov::Image one = ovstress::Render(sc, cam, rs);
      for (int t : { 2, 3, 7 })
      {
        rs.numberOfThreads = t;
        const ov::Image many = ovstress::Render(sc, cam, rs);
        EXPECT_TRUE(many.rgba == one.rgba && many.depth == one.depth)
          << "camera " << q << " mode " << int(mode) << " threads " << t;
      }
    }
  }
}

// The long mode's workload, also run (small) in CI: degenerate cameras (lattice-aligned
// orthographic views, corner-aimed centre rays, inside/far random cameras) on degenerate
// shapes, every pixel checked. In long mode: at least 10^6 rays cast.
TEST(StressLong, DegenerateRays)
{
  const std::uint64_t target = ovstress::LongMode() ? 1000000 : 20000;
  const auto start = std::chrono::steady_clock::now();
  std::uint64_t rays = 0, pixels = 0, renders = 0, failures = 0;
  std::mt19937 rng(99);
  const std::array<std::int64_t, 3> shapes[] = { { 1, 1, 1 }, { 1, 16, 16 }, { 16, 1, 1 },
    { 4096, 2, 2 }, { 31, 17, 5 } };
  int s = 0;
  while (rays < target && failures < 5)
  {
    const auto& dims = shapes[s % 5];
    const auto c = (s / 5) % 2 == 0 ? ov::Centering::Cell : ov::Centering::Point;
    ++s;
    const auto sc = ovstress::MakeScene(dims, ov::VoxelType::Float32, c, ovtest::SmoothField(dims),
      ovstress::Ramp(0, 1, 0.1, 0.5), { 1, 1, 1 }, { -3, 1e7, 0.5 });
    ov::Octree tree;
    ASSERT_TRUE(tree.Build(sc.vol.view, &sc.tf));
    for (int q = 0; q < 40 && rays < target; ++q)
    {
      ov::Camera cam;
      if (q % 4 == 0)
      {
        cam = ovstress::LatticeCamera(sc.vol.view, q / 4 % 3, 1, q % 8 == 0);
      }
      else
      {
        cam = ovstress::RandomCamera(rng, sc.vol.view, 64, 64);
      }
      for (auto mode : { ov::CompositingMode::FrontToBack, ov::CompositingMode::BackToFront,
             ov::CompositingMode::FirstHit })
      {
        ov::RenderSettings rs;
        rs.mode = mode;
        rs.sampleDistance = 0.5;
        ov::Image img;
        const ov::FrameStats st = ov::Render(sc.vol.view, tree, &sc.tf, cam, rs, img);
        ASSERT_EQ(st.error, "");
        rays += st.raysCast;
        pixels += std::uint64_t(img.width) * std::uint64_t(img.height);
        ++renders;
        const std::string bad = ovstress::CheckPixels(img);
        if (!bad.empty())
        {
          ++failures;
          ADD_FAILURE() << "shape " << dims[0] << "x" << dims[1] << "x" << dims[2] << ": " << bad;
        }
      }
    }
  }
  const double secs =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("degenerate rays: %llu rays cast (%llu pixels, %llu frames) in %.1f s, "
              "%llu frames with a bad pixel\n",
    (unsigned long long)rays, (unsigned long long)pixels, (unsigned long long)renders, secs,
    (unsigned long long)failures);
  EXPECT_GE(rays, target);
}

int main(int argc, char** argv)
{
  for (int i = 1; i < argc; ++i)
  {
    if (std::strcmp(argv[i], "--long") == 0)
    {
      LongFlag = true;
    }
  }
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
