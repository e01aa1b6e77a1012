// SPDX-License-Identifier: BSD-3-Clause
// The kernel against the independent float64 reference (ovReference.h): the reference has
// converged, per-cell integration is exact, and sampled point data stays within its bounds.
#include "ovReference.h"

#include "ovOctree.h"
#include "ovRenderer.h"
#include "ovTestScenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace
{

struct Case
{
  const char* name;
  ovref::Scene ref;
  ovtest::OwnedVolume vol;
  ov::TransferFunction tf;
};

Case MakeCase(const char* name, std::array<std::int64_t, 3> d, const ovtest::ValueFn& fn,
  const std::vector<ovref::Node>& nodes, bool cells)
{
  Case c;
  c.name = name;
  const std::array<double, 3> spacing{ 1.0, 0.8, 1.2 }, origin{ -3, 5, 11 };
  c.vol = ovtest::MakeVolume(d, ov::VoxelType::Float32,
    cells ? ov::Centering::Cell : ov::Centering::Point, fn, spacing, origin);
  c.ref.dims = { d[0], d[1], d[2] };
  c.ref.spacing = spacing;
  c.ref.origin = origin;
  c.ref.cells = cells;
  c.ref.tf = nodes;
  for (std::int64_t k = 0; k < d[2]; ++k)
    for (std::int64_t j = 0; j < d[1]; ++j)
      for (std::int64_t i = 0; i < d[0]; ++i)
        c.ref.values.push_back(double(float(fn(i, j, k)))); // the float32 data the kernel sees
  std::vector<ov::TransferFunction::Node> tn(nodes.begin(), nodes.end());
  c.tf = ov::TransferFunction::FromNodes(tn, 4096, 1.0);
  return c;
}

std::vector<ovref::Node> Ramp(double threshold, double opacity)
{
  return { { 0, 0.1, 0.2, 0.9, 0 }, { threshold, 0.2, 0.5, 1.0, 0 },
    { 0.5 * (threshold + 1), 1.0, 0.8, 0.2, 0.5 * opacity }, { 1, 1.0, 0.2, 0.1, opacity } };
}

// RMSE and max error in 8-bit units over all channels.
std::pair<double, double> Error(const std::vector<double>& ref, const ov::Image& img)
{
  double maxAlpha = 0;
  for (std::size_t i = 3; i < ref.size(); i += 4)
  {
    maxAlpha = std::max(maxAlpha, ref[i]);
  }
  EXPECT_GT(maxAlpha, 0.2) << "the scene must be visible for its error to mean anything";
  double sum = 0, worst = 0;
  for (std::size_t i = 0; i < ref.size(); ++i)
  {
    const double e = 255.0 * std::fabs(ref[i] - double(img.rgba[i]));
    sum += e * e;
    worst = std::max(worst, e);
  }
  return { std::sqrt(sum / double(ref.size())), worst };
}

ov::Image Kernel(const Case& c, const ov::Camera& cam, ov::RenderSettings rs)
{
  ov::Octree tree;
  EXPECT_TRUE(tree.Build(c.vol.view, &c.tf));
  ov::Image img;
  EXPECT_EQ(ov::Render(c.vol.view, tree, &c.tf, cam, rs, img).error, "");
  return img;
}

// Point sampling at `sampleDistance`, early termination off (the error of sampling alone).
ov::RenderSettings PointSampled(double sampleDistance)
{
  ov::RenderSettings rs;
  rs.sampleDistance = sampleDistance;
  rs.earlyTerminationOpacity = 1.0;
  return rs;
}

ov::Image Kernel(const Case& c, const ov::Camera& cam, double sampleDistance)
{
  return Kernel(c, cam, PointSampled(sampleDistance));
}

// Scalar v moved onto the nearest entry of a 4096-entry table over [0, 1], so that a step of
// the transfer function is one table interval wide in the kernel's table and in the reference
// alike (otherwise the table's own resolution, not the integration, would be measured).
double OnEntry(double v)
{
  return std::round(v * 4095) / 4095;
}

// Transfer functions that change faster than the data: steps between transparent, red and
// blue material, and a narrow peak (0.01 of the range, 41 table entries) of bright green.
std::vector<ovref::Node> SharpStep()
{
  const double e = 1.0 / 4095, s1 = OnEntry(0.52), s2 = OnEntry(0.7);
  return { { 0, 0.9, 0.9, 0.9, 0 }, { s1, 0.9, 0.9, 0.9, 0 }, { s1 + e, 1.0, 0.3, 0.1, 0.3 },
    { s2, 1.0, 0.3, 0.1, 0.3 }, { s2 + e, 0.1, 0.4, 1.0, 0.8 }, { 1, 0.1, 0.4, 1.0, 0.8 } };
}

std::vector<ovref::Node> NarrowPeak()
{
  const double p = OnEntry(0.6), w = OnEntry(0.005);
  return { { 0, 0.2, 0.2, 0.2, 0 }, { p - w, 0.2, 0.9, 0.2, 0 }, { p, 1.0, 1.0, 0.3, 0.9 },
    { p + w, 0.2, 0.2, 0.9, 0 }, { 1, 0.2, 0.2, 0.2, 0 } };
}

// How much smaller pre-integration's error must be than point sampling's, somewhat below the
// measured ratios (which the test prints): sharp step 10.9, 4.9, 1.8 and narrow peak 38, 14,
// 4.8 at steps 1, 2, 4. At 4 voxels (a twelfth of this field's wavelength) the data itself is no
// longer linear between samples, which pre-integration cannot undo (adaptive steps can).
double MinRatio(const std::string& name, double step)
{
  if (name == "narrow peak")
  {
    return step < 2 ? 25.0 : (step < 4 ? 10.0 : 3.5);
  }
  return step < 2 ? 7.0 : (step < 4 ? 3.5 : 1.4);
}

std::vector<Case> SharpCases()
{
  const std::array<std::int64_t, 3> d{ 40, 36, 32 };
  std::vector<Case> cs;
  cs.push_back(MakeCase("sharp step", d, ovtest::SmoothField(d), SharpStep(), false));
  cs.push_back(MakeCase("narrow peak", d, ovtest::SmoothField(d), NarrowPeak(), false));
  return cs;
}

std::vector<Case> Cases(bool cells)
{
  const std::array<std::int64_t, 3> d{ 40, 36, 32 };
  std::vector<Case> cs;
  cs.push_back(MakeCase("dense", d, ovtest::SmoothField(d), Ramp(0.0, 0.06), cells));
  cs.push_back(MakeCase("blobs", d, ovtest::Blobs(d, 6, 3.5, 5), Ramp(0.4, 0.5), cells));
  cs.push_back(MakeCase(
    "shell", d,
    [](std::int64_t i, std::int64_t j, std::int64_t k)
    {
      const double r =
        std::sqrt((i - 19.5) * (i - 19.5) + (j - 17.5) * (j - 17.5) + (k - 15.5) * (k - 15.5));
      return std::exp(-(r - 12) * (r - 12) / 2.0);
    },
    Ramp(0.3, 0.3), cells));
  return cs;
}

} // namespace

// Halving the reference's substep changes its image by < 0.05/255 RMSE, also where the
// transfer function has steps and a narrow peak (measured: 0.0002 and 0.011).
TEST(Accuracy, ReferenceHasConverged)
{
  auto cases = Cases(false);
  for (Case& c : SharpCases())
  {
    cases.push_back(std::move(c));
  }
  for (const Case& c : cases)
  {
    const ov::Camera cam = ovtest::OrbitCamera(c.vol.view, 35, 25, 48, 48, true);
    const auto a = ovref::Render(c.ref, cam.viewProjection, cam.width, cam.height, 1.0 / 16);
    const auto b = ovref::Render(c.ref, cam.viewProjection, cam.width, cam.height, 1.0 / 32);
    double sum = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
    {
      sum += 255.0 * 255.0 * (a[i] - b[i]) * (a[i] - b[i]);
    }
    std::printf("reference %s: halving the substep changes %.4f RMSE\n", c.name,
      std::sqrt(sum / double(a.size())));
    EXPECT_LT(std::sqrt(sum / double(a.size())), 0.05) << c.name;
  }
}

// Cell data is integrated exactly: only the 4096-entry tables and float rounding remain.
// (Measured: RMSE below 0.01/255 on all three scenes.)
TEST(Accuracy, CellDataIsExact)
{
  for (const Case& c : Cases(true))
  {
    const ov::Camera cam = ovtest::OrbitCamera(c.vol.view, 35, 25, 48, 48, true);
    const auto ref = ovref::Render(c.ref, cam.viewProjection, cam.width, cam.height, 1.0 / 32);
    const auto [rmse, worst] = Error(ref, Kernel(c, cam, 1.0));
    std::printf("cells %s: RMSE %.4f, max %.4f (8-bit units)\n", c.name, rmse, worst);
    EXPECT_LT(rmse, 0.02) << c.name;
    EXPECT_LT(worst, 0.25) << c.name;
  }
}

// Point data at the default step (one voxel) and at half of it. Measured (RMSE / max, 8-bit
// units): dense 0.007 / 0.06, blobs 0.18 / 5.3, thin shell 0.63 / 9.8 at step 1; the shell,
// about 1.4 voxels thick, is undersampled at one sample per voxel. Halving the step divides the
// error by 3 to 4.6 (second order).
TEST(Accuracy, PointDataWithinBounds)
{
  for (const Case& c : Cases(false))
  {
    const ov::Camera cam = ovtest::OrbitCamera(c.vol.view, 35, 25, 48, 48, true);
    const auto ref = ovref::Render(c.ref, cam.viewProjection, cam.width, cam.height, 1.0 / 32);
    const auto [e1, w1] = Error(ref, Kernel(c, cam, 1.0));
    const auto [e2, w2] = Error(ref, Kernel(c, cam, 0.5));
    std::printf("points %s: step 1: RMSE %.3f max %.3f; step 0.5: RMSE %.3f max %.3f\n", c.name, e1,
      w1, e2, w2);
    EXPECT_LT(e1, 1.0) << c.name << ": default settings RMSE";
    EXPECT_LT(e2, 0.25) << c.name << ": half-voxel step RMSE";
    if (e1 > 0.05)
    {
      EXPECT_GT(e1 / e2, 2.5) << c.name << ": not second order";
    }
  }
}

// Transfer functions sharper than the data at steps of 1, 2 and 4 voxels (early termination
// off). Point sampling misses a narrow peak between samples and places a step by up to half a
// step off, so its error grows with the step; pre-integration integrates both exactly between
// samples. Measured (RMSE, 8-bit units) at steps 1, 2, 4: sharp step, point sampled 3.6, 6.9,
// 12.4, pre-integrated 0.33, 1.40, 6.8; narrow peak 24.6, 28.8, 30.1 against 0.64, 2.06, 6.3.
TEST(Accuracy, SharpTransferFunctionsAtLargeSteps)
{
  for (const Case& c : SharpCases())
  {
    const ov::Camera cam = ovtest::OrbitCamera(c.vol.view, 35, 25, 48, 48, true);
    const auto ref = ovref::Render(c.ref, cam.viewProjection, cam.width, cam.height, 1.0 / 32);
    double previous = 0;
    for (double step : { 1.0, 2.0, 4.0 })
    {
      const auto [point, worst] = Error(ref, Kernel(c, cam, PointSampled(step)));
      ov::RenderSettings rs = PointSampled(step);
      rs.preIntegration = true;
      const auto [pre, preWorst] = Error(ref, Kernel(c, cam, rs));
      std::printf("%s, step %g: point sampled RMSE %.3f (max %.2f), pre-integrated %.3f (max "
                  "%.2f), ratio %.1f\n",
        c.name, step, point, worst, pre, preWorst, point / pre);
      EXPECT_GT(point, previous) << c.name << " step " << step << ": the case must be sensitive";
      previous = point;
      EXPECT_GT(point / pre, MinRatio(c.name, step)) << c.name << " step " << step;
    }
  }
}

// Adaptive steps choose per 8^3 block between a quarter and four times the nominal step
// (ovStepField.h). They must never cost more than 0.15/255 RMSE over fixed steps of the
// nominal length; where the data curves they cut the error.
TEST(Accuracy, AdaptiveStepsCostAtMostABoundOverFixedSteps)
{
  auto cases = Cases(false);
  for (Case& c : SharpCases())
  {
    cases.push_back(std::move(c));
  }
  for (const Case& c : cases)
  {
    const ov::Camera cam = ovtest::OrbitCamera(c.vol.view, 35, 25, 48, 48, true);
    const auto ref = ovref::Render(c.ref, cam.viewProjection, cam.width, cam.height, 1.0 / 32);
    ov::StepField field;
    ASSERT_TRUE(field.Build(c.vol.view));
    for (double step : { 1.0, 2.0 })
    {
      ov::RenderSettings rs = PointSampled(step);
      rs.preIntegration = true;
      const auto [fixed, fixedWorst] = Error(ref, Kernel(c, cam, rs));
      rs.adaptiveSteps = &field;
      ov::Octree tree;
      ASSERT_TRUE(tree.Build(c.vol.view, &c.tf));
      ov::Image img;
      const ov::FrameStats st = ov::Render(c.vol.view, tree, &c.tf, cam, rs, img);
      const auto [adaptive, adaptiveWorst] = Error(ref, img);
      std::printf("%s, nominal step %g: fixed RMSE %.3f, adaptive %.3f (%llu pieces)\n", c.name,
        step, fixed, adaptive, static_cast<unsigned long long>(st.samples));
      EXPECT_LT(adaptive, fixed + 0.15) << c.name << " step " << step;
    }
  }
}
