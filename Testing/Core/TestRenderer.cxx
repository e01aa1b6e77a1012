// SPDX-License-Identifier: BSD-3-Clause
// Compositing, sampling and the whole-frame guarantees of ov::Render.
#include "ovRenderer.h"

#include "ovCamera.h"
#include "ovOctree.h"
#include "ovTestScenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace
{

using ovtest::OwnedVolume;

struct Scene
{
  const char* name;
  OwnedVolume vol;
  ov::TransferFunction tf;
};

std::vector<Scene> Scenes()
{
  std::vector<Scene> s;
  {
    const std::array<std::int64_t, 3> d{ 23, 17, 29 };
    s.push_back({ "blobs-point-float",
      ovtest::MakeVolume(d, ov::VoxelType::Float32, ov::Centering::Point,
        ovtest::Blobs(d, 4, 4.0, 3), { 1.0, 1.5, 0.7 }, { -3, 2, 10 }),
      ovtest::RampTF(0, 1, 0.3, 0.8) });
  }
  {
    const std::array<std::int64_t, 3> d{ 20, 20, 20 };
    auto f = ovtest::SmoothField(d);
    s.push_back({ "smooth-cell-uint8",
      ovtest::MakeVolume(d, ov::VoxelType::UInt8, ov::Centering::Cell,
        [&](std::int64_t i, std::int64_t j, std::int64_t k)
        { return std::round(255 * f(i, j, k)); }),
      ovtest::RampTF(0, 255, 0.5, 0.6) });
  }
  {
    const std::array<std::int64_t, 3> d{ 19, 24, 15 };
    auto f = ovtest::Blobs(d, 6, 3.0, 9);
    auto voxel = [&](std::int64_t i, std::int64_t j, std::int64_t k)
    {
      const double v = f(i, j, k);
      if (v < 0.35)
      {
        return 0.0;
      }
      const std::uint8_t a = v > 0.8 ? 255 : std::uint8_t(255 * v * 0.5);
      return double(ov::PackRGBA(std::uint8_t(50 + 200 * v), std::uint8_t(i * 10), 90, a));
    };
    s.push_back({ "voxels-rgba32",
      ovtest::MakeVolume(d, ov::VoxelType::RGBA32, ov::Centering::Cell, voxel, { 0.5, 0.5, 0.8 }),
      ov::TransferFunction() });
    s.push_back({ "voxels-rgba64",
      ovtest::MakeVolume(d, ov::VoxelType::RGBA64, ov::Centering::Cell, voxel, { 0.5, 0.5, 0.8 }),
      ov::TransferFunction() });
  }
  return s;
}

ov::Image RenderScene(const Scene& sc, const ov::Camera& cam, ov::RenderSettings rs)
{
  const bool packed = ov::IsPackedRGBA(sc.vol.view.type);
  ov::Octree tree;
  EXPECT_TRUE(tree.Build(sc.vol.view, packed ? nullptr : &sc.tf));
  ov::Image img;
  const ov::FrameStats st = ov::Render(sc.vol.view, tree, packed ? nullptr : &sc.tf, cam, rs, img);
  EXPECT_EQ(st.error, "");
  return img;
}

const ov::CompositingMode AllModes[] = { ov::CompositingMode::FrontToBack,
  ov::CompositingMode::BackToFront, ov::CompositingMode::FirstHit };

} // namespace

using ovtest::MaxAlpha;
using ovtest::MaxDifference;
using ovtest::TopDown;

TEST(Renderer, OctreeOnAndOffGiveBitIdenticalImages)
{
  for (const Scene& sc : Scenes())
  {
    for (auto mode : AllModes)
    {
      for (int view = 0; view < 4; ++view)
      {
        const ov::Camera cam = ovtest::OrbitCamera(
          sc.vol.view, 35.0 + 80 * view, 25.0 - 17 * view, 48, 40, view % 2 == 0);
        ov::RenderSettings rs;
        rs.mode = mode;
        rs.sampleDistance = 0.6;
        rs.useOctree = false;
        const ov::Image off = RenderScene(sc, cam, rs);
        ASSERT_GT(MaxAlpha(off), 0.2) << sc.name << ": the scene must be visible";
        rs.useOctree = true;
        for (int leaf : { -1, 0, 1, 3 })
        {
          rs.leafLevel = leaf;
          const ov::Image on = RenderScene(sc, cam, rs);
          EXPECT_EQ(on.rgba, off.rgba)
            << sc.name << " mode " << int(mode) << " view " << view << " leaf level " << leaf;
          EXPECT_EQ(on.depth, off.depth) << sc.name << " mode " << int(mode) << " view " << view;
        }
      }
    }
  }
}

TEST(Renderer, ThreadCountsGiveBitIdenticalImages)
{
  for (const Scene& sc : Scenes())
  {
    const ov::Camera cam = ovtest::OrbitCamera(sc.vol.view, 20, 30, 61, 47, true);
    // Unlit, and shaded with gradient opacity (both on the SIMD path for point scalars).
    for (bool lit : { false, true })
    {
      ov::RenderSettings rs;
      rs.tileSize = 8;
      rs.shading.enabled = rs.gradientOpacity.enabled = lit;
      rs.shading.lights.push_back({ { 0.3, 0.5, 1 }, { 1, 0.9, 0.8 }, 1 });
      rs.gradientOpacity.rangeMax = 0.2;
      rs.gradientOpacity.table = { 0.2f, 1.f };
      rs.numberOfThreads = 1;
      const ov::Image ref = RenderScene(sc, cam, rs);
      for (int threads : { 2, 3, 8 })
      {
        rs.numberOfThreads = threads;
        const ov::Image img = RenderScene(sc, cam, rs);
        EXPECT_EQ(img.rgba, ref.rgba) << sc.name << " threads " << threads << " lit " << lit;
        EXPECT_EQ(img.depth, ref.depth) << sc.name << " threads " << threads << " lit " << lit;
      }
    }
  }
}

// The image is cleared tile by tile in the frame's one parallel pass (CoverTile): a frame drawn
// over an old image of the same size, pixels outside the tile grid and other parts' tiles
// included, equals one drawn into a new image.
TEST(Renderer, FrameOverAnOldImageEqualsAFreshOne)
{
  for (const Scene& sc : Scenes())
  {
    // Far away: the box covers the middle of the image only, so the grid leaves pixels outside.
    const ov::Camera cam = ovtest::OrbitCamera(sc.vol.view, 35, 25, 70, 53, true, 3.0);
    for (bool octree : { true, false })
    {
      for (int parts : { 1, 2 })
      {
        ov::RenderSettings rs;
        rs.tileSize = 8;
        rs.useOctree = octree;
        rs.imageParts = parts;
        rs.imagePart = parts - 1;
        const ov::Image fresh = RenderScene(sc, cam, rs);
        ASSERT_GT(MaxAlpha(fresh), 0.05) << sc.name;
        ASSERT_EQ(fresh.rgba[0], 0.f) << sc.name << ": the corner must be outside the box";
        for (int threads : { 1, 3 })
        {
          rs.numberOfThreads = threads;
          const bool packed = ov::IsPackedRGBA(sc.vol.view.type);
          ov::Octree tree;
          ASSERT_TRUE(tree.Build(sc.vol.view, packed ? nullptr : &sc.tf));
          ov::Image old;
          old.Resize(cam.width, cam.height);
          std::fill(old.rgba.begin(), old.rgba.end(), 0.5f);
          std::fill(old.depth.begin(), old.depth.end(), 0.25f);
          const ov::FrameStats st =
            ov::Render(sc.vol.view, tree, packed ? nullptr : &sc.tf, cam, rs, old);
          ASSERT_TRUE(st.error.empty()) << st.error;
          EXPECT_EQ(old.rgba, fresh.rgba)
            << sc.name << " octree " << octree << " parts " << parts << " threads " << threads;
          EXPECT_EQ(old.depth, fresh.depth)
            << sc.name << " octree " << octree << " parts " << parts << " threads " << threads;
        }
      }
    }
  }
}

TEST(Renderer, BackToFrontEqualsFrontToBack)
{
  for (const Scene& sc : Scenes())
  {
    for (bool perspective : { true, false })
    {
      const ov::Camera cam = ovtest::OrbitCamera(sc.vol.view, 130, -40, 40, 40, perspective);
      ov::RenderSettings rs;
      rs.earlyTerminationOpacity = 1.0;
      rs.sampleDistance = 0.45;
      const ov::Image ftb = RenderScene(sc, cam, rs);
      rs.mode = ov::CompositingMode::BackToFront;
      const ov::Image btf = RenderScene(sc, cam, rs);
      ASSERT_GT(MaxAlpha(ftb), 0.2);
      EXPECT_LT(MaxDifference(ftb, btf), 2e-5) << sc.name;
      // The depth of the first contribution is the same point from either side.
      for (std::size_t p = 0; p < ftb.depth.size(); ++p)
      {
        EXPECT_NEAR(ftb.depth[p], btf.depth[p], 1e-5) << sc.name << " pixel " << p;
      }
    }
  }
}

TEST(Renderer, EarlyTerminationStopsAtTheThreshold)
{
  const Scene sc = std::move(Scenes()[0]);
  const ov::Camera cam = ovtest::OrbitCamera(sc.vol.view, 10, 10, 32, 32, true);
  ov::RenderSettings rs;
  rs.earlyTerminationOpacity = 0.5;
  const ov::Image img = RenderScene(sc, cam, rs);
  rs.earlyTerminationOpacity = 1.0;
  const ov::Image full = RenderScene(sc, cam, rs);
  for (std::size_t p = 3; p < img.rgba.size(); p += 4)
  {
    EXPECT_LE(img.rgba[p], full.rgba[p] + 1e-6f);
    if (full.rgba[p] > 0.6f)
    {
      EXPECT_GE(img.rgba[p], 0.5f);
      EXPECT_LT(img.rgba[p], full.rgba[p]);
    }
  }
}

// A constant slab of thickness L: alpha = 1 - (1 - a)^(L/u) = 1 - exp(-sigma L), for cell data
// (integrated per cell) and point data (sampled, with the partial last step), any step size.
TEST(Renderer, ConstantSlabMatchesBeerLambert)
{
  const double sigma = 0.37, unit = 2.0;
  const double a = 1 - std::exp(-sigma * unit);
  for (auto centering : { ov::Centering::Cell, ov::Centering::Point })
  {
    const OwnedVolume vol = ovtest::MakeVolume({ 6, 5, 9 }, ov::VoxelType::Float32, centering,
      [](std::int64_t, std::int64_t, std::int64_t) { return 0.5; }, { 1.0, 1.0, 0.75 },
      { 4, -2, 1e3 });
    const ov::TransferFunction tf = ov::TransferFunction::FromNodes(
      { { 0, 0.2, 0.4, 0.8, a }, { 1, 0.2, 0.4, 0.8, a } }, 64, unit);
    ov::Octree tree;
    ASSERT_TRUE(tree.Build(vol.view, &tf));
    const double L = vol.view.GridExtent()[2] * vol.view.spacing[2];
    for (double h : { 1.0, 0.3, 0.77 })
    {
      ov::RenderSettings rs;
      rs.sampleDistance = h;
      rs.earlyTerminationOpacity = 1.0;
      ov::Image img;
      const ov::Camera cam = TopDown(vol.view, 16, 16, 1.5);
      ASSERT_EQ(ov::Render(vol.view, tree, &tf, cam, rs, img).error, "");
      const std::size_t centre = 8 * 16 + 8;
      const double expected = 1 - std::exp(-sigma * L);
      EXPECT_NEAR(img.rgba[4 * centre + 3], expected, 2e-6) << "h " << h;
      EXPECT_NEAR(img.rgba[4 * centre + 2], 0.8 * expected, 2e-6);
    }
  }
}

TEST(Renderer, SingleVoxel)
{
  const std::uint32_t word = ov::PackRGBA(255, 128, 0, 100);
  const OwnedVolume vol =
    ovtest::MakeVolume({ 5, 5, 5 }, ov::VoxelType::RGBA32, ov::Centering::Cell,
      [&](std::int64_t i, std::int64_t j, std::int64_t k)
      { return (i == 2 && j == 2 && k == 2) ? double(word) : 0.0; });
  ov::Octree tree;
  ASSERT_TRUE(tree.Build(vol.view, nullptr));
  EXPECT_EQ(tree.NumberOfNonEmptyCells(), 1u);
  ov::RenderSettings rs;
  rs.voxelUnitDistance = 0.5;
  // 10 x 10 pixels over the 5 x 5 face: pixels 4 and 5 see voxel column 2.
  const ov::Camera cam = TopDown(vol.view, 10, 10, 2.5);
  for (auto mode : AllModes)
  {
    rs.mode = mode;
    ov::Image img;
    ASSERT_EQ(ov::Render(vol.view, tree, nullptr, cam, rs, img).error, "");
    const double a = 100 / 255.0;
    const double expected =
      mode == ov::CompositingMode::FirstHit ? 1.0 : 1 - std::pow(1 - a, 1.0 / 0.5);
    for (int y = 0; y < 10; ++y)
    {
      for (int x = 0; x < 10; ++x)
      {
        const float* p = &img.rgba[4 * std::size_t(y * 10 + x)];
        const bool inside = (x == 4 || x == 5) && (y == 4 || y == 5);
        EXPECT_NEAR(p[3], inside ? expected : 0.0, 1e-6) << x << "," << y;
        EXPECT_NEAR(p[0], inside ? expected : 0.0, 1e-6);
        EXPECT_NEAR(p[1], inside ? expected * 128 / 255.0 : 0.0, 1e-6);
        EXPECT_EQ(p[2], 0.f);
      }
    }
  }
}

// First-hit depth is the window depth of the analytic entry into the top face of an opaque
// block, computed here by intersecting each pixel's ray with the plane z = zmax.
TEST(Renderer, FirstHitDepthIsTheBoxEntry)
{
  const OwnedVolume vol =
    ovtest::MakeVolume({ 8, 8, 4 }, ov::VoxelType::RGBA32, ov::Centering::Cell,
      [](std::int64_t, std::int64_t, std::int64_t) { return double(ov::PackRGBA(9, 9, 9, 255)); },
      { 0.5, 0.5, 0.5 }, { 100, 200, -50 });
  ov::Octree tree;
  ASSERT_TRUE(tree.Build(vol.view, nullptr));
  const auto lo = vol.view.BoundsMin(), hi = vol.view.BoundsMax();
  const ov::Vec3 c{ 0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), hi[2] };
  ov::Camera cam;
  cam.width = 32;
  cam.height = 24;
  cam.viewProjection = ov::Multiply(ov::Perspective(40, 32.0 / 24, 2, 20),
    ov::LookAt({ c[0] + 0.3, c[1] - 0.2, c[2] + 6 }, c, { 0, 1, 0 }));
  ov::RenderSettings rs;
  rs.mode = ov::CompositingMode::FirstHit;
  ov::Image img;
  ASSERT_EQ(ov::Render(vol.view, tree, nullptr, cam, rs, img).error, "");
  ov::Mat4 inv;
  ASSERT_TRUE(ov::Invert(cam.viewProjection, inv));
  int hits = 0;
  for (int y = 0; y < cam.height; ++y)
  {
    for (int x = 0; x < cam.width; ++x)
    {
      const double nx = 2 * (x + 0.5) / cam.width - 1, ny = 2 * (y + 0.5) / cam.height - 1;
      ov::Vec3 n, f;
      ov::TransformPoint(inv, { nx, ny, -1 }, 1, n);
      ov::TransformPoint(inv, { nx, ny, 1 }, 1, f);
      const double s = (hi[2] - n[2]) / (f[2] - n[2]);
      const ov::Vec3 p{ n[0] + s * (f[0] - n[0]), n[1] + s * (f[1] - n[1]), hi[2] };
      const bool inside =
        p[0] > lo[0] + 1e-9 && p[0] < hi[0] - 1e-9 && p[1] > lo[1] + 1e-9 && p[1] < hi[1] - 1e-9;
      const std::size_t idx = std::size_t(y * cam.width + x);
      if (!inside)
      {
        continue;
      }
      ov::Vec3 ndc;
      ov::TransformPoint(cam.viewProjection, p, 1, ndc);
      EXPECT_NEAR(img.depth[idx], 0.5 * ndc[2] + 0.5, 1e-6) << x << "," << y;
      EXPECT_EQ(img.rgba[4 * idx + 3], 1.f);
      ++hits;
    }
  }
  EXPECT_GT(hits, 100);
}

TEST(Renderer, AllScalarTypesGiveTheSameImage)
{
  const std::array<std::int64_t, 3> d{ 14, 11, 9 };
  auto f = ovtest::Blobs(d, 3, 3.0, 21);
  auto values = [&](std::int64_t i, std::int64_t j, std::int64_t k)
  { return std::round(100 * f(i, j, k)); };
  const ov::TransferFunction tf = ovtest::RampTF(0, 100, 0.2, 0.7);
  for (auto centering : { ov::Centering::Point, ov::Centering::Cell })
  {
    const OwnedVolume ref = ovtest::MakeVolume(d, ov::VoxelType::Float32, centering, values);
    const ov::Camera cam = ovtest::OrbitCamera(ref.view, 60, 20, 40, 30, true);
    const ov::Image refImg = RenderScene({ "ref", ref, tf }, cam, {});
    ASSERT_GT(MaxAlpha(refImg), 0.3);
    for (auto type : { ov::VoxelType::UInt8, ov::VoxelType::Int8, ov::VoxelType::UInt16,
           ov::VoxelType::Int16, ov::VoxelType::Int32, ov::VoxelType::Float64 })
    {
      const OwnedVolume vol = ovtest::MakeVolume(d, type, centering, values);
      const ov::Image img = RenderScene({ "t", vol, tf }, cam, {});
      if (type == ov::VoxelType::Float64)
      {
        EXPECT_LT(MaxDifference(img, refImg), 1e-5);
      }
      else
      {
        EXPECT_EQ(img.rgba, refImg.rgba) << ov::VoxelTypeName(type);
      }
    }
  }
  // Packed colours: 64-bit voxels with auxiliary data render exactly like their 32-bit RGBA.
  const auto sc = Scenes();
  const ov::Camera cam = ovtest::OrbitCamera(sc[2].vol.view, 200, 10, 40, 30, false);
  EXPECT_EQ(RenderScene(sc[2], cam, {}).rgba, RenderScene(sc[3], cam, {}).rgba);
}

// Midpoint samples plus the corrected partial step: error falls with the square of the step.
TEST(Renderer, SamplingErrorIsSecondOrderInTheStep)
{
  const std::array<std::int64_t, 3> d{ 24, 24, 24 };
  const OwnedVolume vol =
    ovtest::MakeVolume(d, ov::VoxelType::Float32, ov::Centering::Point, ovtest::SmoothField(d));
  const ov::TransferFunction tf = ovtest::RampTF(0, 1, 0.1, 0.15, 1.0, 4096);
  const Scene sc{ "smooth", vol, tf };
  const ov::Camera cam = ovtest::OrbitCamera(vol.view, 33, 21, 24, 24, true);
  ov::RenderSettings rs;
  rs.earlyTerminationOpacity = 1.0;
  rs.sampleDistance = 1.0 / 64;
  const ov::Image ref = RenderScene(sc, cam, rs);
  std::vector<double> err;
  for (double h : { 2.0, 1.0, 0.5 })
  {
    rs.sampleDistance = h;
    const ov::Image img = RenderScene(sc, cam, rs);
    double e = 0;
    for (std::size_t i = 0; i < img.rgba.size(); ++i)
    {
      e += (img.rgba[i] - ref.rgba[i]) * double(img.rgba[i] - ref.rgba[i]);
    }
    err.push_back(std::sqrt(e / img.rgba.size()));
  }
  ASSERT_GT(MaxAlpha(ref), 0.3);
  EXPECT_GT(err[0] / err[1], 3.0) << err[0] << " " << err[1];
  EXPECT_GT(err[1] / err[2], 3.0) << err[1] << " " << err[2];
}

// Opaque geometry at half the slab's depth: the ray integrates only the part in front of it.
TEST(Renderer, RaysStopAtTheDepthOfOpaqueGeometry)
{
  const OwnedVolume vol = ovtest::MakeVolume({ 4, 4, 10 }, ov::VoxelType::UInt8,
    ov::Centering::Cell, [](std::int64_t, std::int64_t, std::int64_t) { return 1.0; });
  const double a = 0.2;
  const ov::TransferFunction tf =
    ov::TransferFunction::FromNodes({ { 0, 1, 1, 1, a }, { 1, 1, 1, 1, a } }, 8);
  ov::Octree tree;
  ASSERT_TRUE(tree.Build(vol.view, &tf));
  ov::Camera cam = TopDown(vol.view, 8, 8, 2);
  // Window depth of the plane z = 5 (the slab spans z in [0, 10]).
  ov::Vec3 ndc;
  ov::TransformPoint(cam.viewProjection, { 2, 2, 5 }, 1, ndc);
  std::vector<float> depth(64, float(0.5 * ndc[2] + 0.5));
  cam.depthLimit = depth.data();
  for (auto mode : { ov::CompositingMode::FrontToBack, ov::CompositingMode::BackToFront })
  {
    ov::RenderSettings rs;
    rs.mode = mode;
    rs.earlyTerminationOpacity = 1;
    ov::Image img;
    ASSERT_EQ(ov::Render(vol.view, tree, &tf, cam, rs, img).error, "");
    EXPECT_NEAR(img.rgba[4 * (4 * 8 + 4) + 3], 1 - std::pow(1 - a, 5.0), 1e-5);
  }
}

// A camera inside a constant volume sees from its near plane to the box's far face.
TEST(Renderer, CameraInsideTheVolume)
{
  const OwnedVolume vol = ovtest::MakeVolume({ 10, 10, 10 }, ov::VoxelType::Float32,
    ov::Centering::Cell, [](std::int64_t, std::int64_t, std::int64_t) { return 1.0; });
  const double a = 0.1;
  const ov::TransferFunction tf =
    ov::TransferFunction::FromNodes({ { 0, 1, 1, 1, a }, { 1, 1, 1, 1, a } }, 8);
  ov::Octree tree;
  ASSERT_TRUE(tree.Build(vol.view, &tf));
  ov::Camera cam;
  cam.width = cam.height = 9;
  const double zNear = 0.5;
  cam.viewProjection = ov::Multiply(
    ov::Perspective(50, 1, zNear, 100), ov::LookAt({ 5, 5, 5 }, { 5, 5, 0 }, { 0, 1, 0 }));
  ov::RenderSettings rs;
  rs.earlyTerminationOpacity = 1;
  ov::Image img;
  ASSERT_EQ(ov::Render(vol.view, tree, &tf, cam, rs, img).error, "");
  // The centre ray runs from z = 5 - zNear down to z = 0.
  EXPECT_NEAR(img.rgba[4 * (4 * 9 + 4) + 3], 1 - std::pow(1 - a, 5 - zNear), 1e-5);
  for (std::size_t p = 3; p < img.rgba.size(); p += 4)
  {
    EXPECT_GT(img.rgba[p], 0.3f) << "every pixel looks through the volume";
  }
}

TEST(Renderer, OnlyPixelsInsideTheProjectedBoxAreCast)
{
  const Scene sc = std::move(Scenes()[2]);
  ov::Camera cam = ovtest::OrbitCamera(sc.vol.view, 30, 20, 128, 128, true, 5.0);
  ov::Octree tree;
  ASSERT_TRUE(tree.Build(sc.vol.view, nullptr));
  ov::Image img;
  ov::RenderSettings rs;
  const ov::FrameStats st = ov::Render(sc.vol.view, tree, nullptr, cam, rs, img);
  EXPECT_LT(st.tilesCast, 64 / 2) << "the box covers a small part of the image";
  EXPECT_GT(st.raysCast, 0u);
  EXPECT_LT(st.raysCast, std::uint64_t(128 * 128 / 3));
  EXPECT_GT(MaxAlpha(img), 0.5);
}

TEST(Renderer, ReportsBadInputInsteadOfRendering)
{
  const Scene sc = std::move(Scenes()[0]);
  ov::Octree tree;
  ASSERT_TRUE(tree.Build(sc.vol.view, &sc.tf));
  ov::Image img;
  ov::Camera cam = ovtest::OrbitCamera(sc.vol.view, 0, 0, 8, 8, true);
  EXPECT_NE(ov::Render(sc.vol.view, tree, nullptr, cam, {}, img).error, "");
  ov::Camera singular = cam;
  singular.viewProjection.fill(0);
  EXPECT_NE(ov::Render(sc.vol.view, tree, &sc.tf, singular, {}, img).error, "");
  ov::Camera nan = cam;
  nan.viewProjection[0] = std::nan("");
  EXPECT_NE(ov::Render(sc.vol.view, tree, &sc.tf, nan, {}, img).error, "");
  ov::Camera empty = cam;
  empty.width = 0;
  EXPECT_NE(ov::Render(sc.vol.view, tree, &sc.tf, empty, {}, img).error, "");
  ov::Octree unbuilt;
  EXPECT_NE(ov::Render(sc.vol.view, unbuilt, &sc.tf, cam, {}, img).error, "");
  // Nonsense settings are clamped, not obeyed.
  ov::RenderSettings rs;
  rs.sampleDistance = -1;
  rs.earlyTerminationOpacity = std::nan("");
  EXPECT_EQ(ov::Render(sc.vol.view, tree, &sc.tf, cam, rs, img).error, "");
  EXPECT_GT(MaxAlpha(img), 0.0);
}

// The SIMD single-precision path (Precision::Auto) against the double reference path: it is taken
// wherever FastPathApplies says float is enough, stays within float rounding of the reference,
// and steps aside where the stress suite showed float fails. Unlit, shaded (Phong, two lights)
// and shaded with gradient opacity; one view clipped by a plane, one on an anchored grid.
TEST(Renderer, FastPathMatchesReference)
{
  const std::array<std::int64_t, 3> d{ 26, 19, 23 };
  auto blobs = ovtest::Blobs(d, 5, 4.0, 13);
  auto smooth = ovtest::SmoothField(d);
  struct TypeCase
  {
    ov::VoxelType type;
    double scale, offset;
  };
  const TypeCase types[] = { { ov::VoxelType::UInt8, 255, 0 }, { ov::VoxelType::Int8, 200, -100 },
    { ov::VoxelType::UInt16, 60000, 0 }, { ov::VoxelType::Int16, 60000, -30000 },
    { ov::VoxelType::Int32, 1e6, -5e5 }, { ov::VoxelType::Float32, 1, 0 } };
  double worst = 0, worstLit[4] = { 0, 0, 0, 0 };
  int cases = 0;
  for (const auto& tc : types)
  {
    for (int field = 0; field < 2; ++field)
    {
      const OwnedVolume vol = ovtest::MakeVolume(d, tc.type, ov::Centering::Point,
        [&](std::int64_t i, std::int64_t j, std::int64_t k)
        {
          const double v = field ? smooth(i, j, k) : blobs(i, j, k);
          return tc.type == ov::VoxelType::Float32 ? v : std::round(tc.offset + tc.scale * v);
        },
        { 1.0, 0.8, 1.3 }, { 2, -3, 5 });
      const ov::TransferFunction tf =
        ovtest::RampTF(tc.offset, tc.offset + tc.scale, field ? 0.1 : 0.3, 0.6, 1.7, 512);
      ov::Octree tree;
      ASSERT_TRUE(tree.Build(vol.view, &tf));
      for (auto mode : AllModes)
      {
        for (int view = 0; view < 3; ++view)
        {
          for (int lighting = 0; lighting < 4; ++lighting)
          {
            const ov::Camera cam = ovtest::OrbitCamera(
              vol.view, 20.0 + 110 * view, 30.0 - 25 * view, 37, 31, view != 1, 1.6 + view);
            ov::RenderSettings rs;
            rs.mode = mode;
            rs.sampleDistance = view == 2 ? 0.31 : 0.9;
            rs.earlyTerminationOpacity = view == 0 ? 0.95 : 1.0;
            rs.firstHitOpacityThreshold = 0.05;
            rs.leafLevel = 2; // both paths on the same segments (Auto picks 4 for the fast path)
            if (view == 1)
            {
              const auto lo = vol.view.BoundsMin(), hi = vol.view.BoundsMax();
              rs.sampleAnchor.enabled = true;
              rs.sampleAnchor.bounds = { lo[0] - 7, hi[0], lo[1], hi[1] + 3, lo[2] - 1, hi[2] };
            }
            if (view == 2)
            {
              ov::ClipPlane cut;
              cut.normal = { 0.6, -0.3, 0.74 };
              cut.offset = -(0.6 * 14 - 0.3 * 4 + 0.74 * 18); // through (14, 4, 18)
              rs.clipPlanes.push_back(cut);
            }
            if (lighting > 0)
            {
              rs.shading.enabled = true;
              rs.shading.specularPower = 12;
              rs.shading.lights.push_back({ { 0.3, 0.5, 1 }, { 1, 0.9, 0.8 }, 1 });
              rs.shading.lights.push_back({ { -0.7, 0.2, 0.4 }, { 0.3, 0.4, 1 }, 0.6f });
            }
            if (lighting == 3)
            {
              rs.interpolation = ov::Interpolation::Nearest;
            }
            if (lighting == 2)
            {
              rs.gradientOpacity.enabled = true;
              rs.gradientOpacity.rangeMin = 0;
              rs.gradientOpacity.rangeMax = 0.12 * tc.scale;
              rs.gradientOpacity.table = { 0.1f, 0.6f, 1.f, 0.8f };
            }
            ov::Image ref, fast;
            rs.precision = ov::Precision::Reference;
            const ov::FrameStats sr = ov::Render(vol.view, tree, &tf, cam, rs, ref);
            rs.precision = ov::Precision::Auto;
            const ov::FrameStats sf = ov::Render(vol.view, tree, &tf, cam, rs, fast);
            ASSERT_TRUE(sf.fastPath) << ov::VoxelTypeName(tc.type);
            EXPECT_FALSE(sr.fastPath);
            ASSERT_GT(MaxAlpha(ref), 0.1);
            EXPECT_EQ(sf.samples, sr.samples) << "the same samples in both paths";
            const double diff = MaxDifference(fast, ref);
            worst = std::max(worst, diff);
            ++cases;
            EXPECT_LT(diff, 2e-5) << ov::VoxelTypeName(tc.type) << " field " << field << " mode "
                                  << int(mode) << " view " << view << " lighting " << lighting;
            if (mode == ov::CompositingMode::FirstHit && lighting == 0)
            {
              // Unlit, trilinear: the same samples (lit ones are lit in float; nearest values meet
              // the table at a float position).
              EXPECT_LT(MaxDifference(fast, ref), 1e-6)
                << "first hits land on the same samples: view " << view << " lighting " << lighting;
            }
            worstLit[lighting] = std::max(worstLit[lighting], diff);
          }
        }
      }
    }
  }
  std::printf("fast path vs reference: %d images, largest difference %.3g (unlit %.3g, shaded "
              "%.3g, shaded with gradient opacity %.3g, nearest %.3g)\n",
    cases, worst, worstLit[0], worstLit[1], worstLit[2], worstLit[3]);

  // Where float is not enough or the packets do not apply, Auto takes the reference path.
  const OwnedVolume big = ovtest::MakeVolume(d, ov::VoxelType::Int32, ov::Centering::Point,
    [&](std::int64_t i, std::int64_t j, std::int64_t k)
    { return 2147483000.0 + std::round(600 * blobs(i, j, k)); });
  const ov::TransferFunction narrow = ovtest::RampTF(2147483000.0, 2147483600.0, 0.3, 0.6);
  ov::Octree tree;
  ASSERT_TRUE(tree.Build(big.view, &narrow));
  const ov::Camera cam = ovtest::OrbitCamera(big.view, 30, 20, 20, 20, true);
  ov::Image img;
  EXPECT_FALSE(ov::Render(big.view, tree, &narrow, cam, {}, img).fastPath)
    << "int32 near 2^31 with a narrow transfer function stays in double";
  const OwnedVolume small =
    ovtest::MakeVolume(d, ov::VoxelType::Float32, ov::Centering::Point, blobs);
  const ov::TransferFunction tf = ovtest::RampTF(0, 1, 0.3, 0.6);
  ASSERT_TRUE(tree.Build(small.view, &tf));
  ov::RenderSettings rs;
  EXPECT_TRUE(ov::Render(small.view, tree, &tf, cam, rs, img).fastPath);
  rs.cropping.enabled = true;
  rs.cropping.planes = { 2, 20, 2, 15, 2, 18 };
  EXPECT_FALSE(ov::Render(small.view, tree, &tf, cam, rs, img).fastPath) << "cropping";
  rs.cropping.enabled = false;
  rs.shading.enabled = true;
  rs.gradientOpacity.enabled = true;
  EXPECT_TRUE(ov::Render(small.view, tree, &tf, cam, rs, img).fastPath) << "shading";
  rs.shading.enabled = false;
  rs.gradientOpacity.enabled = false;
  rs.clipPlanes.push_back({});
  rs.piece.enabled = true;
  rs.piece.bounds = { 0, 12, 0, 18, 0, 22 };
  EXPECT_TRUE(ov::Render(small.view, tree, &tf, cam, rs, img).fastPath) << "clipped piece";
  rs.clipPlanes.clear();
  rs.piece.enabled = false;
  rs.interpolation = ov::Interpolation::Nearest;
  EXPECT_TRUE(ov::Render(small.view, tree, &tf, cam, rs, img).fastPath) << "nearest";
}

// Maximum and minimum intensity projection of cell data seen straight down the columns: each
// pixel holds the column's extreme, classified once (opacity as the function gives it). With
// opacity zero above 0.5 the octree calls the high cells empty; the projections must still see
// them (a column whose maximum is above 0.5 is transparent, not the colour of a lower cell).
TEST(Renderer, IntensityProjectionsTakeTheColumnExtreme)
{
  const std::array<std::int64_t, 3> d{ 5, 5, 5 };
  auto value = [](std::int64_t i, std::int64_t j, std::int64_t k)
  { return 0.03 + 0.9 * double((i * 37 + j * 11 + k * 53 + i * j * k * 7) % 19) / 18.0; };
  const OwnedVolume vol = ovtest::MakeVolume(d, ov::VoxelType::Float32, ov::Centering::Cell, value);
  const ov::TransferFunction ramp =
    ov::TransferFunction::FromNodes({ { 0, 1, 1, 1, 0 }, { 1, 1, 1, 1, 1 } }, 4096, 1.0);
  const ov::TransferFunction window = ov::TransferFunction::FromNodes(
    { { 0, 1, 1, 1, 0 }, { 0.5, 1, 1, 1, 0.5 }, { 0.5001, 1, 1, 1, 0 }, { 1, 1, 1, 1, 0 } }, 4096,
    1.0);
  const ov::Camera cam = TopDown(vol.view, 10, 10, 2.5); // pixels 2i, 2i+1 see column i
  for (const ov::TransferFunction* tf : { &ramp, &window })
  {
    ov::Octree tree;
    ASSERT_TRUE(tree.Build(vol.view, tf));
    for (auto mode :
      { ov::CompositingMode::MaximumIntensity, ov::CompositingMode::MinimumIntensity })
    {
      ov::RenderSettings rs;
      rs.mode = mode;
      ov::Image img;
      ASSERT_EQ(ov::Render(vol.view, tree, tf, cam, rs, img).error, "");
      for (int y = 0; y < 10; ++y)
      {
        for (int x = 0; x < 10; ++x)
        {
          double extreme = value(x / 2, y / 2, 0);
          for (std::int64_t k = 1; k < d[2]; ++k)
          {
            const double v = value(x / 2, y / 2, k);
            extreme = mode == ov::CompositingMode::MaximumIntensity ? std::max(extreme, v)
                                                                    : std::min(extreme, v);
          }
          const double a = tf == &ramp ? extreme : (extreme <= 0.5 ? extreme : 0.0);
          const float* p = &img.rgba[4 * std::size_t(y * 10 + x)];
          EXPECT_NEAR(p[3], a, 2e-3) << x << "," << y;
          EXPECT_NEAR(p[0], a, 2e-3) << x << "," << y; // white, premultiplied
        }
      }
    }
  }
}
