// SPDX-License-Identifier: BSD-3-Clause
// The 2-D transfer function (ovTransfer2D.h): a table over (scalar, gradient magnitude) or
// (scalar, second array), bilinear between texel centres as VTK's GPU mapper samples it; the
// octree classifies with its maximum over y, so octree on renders exactly as octree off.
#include "ovOctree.h"
#include "ovRenderer.h"
#include "ovTestScenes.h"
#include "ovTransfer2D.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

namespace
{
using ovtest::MaxAlpha;
using ovtest::MaxDifference;

const std::array<std::int64_t, 3> Dims{ 26, 23, 21 };

ovtest::OwnedVolume Scene()
{
  return ovtest::MakeVolume(
    Dims, ov::VoxelType::Float32, ov::Centering::Point, ovtest::Blobs(Dims, 4, 4.0, 7u));
}

// A table of w x h entries over x in [0, 1], y in [0, yMax]; entry (i, j) from fn(x, y) at its
// texel centre: r, g, b, opacity.
ov::Transfer2D Table(
  int w, int h, double yMax, const std::function<std::array<float, 4>(double, double)>& fn)
{
  ov::Transfer2D t;
  t.width = w;
  t.height = h;
  t.xMin = 0.0;
  t.xMax = 1.0;
  t.yMin = 0.0;
  t.yMax = yMax;
  t.unitDistance = 1.0;
  t.rgba.resize(std::size_t(w * h * 4));
  for (int j = 0; j < h; ++j)
  {
    for (int i = 0; i < w; ++i)
    {
      const auto e = fn((i + 0.5) / w, (j + 0.5) / h * yMax);
      std::copy(e.begin(), e.end(), t.rgba.begin() + (std::size_t(j) * w + i) * 4);
    }
  }
  return t;
}

// Opacity only in a scalar window and, if `edges`, only where the gradient is steep.
ov::Transfer2D Boundaries(bool edges)
{
  return Table(64, 32, 0.25,
    [edges](double x, double y)
    {
      const bool inWindow = x > 0.15 && x < 0.85;
      // The blobs' shells in the window have gradients of 0.1-0.2 per voxel.
      const bool steep = !edges || y > 0.14;
      const float a = inWindow && steep ? float(0.4 + 0.5 * x) : 0.f;
      return std::array<float, 4>{ float(x), 0.5f, float(1.0 - x), a };
    });
}

ov::Image Draw(const ov::Volume& v, const ov::Transfer2D& t2, ov::RenderSettings rs, bool useOctree,
  std::uint64_t* nonEmpty = nullptr)
{
  EXPECT_EQ(t2.Validate(v), "");
  const ov::TransferFunction tf = t2.MaxOverY();
  EXPECT_EQ(tf.Validate(), "");
  ov::Octree tree;
  EXPECT_TRUE(tree.Build(v, &tf));
  if (nonEmpty)
  {
    *nonEmpty = tree.NumberOfNonEmptyCells();
  }
  rs.transfer2D = &t2;
  rs.useOctree = useOctree;
  ov::Image img;
  const ov::Camera cam = ovtest::OrbitCamera(v, 30, 20, 96, 80, true);
  EXPECT_EQ(ov::Render(v, tree, &tf, cam, rs, img).error, "");
  return img;
}

std::vector<ov::RenderSettings> AllSettings()
{
  std::vector<ov::RenderSettings> all;
  for (auto mode : { ov::CompositingMode::FrontToBack, ov::CompositingMode::BackToFront,
         ov::CompositingMode::FirstHit })
  {
    for (bool lit : { false, true })
    {
      ov::RenderSettings rs;
      rs.mode = mode;
      rs.sampleDistance = 0.6;
      rs.firstHitOpacityThreshold = 0.2;
      rs.shading.enabled = lit;
      rs.shading.lights.push_back(ov::Light{});
      all.push_back(rs);
    }
  }
  return all;
}
} // namespace

// The lookup is bilinear between texel centres and clamped beyond the outer ones.
TEST(Transfer2D, LookupIsBilinearBetweenTexelCentres)
{
  ov::Transfer2D t = Table(4, 2, 2.0,
    [](double x, double y) {
      return std::array<float, 4>{ 0, 0, 0, float(x + y) };
    });
  float rgb[3], a;
  ASSERT_TRUE(t.Lookup(0.125, 0.5, rgb, a)); // centre of entry (0, 0)
  EXPECT_NEAR(a, 0.625, 1e-6);
  ASSERT_TRUE(t.Lookup(0.25, 1.0, rgb, a)); // halfway between (0, 0), (1, 0), (0, 1), (1, 1)
  EXPECT_FLOAT_EQ(a, 1.f);                  // 1.25, clamped to 1
  ASSERT_TRUE(t.Lookup(0.25, 0.5, rgb, a)); // halfway between (0, 0) and (1, 0)
  EXPECT_NEAR(a, 0.75, 1e-6);
  ASSERT_TRUE(t.Lookup(-3.0, -1.0, rgb, a)); // clamped to entry (0, 0)
  EXPECT_NEAR(a, 0.625, 1e-6);
  EXPECT_FALSE(t.Lookup(std::nan(""), 0.5, rgb, a));
  // MaxOverY: the columns' maxima on the columns' centres.
  const ov::TransferFunction m = t.MaxOverY();
  EXPECT_NEAR(m.OpacityAt(0.125), 1.0, 1e-6); // 0.125 + 1.5 clamped
  EXPECT_FALSE(Table(4, 2, 1.0,
    [](double, double) {
      return std::array<float, 4>{ 1, 1, 1, 0 };
    })
                 .MaxOverY()
                 .MayBeVisible(0.0, 1.0));
}

// The octree classified by MaxOverY() changes no bit of the image, in every compositing mode,
// lit and not, with the gradient and with a second array as the y axis; and it does skip.
TEST(Transfer2D, OctreeOnEqualsOff)
{
  const ovtest::OwnedVolume vol = Scene();
  const ovtest::OwnedVolume second =
    ovtest::MakeVolume(Dims, ov::VoxelType::UInt8, ov::Centering::Point,
      [](std::int64_t i, std::int64_t j, std::int64_t) { return double((7 * i + 3 * j) % 256); });
  ov::Transfer2D byArray = Table(32, 16, 255.0,
    [](double x, double y) {
      return std::array<float, 4>{ 1, float(y / 255), 0, x > 0.3 && y > 60 ? 0.6f : 0.f };
    });
  byArray.yAxis = ov::Transfer2D::YAxis::Array;
  byArray.yArray = second.view;
  const ov::Transfer2D edges = Boundaries(true);
  for (const ov::Transfer2D* t2 : std::vector<const ov::Transfer2D*>{ &edges, &byArray })
  {
    for (const ov::RenderSettings& rs : AllSettings())
    {
      std::uint64_t nonEmpty = 0;
      const ov::Image on = Draw(vol.view, *t2, rs, true, &nonEmpty);
      const ov::Image off = Draw(vol.view, *t2, rs, false);
      EXPECT_GT(MaxAlpha(on), 0.2);
      EXPECT_EQ(MaxDifference(on, off), 0.0)
        << "mode " << int(rs.mode) << " lit " << rs.shading.enabled;
      EXPECT_LT(nonEmpty, std::uint64_t((Dims[0] - 1) * (Dims[1] - 1) * (Dims[2] - 1)));
      EXPECT_GT(nonEmpty, 0u);
    }
  }
}

// A table that does not depend on y renders as the 1-D function of its rows; one that depends
// on the gradient renders differently (only the blobs' flanks, not their cores).
TEST(Transfer2D, GradientDependenceChangesTheImage)
{
  const ovtest::OwnedVolume vol = Scene();
  ov::RenderSettings rs;
  rs.sampleDistance = 0.5;
  const ov::Transfer2D flat = Boundaries(false);
  const ov::Transfer2D edges = Boundaries(true);
  const ov::Image flatImage = Draw(vol.view, flat, rs, true);
  const ov::Image edgeImage = Draw(vol.view, edges, rs, true);

  // The same function as a 1-D table on the columns' centres.
  std::vector<float> rgb, op;
  for (int i = 0; i < flat.width; ++i)
  {
    rgb.insert(rgb.end(), flat.rgba.begin() + 4 * i, flat.rgba.begin() + 4 * i + 3);
    op.push_back(flat.rgba[std::size_t(4 * i + 3)]);
  }
  ov::TransferFunction oneD;
  const double half = 0.5 / flat.width;
  oneD.SetTables(half, 1.0 - half, rgb, op, 1.0);
  ov::Octree tree;
  ASSERT_TRUE(tree.Build(vol.view, &oneD));
  ov::Image oneDImage;
  ov::RenderSettings rs1 = rs;
  rs1.precision = ov::Precision::Reference;
  ASSERT_EQ(ov::Render(vol.view, tree, &oneD, ovtest::OrbitCamera(vol.view, 30, 20, 96, 80, true),
              rs1, oneDImage)
              .error,
    "");
  EXPECT_GT(MaxAlpha(flatImage), 0.5);
  // Interpolating before or after the step correction (the window's opacity steps): at most a
  // few hundredths apart where a sample meets a step, 0.029 measured.
  EXPECT_LT(MaxDifference(flatImage, oneDImage), 0.04);
  EXPECT_GT(MaxDifference(flatImage, edgeImage), 0.15);
  EXPECT_GT(MaxAlpha(edgeImage), 0.2);
  // Less material where the gradient is required: total opacity drops.
  double flatSum = 0, edgeSum = 0;
  for (std::size_t p = 3; p < flatImage.rgba.size(); p += 4)
  {
    flatSum += flatImage.rgba[p];
    edgeSum += edgeImage.rgba[p];
  }
  double oneSum = 0;
  for (std::size_t p = 3; p < oneDImage.rgba.size(); p += 4)
  {
    oneSum += oneDImage.rgba[p];
  }
  std::printf("alpha sums: flat %.3f edges %.3f 1-D %.3f\n", flatSum, edgeSum, oneSum);
  EXPECT_LT(edgeSum, 0.9 * flatSum);
  EXPECT_NEAR(flatSum, oneSum, 0.005 * oneSum);
}

// The second array as the y axis: a constant second array picks one row of the table.
TEST(Transfer2D, SecondArrayPicksTheRow)
{
  const ovtest::OwnedVolume vol = Scene();
  const auto constant = [](double c)
  {
    return ovtest::MakeVolume(Dims, ov::VoxelType::Float32, ov::Centering::Point,
      [c](std::int64_t, std::int64_t, std::int64_t) { return c; });
  };
  const ovtest::OwnedVolume zero = constant(0.0), one = constant(1.0);
  // Row 0 transparent, row 1 a ramp.
  const auto row = [](double x, double y) {
    return std::array<float, 4>{ float(x), 0.5f, 0.2f, y > 0.5 && x > 0.2 ? float(x) : 0.f };
  };
  ov::Transfer2D t2 = Table(40, 2, 1.0, row);
  t2.yAxis = ov::Transfer2D::YAxis::Array;
  ov::Transfer2D rowOne =
    Table(40, 2, 1.0, [&](double x, double) { return row(x, 1.0); }); // y-independent
  ov::RenderSettings rs;
  t2.yArray = zero.view;
  EXPECT_EQ(MaxAlpha(Draw(vol.view, t2, rs, true)), 0.0);
  t2.yArray = one.view;
  const ov::Image picked = Draw(vol.view, t2, rs, true);
  EXPECT_GT(MaxAlpha(picked), 0.3);
  EXPECT_EQ(MaxDifference(picked, Draw(vol.view, rowOne, rs, true)), 0.0);
  // A wrong-sized second array or component is refused.
  t2.yComponent = 1;
  EXPECT_NE(t2.Validate(vol.view), "");
}
