// SPDX-License-Identifier: BSD-3-Clause
// Clip planes, cropping, shading and gradient opacity in ov::Render.
#include "ovRenderer.h"

#include "ovCamera.h"
#include "ovOctree.h"
#include "ovTestScenes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace
{

using ovtest::OwnedVolume;

ov::Image Draw(const OwnedVolume& v, const ov::TransferFunction* tf, const ov::Camera& cam,
  const ov::RenderSettings& rs)
{
  ov::Octree tree;
  EXPECT_TRUE(tree.Build(v.view, tf));
  ov::Image img;
  EXPECT_EQ(ov::Render(v.view, tree, tf, cam, rs, img).error, "");
  return img;
}

// The worst channel difference between `all` and pieces a, b (split on x) blended in visibility
// order; the camera's x (sin(azimuth) > 0: the +x side) decides which piece is in front.
double WorstBlendError(const ov::Image& all, const ov::Image& a, const ov::Image& b, double azimuth)
{
  const bool hiInFront = std::sin(azimuth * M_PI / 180) > 0;
  const ov::Image& front = hiInFront ? b : a;
  const ov::Image& back = hiInFront ? a : b;
  double worst = 0;
  for (std::size_t p = 0; p < all.rgba.size(); p += 4)
  {
    for (int c = 0; c < 4; ++c)
    {
      const double blended = front.rgba[p + c] + (1 - front.rgba[p + 3]) * back.rgba[p + c];
      worst = std::max(worst, std::fabs(blended - all.rgba[p + c]));
    }
  }
  return worst;
}

} // namespace

using ovtest::MaxAlpha;
using ovtest::MaxDifference;
using ovtest::TopDown;

// A plane keeping z <= 5 halves a constant slab spanning z in [0, 10].
TEST(RendererOptions, ClipPlaneCutsTheSlab)
{
  const double a = 0.15;
  const ov::TransferFunction tf =
    ov::TransferFunction::FromNodes({ { 0, 1, 1, 1, a }, { 1, 1, 1, 1, a } }, 8);
  for (auto centering : { ov::Centering::Cell, ov::Centering::Point })
  {
    const std::array<std::int64_t, 3> dims{ 4, 4, centering == ov::Centering::Cell ? 10 : 11 };
    const OwnedVolume vol = ovtest::MakeVolume(dims, ov::VoxelType::Float32, centering,
      [](std::int64_t, std::int64_t, std::int64_t) { return 0.5; });
    ov::RenderSettings rs;
    rs.earlyTerminationOpacity = 1;
    rs.sampleDistance = 0.7;
    rs.clipPlanes.push_back({ { 0, 0, -1 }, 5.0 });
    const ov::Image img = Draw(vol, &tf, TopDown(vol.view, 8, 8, 1.5), rs);
    EXPECT_NEAR(img.rgba[4 * (4 * 8 + 4) + 3], 1 - std::pow(1 - a, 5.0), 2e-6);
    // A second plane that excludes everything.
    rs.clipPlanes.push_back({ { 0, 0, 1 }, -6.0 });
    EXPECT_EQ(MaxAlpha(Draw(vol, &tf, TopDown(vol.view, 8, 8, 1.5), rs)), 0.0);
  }
}

// Cropping to the middle region equals zeroing the voxels outside it, and the inverse flags
// equal zeroing the voxels inside; planes on cell boundaries make it exact for cell data.
TEST(RendererOptions, CroppingRegionsEqualMaskedData)
{
  const std::array<std::int64_t, 3> d{ 16, 14, 12 };
  const std::array<double, 3> spacing{ 0.5, 0.7, 1.1 };
  const std::array<double, 3> origin{ 3, -2, 5 };
  auto f = ovtest::Blobs(d, 5, 3.5, 4);
  auto value = [&](std::int64_t i, std::int64_t j, std::int64_t k)
  { return std::round(200 * f(i, j, k)); };
  const std::array<std::int64_t, 6> box{ 4, 11, 3, 9, 2, 8 }; // cells [4,11) x [3,9) x [2,8)
  auto inside = [&](std::int64_t i, std::int64_t j, std::int64_t k)
  { return i >= box[0] && i < box[1] && j >= box[2] && j < box[3] && k >= box[4] && k < box[5]; };
  const ov::TransferFunction tf = ovtest::RampTF(0, 200, 0.15, 0.6);
  const OwnedVolume vol =
    ovtest::MakeVolume(d, ov::VoxelType::UInt8, ov::Centering::Cell, value, spacing, origin);
  const OwnedVolume in = ovtest::MakeVolume(
    d, ov::VoxelType::UInt8, ov::Centering::Cell,
    [&](std::int64_t i, std::int64_t j, std::int64_t k)
    { return inside(i, j, k) ? value(i, j, k) : 0.0; },
    spacing, origin);
  const OwnedVolume out = ovtest::MakeVolume(
    d, ov::VoxelType::UInt8, ov::Centering::Cell,
    [&](std::int64_t i, std::int64_t j, std::int64_t k)
    { return inside(i, j, k) ? 0.0 : value(i, j, k); },
    spacing, origin);
  ov::RenderSettings rs;
  rs.cropping.enabled = true;
  for (int q = 0; q < 6; ++q)
  {
    rs.cropping.planes[q] = origin[q / 2] + spacing[q / 2] * double(box[q]);
  }
  for (bool perspective : { true, false })
  {
    for (auto mode : { ov::CompositingMode::FrontToBack, ov::CompositingMode::BackToFront })
    {
      rs.mode = mode;
      const ov::Camera cam = ovtest::OrbitCamera(vol.view, 40, 30, 48, 48, perspective);
      ov::RenderSettings plain;
      plain.mode = mode;
      rs.cropping.flags = 0x2000;
      const ov::Image cropped = Draw(vol, &tf, cam, rs);
      const ov::Image masked = Draw(in, &tf, cam, plain);
      ASSERT_GT(MaxAlpha(masked), 0.3);
      EXPECT_LT(MaxDifference(cropped, masked), 1e-5);
      rs.cropping.flags = 0x7ffffff & ~0x2000;
      const ov::Image inverse = Draw(vol, &tf, cam, rs);
      const ov::Image maskedOut = Draw(out, &tf, cam, plain);
      ASSERT_GT(MaxAlpha(maskedOut), 0.3);
      EXPECT_LT(MaxDifference(inverse, maskedOut), 1e-5);
    }
  }
}

TEST(RendererOptions, ShadingTerms)
{
  const std::array<std::int64_t, 3> d{ 24, 24, 24 };
  const OwnedVolume vol = ovtest::MakeVolume(d, ov::VoxelType::Float32, ov::Centering::Point,
    [](std::int64_t i, std::int64_t j, std::int64_t k)
    {
      const double r =
        std::sqrt((i - 11.5) * (i - 11.5) + (j - 11.5) * (j - 11.5) + (k - 11.5) * (k - 11.5));
      return std::exp(-r * r / 40.0);
    });
  const ov::TransferFunction tf = ovtest::RampTF(0, 1, 0.4, 0.9);
  const ov::Camera cam = TopDown(vol.view, 32, 32, 13);
  ov::RenderSettings rs;
  const ov::Image plain = Draw(vol, &tf, cam, rs);
  ASSERT_GT(MaxAlpha(plain), 0.5);
  // Ambient 1 alone is the unshaded colour.
  rs.shading.enabled = true;
  rs.shading.ambient = 1;
  rs.shading.diffuse = 0;
  rs.shading.specular = 0;
  rs.shading.lights.push_back({ { 1, 0, 0 }, { 1, 1, 1 }, 1 });
  EXPECT_LT(MaxDifference(Draw(vol, &tf, cam, rs), plain), 2e-6);
  // Diffuse light from +x: the +x half of the blob is brighter than the -x half.
  rs.shading.ambient = 0.05f;
  rs.shading.diffuse = 0.95f;
  const ov::Image lit = Draw(vol, &tf, cam, rs);
  double left = 0, right = 0;
  for (int y = 0; y < 32; ++y)
  {
    for (int x = 0; x < 32; ++x)
    {
      const float* p = &lit.rgba[4 * std::size_t(y * 32 + x)];
      (x < 16 ? left : right) += p[0] + p[1] + p[2];
    }
  }
  EXPECT_GT(right, 3 * left);
  // Specular highlights only add light.
  rs.shading.specular = 0.5f;
  const ov::Image shiny = Draw(vol, &tf, cam, rs);
  for (std::size_t i = 0; i < shiny.rgba.size(); ++i)
  {
    EXPECT_GE(shiny.rgba[i] + 1e-6f, lit.rgba[i]);
  }
  EXPECT_GT(MaxDifference(shiny, lit), 0.01);
}

TEST(RendererOptions, GradientOpacity)
{
  const std::array<std::int64_t, 3> d{ 20, 20, 20 };
  const OwnedVolume vol =
    ovtest::MakeVolume(d, ov::VoxelType::Float32, ov::Centering::Point, ovtest::SmoothField(d));
  const ov::TransferFunction tf = ovtest::RampTF(0, 1, 0.2, 0.3);
  const ov::Camera cam = ovtest::OrbitCamera(vol.view, 20, 20, 32, 32, true);
  ov::RenderSettings rs;
  const ov::Image plain = Draw(vol, &tf, cam, rs);
  ASSERT_GT(MaxAlpha(plain), 0.3);
  rs.gradientOpacity.enabled = true;
  rs.gradientOpacity.table = { 1.f, 1.f };
  EXPECT_LT(MaxDifference(Draw(vol, &tf, cam, rs), plain), 1e-5)
    << "a table of ones changes nothing";
  rs.gradientOpacity.table = { 0.f, 0.f };
  EXPECT_EQ(MaxAlpha(Draw(vol, &tf, cam, rs)), 0.0) << "a table of zeros hides everything";
  // Opacity rising with the gradient magnitude: less opacity than plain, but not none.
  rs.gradientOpacity.rangeMin = 0;
  rs.gradientOpacity.rangeMax = 0.2;
  rs.gradientOpacity.table = { 0.f, 1.f };
  const ov::Image ramp = Draw(vol, &tf, cam, rs);
  EXPECT_GT(MaxAlpha(ramp), 0.05);
  for (std::size_t p = 3; p < ramp.rgba.size(); p += 4)
  {
    EXPECT_LE(ramp.rgba[p], plain.rgba[p] + 1e-6f);
  }
}

// Every option together still gives bit-identical images with and without the octree.
TEST(RendererOptions, OctreeOnAndOffIdenticalWithAllOptions)
{
  const std::array<std::int64_t, 3> d{ 21, 18, 15 };
  for (auto centering : { ov::Centering::Point, ov::Centering::Cell })
  {
    const OwnedVolume vol =
      ovtest::MakeVolume(d, ov::VoxelType::Float32, centering, ovtest::Blobs(d, 4, 3.0, 8));
    const ov::TransferFunction tf = ovtest::RampTF(0, 1, 0.3, 0.8);
    ov::RenderSettings rs;
    rs.shading.enabled = true;
    rs.shading.lights.push_back({ { 0.3, 0.5, 1 }, { 1, 0.9, 0.8 }, 1 });
    rs.gradientOpacity.enabled = true;
    rs.gradientOpacity.rangeMax = 0.3;
    rs.gradientOpacity.table = { 0.3f, 1.f };
    rs.clipPlanes.push_back({ { 1, 0.2, 0 }, -4.0 });
    rs.cropping.enabled = true;
    rs.cropping.planes = { 5, 15, 4, 12, 3, 11 };
    rs.cropping.flags = 0x2000 | 0x1 | 0x4000;
    for (auto mode : { ov::CompositingMode::FrontToBack, ov::CompositingMode::BackToFront,
           ov::CompositingMode::FirstHit })
    {
      rs.mode = mode;
      const ov::Camera cam = ovtest::OrbitCamera(vol.view, 70, 35, 40, 40, true);
      rs.useOctree = true;
      const ov::Image on = Draw(vol, &tf, cam, rs);
      rs.useOctree = false;
      const ov::Image off = Draw(vol, &tf, cam, rs);
      ASSERT_GT(MaxAlpha(off), 0.2);
      EXPECT_EQ(on.rgba, off.rgba);
      EXPECT_EQ(on.depth, off.depth);
    }
  }
}

// Two pieces of one volume (sharing their boundary layer of points, as ParaView's pieces do),
// rendered apart on the whole volume's sample grid and blended in visibility order, give the
// whole volume's image: what IceT's ordered compositing does across ranks.
TEST(RendererOptions, AnchoredPiecesCompositeToTheWhole)
{
  const std::array<std::int64_t, 3> d{ 33, 21, 19 };
  const std::array<double, 3> spacing{ 0.7, 1.0, 1.3 };
  const std::array<double, 3> origin{ -5, 2, 7 };
  auto f = ovtest::SmoothField(d);
  const OwnedVolume whole =
    ovtest::MakeVolume(d, ov::VoxelType::Float32, ov::Centering::Point, f, spacing, origin);
  const std::int64_t split = 16;
  const OwnedVolume lo = ovtest::MakeVolume(
    { split + 1, d[1], d[2] }, ov::VoxelType::Float32, ov::Centering::Point, f, spacing, origin);
  const OwnedVolume hi =
    ovtest::MakeVolume({ d[0] - split, d[1], d[2] }, ov::VoxelType::Float32, ov::Centering::Point,
      [&](std::int64_t i, std::int64_t j, std::int64_t k) { return f(i + split, j, k); }, spacing,
      { origin[0] + split * spacing[0], origin[1], origin[2] });
  const ov::TransferFunction tf = ovtest::RampTF(0, 1, 0.2, 0.25);
  ov::RenderSettings rs;
  rs.earlyTerminationOpacity = 1.0;
  rs.sampleDistance = 0.9;
  const auto bmin = whole.view.BoundsMin(), bmax = whole.view.BoundsMax();
  rs.sampleAnchor.enabled = true;
  rs.sampleAnchor.bounds = { bmin[0], bmax[0], bmin[1], bmax[1], bmin[2], bmax[2] };
  for (double azimuth : { 70.0, 250.0 })
  {
    const ov::Camera cam = ovtest::OrbitCamera(whole.view, azimuth, 15, 48, 48, true);
    const ov::Image all = Draw(whole, &tf, cam, rs);
    const ov::Image a = Draw(lo, &tf, cam, rs);
    const ov::Image b = Draw(hi, &tf, cam, rs);
    const double worst = WorstBlendError(all, a, b, azimuth);
    ASSERT_GT(MaxAlpha(all), 0.3);
    EXPECT_LT(worst, 0.5 / 255) << "azimuth " << azimuth;
  }
}

// Pieces as MPI ranks hold them with exact parallel compositing: each with one layer of ghost
// points beyond every face it shares, told its own box (PieceBox) and the whole dataset's grid.
// A step across a shared face is taken whole by one piece, so the pieces take exactly the whole
// volume's samples: blended front to back in float, the pieces equal the whole image up to float
// rounding (the split steps of AnchoredPiecesCompositeToTheWhole left up to 2/255 on shaded
// data). Shaded (gradients at the faces read the ghost layer), both translucent modes, a split
// off the sample grid and cameras from both sides.
TEST(RendererOptions, PiecesWithGhostLayersCompositeToTheWholeExactly)
{
  const std::array<std::int64_t, 3> d{ 33, 21, 19 };
  const std::array<double, 3> spacing{ 0.7, 1.0, 1.3 };
  const std::array<double, 3> origin{ -5, 2, 7 };
  auto f = ovtest::SmoothField(d);
  const OwnedVolume whole =
    ovtest::MakeVolume(d, ov::VoxelType::Float32, ov::Centering::Point, f, spacing, origin);
  const std::int64_t split = 13; // the shared face is point 13 on x
  // Piece lo: points 0..split+1 (one ghost layer), owns x <= split; hi: points split-1..end.
  const OwnedVolume lo = ovtest::MakeVolume(
    { split + 2, d[1], d[2] }, ov::VoxelType::Float32, ov::Centering::Point, f, spacing, origin);
  const OwnedVolume hi = ovtest::MakeVolume({ d[0] - split + 1, d[1], d[2] },
    ov::VoxelType::Float32, ov::Centering::Point,
    [&](std::int64_t i, std::int64_t j, std::int64_t k) { return f(i + split - 1, j, k); }, spacing,
    { origin[0] + (split - 1) * spacing[0], origin[1], origin[2] });
  const ov::TransferFunction tf = ovtest::RampTF(0, 1, 0.2, 0.35);
  const auto bmin = whole.view.BoundsMin(), bmax = whole.view.BoundsMax();
  const double face = origin[0] + split * spacing[0];
  ov::RenderSettings rs;
  rs.earlyTerminationOpacity = 1.0;
  rs.sampleDistance = 0.9;
  rs.shading.enabled = true;
  rs.shading.lights.push_back({ { 0.3, 0.5, 1 }, { 1, 0.9, 0.8 }, 1 });
  rs.sampleAnchor.enabled = true;
  rs.sampleAnchor.bounds = { bmin[0], bmax[0], bmin[1], bmax[1], bmin[2], bmax[2] };
  ov::RenderSettings rsLo = rs, rsHi = rs;
  rsLo.piece.enabled = rsHi.piece.enabled = true;
  rsLo.piece.bounds = { bmin[0], face, bmin[1], bmax[1], bmin[2], bmax[2] };
  rsHi.piece.bounds = { face, bmax[0], bmin[1], bmax[1], bmin[2], bmax[2] };
  // Point samples and pre-integrated pieces alike (WholeStepsAtPieceFaces).
  for (bool pre : { false, true })
  {
    rs.preIntegration = rsLo.preIntegration = rsHi.preIntegration = pre;
    for (auto mode : { ov::CompositingMode::FrontToBack, ov::CompositingMode::BackToFront })
    {
      rs.mode = rsLo.mode = rsHi.mode = mode;
      for (double azimuth : { 70.0, 250.0 })
      {
        const ov::Camera cam = ovtest::OrbitCamera(whole.view, azimuth, 15, 48, 48, true);
        const ov::Image all = Draw(whole, &tf, cam, rs);
        const ov::Image a = Draw(lo, &tf, cam, rsLo);
        const ov::Image b = Draw(hi, &tf, cam, rsHi);
        const double worst = WorstBlendError(all, a, b, azimuth);
        ASSERT_GT(MaxAlpha(all), 0.3);
        ASSERT_GT(MaxAlpha(a), 0.1);
        ASSERT_GT(MaxAlpha(b), 0.1);
        // Pre-integrated pieces: 2.9e-4 measured (the cubic correction of a piece at a stretch
        // end sees one side only); before pieces took whole steps at the face, 2/255 in pvbatch.
        EXPECT_LT(worst, pre ? 0.25 / 255 : 1e-5)
          << "pre-integration " << pre << " mode " << int(mode) << " azimuth " << azimuth;
      }
    }
  }
}

// The SIMD path (Precision::Auto) over MPI pieces: a volume cut into 2 and 4 slabs on x, each
// with one ghost layer beyond every face it shares, rendered on the whole volume's sample grid
// and blended in visibility order, equals the whole volume's image as closely as the double path
// holds it (the same blend of the double path's pieces against its whole), unlit and shaded, in
// both translucent modes; every piece takes the fast path, and the whole stays within the fast
// path's bound of the reference (FastPathMatchesReference).
TEST(RendererOptions, FastPathPiecesCompositeToTheWhole)
{
  const std::array<std::int64_t, 3> d{ 41, 23, 19 };
  const std::array<double, 3> spacing{ 0.7, 1.0, 1.3 };
  const std::array<double, 3> origin{ -5, 2, 7 };
  auto f = ovtest::SmoothField(d);
  double worstFast = 0, worstRef = 0;
  for (auto type : { ov::VoxelType::Float32, ov::VoxelType::UInt16 })
  {
    const double scale = type == ov::VoxelType::UInt16 ? 60000 : 1;
    auto value = [&](std::int64_t i, std::int64_t j, std::int64_t k)
    { return type == ov::VoxelType::UInt16 ? std::round(scale * f(i, j, k)) : f(i, j, k); };
    const OwnedVolume whole =
      ovtest::MakeVolume(d, type, ov::Centering::Point, value, spacing, origin);
    const ov::TransferFunction tf = ovtest::RampTF(0, scale, 0.2, 0.35);
    const auto bmin = whole.view.BoundsMin(), bmax = whole.view.BoundsMax();
    for (bool shaded : { false, true })
    {
      ov::RenderSettings rs;
      rs.earlyTerminationOpacity = 1.0;
      rs.sampleDistance = 0.9;
      rs.shading.enabled = shaded;
      rs.shading.lights.push_back({ { 0.3, 0.5, 1 }, { 1, 0.9, 0.8 }, 1 });
      rs.sampleAnchor.enabled = true;
      rs.sampleAnchor.bounds = { bmin[0], bmax[0], bmin[1], bmax[1], bmin[2], bmax[2] };
      for (auto mode : { ov::CompositingMode::FrontToBack, ov::CompositingMode::BackToFront })
      {
        rs.mode = mode;
        for (double azimuth : { 70.0, 250.0 })
        {
          const ov::Camera cam = ovtest::OrbitCamera(whole.view, azimuth, 15, 48, 48, true);
          ov::Octree tree;
          ASSERT_TRUE(tree.Build(whole.view, &tf));
          ov::Image all, ref;
          ASSERT_TRUE(ov::Render(whole.view, tree, &tf, cam, rs, all).fastPath);
          ov::RenderSettings rr = rs;
          rr.precision = ov::Precision::Reference;
          ASSERT_EQ(ov::Render(whole.view, tree, &tf, cam, rr, ref).error, "");
          ASSERT_GT(MaxAlpha(all), 0.3);
          EXPECT_LT(MaxDifference(all, ref), 2e-5);
          for (int count : { 2, 4 })
          {
            // Slabs of owned points [i0, i1], ghosts one point beyond a shared face, rendered
            // with `precision` and blended from the eye's side (+x in front when
            // sin(azimuth) > 0).
            auto composite = [&](ov::Precision precision)
            {
              std::vector<ov::Image> parts;
              for (int p = 0; p < count; ++p)
              {
                const std::int64_t i0 = (d[0] - 1) * p / count;
                const std::int64_t i1 = (d[0] - 1) * (p + 1) / count;
                const std::int64_t g0 = std::max<std::int64_t>(i0 - 1, 0);
                const std::int64_t g1 = std::min<std::int64_t>(i1 + 1, d[0] - 1);
                const OwnedVolume piece =
                  ovtest::MakeVolume({ g1 - g0 + 1, d[1], d[2] }, type, ov::Centering::Point,
                    [&](std::int64_t i, std::int64_t j, std::int64_t k)
                    { return value(i + g0, j, k); },
                    spacing, { origin[0] + double(g0) * spacing[0], origin[1], origin[2] });
                ov::RenderSettings rp = rs;
                rp.precision = precision;
                rp.piece.enabled = true;
                rp.piece.bounds = { origin[0] + double(i0) * spacing[0],
                  origin[0] + double(i1) * spacing[0], bmin[1], bmax[1], bmin[2], bmax[2] };
                ov::Octree pt;
                EXPECT_TRUE(pt.Build(piece.view, &tf));
                ov::Image img;
                const ov::FrameStats st = ov::Render(piece.view, pt, &tf, cam, rp, img);
                EXPECT_EQ(st.error, "");
                EXPECT_EQ(st.fastPath, precision == ov::Precision::Auto)
                  << "piece " << p << " of " << count;
                EXPECT_GT(MaxAlpha(img), 0.05);
                parts.push_back(img);
              }
              const bool hiInFront = std::sin(azimuth * M_PI / 180) > 0;
              ov::Image blended = parts[hiInFront ? count - 1 : 0];
              for (int q = 1; q < count; ++q)
              {
                const ov::Image& back = parts[std::size_t(hiInFront ? count - 1 - q : q)];
                for (std::size_t i = 0; i < blended.rgba.size(); i += 4)
                {
                  const float t = 1.f - blended.rgba[i + 3];
                  for (int c = 0; c < 4; ++c)
                  {
                    blended.rgba[i + c] += t * back.rgba[i + c];
                  }
                }
              }
              return blended;
            };
            const double fastError = MaxDifference(composite(ov::Precision::Auto), all);
            const double refError = MaxDifference(composite(ov::Precision::Reference), ref);
            worstFast = std::max(worstFast, fastError);
            worstRef = std::max(worstRef, refError);
            // 4 shaded pieces: 2.0e-5 on both paths (the blend of four float layers).
            EXPECT_LT(refError, 3e-5);
            EXPECT_LT(fastError, refError + 1e-5)
              << ov::VoxelTypeName(type) << " shaded " << shaded << " mode " << int(mode)
              << " azimuth " << azimuth << ", " << count << " pieces (double path " << refError
              << ")";
          }
        }
      }
    }
  }
  std::printf("pieces against the whole: fast path %.3g, double path %.3g\n", worstFast, worstRef);
}

// An image split into K interleaved parts (replication groups): every pixel is cast by exactly
// one part, the others leave it empty, so the parts add up to the whole image bit for bit, and
// the parts' work adds up to the whole frame's.
TEST(RendererOptions, ImagePartsAddUpToTheImage)
{
  const std::array<std::int64_t, 3> d{ 21, 18, 15 };
  const OwnedVolume vol = ovtest::MakeVolume(d, ov::VoxelType::Float32, ov::Centering::Point,
    ovtest::Blobs(d, 4, 3.0, 11), { 1.0, 1.2, 0.9 }, { -4, 2, 1 });
  const ov::TransferFunction tf = ovtest::RampTF(0, 1, 0.1, 0.8);
  ov::Octree tree;
  ASSERT_TRUE(tree.Build(vol.view, &tf));
  const ov::Camera cam = ovtest::OrbitCamera(vol.view, 30, 20, 75, 61, true);
  for (auto mode : { ov::CompositingMode::FrontToBack, ov::CompositingMode::FirstHit })
  {
    ov::RenderSettings rs;
    rs.mode = mode;
    rs.tileSize = 8;
    ov::Image whole;
    const ov::FrameStats all = ov::Render(vol.view, tree, &tf, cam, rs, whole);
    ASSERT_EQ(all.error, "");
    ASSERT_GT(MaxAlpha(whole), 0.1);
    for (int parts : { 2, 3, 4, 7 })
    {
      std::vector<float> sum(whole.rgba.size(), 0.0f);
      std::vector<float> depth(whole.depth.size(), 1.0f);
      std::uint64_t samples = 0, rays = 0;
      std::int64_t tiles = 0;
      std::vector<std::uint64_t> partSamples;
      for (int part = 0; part < parts; ++part)
      {
        rs.imageParts = parts;
        rs.imagePart = part;
        ov::Image img;
        const ov::FrameStats st = ov::Render(vol.view, tree, &tf, cam, rs, img);
        ASSERT_EQ(st.error, "");
        for (std::size_t p = 0; p < img.depth.size(); ++p)
        {
          if (img.rgba[4 * p + 3] > 0)
          {
            ASSERT_EQ(sum[4 * p + 3], 0.0f) << "pixel " << p << " cast by two parts";
            depth[p] = img.depth[p];
          }
          for (int c = 0; c < 4; ++c)
          {
            sum[4 * p + c] += img.rgba[4 * p + c];
          }
        }
        samples += st.samples;
        rays += st.raysCast;
        tiles += st.tilesCast;
        partSamples.push_back(st.samples);
      }
      EXPECT_EQ(sum, whole.rgba) << parts << " parts";
      EXPECT_EQ(depth, whole.depth) << parts << " parts";
      EXPECT_EQ(samples, all.samples);
      EXPECT_EQ(rays, all.raysCast);
      EXPECT_GE(tiles, all.tilesCast);
      // Interleaved tiles share a compact object out evenly (here ~80 tiles of 8 pixels, few for 7
      // parts).
      const double mean = double(samples) / parts;
      for (std::uint64_t s : partSamples)
      {
        EXPECT_LT(double(s), (parts <= 4 ? 1.25 : 2.0) * mean) << parts << " parts";
      }
    }
  }
}

// With a margin, a part also casts the pixels of other parts next to its own tiles, exactly as
// the whole image has them (a magnified part then interpolates across its border correctly).
TEST(RendererOptions, ImagePartMarginCastsTheBorder)
{
  const std::array<std::int64_t, 3> d{ 21, 18, 15 };
  const OwnedVolume vol = ovtest::MakeVolume(d, ov::VoxelType::Float32, ov::Centering::Point,
    ovtest::SmoothField(d), { 1.0, 1.2, 0.9 }, { -4, 2, 1 });
  const ov::TransferFunction tf = ovtest::RampTF(0, 1, 0.1, 0.8);
  ov::Octree tree;
  ASSERT_TRUE(tree.Build(vol.view, &tf));
  const ov::Camera cam = ovtest::OrbitCamera(vol.view, 30, 20, 75, 61, true);
  ov::RenderSettings rs;
  rs.tileSize = 8;
  ov::Image whole;
  ASSERT_EQ(ov::Render(vol.view, tree, &tf, cam, rs, whole).error, "");
  for (int parts : { 2, 3 })
  {
    for (int part = 0; part < parts; ++part)
    {
      rs.imageParts = parts;
      rs.imagePart = part;
      rs.imagePartMargin = 1;
      ov::Image img;
      ASSERT_EQ(ov::Render(vol.view, tree, &tf, cam, rs, img).error, "");
      int border = 0;
      for (int y = 0; y < whole.height; ++y)
      {
        for (int x = 0; x < whole.width; ++x)
        {
          bool near = false, own = ov::ImagePartOfTile(x / 8, y / 8, parts) == part;
          for (int dy = -1; dy <= 1; ++dy)
          {
            for (int dx = -1; dx <= 1; ++dx)
            {
              near = near ||
                (x + dx >= 0 && y + dy >= 0 &&
                  ov::ImagePartOfTile((x + dx) / 8, (y + dy) / 8, parts) == part);
            }
          }
          const std::size_t p = std::size_t(y) * whole.width + x;
          for (int c = 0; c < 4; ++c)
          {
            ASSERT_EQ(img.rgba[4 * p + c], near ? whole.rgba[4 * p + c] : 0.0f)
              << parts << " parts, part " << part << ", pixel " << x << " " << y;
          }
          border += near && !own && whole.rgba[4 * p + 3] > 0 ? 1 : 0;
        }
      }
      EXPECT_GT(border, 0);
    }
  }
}
