// SPDX-License-Identifier: BSD-3-Clause
// Pre-integrated classification and adaptive steps in the renderer (ovSegmentWalk.h): the same
// invariants as point sampling (octree on = off and every thread count bit for bit, both
// orders equal), exactness where the data is linear (any step, with clipping and cropping),
// shading and gradient opacity converging to point sampling, cell data untouched.
#include "ovOctree.h"
#include "ovRenderer.h"
#include "ovTestScenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace
{

using ovtest::MaxAlpha;
using ovtest::MaxDifference;
using ovtest::OwnedVolume;

struct Scene
{
  const char* name;
  OwnedVolume vol;
  ov::TransferFunction tf;
  ov::Octree tree;
  ov::StepField steps;
};

Scene MakeScene(const char* name, const std::array<std::int64_t, 3>& d, const ovtest::ValueFn& fn,
  const std::vector<ov::TransferFunction::Node>& nodes, double unit,
  ov::VoxelType type = ov::VoxelType::Float32)
{
  Scene s{ name,
    ovtest::MakeVolume(d, type, ov::Centering::Point, fn, { 1.0, 0.8, 1.2 }, { -3, 5, 11 }),
    ov::TransferFunction::FromNodes(nodes, 4096, unit), {}, {} };
  EXPECT_TRUE(s.tree.Build(s.vol.view, &s.tf));
  EXPECT_TRUE(s.steps.Build(s.vol.view));
  return s;
}

std::vector<ov::TransferFunction::Node> StepNodes()
{
  const double e = 1.0 / 4095, s1 = std::round(0.52 * 4095) / 4095;
  return { { 0, 0.9, 0.9, 0.9, 0 }, { s1, 0.9, 0.9, 0.9, 0 }, { s1 + e, 1.0, 0.3, 0.1, 0.6 },
    { 1, 0.1, 0.4, 1.0, 0.9 } };
}

// A thin shell (1.2 voxels), blobs with a smooth ramp, a smooth field through a sharp step, and
// the shell as uint8 with a NaN-free but clamped range (integer data, flat plateaus).
std::vector<Scene> Scenes()
{
  const std::array<std::int64_t, 3> d{ 30, 27, 24 };
  std::vector<Scene> out;
  auto shell = [](std::int64_t i, std::int64_t j, std::int64_t k)
  {
    const double r =
      std::sqrt((i - 14.5) * (i - 14.5) + (j - 13.0) * (j - 13.0) + (k - 11.5) * (k - 11.5));
    return std::exp(-(r - 9) * (r - 9) / 1.5);
  };
  out.push_back(MakeScene("shell", d, shell,
    { { 0, 0.1, 0.2, 0.9, 0 }, { 0.3, 0.2, 0.5, 1.0, 0 }, { 0.65, 1.0, 0.8, 0.2, 0.3 },
      { 1, 1.0, 0.2, 0.1, 0.6 } },
    0.5));
  out.push_back(MakeScene("blobs", d, ovtest::Blobs(d, 5, 3.5, 3),
    { { 0, 0.1, 0.2, 0.9, 0 }, { 0.4, 0.2, 0.5, 1.0, 0 }, { 0.7, 1.0, 0.8, 0.2, 0.25 },
      { 1, 1.0, 0.2, 0.1, 0.5 } },
    1.0));
  out.push_back(MakeScene("sharp step", d, ovtest::SmoothField(d), StepNodes(), 1.0));
  out.push_back(MakeScene(
    "uint8 shell", d,
    [&](std::int64_t i, std::int64_t j, std::int64_t k)
    { return std::round(200 * shell(i, j, k)); },
    { { 0, 0.1, 0.2, 0.9, 0 }, { 60, 0.2, 0.5, 1.0, 0 }, { 130, 1.0, 0.8, 0.2, 0.3 },
      { 200, 1.0, 0.2, 0.1, 0.6 } },
    0.5, ov::VoxelType::UInt8));
  return out;
}

ov::RenderSettings PreIntegrated(double step, bool adaptive, const Scene& s)
{
  ov::RenderSettings rs;
  rs.sampleDistance = step;
  rs.preIntegration = true;
  rs.adaptiveSteps = adaptive ? &s.steps : nullptr;
  return rs;
}

ov::Image Render(const Scene& s, const ov::Camera& cam, const ov::RenderSettings& rs)
{
  ov::Image img;
  EXPECT_EQ(ov::Render(s.vol.view, s.tree, &s.tf, cam, rs, img).error, "") << s.name;
  return img;
}

const ov::CompositingMode Orders[] = { ov::CompositingMode::FrontToBack,
  ov::CompositingMode::BackToFront };

} // namespace

// Skipping empty space changes no bit, with fixed and adaptive steps, in both orders and at
// every leaf level (pieces that touch only empty cells add exactly nothing).
TEST(PreIntegratedRendering, OctreeOnAndOffGiveBitIdenticalImages)
{
  for (const Scene& s : Scenes())
  {
    for (bool adaptive : { false, true })
    {
      for (auto mode : Orders)
      {
        for (int view = 0; view < 3; ++view)
        {
          const ov::Camera cam = ovtest::OrbitCamera(
            s.vol.view, 35.0 + 80 * view, 25.0 - 17 * view, 40, 36, view % 2 == 0);
          ov::RenderSettings rs = PreIntegrated(0.7, adaptive, s);
          rs.mode = mode;
          rs.useOctree = false;
          const ov::Image off = Render(s, cam, rs);
          ASSERT_GT(MaxAlpha(off), 0.2) << s.name << ": the scene must be visible";
          rs.useOctree = true;
          for (int leaf : { -1, 0, 1, 3 })
          {
            rs.leafLevel = leaf;
            const ov::Image on = Render(s, cam, rs);
            EXPECT_EQ(on.rgba, off.rgba)
              << s.name << (adaptive ? " adaptive" : " fixed") << " mode " << int(mode) << " view "
              << view << " leaf " << leaf;
            EXPECT_EQ(on.depth, off.depth) << s.name << " view " << view;
          }
        }
      }
    }
  }
}

TEST(PreIntegratedRendering, ThreadCountsGiveBitIdenticalImages)
{
  for (const Scene& s : Scenes())
  {
    for (bool adaptive : { false, true })
    {
      const ov::Camera cam = ovtest::OrbitCamera(s.vol.view, 40, 30, 48, 40, true);
      ov::RenderSettings rs = PreIntegrated(0.8, adaptive, s);
      rs.numberOfThreads = 1;
      const ov::Image one = Render(s, cam, rs);
      for (int threads : { 2, 3, 7 })
      {
        rs.numberOfThreads = threads;
        EXPECT_EQ(Render(s, cam, rs).rgba, one.rgba) << s.name << " threads " << threads;
      }
    }
  }
}

// Back to front composites the same pieces from the far end: the same image up to rounding
// (measured: at most 6e-8).
TEST(PreIntegratedRendering, BackToFrontEqualsFrontToBack)
{
  for (const Scene& s : Scenes())
  {
    for (bool adaptive : { false, true })
    {
      for (int view = 0; view < 2; ++view)
      {
        const ov::Camera cam =
          ovtest::OrbitCamera(s.vol.view, 20.0 + 130 * view, 15.0, 40, 40, view == 0);
        ov::RenderSettings rs = PreIntegrated(1.3, adaptive, s);
        rs.earlyTerminationOpacity = 1.0;
        const ov::Image ftb = Render(s, cam, rs);
        rs.mode = ov::CompositingMode::BackToFront;
        const ov::Image btf = Render(s, cam, rs);
        EXPECT_LT(MaxDifference(ftb, btf), 2e-5) << s.name << " view " << view;
      }
    }
  }
}

// Linear data is integrated exactly at any step: the scalar between samples is the line
// pre-integration assumes (and the cubic midpoint lies on it). With a clip plane and cropping
// the stretches begin and end anywhere, so the first and last pieces are partial. Step 3.7 and
// step 0.05 agree to 1e-5 (measured 2e-7); point sampling at 3.7 misses the step by up to half
// a step (differs by 0.3).
TEST(PreIntegratedRendering, LinearDataIsExactAtAnyStepInsideClippingAndCropping)
{
  const std::array<std::int64_t, 3> d{ 24, 20, 18 };
  Scene s = MakeScene(
    "ramp", d,
    [](std::int64_t i, std::int64_t j, std::int64_t k)
    { return 0.03 * i + 0.01 * j - 0.012 * k + 0.3; },
    StepNodes(), 2.0);
  const ov::Camera cam = ovtest::OrbitCamera(s.vol.view, 50, 20, 40, 36, true);
  for (int options = 0; options < 3; ++options)
  {
    ov::RenderSettings rs = PreIntegrated(0.05, false, s);
    rs.earlyTerminationOpacity = 1.0;
    if (options >= 1)
    {
      ov::ClipPlane p;
      p.normal = { 0.6, -0.3, 0.74 };
      p.offset = -(0.6 * 8 - 0.3 * 12 + 0.74 * 18);
      rs.clipPlanes.push_back(p);
    }
    if (options == 2)
    {
      rs.cropping.enabled = true;
      rs.cropping.planes = { 2, 14, 8, 16, 13, 22 };
      rs.cropping.flags = 0x7ffffff & ~(1 << 13) & ~(1 << 4); // all but the middle and one more
    }
    const ov::Image fine = Render(s, cam, rs);
    ASSERT_GT(MaxAlpha(fine), 0.2) << "options " << options;
    rs.sampleDistance = 3.7;
    const double pre = MaxDifference(fine, Render(s, cam, rs));
    rs.preIntegration = false;
    const double point = MaxDifference(fine, Render(s, cam, rs));
    std::printf("linear data, options %d: step 3.7 against 0.05, pre-integrated %.2g, point "
                "sampled %.2g\n",
      options, pre, point);
    EXPECT_LT(pre, 2e-5) << "options " << options;
    EXPECT_GT(point, 0.02) << "point sampling is not exact";
  }
}

// Shading and gradient opacity: a piece is lit with the gradient at its middle, gradient
// opacity scales its mean opacity per unit distance. Against point sampling at 1/16 voxel
// (converged), pre-integration at one voxel is closer than point sampling at one voxel
// (measured RMSE: shell 0.76 vs 1.61, blobs 0.08 vs 0.11, sharp step 0.45 vs 1.51, uint8 shell
// 2.44 vs 2.53), and halving the step halves its error (the light is taken at the middle of a
// piece whose emission may sit nearer its front: first order).
TEST(PreIntegratedRendering, ShadingAndGradientOpacityConverge)
{
  for (const Scene& s : Scenes())
  {
    const ov::Camera cam = ovtest::OrbitCamera(s.vol.view, 30, 35, 48, 48, true);
    ov::RenderSettings rs;
    rs.earlyTerminationOpacity = 1.0;
    rs.shading.enabled = true;
    rs.shading.lights.push_back({ { 0.3, 0.5, 0.8 }, { 1.f, 1.f, 1.f }, 1.f });
    rs.gradientOpacity.enabled = true;
    rs.gradientOpacity.rangeMax = 0.5;
    rs.gradientOpacity.table = { 0.2f, 1.f };
    rs.sampleDistance = 1.0 / 16;
    const ov::Image truth = Render(s, cam, rs);
    auto rmse = [&](const ov::Image& img)
    {
      double sum = 0;
      for (std::size_t i = 0; i < img.rgba.size(); ++i)
      {
        const double e = 255.0 * (img.rgba[i] - truth.rgba[i]);
        sum += e * e;
      }
      return std::sqrt(sum / double(img.rgba.size()));
    };
    rs.sampleDistance = 1.0;
    const double p1 = rmse(Render(s, cam, rs));
    rs.preIntegration = true;
    const double e1 = rmse(Render(s, cam, rs));
    rs.sampleDistance = 0.5;
    const double e2 = rmse(Render(s, cam, rs));
    std::printf("%s, shaded with gradient opacity (RMSE against point sampling at 1/16): point "
                "sampled step 1 %.3f; pre-integrated step 1 %.3f, step 0.5 %.3f\n",
      s.name, p1, e1, e2);
    EXPECT_LT(e1, 1.5 * p1 + 0.1) << s.name;
    EXPECT_LT(e2, e1) << s.name;
  }
}

// The setting changes nothing for cell data (exact per cell already) and for first hit.
TEST(PreIntegratedRendering, CellDataAndFirstHitUnchanged)
{
  const std::array<std::int64_t, 3> d{ 20, 18, 16 };
  const OwnedVolume cells = ovtest::MakeVolume(d, ov::VoxelType::Float32, ov::Centering::Cell,
    ovtest::SmoothField(d), { 1, 1, 1 }, { 0, 0, 0 });
  const ov::TransferFunction tf = ov::TransferFunction::FromNodes(StepNodes(), 4096, 1.0);
  ov::Octree tree;
  ASSERT_TRUE(tree.Build(cells.view, &tf));
  const ov::Camera cam = ovtest::OrbitCamera(cells.view, 30, 20, 32, 32, true);
  ov::RenderSettings rs;
  ov::Image a, b;
  ov::Render(cells.view, tree, &tf, cam, rs, a);
  rs.preIntegration = true;
  ov::Render(cells.view, tree, &tf, cam, rs, b);
  EXPECT_EQ(a.rgba, b.rgba);
  Scene s = Scenes()[2];
  rs = PreIntegrated(0.9, true, s);
  rs.mode = ov::CompositingMode::FirstHit;
  const ov::Image hit = Render(s, cam, rs);
  rs.preIntegration = false;
  EXPECT_EQ(Render(s, cam, rs).rgba, hit.rgba);
}
