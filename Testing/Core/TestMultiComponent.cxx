// SPDX-License-Identifier: BSD-3-Clause
// Multi-component voxels read in place (Volume::components, scalarComponent, color;
// Voxels<Tuple<S>>): a component, or the magnitude, renders and classifies exactly as a
// one-component volume holding that quantity; dependent colours take the opacity from the
// scalar and the colour from the other components.
#include "ovOctree.h"
#include "ovRenderer.h"
#include "ovTestScenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace
{
using ovtest::MaxDifference;
using ovtest::OwnedVolume;

const std::array<std::int64_t, 3> Dims{ 17, 15, 13 };

// N interleaved components of type T; component c at (i, j, k) is fn(c, i, j, k).
template <typename T>
struct Interleaved
{
  std::vector<T> values;
  ov::Volume view;
};

template <typename T>
Interleaved<T> MakeInterleaved(int n, ov::VoxelType type, ov::Centering centering,
  const std::function<double(int, std::int64_t, std::int64_t, std::int64_t)>& fn)
{
  Interleaved<T> v;
  v.view.dims = Dims;
  v.view.type = type;
  v.view.centering = centering;
  v.view.components = n;
  v.values.resize(std::size_t(Dims[0] * Dims[1] * Dims[2] * n));
  for (std::int64_t k = 0; k < Dims[2]; ++k)
  {
    for (std::int64_t j = 0; j < Dims[1]; ++j)
    {
      for (std::int64_t i = 0; i < Dims[0]; ++i)
      {
        for (int c = 0; c < n; ++c)
        {
          v.values[v.view.Index(i, j, k) * std::size_t(n) + std::size_t(c)] = T(fn(c, i, j, k));
        }
      }
    }
  }
  v.view.data = v.values.data();
  return v;
}

ov::Image Draw(const ov::Volume& v, const ov::TransferFunction* tf, const ov::Camera& cam,
  const ov::RenderSettings& rs, std::uint64_t* nonEmpty = nullptr)
{
  EXPECT_EQ(v.Validate(), "");
  ov::Octree tree;
  EXPECT_TRUE(tree.Build(v, tf));
  if (nonEmpty)
  {
    *nonEmpty = tree.NumberOfNonEmptyCells();
  }
  ov::Image img;
  EXPECT_EQ(ov::Render(v, tree, tf, cam, rs, img).error, "");
  return img;
}

double Component(int c, std::int64_t i, std::int64_t j, std::int64_t k)
{
  const auto f = ovtest::SmoothField(Dims);
  return c == 0 ? f(i, j, k) : (c == 1 ? f(j % 13, k, i % 13) : 1.0 - f(k, i % 13, j));
}
} // namespace

// Component c and the magnitude of a 3-component float32 array render bit for bit as the
// one-component float64 volume holding that quantity (computed the same way, in double), with
// the same octree, in every mode, point and cell data, lit and not.
TEST(MultiComponent, ComponentAndMagnitudeEqualTheirScalarVolume)
{
  const ov::TransferFunction tf = ovtest::RampTF(0.2, 1.6, 0.45, 0.6);
  for (auto centering : { ov::Centering::Point, ov::Centering::Cell })
  {
    const auto vec = MakeInterleaved<float>(3, ov::VoxelType::Float32, centering, Component);
    for (int which : { 0, 2, ov::Volume::Magnitude })
    {
      const OwnedVolume scalar = ovtest::MakeVolume(Dims, ov::VoxelType::Float64, centering,
        [&](std::int64_t i, std::int64_t j, std::int64_t k)
        {
          if (which >= 0)
          {
            return double(float(Component(which, i, j, k)));
          }
          double s = 0;
          for (int c = 0; c < 3; ++c)
          {
            const double v = double(float(Component(c, i, j, k)));
            s += v * v;
          }
          return std::sqrt(s);
        });
      ov::Volume view = vec.view;
      view.scalarComponent = which;
      for (auto mode : { ov::CompositingMode::FrontToBack, ov::CompositingMode::BackToFront,
             ov::CompositingMode::FirstHit })
      {
        for (bool lit : { false, true })
        {
          ov::RenderSettings rs;
          rs.mode = mode;
          rs.firstHitOpacityThreshold = 0.1;
          rs.shading.enabled = lit;
          rs.shading.lights.push_back(ov::Light{});
          const ov::Camera cam = ovtest::OrbitCamera(view, 30, 20, 40, 36, true);
          std::uint64_t nVec = 0, nScalar = 0;
          const ov::Image a = Draw(view, &tf, cam, rs, &nVec);
          const ov::Image b = Draw(scalar.view, &tf, cam, rs, &nScalar);
          EXPECT_GT(ovtest::MaxAlpha(a), 0.05);
          EXPECT_EQ(nVec, nScalar) << "component " << which;
          EXPECT_EQ(MaxDifference(a, b), 0.0)
            << "component " << which << " mode " << int(mode) << " lit " << lit;
          rs.useOctree = false;
          EXPECT_EQ(MaxDifference(Draw(view, &tf, cam, rs), a), 0.0) << "octree on = off";
        }
      }
    }
  }
}

// Two dependent components (colour, opacity): the opacity is the second component's alone
// (the alpha channel equals a one-component volume of it), the colour follows the first (the
// colour channels equal those of a volume whose opacity and colour both come from it where
// the two components are equal); the octree classifies on the opacity component.
TEST(MultiComponent, DependentColourAndOpacity)
{
  const ov::TransferFunction tf = ovtest::RampTF(0.0, 1.0, 0.3, 0.5);
  for (auto centering : { ov::Centering::Point, ov::Centering::Cell })
  {
    auto two = MakeInterleaved<float>(2, ov::VoxelType::Float32, centering,
      [](int c, std::int64_t i, std::int64_t j, std::int64_t k)
      { return Component(c == 0 ? 2 : 0, i, j, k); });
    two.view.scalarComponent = 1;
    two.view.color = ov::DependentColor::OneComponent;
    const OwnedVolume opacityOnly = ovtest::MakeVolume(Dims, ov::VoxelType::Float32, centering,
      [](std::int64_t i, std::int64_t j, std::int64_t k) { return Component(0, i, j, k); });
    ov::RenderSettings rs;
    rs.earlyTerminationOpacity = 1;
    const ov::Camera cam = ovtest::OrbitCamera(two.view, 30, 20, 40, 36, true);
    std::uint64_t nTwo = 0, nOne = 0;
    const ov::Image a = Draw(two.view, &tf, cam, rs, &nTwo);
    const ov::Image b = Draw(opacityOnly.view, &tf, cam, rs, &nOne);
    EXPECT_EQ(nTwo, nOne);
    double alphaDiff = 0, colourDiff = 0;
    for (std::size_t p = 0; p < a.rgba.size(); p += 4)
    {
      alphaDiff = std::max(alphaDiff, std::fabs(double(a.rgba[p + 3]) - b.rgba[p + 3]));
      for (int q = 0; q < 3; ++q)
      {
        colourDiff = std::max(colourDiff, std::fabs(double(a.rgba[p + q]) - b.rgba[p + q]));
      }
    }
    EXPECT_GT(ovtest::MaxAlpha(a), 0.05);
    // Whole steps: PostClassifier interpolates the step table's corrected opacity, the
    // dependent classifier corrects the interpolated one (measured 1e-4; cells: exact).
    EXPECT_LT(alphaDiff, centering == ov::Centering::Cell ? 1e-6 : 2e-3);
    EXPECT_GT(colourDiff, 0.02) << "the colour must come from the other component";
    // Both components equal: the colour is the same too.
    auto same = MakeInterleaved<float>(2, ov::VoxelType::Float32, centering,
      [](int, std::int64_t i, std::int64_t j, std::int64_t k) { return Component(0, i, j, k); });
    same.view.scalarComponent = 1;
    same.view.color = ov::DependentColor::OneComponent;
    EXPECT_LT(MaxDifference(Draw(same.view, &tf, cam, rs), b),
      centering == ov::Centering::Cell ? 1e-6 : 2e-3);
  }
}

// Four dependent uint8 components: colour = components 0..2 / 255, opacity = the transfer
// function at component 3, trilinear like the scalar.
TEST(MultiComponent, DependentRGBPointData)
{
  const ov::TransferFunction tf = ovtest::RampTF(0.0, 255.0, 0.2, 0.8);
  auto rgba = MakeInterleaved<std::uint8_t>(4, ov::VoxelType::UInt8, ov::Centering::Point,
    [](int c, std::int64_t i, std::int64_t j, std::int64_t k)
    {
      const double rgb[3] = { 230, 40, 90 };
      return c < 3 ? rgb[c] : std::round(255 * Component(0, i, j, k));
    });
  rgba.view.scalarComponent = 3;
  rgba.view.color = ov::DependentColor::RGB;
  ov::RenderSettings rs;
  rs.mode = ov::CompositingMode::FirstHit;
  rs.firstHitOpacityThreshold = 0.05;
  const ov::Camera cam = ovtest::OrbitCamera(rgba.view, 30, 20, 40, 36, true);
  const ov::Image img = Draw(rgba.view, &tf, cam, rs);
  int hits = 0;
  for (std::size_t p = 0; p < img.rgba.size(); p += 4)
  {
    if (img.rgba[p + 3] > 0)
    {
      ++hits;
      EXPECT_NEAR(img.rgba[p + 0], 230 / 255.0, 1e-6);
      EXPECT_NEAR(img.rgba[p + 1], 40 / 255.0, 1e-6);
      EXPECT_NEAR(img.rgba[p + 2], 90 / 255.0, 1e-6);
    }
  }
  EXPECT_GT(hits, 100);
  // Validation: RGB colours need four uint8 components with the scalar the fourth.
  ov::Volume bad = rgba.view;
  bad.scalarComponent = 0;
  EXPECT_NE(bad.Validate(), "");
}
