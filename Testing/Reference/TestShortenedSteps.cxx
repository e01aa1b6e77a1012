// SPDX-License-Identifier: BSD-3-Clause
// Shortened steps of point sampling on the SIMD path (StepField::FineShiftFor, ovFastPath.cxx)
// against the float64 reference (ovReference.h): where the transfer function is steep over a
// block's values and the data crosses them fast, the block's steps are a half or a quarter of
// the nominal one. The defaults then meet a bound on a thin shell with a sharp transfer
// function, shortened steps never raise the error, and the images stay deterministic (octree
// on and off, any thread count).
#include "ovReference.h"

#include "ovOctree.h"
#include "ovRenderer.h"
#include "ovStepField.h"
#include "ovTestScenes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>

namespace
{

struct Case
{
  std::string name;
  ovref::Scene ref;
  ovtest::OwnedVolume vol;
  ov::TransferFunction tf;
  ov::StepField field;
};

Case MakeCase(const std::string& name, std::array<std::int64_t, 3> d, const ovtest::ValueFn& fn,
  const std::vector<ovref::Node>& nodes)
{
  Case c;
  c.name = name;
  const std::array<double, 3> spacing{ 1.0, 0.8, 1.2 }, origin{ -3, 5, 11 };
  c.vol = ovtest::MakeVolume(d, ov::VoxelType::Float32, ov::Centering::Point, fn, spacing, origin);
  c.ref.dims = { d[0], d[1], d[2] };
  c.ref.spacing = spacing;
  c.ref.origin = origin;
  c.ref.cells = false;
  c.ref.tf = nodes;
  for (std::int64_t k = 0; k < d[2]; ++k)
    for (std::int64_t j = 0; j < d[1]; ++j)
      for (std::int64_t i = 0; i < d[0]; ++i)
        c.ref.values.push_back(double(float(fn(i, j, k))));
  std::vector<ov::TransferFunction::Node> tn(nodes.begin(), nodes.end());
  c.tf = ov::TransferFunction::FromNodes(tn, 4096, 1.0);
  EXPECT_TRUE(c.field.Build(c.vol.view));
  return c;
}

// A shell about 2.4 voxels thick (radius 12) through a transfer function whose opacity rises
// from 0 to 0.6 over a fifth of the values: the shape of benchmark.py's shell, small.
ovtest::ValueFn Shell()
{
  return [](std::int64_t i, std::int64_t j, std::int64_t k)
  {
    const double r =
      std::sqrt((i - 19.5) * (i - 19.5) + (j - 17.5) * (j - 17.5) + (k - 15.5) * (k - 15.5));
    return std::exp(-(r - 12) * (r - 12) / 2.0);
  };
}

std::vector<ovref::Node> SharpShellTF()
{
  return { { 0, 0.1, 0.2, 0.9, 0 }, { 0.3, 0.2, 0.5, 1.0, 0 }, { 0.4, 1.0, 0.8, 0.2, 0.3 },
    { 0.5, 1.0, 0.2, 0.1, 0.6 }, { 1, 1.0, 0.2, 0.1, 0.6 } };
}

std::vector<ovref::Node> Ramp(double threshold, double opacity)
{
  return { { 0, 0.1, 0.2, 0.9, 0 }, { threshold, 0.2, 0.5, 1.0, 0 },
    { 0.5 * (threshold + 1), 1.0, 0.8, 0.2, 0.5 * opacity }, { 1, 1.0, 0.2, 0.1, opacity } };
}

std::vector<Case> Cases()
{
  const std::array<std::int64_t, 3> d{ 40, 36, 32 };
  std::vector<Case> cs;
  cs.push_back(MakeCase("sharp shell", d, Shell(), SharpShellTF()));
  cs.push_back(MakeCase("shell", d, Shell(), Ramp(0.3, 0.3)));
  cs.push_back(MakeCase("dense", d, ovtest::SmoothField(d), Ramp(0.0, 0.06)));
  cs.push_back(MakeCase("blobs", d, ovtest::Blobs(d, 6, 3.5, 5), Ramp(0.4, 0.5)));
  return cs;
}

// The mapper's defaults: one-voxel steps, early termination at 1 - 0.5/255, point sampling,
// adaptive steps (here: shortened ones) from the block figures.
ov::RenderSettings Defaults(const Case& c, bool shortened)
{
  ov::RenderSettings rs;
  rs.sampleDistance = 1.0;
  rs.earlyTerminationOpacity = 1.0 - 0.5 / 255;
  rs.adaptiveSteps = shortened ? &c.field : nullptr;
  return rs;
}

struct Result
{
  ov::Image img;
  ov::FrameStats st;
};

Result Render(const Case& c, const ov::Camera& cam, const ov::RenderSettings& rs)
{
  ov::Octree tree;
  EXPECT_TRUE(tree.Build(c.vol.view, &c.tf));
  Result r;
  r.st = ov::Render(c.vol.view, tree, &c.tf, cam, rs, r.img);
  EXPECT_EQ(r.st.error, "");
  EXPECT_TRUE(r.st.fastPath) << c.name << ": the defaults take the SIMD path";
  return r;
}

double Rmse(const std::vector<double>& ref, const ov::Image& img)
{
  double maxAlpha = 0, sum = 0;
  for (std::size_t i = 0; i < ref.size(); ++i)
  {
    maxAlpha = i % 4 == 3 ? std::max(maxAlpha, ref[i]) : maxAlpha;
    const double e = 255.0 * (ref[i] - double(img.rgba[i]));
    sum += e * e;
  }
  EXPECT_GT(maxAlpha, 0.2) << "the scene must be visible for its error to mean anything";
  return std::sqrt(sum / double(ref.size()));
}

} // namespace

// The defaults on the sharp-TF shell meet 0.5/255 RMSE (measured 0.24 and 0.26 with shortened
// steps, 2.73 and 2.74 at fixed one-voxel steps); shortened steps never raise the error over fixed
// nominal steps (by more than 0.01/255 of rounding), at nominal steps of 1 and 2 voxels, and take
// extra samples only where the transfer function is steep (the dense field's smooth ramp: none;
// there lengthened steps take 0.56-0.58x the samples for at most 0.05/255 more, see below).
TEST(ShortenedSteps, DefaultsMeetBoundOnSharpShellAndNeverRaiseTheError)
{
  for (const Case& c : Cases())
  {
    for (int view = 0; view < 2; ++view)
    {
      const ov::Camera cam =
        ovtest::OrbitCamera(c.vol.view, 35.0 + 80 * view, 25.0 - 17 * view, 48, 48, view == 0);
      const auto ref = ovref::Render(c.ref, cam.viewProjection, cam.width, cam.height, 1.0 / 32);
      for (double step : { 1.0, 2.0 })
      {
        ov::RenderSettings rs = Defaults(c, false);
        rs.sampleDistance = step;
        const Result fixed = Render(c, cam, rs);
        rs.adaptiveSteps = &c.field;
        const Result shortened = Render(c, cam, rs);
        const double ef = Rmse(ref, fixed.img), es = Rmse(ref, shortened.img);
        std::printf("%s view %d step %g: fixed RMSE %.3f (%llu samples), shortened %.3f (%llu)\n",
          c.name.c_str(), view, step, ef, static_cast<unsigned long long>(fixed.st.samples), es,
          static_cast<unsigned long long>(shortened.st.samples));
        // Lengthened steps (LengthenedStepsCutSamplesWithinBound) may cost up to 0.05/255.
        EXPECT_LE(es, ef + (c.name == "dense" ? 0.05 : 0.01))
          << c.name << " view " << view << " step " << step;
        if (c.name == "dense" && step == 1.0)
        {
          EXPECT_LT(shortened.st.samples, fixed.st.samples) << "smooth: lengthened, none shortened";
        }
        if (c.name == "sharp shell" && step == 1.0)
        {
          EXPECT_GT(ef, 0.6) << "the case must be sensitive to the step";
          EXPECT_LT(es, 0.5) << "default settings RMSE, view " << view;
          EXPECT_GT(shortened.st.samples, fixed.st.samples);
        }
      }
    }
  }
}

// Lengthened steps (StepField::CoarseShiftFor): where the data crosses a block's values slowly
// or they map to a constant piece of the transfer function, 2 or 4 nominal steps merge into one
// sample. On the dense smooth field (a gentle ramp) and on a field whose values mostly lie on a
// plateau of the transfer function, at nominal steps of 1 voxel, they cut the samples (asserted:
// at most 0.7x and 0.8x; measured 0.58x, 0.56x and 0.74x, 0.71x in two views) and raise the
// error against the float64 reference by at most 0.05/255 RMSE (measured: dense 0.007 -> 0.027
// and 0.010 -> 0.034), on the plateau by at most 0.01 (constant extinction is exact at any step:
// 0.017 -> 0.017), where fixed steps of 4 voxels err by 0.13-0.28, more than that bound.
TEST(ShortenedSteps, LengthenedStepsCutSamplesWithinBound)
{
  const std::array<std::int64_t, 3> d{ 40, 36, 32 };
  std::vector<Case> cs;
  cs.push_back(MakeCase("dense", d, ovtest::SmoothField(d), Ramp(0.0, 0.06)));
  // Opacity 0.08 and one colour over [0.35, 1]: a constant classification there.
  cs.push_back(MakeCase("plateau", d, ovtest::SmoothField(d),
    { { 0, 0.1, 0.2, 0.9, 0 }, { 0.35, 1.0, 0.6, 0.2, 0.08 }, { 1, 1.0, 0.6, 0.2, 0.08 } }));
  const double bound = 0.05;
  for (const Case& c : cs)
  {
    for (int view = 0; view < 2; ++view)
    {
      const ov::Camera cam =
        ovtest::OrbitCamera(c.vol.view, 35.0 + 80 * view, 25.0 - 17 * view, 48, 48, view == 0);
      const auto ref = ovref::Render(c.ref, cam.viewProjection, cam.width, cam.height, 1.0 / 32);
      ov::RenderSettings rs = Defaults(c, false);
      rs.earlyTerminationOpacity = 1.0;
      const Result fixed = Render(c, cam, rs);
      rs.sampleDistance = 4.0;
      const double e4 = Rmse(ref, Render(c, cam, rs).img);
      rs.sampleDistance = 1.0;
      rs.adaptiveSteps = &c.field;
      const Result adaptive = Render(c, cam, rs);
      const double ef = Rmse(ref, fixed.img), ea = Rmse(ref, adaptive.img);
      const double share = double(adaptive.st.samples) / double(fixed.st.samples);
      std::printf("%s view %d: fixed RMSE %.3f (%llu samples), lengthened %.3f (%llu, %.2fx), "
                  "fixed steps of 4: %.3f\n",
        c.name.c_str(), view, ef, static_cast<unsigned long long>(fixed.st.samples), ea,
        static_cast<unsigned long long>(adaptive.st.samples), share, e4);
      EXPECT_LE(ea, ef + (c.name == "dense" ? bound : 0.01)) << c.name << " view " << view;
      EXPECT_LE(share, c.name == "dense" ? 0.7 : 0.8) << c.name << " view " << view;
      EXPECT_GT(e4, ef + bound) << c.name << ": the bound must be tighter than plain long steps";
    }
  }
}

// Shaded (Phong, two lights, one of them coloured) the sharp-TF shell at the defaults: the
// reference shades each substep with the gradient ov::Shading documents. Shortened steps never
// raise the error over fixed steps, at nominal steps of 1 and 2 voxels, and meet 0.5/255 RMSE at
// the default step (measured 0.23 and 0.15/255 in two views, fixed steps 1.8 and 0.99/255).
TEST(ShortenedSteps, ShadedSharpShellMeetsBoundAndNeverRaisesTheError)
{
  Case c = MakeCase("sharp shell", { 40, 36, 32 }, Shell(), SharpShellTF());
  ov::Shading shading;
  shading.enabled = true;
  shading.ambient = 0.15f;
  shading.diffuse = 0.65f;
  shading.specular = 0.3f;
  shading.specularPower = 12.f;
  shading.lights = { { { 0.3, 0.5, 1.0 }, { 1.f, 1.f, 1.f }, 0.8f },
    { { -1.0, 0.2, -0.4 }, { 0.9f, 0.6f, 0.3f }, 0.5f } };
  c.ref.shade = true;
  c.ref.ambient = shading.ambient;
  c.ref.diffuse = shading.diffuse;
  c.ref.specular = shading.specular;
  c.ref.specularPower = shading.specularPower;
  for (const ov::Light& l : shading.lights)
  {
    c.ref.lights.push_back({ l.direction,
      { double(l.color[0] * l.intensity), double(l.color[1] * l.intensity),
        double(l.color[2] * l.intensity) } });
  }
  for (int view = 0; view < 2; ++view)
  {
    const ov::Camera cam =
      ovtest::OrbitCamera(c.vol.view, 35.0 + 80 * view, 25.0 - 17 * view, 48, 48, view == 0);
    const auto ref = ovref::Render(c.ref, cam.viewProjection, cam.width, cam.height, 1.0 / 32);
    for (double step : { 1.0, 2.0 })
    {
      ov::RenderSettings rs = Defaults(c, false);
      rs.sampleDistance = step;
      rs.shading = shading;
      const Result fixed = Render(c, cam, rs);
      rs.adaptiveSteps = &c.field;
      const Result shortened = Render(c, cam, rs);
      const double ef = Rmse(ref, fixed.img), es = Rmse(ref, shortened.img);
      std::printf("shaded view %d step %g: fixed RMSE %.3f (%llu samples), shortened %.3f (%llu)\n",
        view, step, ef, static_cast<unsigned long long>(fixed.st.samples), es,
        static_cast<unsigned long long>(shortened.st.samples));
      EXPECT_LE(es, ef + 0.01) << "view " << view << " step " << step;
      EXPECT_GT(shortened.st.samples, fixed.st.samples) << "view " << view << " step " << step;
      if (step == 1.0)
      {
        EXPECT_GT(ef, 0.6) << "the case must be sensitive to the step";
        EXPECT_LT(es, 0.5) << "default settings RMSE, view " << view;
      }
      // Shading must matter here: the unshaded image is far from the shaded reference.
      rs.shading.enabled = false;
      EXPECT_GT(Rmse(ref, Render(c, cam, rs).img), 5.0) << "view " << view;
    }
  }
}

// MPI pieces (PieceBox on the whole's sample grid, one ghost layer on each shared face) with
// shortened steps from the whole's figures: each piece builds the figures of the whole's 8^3
// blocks that its points take part in (StepField::BuildPart), the pieces' fields combine to
// exactly the whole's field (as an all-reduce would), and each piece renders with the combined
// field. 2 pieces (x slabs) and 4 (2 x 2 in x and z, blocks straddling both faces), float32 and
// uint16, both compositing orders, unlit and Phong-shaded: the pieces blended in visibility order
// give the whole volume's shortened-step image (one rank's) within the rounding the fixed-step
// pieces meet (measured 4e-6), and far from its fixed-step image. A piece given a field of its
// own blocks (StepField::Build of the piece) keeps fixed steps, and so blends to the whole's
// fixed-step image.
TEST(ShortenedSteps, PiecesTakeTheWholesShortenedSteps)
{
  const std::array<std::int64_t, 3> d{ 40, 36, 32 };
  const std::array<double, 3> spacing{ 1.0, 0.8, 1.2 }, origin{ -3, 5, 11 };
  ov::Shading shading;
  shading.ambient = 0.15f;
  shading.diffuse = 0.65f;
  shading.specular = 0.3f;
  shading.specularPower = 12.f;
  shading.lights = { { { 0.3, 0.5, 1.0 }, { 1.f, 1.f, 1.f }, 0.8f },
    { { -1.0, 0.2, -0.4 }, { 0.9f, 0.6f, 0.3f }, 0.5f } };
  for (const ov::VoxelType type : { ov::VoxelType::Float32, ov::VoxelType::UInt16 })
  {
    const double scale = type == ov::VoxelType::UInt16 ? 60000.0 : 1.0;
    const ovtest::ValueFn fn = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
      return type == ov::VoxelType::UInt16 ? std::round(scale * Shell()(i, j, k))
                                           : Shell()(i, j, k);
    };
    const ovtest::OwnedVolume whole =
      ovtest::MakeVolume(d, type, ov::Centering::Point, fn, spacing, origin);
    const ov::Volume& v = whole.view;
    std::vector<ov::TransferFunction::Node> tn;
    for (ovref::Node n : SharpShellTF())
    {
      n[0] *= scale;
      tn.push_back(n);
    }
    const ov::TransferFunction tf = ov::TransferFunction::FromNodes(tn, 4096, 1.0);
    ov::StepField wholeField;
    ASSERT_TRUE(wholeField.Build(v));
    ov::Octree wholeTree;
    ASSERT_TRUE(wholeTree.Build(v, &tf));
    const auto bmin = v.BoundsMin(), bmax = v.BoundsMax();
    const char* tname = type == ov::VoxelType::UInt16 ? "uint16" : "float32";
    for (int view = 0; view < 2; ++view)
    {
      const ov::Camera cam =
        ovtest::OrbitCamera(v, 35.0 + 80 * view, 25.0 - 17 * view, 48, 48, view == 0);
      // Which side of a plane x_a = c is in front: the eye's side (perspective), else the side
      // the view direction comes from.
      ov::Mat4 inv;
      ASSERT_TRUE(ov::Invert(cam.viewProjection, inv));
      ov::Vec3 eye, nearP, farP;
      const bool perspective = ov::TransformPoint(inv, { 0, 0, 1 }, 0.0, eye);
      ASSERT_TRUE(ov::TransformPoint(inv, { 0, 0, -1 }, 1, nearP));
      ASSERT_TRUE(ov::TransformPoint(inv, { 0, 0, 1 }, 1, farP));
      auto hiInFront = [&](int a, double c)
      { return perspective ? eye[a] > c : farP[a] < nearP[a]; };
      for (const bool shaded : { false, true })
      {
        for (const ov::CompositingMode mode :
          { ov::CompositingMode::FrontToBack, ov::CompositingMode::BackToFront })
        {
          ov::RenderSettings rs;
          rs.mode = mode;
          rs.earlyTerminationOpacity = 1.0; // pieces blend to the whole exactly
          rs.shading = shading;
          rs.shading.enabled = shaded;
          ov::Image fixedImg, shortImg;
          ASSERT_EQ(ov::Render(v, wholeTree, &tf, cam, rs, fixedImg).error, "");
          rs.adaptiveSteps = &wholeField;
          const ov::FrameStats wst = ov::Render(v, wholeTree, &tf, cam, rs, shortImg);
          ASSERT_EQ(wst.error, "");
          ASSERT_TRUE(wst.fastPath);
          for (const int count : { 2, 4 })
          {
            // Splits: x at the middle point (and z at the middle point for 4 pieces).
            const int nz = count == 4 ? 2 : 1;
            const std::int64_t ghost = shaded ? 2 : 1;
            std::vector<std::array<std::int64_t, 2>> xs{ { 0, (d[0] - 1) / 2 },
              { (d[0] - 1) / 2, d[0] - 1 } };
            std::vector<std::array<std::int64_t, 2>> zs{ { 0, d[2] - 1 } };
            if (nz == 2)
            {
              zs = { { 0, (d[2] - 1) / 2 }, { (d[2] - 1) / 2, d[2] - 1 } };
            }
            struct Piece
            {
              ovtest::OwnedVolume vol;
              std::array<std::int64_t, 3> offset;
              std::array<double, 6> owned;
              int ix, iz;
            };
            std::vector<Piece> pieces;
            ov::StepField combined;
            for (int iz = 0; iz < nz; ++iz)
            {
              for (int ix = 0; ix < 2; ++ix)
              {
                const auto [x0, x1] = xs[std::size_t(ix)];
                const auto [z0, z1] = zs[std::size_t(iz)];
                const std::int64_t gx0 = std::max<std::int64_t>(x0 - ghost, 0);
                const std::int64_t gx1 = std::min(x1 + ghost, d[0] - 1);
                const std::int64_t gz0 = std::max<std::int64_t>(z0 - ghost, 0);
                const std::int64_t gz1 = std::min(z1 + ghost, d[2] - 1);
                Piece p;
                p.ix = ix;
                p.iz = iz;
                p.offset = { gx0, 0, gz0 };
                p.vol = ovtest::MakeVolume({ gx1 - gx0 + 1, d[1], gz1 - gz0 + 1 }, type,
                  ov::Centering::Point,
                  [&](std::int64_t i, std::int64_t j, std::int64_t k)
                  { return fn(i + gx0, j, k + gz0); },
                  spacing,
                  { origin[0] + double(gx0) * spacing[0], origin[1],
                    origin[2] + double(gz0) * spacing[2] });
                p.owned = { origin[0] + double(x0) * spacing[0],
                  origin[0] + double(x1) * spacing[0], bmin[1], bmax[1],
                  origin[2] + double(z0) * spacing[2], origin[2] + double(z1) * spacing[2] };
                ov::StepField part;
                ASSERT_TRUE(part.BuildPart(p.vol.view, p.offset, v.CellDims()));
                if (!combined.IsBuilt())
                {
                  combined = part;
                }
                else
                {
                  ASSERT_TRUE(combined.Combine(part));
                }
                pieces.push_back(std::move(p));
              }
            }
            // The combined figures are the whole's, bit for bit.
            ASSERT_TRUE(combined.IsComplete());
            ASSERT_EQ(combined.BlockDims(), wholeField.BlockDims());
            for (std::size_t b = 0; b < std::size_t(wholeField.BlockDims()[0] *
                                          wholeField.BlockDims()[1] * wholeField.BlockDims()[2]);
                 ++b)
            {
              ASSERT_EQ(combined.Min(b), wholeField.Min(b)) << b;
              ASSERT_EQ(combined.Max(b), wholeField.Max(b)) << b;
              ASSERT_EQ(combined.Curvature(b), wholeField.Curvature(b)) << b;
              ASSERT_EQ(combined.Slope(b), wholeField.Slope(b)) << b;
            }
            // Front to back: near x half first, and in each half the near z half.
            const bool xHi = hiInFront(0, origin[0] + double(xs[0][1]) * spacing[0]);
            const bool zHi = hiInFront(2, origin[2] + double(zs[0][1]) * spacing[2]);
            std::sort(pieces.begin(), pieces.end(),
              [&](const Piece& a, const Piece& b)
              {
                const int ax = xHi ? 1 - a.ix : a.ix, bx = xHi ? 1 - b.ix : b.ix;
                const int az = zHi ? nz - 1 - a.iz : a.iz, bz = zHi ? nz - 1 - b.iz : b.iz;
                return ax != bx ? ax < bx : az < bz;
              });
            for (const bool own : { false, true })
            {
              ov::Image blended;
              std::uint64_t samples = 0;
              for (const Piece& p : pieces)
              {
                ov::StepField ownField;
                ASSERT_TRUE(ownField.Build(p.vol.view));
                ov::RenderSettings rp = rs;
                rp.adaptiveSteps = own ? &ownField : &combined;
                rp.sampleAnchor.enabled = true;
                rp.sampleAnchor.bounds = { bmin[0], bmax[0], bmin[1], bmax[1], bmin[2], bmax[2] };
                rp.piece.enabled = true;
                rp.piece.bounds = p.owned;
                ov::Octree tree;
                ASSERT_TRUE(tree.Build(p.vol.view, &tf));
                ov::Image img;
                const ov::FrameStats st = ov::Render(p.vol.view, tree, &tf, cam, rp, img);
                ASSERT_EQ(st.error, "");
                EXPECT_TRUE(st.fastPath);
                samples += st.samples;
                if (blended.rgba.empty())
                {
                  blended = img;
                  continue;
                }
                for (std::size_t i = 0; i < blended.rgba.size(); i += 4)
                {
                  const float t = 1.f - blended.rgba[i + 3];
                  for (int ch = 0; ch < 4; ++ch)
                  {
                    blended.rgba[i + ch] += t * img.rgba[i + ch];
                  }
                }
              }
              float worstFixed = 0, worstShort = 0;
              for (std::size_t i = 0; i < blended.rgba.size(); ++i)
              {
                worstFixed = std::max(worstFixed, std::fabs(blended.rgba[i] - fixedImg.rgba[i]));
                worstShort = std::max(worstShort, std::fabs(blended.rgba[i] - shortImg.rgba[i]));
              }
              std::printf("%s view %d %s %s, %d pieces, %s field: largest difference to the "
                          "whole's fixed steps %.3g, shortened %.3g (x 255); samples %llu "
                          "(whole %llu)\n",
                tname, view, shaded ? "shaded" : "unlit",
                mode == ov::CompositingMode::FrontToBack ? "front to back" : "back to front", count,
                own ? "own" : "whole's", 255.0 * double(worstFixed), 255.0 * double(worstShort),
                static_cast<unsigned long long>(samples),
                static_cast<unsigned long long>(wst.samples));
              const std::string what = std::string(tname) + " view " + std::to_string(view) +
                (shaded ? " shaded " : " unlit ") + std::to_string(int(mode)) + " " +
                std::to_string(count) + " pieces";
              if (own)
              {
                EXPECT_LT(worstFixed, 3e-5f) << what << ": own blocks keep fixed steps";
                EXPECT_GT(255.0 * double(worstShort), 1.0) << what;
              }
              else
              {
                EXPECT_LT(worstShort, 3e-5f) << what << ": the whole's shortened steps";
                EXPECT_GT(255.0 * double(worstFixed), 1.0) << what;
              }
            }
          }
        }
      }
    }
  }
}

// Lengthened steps of pieces: on the dense smooth field (a gentle ramp, where nearly every block
// allows steps of 4) and on a plateau of the transfer function, MPI-style pieces (one piece
// that is the whole, as ParaView's one rank renders; 2 x slabs; 2 x 2 in x and z, split at
// points that do not lie on the 8^3 blocks' faces, so groups of steps straddle the faces) with
// the whole's combined figures take the whole's lengthened steps: blended in visibility order
// they give the whole volume's adaptive image within the rounding fixed-step pieces meet, in
// both orders, unlit and shaded, with exactly the whole's samples (every merged group taken by one
// piece), far fewer than fixed-step pieces take. Fixed steps, against the same adaptive image,
// differ by much more (except unlit on the plateau, where lengthened steps are exact).
TEST(ShortenedSteps, PiecesTakeTheWholesLengthenedSteps)
{
  const std::array<std::int64_t, 3> d{ 40, 36, 32 };
  const std::array<double, 3> spacing{ 1.0, 0.8, 1.2 }, origin{ -3, 5, 11 };
  ov::Shading shading;
  shading.ambient = 0.2f;
  shading.diffuse = 0.7f;
  shading.specular = 0.2f;
  shading.specularPower = 10.f;
  shading.lights = { { { 0.3, 0.5, 1.0 }, { 1.f, 1.f, 1.f }, 0.9f } };
  const ovtest::ValueFn fn = ovtest::SmoothField(d);
  const ovtest::OwnedVolume whole =
    ovtest::MakeVolume(d, ov::VoxelType::Float32, ov::Centering::Point, fn, spacing, origin);
  const ov::Volume& v = whole.view;
  const auto bmin = v.BoundsMin(), bmax = v.BoundsMax();
  ov::StepField wholeField;
  ASSERT_TRUE(wholeField.Build(v));
  struct Tf
  {
    const char* name;
    std::vector<ovref::Node> nodes;
  };
  const std::vector<Tf> tfs{ { "dense", Ramp(0.0, 0.06) },
    { "plateau",
      { { 0, 0.1, 0.2, 0.9, 0 }, { 0.35, 1.0, 0.6, 0.2, 0.08 }, { 1, 1.0, 0.6, 0.2, 0.08 } } } };
  for (const Tf& t : tfs)
  {
    std::vector<ov::TransferFunction::Node> tn(t.nodes.begin(), t.nodes.end());
    const ov::TransferFunction tf = ov::TransferFunction::FromNodes(tn, 4096, 1.0);
    ov::Octree wholeTree;
    ASSERT_TRUE(wholeTree.Build(v, &tf));
    for (int view = 0; view < 2; ++view)
    {
      const ov::Camera cam =
        ovtest::OrbitCamera(v, 35.0 + 80 * view, 25.0 - 17 * view, 48, 48, view == 0);
      ov::Mat4 inv;
      ASSERT_TRUE(ov::Invert(cam.viewProjection, inv));
      ov::Vec3 eye, nearP, farP;
      const bool perspective = ov::TransformPoint(inv, { 0, 0, 1 }, 0.0, eye);
      ASSERT_TRUE(ov::TransformPoint(inv, { 0, 0, -1 }, 1, nearP));
      ASSERT_TRUE(ov::TransformPoint(inv, { 0, 0, 1 }, 1, farP));
      auto hiInFront = [&](int a, double c)
      { return perspective ? eye[a] > c : farP[a] < nearP[a]; };
      for (const bool shaded : { false, true })
      {
        for (const ov::CompositingMode mode :
          { ov::CompositingMode::FrontToBack, ov::CompositingMode::BackToFront })
        {
          ov::RenderSettings rs;
          rs.mode = mode;
          rs.earlyTerminationOpacity = 1.0; // pieces blend to the whole exactly
          rs.shading = shading;
          rs.shading.enabled = shaded;
          ov::Image wholeImg;
          rs.adaptiveSteps = &wholeField;
          const ov::FrameStats wst = ov::Render(v, wholeTree, &tf, cam, rs, wholeImg);
          ASSERT_EQ(wst.error, "");
          ASSERT_TRUE(wst.fastPath);
          for (const int count : { 1, 2, 4 })
          {
            const std::int64_t ghost = shaded ? 2 : 1;
            // Split points 21 (x) and 13 (z): inside blocks, not on their faces.
            std::vector<std::array<std::int64_t, 2>> xs{ { 0, d[0] - 1 } }, zs{ { 0, d[2] - 1 } };
            if (count > 1)
            {
              xs = { { 0, 21 }, { 21, d[0] - 1 } };
            }
            if (count > 2)
            {
              zs = { { 0, 13 }, { 13, d[2] - 1 } };
            }
            struct Piece
            {
              ovtest::OwnedVolume vol;
              std::array<double, 6> owned;
              std::size_t ix, iz;
            };
            std::vector<Piece> pieces;
            ov::StepField combined;
            for (std::size_t iz = 0; iz < zs.size(); ++iz)
            {
              for (std::size_t ix = 0; ix < xs.size(); ++ix)
              {
                const auto [x0, x1] = xs[ix];
                const auto [z0, z1] = zs[iz];
                const std::int64_t gx0 = std::max<std::int64_t>(x0 - ghost, 0);
                const std::int64_t gx1 = std::min(x1 + ghost, d[0] - 1);
                const std::int64_t gz0 = std::max<std::int64_t>(z0 - ghost, 0);
                const std::int64_t gz1 = std::min(z1 + ghost, d[2] - 1);
                Piece p;
                p.ix = ix;
                p.iz = iz;
                p.vol = ovtest::MakeVolume({ gx1 - gx0 + 1, d[1], gz1 - gz0 + 1 },
                  ov::VoxelType::Float32, ov::Centering::Point,
                  [&](std::int64_t i, std::int64_t j, std::int64_t k)
                  { return fn(i + gx0, j, k + gz0); },
                  spacing,
                  { origin[0] + double(gx0) * spacing[0], origin[1],
                    origin[2] + double(gz0) * spacing[2] });
                p.owned = { origin[0] + double(x0) * spacing[0],
                  origin[0] + double(x1) * spacing[0], bmin[1], bmax[1],
                  origin[2] + double(z0) * spacing[2], origin[2] + double(z1) * spacing[2] };
                ov::StepField part;
                ASSERT_TRUE(part.BuildPart(p.vol.view, { gx0, 0, gz0 }, v.CellDims()));
                if (!combined.IsBuilt())
                {
                  combined = part;
                }
                else
                {
                  ASSERT_TRUE(combined.Combine(part));
                }
                pieces.push_back(std::move(p));
              }
            }
            ASSERT_TRUE(combined.IsComplete());
            const bool xHi = hiInFront(0, origin[0] + double(xs[0][1]) * spacing[0]);
            const bool zHi = hiInFront(2, origin[2] + double(zs[0][1]) * spacing[2]);
            std::sort(pieces.begin(), pieces.end(),
              [&](const Piece& a, const Piece& b)
              {
                const std::size_t nx = xs.size(), nz = zs.size();
                const std::size_t ax = xHi ? nx - 1 - a.ix : a.ix, bx = xHi ? nx - 1 - b.ix : b.ix;
                const std::size_t az = zHi ? nz - 1 - a.iz : a.iz, bz = zHi ? nz - 1 - b.iz : b.iz;
                return ax != bx ? ax < bx : az < bz;
              });
            float worst[2] = { 0, 0 };
            std::uint64_t samples[2] = { 0, 0 };
            for (const bool adaptive : { false, true })
            {
              ov::Image blended;
              for (const Piece& p : pieces)
              {
                ov::RenderSettings rp = rs;
                rp.adaptiveSteps = adaptive ? &combined : nullptr;
                rp.sampleAnchor.enabled = true;
                rp.sampleAnchor.bounds = { bmin[0], bmax[0], bmin[1], bmax[1], bmin[2], bmax[2] };
                rp.piece.enabled = true;
                rp.piece.bounds = p.owned;
                ov::Octree tree;
                ASSERT_TRUE(tree.Build(p.vol.view, &tf));
                ov::Image img;
                const ov::FrameStats st = ov::Render(p.vol.view, tree, &tf, cam, rp, img);
                ASSERT_EQ(st.error, "");
                EXPECT_TRUE(st.fastPath);
                samples[adaptive] += st.samples;
                if (blended.rgba.empty())
                {
                  blended = img;
                  continue;
                }
                for (std::size_t i = 0; i < blended.rgba.size(); i += 4)
                {
                  const float tr = 1.f - blended.rgba[i + 3];
                  for (int ch = 0; ch < 4; ++ch)
                  {
                    blended.rgba[i + ch] += tr * img.rgba[i + ch];
                  }
                }
              }
              for (std::size_t i = 0; i < blended.rgba.size(); ++i)
              {
                worst[adaptive] =
                  std::max(worst[adaptive], std::fabs(blended.rgba[i] - wholeImg.rgba[i]));
              }
            }
            const double share = double(samples[1]) / double(samples[0]);
            std::printf("%s view %d %s %s, %d pieces: largest difference to the whole's adaptive "
                        "image %.3g (fixed-step pieces %.3g) x 255; samples %llu, %.2fx the "
                        "fixed-step pieces' (whole %llu)\n",
              t.name, view, shaded ? "shaded" : "unlit",
              mode == ov::CompositingMode::FrontToBack ? "front to back" : "back to front", count,
              255.0 * double(worst[1]), 255.0 * double(worst[0]),
              static_cast<unsigned long long>(samples[1]), share,
              static_cast<unsigned long long>(wst.samples));
            const std::string what = std::string(t.name) + " view " + std::to_string(view) +
              (shaded ? " shaded " : " unlit ") + std::to_string(int(mode)) + " " +
              std::to_string(count) + " pieces";
            EXPECT_LT(worst[1], 3e-5f) << what << ": the whole's lengthened steps";
            // Every merged group taken once: the pieces' samples are the whole's.
            EXPECT_EQ(samples[1], wst.samples) << what;
            EXPECT_LT(share, 0.8) << what << ": lengthened steps in the pieces";
            if (t.name == std::string("dense") || shaded)
            {
              // (Unlit on the plateau, lengthened steps are exact: the fixed image is the same.)
              EXPECT_GT(worst[0], 10 * worst[1] + 1e-4f) << what << ": fixed steps differ more";
            }
          }
        }
      }
    }
  }
}

// Shortened steps are chosen per block from the data and the transfer function alone: the
// octree on and off, every leaf level and any thread count give bit-identical images, in both
// orders; back to front equals front to back up to rounding.
TEST(ShortenedSteps, DeterministicAndBothOrdersAgree)
{
  auto cases = Cases();
  for (const Case* cp : { &cases[0], &cases[2], &cases[3] })
  {
    const Case& c = *cp;
    for (int view = 0; view < 3; ++view)
    {
      const ov::Camera cam =
        ovtest::OrbitCamera(c.vol.view, 35.0 + 80 * view, 25.0 - 17 * view, 40, 36, view % 2 == 0);
      for (auto mode : { ov::CompositingMode::FrontToBack, ov::CompositingMode::BackToFront })
      {
        ov::RenderSettings rs = Defaults(c, true);
        rs.sampleDistance = 0.9;
        rs.earlyTerminationOpacity = 1.0; // so that both orders take the same samples
        rs.mode = mode;
        rs.useOctree = false;
        const Result off = Render(c, cam, rs);
        rs.useOctree = true;
        for (int leaf : { -1, 0, 2 })
        {
          rs.leafLevel = leaf;
          const Result on = Render(c, cam, rs);
          EXPECT_EQ(on.img.rgba, off.img.rgba)
            << c.name << " view " << view << " mode " << int(mode) << " leaf " << leaf;
          EXPECT_EQ(on.img.depth, off.img.depth) << c.name << " view " << view;
        }
        rs.leafLevel = -1;
        rs.numberOfThreads = 1;
        const Result one = Render(c, cam, rs);
        for (int threads : { 2, 3 })
        {
          rs.numberOfThreads = threads;
          EXPECT_EQ(Render(c, cam, rs).img.rgba, one.img.rgba) << c.name << " threads " << threads;
        }
        if (mode == ov::CompositingMode::BackToFront)
        {
          rs.mode = ov::CompositingMode::FrontToBack;
          const Result ftb = Render(c, cam, rs);
          float worst = 0;
          for (std::size_t i = 0; i < ftb.img.rgba.size(); ++i)
          {
            worst = std::max(worst, std::fabs(ftb.img.rgba[i] - one.img.rgba[i]));
          }
          EXPECT_LT(worst, 1e-5f) << c.name << " view " << view;
        }
      }
    }
  }
}

// The slope figure (with the others) follows voxel edits: StepField::Update over the edited box
// gives what a fresh Build gives.
TEST(ShortenedSteps, SlopeFigureFollowsVoxelEdits)
{
  Case c = MakeCase("shell", { 40, 36, 32 }, Shell(), SharpShellTF());
  float* v = reinterpret_cast<float*>(c.vol.bytes.data());
  const std::int64_t nx = 40, ny = 36;
  for (std::int64_t k = 10; k <= 13; ++k)
    for (std::int64_t j = 5; j <= 9; ++j)
      for (std::int64_t i = 17; i <= 24; ++i)
        v[(k * ny + j) * nx + i] = float((i + 2 * j + 3 * k) % 5) * 0.25f;
  c.field.Update(c.vol.view, { 17, 24, 5, 9, 10, 13 });
  ov::StepField fresh;
  ASSERT_TRUE(fresh.Build(c.vol.view));
  const auto& b = fresh.BlockDims();
  bool changed = false;
  for (std::size_t q = 0; q < std::size_t(b[0] * b[1] * b[2]); ++q)
  {
    EXPECT_EQ(c.field.Slope(q), fresh.Slope(q)) << "block " << q;
    EXPECT_EQ(c.field.Min(q), fresh.Min(q)) << "block " << q;
    EXPECT_EQ(c.field.Max(q), fresh.Max(q)) << "block " << q;
    EXPECT_EQ(c.field.Curvature(q), fresh.Curvature(q)) << "block " << q;
    changed = changed || fresh.Slope(q) >= 0.9f; // the shell alone: under 0.61
  }
  EXPECT_TRUE(changed) << "the edit must raise some block's slope";
}

namespace
{

void ExpectSameFigures(
  const ov::StepField& a, const ov::StepField& b, std::size_t q, const std::string& what)
{
  EXPECT_EQ(a.Min(q), b.Min(q)) << what << " block " << q;
  EXPECT_EQ(a.Max(q), b.Max(q)) << what << " block " << q;
  EXPECT_EQ(a.Curvature(q), b.Curvature(q)) << what << " block " << q;
  EXPECT_EQ(a.Slope(q), b.Slope(q)) << what << " block " << q;
}

} // namespace

// Lazy figures (StepField::Allocate + Ensure, what the mapper does): every block computed
// equals the eager Build's bit for bit, for any subset of blocks asked for, in any order of
// calls and at any thread count (types whose figures are computed in float and in double, NaN
// points, sizes that are not multiples of the blocks); blocks not asked for stay uncomputed;
// an update of a lazy field computes its box's blocks as a fresh Build does.
TEST(StepField, LazyFiguresEqualEagerOnes)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (auto type :
    { ov::VoxelType::UInt8, ov::VoxelType::Int16, ov::VoxelType::Float32, ov::VoxelType::Float64 })
  {
    for (std::array<std::int64_t, 3> d :
      { std::array<std::int64_t, 3>{ 37, 29, 26 }, std::array<std::int64_t, 3>{ 33, 17, 41 } })
    {
      const bool real = type == ov::VoxelType::Float32 || type == ov::VoxelType::Float64;
      auto fn = [d, real, nan](std::int64_t i, std::int64_t j, std::int64_t k)
      {
        if (real && (i * 7 + j * 13 + k * 3) % 97 == 0)
        {
          return nan;
        }
        const double r =
          std::sqrt(double((i - 15) * (i - 15) + (j - 9) * (j - 9) + (k - 12) * (k - 12)));
        return 100.0 * std::exp(-(r - 8) * (r - 8) / 6.0) + double((i * 31 + j * 17 + k * 5) % 7) +
          (real ? 0.001 * double(d[0]) : 0.0);
      };
      ovtest::OwnedVolume vol = ovtest::MakeVolume(d, type, ov::Centering::Point, fn);
      const std::string what = std::string(ov::VoxelTypeName(type)) + " " + std::to_string(d[0]);
      ov::StepField eager;
      ASSERT_TRUE(eager.Build(vol.view, 1));
      ASSERT_TRUE(eager.IsComplete());
      const auto& b = eager.BlockDims();
      const std::size_t count = std::size_t(b[0] * b[1] * b[2]);
      for (int threads : { 1, 2, 3 })
      {
        ov::StepField lazy;
        ASSERT_TRUE(lazy.Allocate(vol.view));
        EXPECT_TRUE(lazy.IsBuilt());
        EXPECT_FALSE(lazy.IsComplete());
        // A scattered subset (runs of every length along x, whole and partial slabs), then a
        // second one overlapping it, then everything.
        auto first = [](std::int64_t i, std::int64_t j, std::int64_t k)
        { return k == 1 || (i * 5 + j * 3 + k) % 4 == 0 || (i + j) % 5 < 2; };
        auto second = [](std::int64_t i, std::int64_t j, std::int64_t k)
        { return (i + 2 * j + 3 * k) % 3 == 0; };
        std::int64_t asked = 0;
        for (std::int64_t k = 0; k < b[2]; ++k)
          for (std::int64_t j = 0; j < b[1]; ++j)
            for (std::int64_t i = 0; i < b[0]; ++i)
              asked += first(i, j, k) ? 1 : 0;
        ASSERT_GT(asked, 0);
        ASSERT_LT(asked, std::int64_t(count));
        EXPECT_EQ(lazy.Ensure(vol.view, first, threads), asked) << what;
        EXPECT_EQ(lazy.Ensure(vol.view, first, threads), 0) << what << ": nothing twice";
        for (std::int64_t k = 0; k < b[2]; ++k)
          for (std::int64_t j = 0; j < b[1]; ++j)
            for (std::int64_t i = 0; i < b[0]; ++i)
            {
              const std::size_t q = lazy.Index(i, j, k);
              EXPECT_EQ(lazy.Has(q), first(i, j, k)) << what << " block " << q;
              if (lazy.Has(q))
              {
                ExpectSameFigures(lazy, eager, q, what + " first");
              }
            }
        lazy.Ensure(vol.view, second, threads);
        EXPECT_FALSE(lazy.IsComplete());
        lazy.Ensure(
          vol.view, [](std::int64_t, std::int64_t, std::int64_t) { return true; }, threads);
        ASSERT_TRUE(lazy.IsComplete()) << what;
        for (std::size_t q = 0; q < count; ++q)
        {
          ExpectSameFigures(lazy, eager, q, what + " all");
        }
      }
      // An edit on a lazy field with few blocks computed: the box's blocks as a fresh Build.
      ov::StepField lazy;
      ASSERT_TRUE(lazy.Allocate(vol.view));
      lazy.Ensure(vol.view, [](std::int64_t i, std::int64_t, std::int64_t) { return i == 0; });
      for (std::int64_t k = 9; k <= 14; ++k)
        for (std::int64_t j = 3; j <= 8; ++j)
          for (std::int64_t i = 5; i <= 12; ++i)
            vol.Set(i, j, k, double((i * j + k) % 11) * 3);
      lazy.Update(vol.view, { 5, 12, 3, 8, 9, 14 }, 2);
      ov::StepField fresh;
      ASSERT_TRUE(fresh.Build(vol.view));
      bool edited = false;
      for (std::size_t q = 0; q < count; ++q)
      {
        if (lazy.Has(q))
        {
          ExpectSameFigures(lazy, fresh, q, what + " edited");
          edited = edited || fresh.Slope(q) != eager.Slope(q);
        }
      }
      EXPECT_TRUE(edited) << what << ": the edit must change a computed block";
    }
  }
}

// Through the renderer: a field whose figures are ensured only for the blocks the octree marks
// non-empty renders exactly as the eager one (shortened and pre-integrated adaptive steps,
// octree on and off), with fewer blocks computed; after a transfer-function edit that makes
// more blocks non-empty, ensuring again gives the eager images again. A field missing a needed
// block renders with fixed steps, never with a wrong figure.
TEST(StepField, LazyFieldRendersAsEagerOne)
{
  auto cases = Cases();
  for (const Case* cp : { &cases[0], &cases[3] })
  {
    const Case& c = *cp;
    ov::Octree tree;
    ASSERT_TRUE(tree.Build(c.vol.view, &c.tf));
    ov::StepField lazy;
    ASSERT_TRUE(lazy.Allocate(c.vol.view));
    auto nonEmpty = [&tree](std::int64_t i, std::int64_t j, std::int64_t k)
    { return tree.Count(ov::StepField::Level, i, j, k) != 0; };
    const std::int64_t computed = lazy.Ensure(c.vol.view, nonEmpty, 2);
    const auto& b = lazy.BlockDims();
    EXPECT_GT(computed, 0) << c.name;
    EXPECT_LT(computed, b[0] * b[1] * b[2]) << c.name << ": some blocks must stay uncomputed";
    const ov::Camera cam = ovtest::OrbitCamera(c.vol.view, 35.0, 25.0, 40, 36, true);
    auto renderWith =
      [&](const ov::StepField* field, const ov::TransferFunction& tf, bool pre, bool octree)
    {
      ov::RenderSettings rs = Defaults(c, true);
      rs.adaptiveSteps = field;
      rs.preIntegration = pre;
      rs.useOctree = octree;
      ov::Image img;
      const ov::FrameStats st = ov::Render(c.vol.view, tree, &tf, cam, rs, img);
      EXPECT_EQ(st.error, "");
      return img.rgba;
    };
    for (bool pre : { false, true })
    {
      for (bool octree : { true, false })
      {
        EXPECT_EQ(renderWith(&lazy, c.tf, pre, octree), renderWith(&c.field, c.tf, pre, octree))
          << c.name << " pre " << pre << " octree " << octree;
      }
    }
    // An edit: a steep opacity ramp from lower values on, more blocks non-empty.
    const std::vector<ovref::Node> nodes{ { 0, 0.1, 0.2, 0.9, 0 }, { 0.1, 0.2, 0.5, 1.0, 0 },
      { 0.2, 1.0, 0.8, 0.2, 0.3 }, { 0.3, 1.0, 0.2, 0.1, 0.6 }, { 1, 1.0, 0.2, 0.1, 0.6 } };
    std::vector<ov::TransferFunction::Node> tn(nodes.begin(), nodes.end());
    const ov::TransferFunction edited = ov::TransferFunction::FromNodes(tn, 4096, 1.0);
    tree.Reclassify(c.vol.view, edited);
    std::int64_t needed = 0, missing = 0;
    for (std::int64_t k = 0; k < b[2]; ++k)
      for (std::int64_t j = 0; j < b[1]; ++j)
        for (std::int64_t i = 0; i < b[0]; ++i)
        {
          needed += nonEmpty(i, j, k) ? 1 : 0;
          missing += nonEmpty(i, j, k) && !lazy.Has(lazy.Index(i, j, k)) ? 1 : 0;
        }
    ASSERT_GT(missing, 0) << c.name << ": the edit must need new blocks";
    const auto fixed = renderWith(nullptr, edited, false, true);
    EXPECT_EQ(renderWith(&lazy, edited, false, true), fixed)
      << c.name << ": a missing figure falls back to fixed steps";
    EXPECT_EQ(lazy.Ensure(c.vol.view, nonEmpty, 1), missing) << c.name;
    for (bool pre : { false, true })
    {
      EXPECT_EQ(renderWith(&lazy, edited, pre, true), renderWith(&c.field, edited, pre, true))
        << c.name << " edited, pre " << pre;
    }
    EXPECT_NE(renderWith(&lazy, edited, false, true), fixed)
      << c.name << ": the edited scene must take shortened steps somewhere";
  }
}
