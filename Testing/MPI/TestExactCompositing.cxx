// SPDX-License-Identifier: BSD-3-Clause
// The per-pixel arithmetic of exact parallel compositing (vtkOctreeVolumeCompositor), without
// MPI: partial images of pieces composited by depth, the one rounding into IceT's 8-bit tile,
// and the resampling of a reduced image.
#include "vtkOctreeVolumeCompositor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace
{
using Layer = vtkOctreeVolumeCompositor::Layer;

// A layer of w x h pixels at (x0, y0), every pixel the same premultiplied colour and depth.
std::vector<float> Uniform(int w, int h, float r, float g, float b, float a, float depth)
{
  std::vector<float> p;
  for (int i = 0; i < w * h; ++i)
  {
    p.insert(p.end(), { r, g, b, a, depth });
  }
  return p;
}

Layer MakeLayer(const std::vector<float>& pixels, int x0, int y0, int w, int h, int rank)
{
  Layer l;
  l.x0 = x0;
  l.y0 = y0;
  l.width = w;
  l.height = h;
  l.rank = rank;
  l.pixels = pixels.data();
  return l;
}
} // namespace

// Layers blend front to back in the order of their depths, whatever their order in the list.
TEST(ExactCompositing, LayersBlendInDepthOrder)
{
  const auto near = Uniform(3, 2, 0.2f, 0.1f, 0.0f, 0.4f, 0.3f);
  const auto far = Uniform(4, 4, 0.0f, 0.3f, 0.5f, 0.6f, 0.7f);
  for (bool nearFirst : { true, false })
  {
    std::vector<Layer> layers;
    const Layer a = MakeLayer(near, 1, 1, 3, 2, 0), b = MakeLayer(far, 0, 0, 4, 4, 1);
    layers = nearFirst ? std::vector<Layer>{ a, b } : std::vector<Layer>{ b, a };
    std::vector<float> rgba;
    vtkOctreeVolumeCompositor::CompositeLayers(layers, 5, 5, 2.0, rgba);
    ASSERT_EQ(rgba.size(), 5u * 5u * 4u);
    auto at = [&](int x, int y, int k) { return rgba[4 * (y * 5 + x) + k]; };
    // Both layers: near over far.
    const float expect[4] = { 0.2f, 0.1f + 0.6f * 0.3f, 0.6f * 0.5f, 0.4f + 0.6f * 0.6f };
    for (int k = 0; k < 4; ++k)
    {
      EXPECT_NEAR(at(2, 2, k), expect[k], 1e-7) << k;
      EXPECT_NEAR(at(0, 0, k), far[k], 1e-7) << k; // the far layer only
      EXPECT_EQ(at(4, 4, k), 0.f);                 // no layer
    }
  }
}

// Equal depths: the lower rank is in front (a deterministic order); empty pixels of a layer
// (alpha 0) do not take part.
TEST(ExactCompositing, TiesAndEmptyPixels)
{
  const auto a = Uniform(1, 1, 0.5f, 0.f, 0.f, 0.5f, 0.5f);
  const auto b = Uniform(1, 1, 0.f, 0.5f, 0.f, 0.5f, 0.5f);
  const auto empty = Uniform(1, 1, 0.f, 0.f, 0.f, 0.f, 0.1f);
  std::vector<float> rgba;
  vtkOctreeVolumeCompositor::CompositeLayers(
    { MakeLayer(b, 0, 0, 1, 1, 3), MakeLayer(empty, 0, 0, 1, 1, 0), MakeLayer(a, 0, 0, 1, 1, 2) },
    1, 1, 2.0, rgba);
  EXPECT_FLOAT_EQ(rgba[0], 0.5f);  // rank 2 in front
  EXPECT_FLOAT_EQ(rgba[1], 0.25f); // rank 3 behind it
  EXPECT_FLOAT_EQ(rgba[3], 0.75f);
}

// Front to back stops where the single ray would: layers behind an accumulated opacity at or
// over the termination opacity are left out.
TEST(ExactCompositing, EarlyTermination)
{
  const auto opaque = Uniform(1, 1, 0.9f, 0.f, 0.f, 0.995f, 0.2f);
  const auto behind = Uniform(1, 1, 0.f, 1.f, 0.f, 1.f, 0.8f);
  const std::vector<Layer> layers{ MakeLayer(opaque, 0, 0, 1, 1, 0),
    MakeLayer(behind, 0, 0, 1, 1, 1) };
  std::vector<float> stopped, full;
  vtkOctreeVolumeCompositor::CompositeLayers(layers, 1, 1, 0.99, stopped);
  vtkOctreeVolumeCompositor::CompositeLayers(layers, 1, 1, 2.0, full);
  EXPECT_FLOAT_EQ(stopped[1], 0.f);
  EXPECT_NEAR(full[1], 0.005f, 1e-6);
  EXPECT_NEAR(full[3], 1.f, 1e-6);
}

// Over IceT's premultiplied 8-bit composite: c = 255 v + (1 - a_v) c, rounded once; pixels
// the volume leaves empty keep their bytes exactly.
TEST(ExactCompositing, BlendOverRoundsOnce)
{
  std::vector<float> v = { 0.1f, 0.2f, 0.3f, 0.5f, 0, 0, 0, 0, 1.f, 1.f, 1.f, 1.f };
  std::vector<unsigned char> tile = { 200, 100, 50, 255, 7, 8, 9, 255, 10, 20, 30, 255 };
  vtkOctreeVolumeCompositor::BlendOver(v.data(), 3, 1, tile.data());
  const unsigned char expect[12] = { 126, 101, 102, 255, 7, 8, 9, 255, 255, 255, 255, 255 };
  for (int i = 0; i < 12; ++i)
  {
    // 255 * 0.1 + 0.5 * 200 = 125.5 -> 126 (the first), ...
    EXPECT_EQ(int(tile[i]), int(expect[i])) << i;
  }
}

// Resampling as linear texture filtering does: the same size is the identity, a constant image
// stays constant, a ramp doubled in size interpolates between texel centres.
TEST(ExactCompositing, ResampleLikeLinearFiltering)
{
  std::vector<float> ramp;
  for (int y = 0; y < 2; ++y)
  {
    for (int x = 0; x < 4; ++x)
    {
      ramp.insert(ramp.end(), { float(x), 0.5f, float(y), 1.f });
    }
  }
  std::vector<float> same, twice;
  vtkOctreeVolumeCompositor::Resample(ramp, 4, 2, 4, 2, same);
  EXPECT_EQ(same, ramp);
  vtkOctreeVolumeCompositor::Resample(ramp, 4, 2, 8, 4, twice);
  ASSERT_EQ(twice.size(), 8u * 4u * 4u);
  auto at = [&](int x, int y, int k) { return twice[4 * (y * 8 + x) + k]; };
  EXPECT_FLOAT_EQ(at(0, 0, 0), 0.f);   // clamped at the edge
  EXPECT_FLOAT_EQ(at(1, 0, 0), 0.25f); // centre 1.5 / 2 - 0.5 = 0.25 texels
  EXPECT_FLOAT_EQ(at(2, 0, 0), 0.75f);
  EXPECT_FLOAT_EQ(at(7, 0, 0), 3.f);
  EXPECT_FLOAT_EQ(at(3, 1, 2), 0.25f);
  for (int i = 0; i < 32; ++i)
  {
    EXPECT_FLOAT_EQ(twice[4 * i + 1], 0.5f);
    EXPECT_FLOAT_EQ(twice[4 * i + 3], 1.f);
  }
}

// Intensity projections: a value survives its two-float encoding to about 48 bits (NaN stays
// NaN); the layer with the extreme value gives the pixel as it is, even when transparent, and a
// layer of the plain five floats per pixel takes no part.
TEST(ExactCompositing, IntensityProjectionsSelectTheExtreme)
{
  for (double v : { 0.0, 1.0 / 3.0, -277.123456789012345, 1e30 })
  {
    float parts[2];
    vtkOctreeVolumeCompositor::EncodeValue(v, parts);
    EXPECT_NEAR(vtkOctreeVolumeCompositor::DecodeValue(parts), v, std::fabs(v) * 1e-14) << v;
  }
  float parts[2];
  vtkOctreeVolumeCompositor::EncodeValue(std::nan(""), parts);
  EXPECT_TRUE(std::isnan(vtkOctreeVolumeCompositor::DecodeValue(parts)));
  // Two values that one float cannot tell apart: the larger wins.
  const double big = 100.0 + 1e-9, small = 100.0;
  auto pixels = [](float r, float g, float b, float a, float depth, double v)
  {
    std::vector<float> p{ r, g, b, a, depth, 0, 0 };
    vtkOctreeVolumeCompositor::EncodeValue(v, &p[5]);
    return p;
  };
  const auto red = pixels(0.5f, 0, 0, 0.5f, 0.2f, small);
  const auto blue = pixels(0, 0, 0.8f, 0.8f, 0.6f, big);
  const auto clear = pixels(0, 0, 0, 0, 1.f, 300.0);
  Layer a = MakeLayer(red, 0, 0, 1, 1, 0), b = MakeLayer(blue, 0, 0, 1, 1, 1),
        c = MakeLayer(clear, 0, 0, 1, 1, 2);
  a.floats = b.floats = c.floats = 7;
  std::vector<float> rgba;
  vtkOctreeVolumeCompositor::SelectExtremes({ a, b }, 1, 1, true, rgba);
  EXPECT_FLOAT_EQ(rgba[2], 0.8f);
  EXPECT_FLOAT_EQ(rgba[3], 0.8f);
  vtkOctreeVolumeCompositor::SelectExtremes({ b, a }, 1, 1, false, rgba);
  EXPECT_FLOAT_EQ(rgba[0], 0.5f);
  EXPECT_FLOAT_EQ(rgba[3], 0.5f);
  vtkOctreeVolumeCompositor::SelectExtremes({ a, c, b }, 1, 1, true, rgba);
  EXPECT_FLOAT_EQ(rgba[3], 0.f); // the transparent maximum, not a blend of the others
  const auto plain = Uniform(1, 1, 0.1f, 0.1f, 0.1f, 0.9f, 0.1f);
  vtkOctreeVolumeCompositor::SelectExtremes(
    { MakeLayer(plain, 0, 0, 1, 1, 3), a }, 1, 1, true, rgba);
  EXPECT_FLOAT_EQ(rgba[0], 0.5f);
}
