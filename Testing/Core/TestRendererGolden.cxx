// SPDX-License-Identifier: BSD-3-Clause
// Bit-exact record of the reference path's images: the hashes below were taken from the renderer
// as it was before the walker/compositor restructuring (commit 619bd3f), so any change of a bit
// in any of these images (every voxel kind, mode and option) fails here. Speed work that
// changes arithmetic goes into the fast path; the reference path stays as recorded.
//
// The hashes hold for IEEE double arithmetic without fused multiply-add contraction and glibc's
// libm (expm1, log1p, pow), i.e. the project's Debian 12 x86-64 build; elsewhere the test skips.
// OV_GOLDEN_PRINT=1 prints the table instead of checking it (to re-record after a deliberate
// change of the reference path: say why in the commit).
#include "ovRenderer.h"

#include "ovCamera.h"
#include "ovOctree.h"
#include "ovTestScenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>
#include <string>

namespace
{

using ovtest::OwnedVolume;

std::uint64_t Hash(const ov::Image& img)
{
  std::uint64_t h = 1469598103934665603ull; // FNV-1a, 64 bits
  auto add = [&h](const void* p, std::size_t n)
  {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i)
    {
      h = (h ^ b[i]) * 1099511628211ull;
    }
  };
  add(img.rgba.data(), img.rgba.size() * sizeof(float));
  add(img.depth.data(), img.depth.size() * sizeof(float));
  return h;
}

struct Case
{
  std::string name;
  const OwnedVolume* vol;
  const ov::TransferFunction* tf; // nullptr for packed RGBA
  ov::Camera cam;
  ov::RenderSettings rs;
};

// Recorded with the renderer of commit 619bd3f (GCC 12, Debian 12, x86-64, Release).
const std::map<std::string, std::uint64_t>& Recorded()
{
  static const std::map<std::string, std::uint64_t> table = {
#include "TestRendererGolden.inc"
  };
  return table;
}

bool PlatformMatches()
{
#if defined(__x86_64__) && defined(__GLIBC__) && !defined(__FMA__) && !defined(__FAST_MATH__)
  return true;
#else
  return false;
#endif
}

struct Scenes
{
  std::array<std::int64_t, 3> d{ 17, 14, 12 };
  std::vector<OwnedVolume> vols;
  std::vector<ov::TransferFunction> tfs;
  std::vector<std::string> names;

  Scenes()
  {
    auto smooth = ovtest::SmoothField(this->d);
    auto blobs = ovtest::Blobs(this->d, 4, 3.0, 5);
    struct TypeRange
    {
      ov::VoxelType type;
      double lo, hi;
      const char* name;
    };
    const TypeRange types[] = { { ov::VoxelType::UInt8, 0, 255, "uint8" },
      { ov::VoxelType::Int8, -128, 127, "int8" }, { ov::VoxelType::UInt16, 0, 65535, "uint16" },
      { ov::VoxelType::Int16, -32768, 32767, "int16" },
      { ov::VoxelType::Int32, -2e9, 2e9, "int32" }, { ov::VoxelType::Float32, 0, 1, "float32" },
      { ov::VoxelType::Float64, -1e3, 1e3, "float64" } };
    this->vols.reserve(32);
    for (const auto& t : types)
    {
      for (auto centering : { ov::Centering::Point, ov::Centering::Cell })
      {
        const bool point = centering == ov::Centering::Point;
        const std::array<double, 3> spacing =
          point ? std::array<double, 3>{ 1.0, 1.3, 0.8 } : std::array<double, 3>{ 0.9, 0.9, 1.2 };
        this->vols.push_back(ovtest::MakeVolume(this->d, t.type, centering,
          [&](std::int64_t i, std::int64_t j, std::int64_t k)
          {
            const double v = point ? blobs(i, j, k) : smooth(i, j, k);
            return std::round(t.lo + (t.hi - t.lo) * v);
          },
          spacing, { -4.0, 3.0, 11.0 }));
        this->tfs.push_back(ovtest::RampTF(t.lo, t.hi, point ? 0.3 : 0.45, 0.7, 1.3, 256));
        this->names.push_back(std::string(t.name) + (point ? "-point" : "-cell"));
      }
    }
    auto voxel = [&](std::int64_t i, std::int64_t j, std::int64_t k)
    {
      const double v = blobs(i, j, k);
      if (v < 0.3)
      {
        return 0.0;
      }
      const std::uint8_t a = v > 0.8 ? 255 : std::uint8_t(255 * v * 0.4);
      return double(ov::PackRGBA(std::uint8_t(40 + 200 * v), std::uint8_t(i * 12), 90, a));
    };
    for (auto type : { ov::VoxelType::RGBA32, ov::VoxelType::RGBA64 })
    {
      this->vols.push_back(ovtest::MakeVolume(
        this->d, type, ov::Centering::Cell, voxel, { 0.5, 0.6, 0.7 }, { 1, 2, 3 }));
      this->tfs.emplace_back();
      this->names.push_back(type == ov::VoxelType::RGBA32 ? "rgba32" : "rgba64");
    }
    // Non-finite values among the samples.
    this->vols.push_back(ovtest::MakeVolume(this->d, ov::VoxelType::Float32, ov::Centering::Point,
      [&](std::int64_t i, std::int64_t j, std::int64_t k)
      {
        if ((i * 7 + j * 3 + k) % 23 == 0)
        {
          return std::nan("");
        }
        if ((i + j * 5 + k * 11) % 31 == 0)
        {
          return (i & 1) ? HUGE_VAL : -HUGE_VAL;
        }
        return blobs(i, j, k);
      }));
    this->tfs.push_back(ovtest::RampTF(0, 1, 0.2, 0.8));
    this->names.push_back("float32-nonfinite");
  }
};

std::vector<Case> Cases(const Scenes& s)
{
  std::vector<Case> cases;
  const ov::CompositingMode modes[] = { ov::CompositingMode::FrontToBack,
    ov::CompositingMode::BackToFront, ov::CompositingMode::FirstHit };
  const char* modeNames[] = { "ftb", "btf", "firsthit" };
  for (std::size_t v = 0; v < s.vols.size(); ++v)
  {
    const OwnedVolume* vol = &s.vols[v];
    const ov::TransferFunction* tf = ov::IsPackedRGBA(vol->view.type) ? nullptr : &s.tfs[v];
    for (int m = 0; m < 3; ++m)
    {
      for (int view = 0; view < 2; ++view)
      {
        Case c{ s.names[v] + "/" + modeNames[m] + "/view" + std::to_string(view), vol, tf,
          ovtest::OrbitCamera(vol->view, 30.0 + 100 * view, 20.0 - 35 * view, 33, 29, view == 0),
          {} };
        c.rs.mode = modes[m];
        c.rs.sampleDistance = view == 0 ? 0.7 : 1.3;
        c.rs.tileSize = 8;
        c.rs.numberOfThreads = 2;
        cases.push_back(c);
      }
    }
  }
  // Options, on the float32 point, uint16 cell and rgba32 scenes, in every mode.
  const std::size_t optionScenes[] = { 10, 5, 14 };
  for (std::size_t v : optionScenes)
  {
    const OwnedVolume* vol = &s.vols[v];
    const ov::TransferFunction* tf = ov::IsPackedRGBA(vol->view.type) ? nullptr : &s.tfs[v];
    for (int m = 0; m < 3; ++m)
    {
      auto add = [&](const std::string& what, const std::function<void(Case&)>& edit)
      {
        Case c{ s.names[v] + "/" + modeNames[m] + "/" + what, vol, tf,
          ovtest::OrbitCamera(vol->view, 55, 30, 31, 27, true), {} };
        c.rs.mode = modes[m];
        c.rs.sampleDistance = 0.9;
        c.rs.tileSize = 8;
        edit(c);
        cases.push_back(c);
      };
      add("nearest", [](Case& c) { c.rs.interpolation = ov::Interpolation::Nearest; });
      add("shading",
        [](Case& c)
        {
          c.rs.shading.enabled = true;
          c.rs.shading.specular = 0.4f;
          c.rs.shading.lights.push_back({ { 0.3, 0.5, 1 }, { 1, 0.9, 0.8 }, 1 });
          c.rs.shading.lights.push_back({ { -1, 0.2, 0.1 }, { 0.3, 0.3, 0.5 }, 0.7f });
        });
      add("gradient-opacity",
        [&](Case& c)
        {
          c.rs.gradientOpacity.enabled = true;
          c.rs.gradientOpacity.rangeMax = tf ? 0.2 * (tf->RangeMax() - tf->RangeMin()) : 0.3;
          c.rs.gradientOpacity.table = { 0.2f, 0.6f, 1.f };
        });
      add("clip-crop",
        [](Case& c)
        {
          const auto lo = c.vol->view.BoundsMin(), hi = c.vol->view.BoundsMax();
          c.rs.clipPlanes.push_back({ { 1, 0.3, 0 }, -(lo[0] + 0.4 * (hi[0] - lo[0])) });
          c.rs.cropping.enabled = true;
          for (int a = 0; a < 3; ++a)
          {
            c.rs.cropping.planes[2 * a] = lo[a] + 0.3 * (hi[a] - lo[a]);
            c.rs.cropping.planes[2 * a + 1] = lo[a] + 0.7 * (hi[a] - lo[a]);
          }
          c.rs.cropping.flags = 0x2000 | 0x1 | 0x4000 | 0x10;
        });
      add("depth-limit",
        [](Case& c)
        {
          static std::vector<float> depth;
          depth.assign(std::size_t(c.cam.width) * c.cam.height, 1.f);
          for (int y = 0; y < c.cam.height; ++y)
          {
            for (int x = 0; x < c.cam.width; ++x)
            {
              depth[std::size_t(y) * c.cam.width + x] = 0.9f + 0.1f * float(x) / c.cam.width;
            }
          }
          c.cam.depthLimit = depth.data();
        });
      add("anchor",
        [](Case& c)
        {
          const auto lo = c.vol->view.BoundsMin(), hi = c.vol->view.BoundsMax();
          c.rs.sampleAnchor.enabled = true;
          c.rs.sampleAnchor.bounds = { lo[0] - 3.3, hi[0], lo[1] - 1.1, hi[1] + 2, lo[2], hi[2] };
        });
      add("image-part",
        [](Case& c)
        {
          c.rs.imageParts = 3;
          c.rs.imagePart = 1;
          c.rs.imagePartMargin = 2;
        });
      add("early-termination", [](Case& c) { c.rs.earlyTerminationOpacity = 0.4; });
      add("threshold", [](Case& c) { c.rs.firstHitOpacityThreshold = 0.12; });
      add("unit-distance", [](Case& c) { c.rs.voxelUnitDistance = 2.5; });
      add("leaf0-fine-step",
        [](Case& c)
        {
          c.rs.leafLevel = 0;
          c.rs.sampleDistance = 0.23;
        });
      add("no-octree-coarse-step",
        [](Case& c)
        {
          c.rs.useOctree = false;
          c.rs.sampleDistance = 3.1;
        });
      add("parallel-inside",
        [](Case& c)
        {
          const auto lo = c.vol->view.BoundsMin(), hi = c.vol->view.BoundsMax();
          const ov::Vec3 mid{ 0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2]) };
          c.cam.viewProjection = ov::Multiply(ov::Perspective(70, 31.0 / 27, 0.1, 100),
            ov::LookAt(mid, { mid[0] + 1, mid[1] + 0.2, mid[2] - 0.5 }, { 0, 1, 0 }));
        });
    }
  }
  return cases;
}

} // namespace

TEST(RendererGolden, ReferencePathImagesAreBitExact)
{
  const bool print = std::getenv("OV_GOLDEN_PRINT") != nullptr;
  if (!print && !PlatformMatches())
  {
    GTEST_SKIP() << "the recorded hashes hold for x86-64 glibc without FMA contraction";
  }
  const Scenes scenes;
  const auto cases = Cases(scenes);
  ASSERT_GT(cases.size(), 100u);
  std::map<std::string, int> seen;
  for (const Case& c : cases)
  {
    ASSERT_EQ(seen[c.name]++, 0) << "duplicate case name " << c.name;
    ov::Octree tree;
    ASSERT_TRUE(tree.Build(c.vol->view, c.tf));
    ov::Image img;
    const ov::FrameStats st = ov::Render(c.vol->view, tree, c.tf, c.cam, c.rs, img);
    ASSERT_EQ(st.error, "") << c.name;
    EXPECT_GT(ovtest::MaxAlpha(img), 0.05) << c.name << ": nothing to compare";
    const std::uint64_t h = Hash(img);
    if (print)
    {
      std::printf("{ \"%s\", 0x%016llxull },\n", c.name.c_str(), (unsigned long long)h);
      continue;
    }
    const auto it = Recorded().find(c.name);
    ASSERT_NE(it, Recorded().end()) << "no recorded hash for " << c.name;
    EXPECT_EQ(h, it->second) << c.name << ": the image changed";
  }
  if (!print)
  {
    EXPECT_EQ(Recorded().size(), cases.size());
  }
}
