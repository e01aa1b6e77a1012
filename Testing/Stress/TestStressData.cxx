// SPDX-License-Identifier: BSD-3-Clause
// Awkward data: NaN, infinities, denormals, constant fields, the full range of float and integer
// types, opacity 0 and 1 everywhere, tiny and huge unit distances, rays of thousands of samples.
#include "ovStress.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

namespace
{

using ovstress::CheckAll;
using ovstress::CheckPixels;

constexpr double NaN = std::numeric_limits<double>::quiet_NaN();
constexpr double Inf = std::numeric_limits<double>::infinity();

std::vector<ov::Camera> SomeCameras(const ov::Volume& v, int count, unsigned seed, int w = 9)
{
  std::mt19937 rng(seed);
  std::vector<ov::Camera> cams;
  for (int q = 0; q < count; ++q)
  {
    cams.push_back(ovstress::RandomCamera(rng, v, w, w - 1));
  }
  return cams;
}

const ov::Centering BothCentrings[] = { ov::Centering::Cell, ov::Centering::Point };

} // namespace

// NaN and infinities among ordinary values: NaN cells are transparent and infinite cells take
// the transfer function's end colours; an interpolated sample that reads a NaN or an infinite
// corner is NaN (inf - inf, 0 * inf) and so transparent. Nothing becomes NaN in a pixel. Point
// data gets sparser non-finite values, or no cell would be left to see.
TEST(StressData, NaNAndInfinities)
{
  const std::array<std::int64_t, 3> d{ 11, 9, 10 };
  const auto smooth = ovtest::SmoothField(d);
  for (auto type : { ov::VoxelType::Float32, ov::VoxelType::Float64 })
  {
    for (auto c : BothCentrings)
    {
      const int every = c == ov::Centering::Cell ? 7 : 61;
      const auto sc = ovstress::MakeScene(d, type, c,
        [&](std::int64_t i, std::int64_t j, std::int64_t k)
        {
          const int h = int((i * 73 + j * 31 + k * 17) % every);
          return h == 0 ? NaN : (h == 1 ? Inf : (h == 2 ? -Inf : smooth(i, j, k)));
        },
        ovstress::Ramp(0, 1, 0.0, 0.9), { 1, 1, 1 }, { 0, 0, 0 });
      int visible = 0;
      for (const ov::Camera& cam : SomeCameras(sc.vol.view, 60, 3))
      {
        const ov::Image img = CheckAll(sc, cam, {},
          std::string("nan/inf ") + ov::VoxelTypeName(type) +
            (c == ov::Centering::Cell ? " cells" : " points"));
        visible += ovtest::MaxAlpha(img) > 0.1 ? 1 : 0;
      }
      EXPECT_GT(visible, 10) << "the finite and infinite voxels are visible";
    }
  }
}

// A volume of NaN only is invisible; one of +Inf only shows the top of the transfer function.
TEST(StressData, AllNaNAndAllInfinite)
{
  const std::array<std::int64_t, 3> d{ 5, 6, 7 };
  for (double value : { NaN, Inf, -Inf })
  {
    for (auto c : BothCentrings)
    {
      const auto sc = ovstress::MakeScene(d, ov::VoxelType::Float32, c,
        [&](std::int64_t, std::int64_t, std::int64_t) { return value; },
        { { 0, 0, 0, 1, 0.2 }, { 1, 1, 0, 0, 0.7 } }, { 1, 1, 1 }, { 0, 0, 0 });
      ov::Octree tree;
      ASSERT_TRUE(tree.Build(sc.vol.view, &sc.tf));
      if (value != value)
      {
        EXPECT_EQ(tree.NumberOfNonEmptyCells(), 0u) << "NaN cells are empty";
      }
      for (const ov::Camera& cam : SomeCameras(sc.vol.view, 30, 5))
      {
        const ov::Image img = CheckAll(sc, cam, {}, "constant " + std::to_string(value));
        if (value != value)
        {
          EXPECT_EQ(ovtest::MaxAlpha(img), 0.0);
        }
      }
    }
  }
}

// Denormal values under a transfer function as narrow as they are: float32 denormals (range
// 4e-45) and float64 values 1e-301 apart render as the reference says. A float64 range that is
// itself denormal (1.5e-323: 4095 / range overflows) collapses to the table's first entry, as
// TransferFunction::Position documents, in the octree and the renderer alike (before the fix the
// renderer's own scale became inf, 0 * inf = NaN, and octree on and off disagreed).
TEST(StressData, DenormalsAndDenormalRange)
{
  const std::array<std::int64_t, 3> d{ 8, 8, 8 };
  for (double unit : { 1e-45, 1e-301, 4.9e-324 })
  {
    const auto type = unit == 1e-45 ? ov::VoxelType::Float32 : ov::VoxelType::Float64;
    const bool collapses = unit < 1e-310;
    for (auto c : BothCentrings)
    {
      const auto sc = ovstress::MakeScene(d, type, c,
        [&](std::int64_t i, std::int64_t j, std::int64_t k)
        { return double((i + j + k) % 4) * unit; },
        { { 0, 0.2, 0.3, 0.9, 0.0 }, { 3 * unit, 1, 0.6, 0.1, 0.5 } }, { 1, 1, 1 }, { 0, 0, 0 });
      ov::Octree tree;
      ASSERT_TRUE(tree.Build(sc.vol.view, &sc.tf));
      for (const ov::Camera& cam : SomeCameras(sc.vol.view, 30, 9))
      {
        CheckAll(sc, cam, {}, std::string("denormal ") + ov::VoxelTypeName(type));
      }
      // The reference evaluates the same nodes exactly: cell data must agree to rounding.
      if (c == ov::Centering::Cell && !collapses)
      {
        const ov::Camera cam = ovtest::OrbitCamera(sc.vol.view, 30, 20, 24, 24, true);
        ov::RenderSettings rs;
        rs.earlyTerminationOpacity = 1;
        const ov::Image img = ovstress::Render(sc, cam, rs);
        const auto ref = ovref::Render(
          ovstress::ToReference(sc), cam.viewProjection, cam.width, cam.height, 1.0 / 16);
        const auto [rmse, worst] = ovstress::ErrorVsReference(ref, img);
        EXPECT_LT(worst, 1.0) << ov::VoxelTypeName(type) << ": RMSE " << rmse;
        EXPECT_GT(ovtest::MaxAlpha(img), 0.3);
      }
      if (collapses)
      {
        // Entry 0 has opacity 0: nothing is visible, and the octree knows it.
        EXPECT_EQ(tree.NumberOfNonEmptyCells(), 0u);
        const ov::Image img =
          ovstress::Render(sc, ovtest::OrbitCamera(sc.vol.view, 30, 20, 16, 16, true), {});
        EXPECT_EQ(ovtest::MaxAlpha(img), 0.0);
      }
    }
  }
}

// The full range of every scalar type, with the transfer function over that range, against
// the float64 reference; and a narrow transfer function at the top of the int32 range (values
// that float32 arithmetic cannot tell apart).
TEST(StressData, FullRangeTypesAgainstReference)
{
  const std::array<std::int64_t, 3> d{ 9, 8, 10 };
  struct T
  {
    ov::VoxelType type;
    double lo, hi;
  };
  const T types[] = { { ov::VoxelType::UInt8, 0, 255 }, { ov::VoxelType::Int8, -128, 127 },
    { ov::VoxelType::UInt16, 0, 65535 }, { ov::VoxelType::Int16, -32768, 32767 },
    { ov::VoxelType::Int32, -2147483648.0, 2147483647.0 },
    { ov::VoxelType::Float32, -double(std::numeric_limits<float>::max()),
      double(std::numeric_limits<float>::max()) },
    { ov::VoxelType::Float64, -1e300, 1e300 } };
  for (const T& t : types)
  {
    for (auto c : BothCentrings)
    {
      // Values alternate between the extremes and the middle: the largest differences the type
      // can hold between neighbouring voxels.
      const auto sc = ovstress::MakeScene(
        d, t.type, c,
        [&](std::int64_t i, std::int64_t j, std::int64_t k)
        {
          const int h = int((i + 2 * j + 3 * k) % 3);
          return h == 0 ? t.lo : (h == 1 ? t.hi : 0.5 * t.lo + 0.5 * t.hi);
        },
        { { t.lo, 0.1, 0.2, 0.9, 0.05 }, { 0.5 * t.lo + 0.5 * t.hi, 0.9, 0.9, 0.1, 0.3 },
          { t.hi, 1.0, 0.1, 0.1, 0.6 } },
        { 1, 1, 1 }, { 0, 0, 0 }, 1.0, 4097);
      const std::string what =
        std::string(ov::VoxelTypeName(t.type)) + (c == ov::Centering::Cell ? " cells" : " points");
      for (const ov::Camera& cam : SomeCameras(sc.vol.view, 20, 13))
      {
        CheckAll(sc, cam, {}, "full range " + what);
      }
      const ov::Camera cam = ovtest::OrbitCamera(sc.vol.view, 40, 30, 24, 24, true);
      ov::RenderSettings rs;
      rs.earlyTerminationOpacity = 1;
      rs.sampleDistance = 0.25;
      const ov::Image img = ovstress::Render(sc, cam, rs);
      const auto ref = ovref::Render(
        ovstress::ToReference(sc), cam.viewProjection, cam.width, cam.height, 1.0 / 32);
      const auto [rmse, worst] = ovstress::ErrorVsReference(ref, img);
      std::printf("full range %-16s RMSE %.4f max %.4f (8-bit units)\n", what.c_str(), rmse, worst);
      // Cells are exact; point data at a quarter-voxel step on this rough field (the worst a
      // field can be: a jump over the whole range every voxel) stays within these bounds.
      EXPECT_LT(rmse, c == ov::Centering::Cell ? 0.02 : 1.0) << what;
      EXPECT_LT(worst, c == ov::Centering::Cell ? 0.25 : 6.0) << what;
    }
  }
}

// int32 values near 2^31 under a transfer function 64 units wide: float32 interpolation would
// round every value to a multiple of 128. Against the reference.
TEST(StressData, NarrowTransferFunctionOnLargeIntegers)
{
  const std::array<std::int64_t, 3> d{ 10, 10, 10 };
  const double base = 2147483000.0;
  for (auto c : BothCentrings)
  {
    const auto sc = ovstress::MakeScene(d, ov::VoxelType::Int32, c,
      [&](std::int64_t i, std::int64_t j, std::int64_t k)
      { return base + double((i * 5 + j * 3 + k * 7) % 64); },
      { { base, 0.1, 0.2, 0.9, 0.0 }, { base + 63, 1.0, 0.5, 0.1, 0.5 } }, { 1, 1, 1 },
      { 0, 0, 0 });
    const ov::Camera cam = ovtest::OrbitCamera(sc.vol.view, 30, 20, 24, 24, true);
    ov::RenderSettings rs;
    rs.earlyTerminationOpacity = 1;
    rs.sampleDistance = 0.25;
    const ov::Image img = CheckAll(sc, cam, rs, "large int32");
    const auto ref =
      ovref::Render(ovstress::ToReference(sc), cam.viewProjection, cam.width, cam.height, 1.0 / 32);
    const auto [rmse, worst] = ovstress::ErrorVsReference(ref, img);
    std::printf("int32 near 2^31, %s: RMSE %.4f max %.4f\n",
      c == ov::Centering::Cell ? "cells" : "points", rmse, worst);
    EXPECT_LT(rmse, c == ov::Centering::Cell ? 0.02 : 1.0);
    EXPECT_LT(worst, c == ov::Centering::Cell ? 0.25 : 6.0);
  }
}

// Constant fields, opacity 0 everywhere and opacity 1 everywhere, in every mode.
TEST(StressData, ConstantFieldsAndExtremeOpacities)
{
  const std::array<std::int64_t, 3> d{ 7, 6, 5 };
  for (double opacity : { 0.0, 1.0, 1e-7 })
  {
    for (auto c : BothCentrings)
    {
      const auto sc = ovstress::MakeScene(d, ov::VoxelType::Float32, c,
        [](std::int64_t, std::int64_t, std::int64_t) { return 0.25; },
        { { 0, 1, 0.5, 0.25, opacity }, { 1, 1, 0.5, 0.25, opacity } }, { 1, 1, 1 }, { 0, 0, 0 });
      for (const ov::Camera& cam : SomeCameras(sc.vol.view, 40, 17))
      {
        ov::RenderSettings rs;
        rs.sampleDistance = 0.3;
        const ov::Image img = CheckAll(sc, cam, rs, "opacity " + std::to_string(opacity));
        for (std::size_t p = 0; 4 * p < img.rgba.size(); ++p)
        {
          const float a = img.rgba[4 * p + 3];
          if (opacity == 0)
          {
            ASSERT_EQ(a, 0.f);
            ASSERT_EQ(img.depth[p], 1.f);
          }
          if (opacity == 1 && a > 0)
          {
            // Opaque material: any stretch is fully opaque, colour is the material's.
            ASSERT_EQ(a, 1.f);
            ASSERT_NEAR(img.rgba[4 * p], 1.f, 1e-6);
            ASSERT_NEAR(img.rgba[4 * p + 1], 0.5f, 1e-6);
          }
        }
      }
    }
  }
}

// Packed RGBA with alpha 0 and 255 everywhere, and colours at the byte extremes.
TEST(StressData, PackedExtremes)
{
  const std::array<std::int64_t, 3> d{ 6, 7, 5 };
  for (std::uint8_t alpha : { std::uint8_t(0), std::uint8_t(1), std::uint8_t(255) })
  {
    for (auto type : { ov::VoxelType::RGBA32, ov::VoxelType::RGBA64 })
    {
      const auto sc = ovstress::MakeScene(d, type, ov::Centering::Cell,
        [&](std::int64_t i, std::int64_t j, std::int64_t)
        { return double(ov::PackRGBA(std::uint8_t(255 * (i % 2)), 255, std::uint8_t(j), alpha)); },
        {}, { 1, 1, 1 }, { 0, 0, 0 });
      for (double unit : { 1e-300, 1.0, 1e300 })
      {
        for (const ov::Camera& cam : SomeCameras(sc.vol.view, 20, 19))
        {
          ov::RenderSettings rs;
          rs.voxelUnitDistance = unit;
          CheckAll(sc, cam, rs, "packed alpha " + std::to_string(alpha));
        }
      }
    }
  }
}

// Unit distances from 1e-300 to 1e300 (opacity per unit distance): tiny makes everything opaque,
// huge makes everything nearly transparent; no NaN either way.
TEST(StressData, TinyAndHugeUnitDistance)
{
  const std::array<std::int64_t, 3> d{ 8, 9, 7 };
  for (double unit : { 1e-300, 1e-30, 1e-6, 1e6, 1e30, 1e300 })
  {
    for (auto c : BothCentrings)
    {
      const auto sc = ovstress::MakeScene(d, ov::VoxelType::Float32, c, ovtest::SmoothField(d),
        ovstress::Ramp(0, 1, 0.3, 0.5), { 1, 1, 1 }, { 0, 0, 0 }, unit);
      for (const ov::Camera& cam : SomeCameras(sc.vol.view, 20, 23))
      {
        ov::RenderSettings rs;
        rs.sampleDistance = 0.7;
        const ov::Image img = CheckAll(sc, cam, rs, "unit distance " + std::to_string(unit));
        if (unit >= 1e30)
        {
          EXPECT_LT(ovtest::MaxAlpha(img), 1e-6);
        }
      }
    }
  }
}

// Long rays: 4096 cells along x, sampled at a quarter voxel (16k samples per ray) through a
// faint medium, against Beer-Lambert and the reference; float accumulation over that many steps.
TEST(StressData, LongRaysThroughThousandsOfSamples)
{
  const std::array<std::int64_t, 3> d{ 4096, 2, 2 };
  const double a = 1e-4; // opacity per voxel: alpha after 4096 voxels ~ 0.336
  for (auto c : BothCentrings)
  {
    const auto sc = ovstress::MakeScene(d, ov::VoxelType::Float32, c,
      [](std::int64_t, std::int64_t, std::int64_t) { return 0.5; },
      { { 0, 0.3, 0.6, 0.9, a }, { 1, 0.3, 0.6, 0.9, a } }, { 1, 1, 1 }, { 0, 0, 0 });
    const double len = c == ov::Centering::Cell ? 4096.0 : 4095.0;
    const double yz = c == ov::Centering::Cell ? 1.0 : 0.5;
    for (bool perspective : { false, true })
    {
      const ov::Vec3 eye{ -100, yz, yz }, target{ 0, yz, yz };
      const ov::Camera cam = ovstress::LookCamera(
        eye, target, { 0, 1, 0 }, perspective, perspective ? 1e-3 : 0.01, 50, 4400, 3, 3);
      for (double step : { 1.0, 0.25 })
      {
        ov::RenderSettings rs;
        rs.sampleDistance = step;
        rs.earlyTerminationOpacity = 1;
        const ov::Image img = CheckAll(sc, cam, rs, "long ray");
        const double expected = 1 - std::pow(1 - a, len);
        const float alpha = img.rgba[4 * 4 + 3];
        std::printf("long ray (%s, %s, step %.2f): alpha %.9f, exact %.9f, error %.2e\n",
          c == ov::Centering::Cell ? "cells" : "points", perspective ? "persp" : "ortho", step,
          alpha, expected, alpha - expected);
        // float32 transmittance over 16k multiplications: measured error below 2e-6.
        EXPECT_NEAR(alpha, expected, 1e-5);
        EXPECT_NEAR(img.rgba[4 * 4 + 2], 0.9 * expected, 1e-5);
      }
    }
  }
}
