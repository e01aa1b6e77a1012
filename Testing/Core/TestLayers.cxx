// SPDX-License-Identifier: BSD-3-Clause
// Per-pixel compositing of disjoint pieces in visibility order (ov::CompositeLayers): the order
// comes from the depths, not the list; first-hit takes the nearest; and a volume cut into blocks
// that share a point layer (a multiblock dataset's leaves), each rendered on its own on the
// common sample grid and composited, equals the uncut volume's image.
#include "ovLayers.h"
#include "ovOctree.h"
#include "ovRenderer.h"
#include "ovTestScenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace
{
using ovtest::MakeVolume;
using ovtest::MaxDifference;
using ovtest::OwnedVolume;

ov::ImageLayer LayerOf(const ov::Image& img, int order)
{
  ov::ImageLayer l;
  l.width = img.width;
  l.height = img.height;
  l.rgba = img.rgba.data();
  l.depth = img.depth.data();
  l.value = img.value.empty() ? nullptr : img.value.data();
  l.order = order;
  return l;
}

TEST(Layers, OrderFromDepthNotFromList)
{
  // One pixel, two premultiplied contributions: red in front (depth 0.2), blue behind (0.6).
  const std::vector<float> red{ 0.5f, 0, 0, 0.5f }, blue{ 0, 0, 0.8f, 0.8f };
  const std::vector<float> near{ 0.2f }, far{ 0.6f };
  ov::ImageLayer a, b;
  a.width = a.height = b.width = b.height = 1;
  a.rgba = red.data();
  a.depth = near.data();
  b.rgba = blue.data();
  b.depth = far.data();
  for (bool nearFirst : { true, false })
  {
    std::vector<float> rgba, depth;
    ov::CompositeLayers(
      nearFirst ? std::vector<ov::ImageLayer>{ a, b } : std::vector<ov::ImageLayer>{ b, a }, 1, 1,
      2.0, false, 1, rgba, &depth);
    EXPECT_FLOAT_EQ(rgba[0], 0.5f);
    EXPECT_FLOAT_EQ(rgba[2], 0.4f); // (1 - 0.5) * 0.8
    EXPECT_FLOAT_EQ(rgba[3], 0.9f);
    EXPECT_FLOAT_EQ(depth[0], 0.2f);
  }
  // First hit: the nearest alone; termination: nothing behind an opaque-enough front.
  std::vector<float> rgba;
  ov::CompositeLayers({ b, a }, 1, 1, 2.0, true, 1, rgba, nullptr);
  EXPECT_FLOAT_EQ(rgba[2], 0.f);
  EXPECT_FLOAT_EQ(rgba[3], 0.5f);
  ov::CompositeLayers({ b, a }, 1, 1, 0.5, false, 1, rgba, nullptr);
  EXPECT_FLOAT_EQ(rgba[3], 0.5f);
  // Empty pixels (alpha 0) and pixels outside a layer's window contribute nothing.
  ov::ImageLayer off = b;
  off.x0 = 1;
  std::vector<float> depth;
  ov::CompositeLayers({ off }, 1, 1, 2.0, false, 1, rgba, &depth);
  EXPECT_FLOAT_EQ(rgba[3], 0.f);
  EXPECT_FLOAT_EQ(depth[0], 1.f);
}

// Intensity projections combine by the extreme value, not by blending: the layer holding the
// largest (smallest) value gives the pixel, even when its classification is transparent; equal
// values go to the nearer layer; pixels without a value (NaN) and layers without values do not
// take part.
TEST(Layers, IntensityProjectionsTakeTheExtreme)
{
  const std::vector<float> red{ 0.5f, 0, 0, 0.5f }, clear{ 0, 0, 0, 0 }, blue{ 0, 0, 0.8f, 0.8f };
  const std::vector<float> near{ 0.2f }, far{ 0.6f }, none{ 1.f };
  const double nan = std::nan("");
  const std::vector<double> v3{ 3.0 }, v7{ 7.0 }, v5{ 5.0 }, vNaN{ nan };
  auto layer = [](const std::vector<float>& c, const std::vector<float>& d,
                 const std::vector<double>& v, int order)
  {
    ov::ImageLayer l;
    l.width = l.height = 1;
    l.rgba = c.data();
    l.depth = d.data();
    l.value = v.data();
    l.order = order;
    return l;
  };
  std::vector<float> rgba, depth;
  std::vector<double> value;
  // red (3, near), transparent (7, far), blue (5, far): the maximum is the transparent 7.
  const std::vector<ov::ImageLayer> three{ layer(red, near, v3, 0), layer(clear, none, v7, 1),
    layer(blue, far, v5, 2) };
  ov::SelectExtremeLayers(three, 1, 1, true, 1, rgba, &depth, &value);
  EXPECT_FLOAT_EQ(rgba[3], 0.f);
  EXPECT_EQ(value[0], 7.0);
  ov::SelectExtremeLayers(three, 1, 1, false, 1, rgba, &depth, &value);
  EXPECT_FLOAT_EQ(rgba[0], 0.5f);
  EXPECT_FLOAT_EQ(depth[0], 0.2f);
  EXPECT_EQ(value[0], 3.0);
  // Ties: the nearer layer, whatever the list's order.
  ov::SelectExtremeLayers(
    { layer(blue, far, v5, 0), layer(red, near, v5, 1) }, 1, 1, true, 1, rgba, &depth, &value);
  EXPECT_FLOAT_EQ(rgba[0], 0.5f);
  EXPECT_FLOAT_EQ(depth[0], 0.2f);
  // NaN and layers without values: nothing.
  ov::ImageLayer plain = layer(blue, far, v5, 0);
  plain.value = nullptr;
  ov::SelectExtremeLayers(
    { layer(red, near, vNaN, 1), plain }, 1, 1, true, 1, rgba, &depth, &value);
  EXPECT_FLOAT_EQ(rgba[3], 0.f);
  EXPECT_FLOAT_EQ(depth[0], 1.f);
  EXPECT_TRUE(std::isnan(value[0]));
}

// Blocks [from, to] (point or cell indices along each axis) of `whole`, as their own volumes.
OwnedVolume Block(const OwnedVolume& whole, std::array<std::int64_t, 3> from,
  std::array<std::int64_t, 3> to, const ovtest::ValueFn& fn)
{
  const ov::Volume& w = whole.view;
  std::array<std::int64_t, 3> dims;
  std::array<double, 3> origin;
  for (int a = 0; a < 3; ++a)
  {
    dims[a] = to[a] - from[a] + 1;
    origin[a] = w.origin[a] + w.spacing[a] * double(from[a]);
  }
  return MakeVolume(
    dims, w.type, w.centering,
    [&](std::int64_t i, std::int64_t j, std::int64_t k)
    { return fn(i + from[0], j + from[1], k + from[2]); },
    w.spacing, origin);
}

// Renders the blocks on the whole box's sample grid and composites them.
ov::Image RenderBlocks(const std::vector<OwnedVolume>& blocks, const ov::Volume& whole,
  const ov::TransferFunction& tf, const ov::Camera& cam, ov::RenderSettings rs)
{
  rs.sampleAnchor.enabled = true;
  const auto lo = whole.BoundsMin(), hi = whole.BoundsMax();
  rs.sampleAnchor.bounds = { lo[0], hi[0], lo[1], hi[1], lo[2], hi[2] };
  std::vector<ov::Image> images(blocks.size());
  std::vector<ov::ImageLayer> layers;
  for (std::size_t b = 0; b < blocks.size(); ++b)
  {
    ov::Octree tree;
    tree.Build(blocks[b].view, &tf);
    const ov::FrameStats stats = ov::Render(blocks[b].view, tree, &tf, cam, rs, images[b]);
    EXPECT_TRUE(stats.error.empty()) << stats.error;
    layers.push_back(LayerOf(images[b], int(b)));
  }
  ov::Image out;
  out.width = cam.width;
  out.height = cam.height;
  if (ov::IsIntensityMode(rs.mode))
  {
    ov::SelectExtremeLayers(layers, cam.width, cam.height,
      rs.mode == ov::CompositingMode::MaximumIntensity, 0, out.rgba, &out.depth, &out.value);
    return out;
  }
  const double stop =
    rs.mode == ov::CompositingMode::FrontToBack ? rs.earlyTerminationOpacity : 2.0;
  ov::CompositeLayers(layers, cam.width, cam.height, stop, rs.mode == ov::CompositingMode::FirstHit,
    0, out.rgba, &out.depth);
  return out;
}

TEST(Layers, BlocksSharingFacesEqualTheWhole)
{
  const std::array<std::int64_t, 3> dims{ 24, 20, 18 };
  for (ov::Centering centering : { ov::Centering::Point, ov::Centering::Cell })
  {
    const ovtest::ValueFn fn = ovtest::SmoothField(dims);
    const OwnedVolume whole = MakeVolume(dims, ov::VoxelType::Float32, centering, fn);
    // 2 x 2 x 1 blocks; point data: neighbours share the point layer at the cut, as blocks cut
    // from one grid do; cell data: the cells are divided between them.
    const bool points = centering == ov::Centering::Point;
    const std::int64_t cx = 11, cy = 9, share = points ? 0 : 1;
    std::vector<OwnedVolume> blocks;
    for (auto y : { std::array<std::int64_t, 2>{ 0, cy }, { cy + share, dims[1] - 1 } })
    {
      for (auto x : { std::array<std::int64_t, 2>{ 0, cx }, { cx + share, dims[0] - 1 } })
      {
        blocks.push_back(Block(whole, { x[0], y[0], 0 }, { x[1], y[1], dims[2] - 1 }, fn));
      }
    }
    const ov::TransferFunction tf = ovtest::RampTF(0, 1, 0.3, 0.4);
    ov::Octree tree;
    tree.Build(whole.view, &tf);
    for (ov::CompositingMode mode : { ov::CompositingMode::FrontToBack,
           ov::CompositingMode::BackToFront, ov::CompositingMode::FirstHit,
           ov::CompositingMode::MaximumIntensity, ov::CompositingMode::MinimumIntensity })
    {
      for (double azimuth : { 30.0, 200.0 })
      {
        const ov::Camera cam = ovtest::OrbitCamera(whole.view, azimuth, 25, 96, 80, true);
        ov::RenderSettings rs;
        rs.mode = mode;
        rs.firstHitOpacityThreshold = 0.1;
        rs.numberOfThreads = 1;
        rs.earlyTerminationOpacity = 1 - 0.5 / 255; // the mapper's default
        ov::Image ref;
        ov::Render(whole.view, tree, &tf, cam, rs, ref);
        const ov::Image split = RenderBlocks(blocks, whole.view, tf, cam, rs);
        // Cells are integrated exactly: rounding only. Points: the step across a shared face is
        // two partial steps in the blocks. Front to back: a block behind goes on where the one
        // ray would have stopped, adding at most the light termination leaves out.
        const double stopped =
          mode == ov::CompositingMode::FrontToBack ? 1 - rs.earlyTerminationOpacity : 0.0;
        const double bound = (points ? 2e-3 : 1e-5) + stopped;
        EXPECT_LT(MaxDifference(split, ref), bound)
          << "centering " << int(centering) << " mode " << int(mode) << " azimuth " << azimuth;
        double maxAlpha = 0, depthDiff = 0;
        for (std::size_t i = 0; i < ref.depth.size(); ++i)
        {
          maxAlpha = std::max(maxAlpha, double(ref.rgba[4 * i + 3]));
          if (mode == ov::CompositingMode::FirstHit)
          {
            depthDiff = std::max(depthDiff, double(std::fabs(split.depth[i] - ref.depth[i])));
          }
        }
        EXPECT_GT(maxAlpha, 0.3);
        EXPECT_LT(depthDiff, 1e-6);
        // And it can fail: without the last block the picture is far off.
        std::vector<OwnedVolume> three(blocks.begin(), blocks.end() - 1);
        EXPECT_GT(MaxDifference(RenderBlocks(three, whole.view, tf, cam, rs), ref), 0.05);
      }
    }
  }
}
} // namespace
