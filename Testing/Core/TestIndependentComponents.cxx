// SPDX-License-Identifier: BSD-3-Clause
// Independent components with functions of their own (TransferFunction::SetComponents): each
// component read in place through its own table and weight, combined per sample as VTK's GPU
// mapper combines them (ovClassify.h, CombineComponents); the octree calls a cell empty only
// where every weighted component is transparent.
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

const std::array<std::int64_t, 3> Dims{ 19, 16, 14 };

// Component c of voxel (i, j, k): three different smooth fields.
double Field(int c, std::int64_t i, std::int64_t j, std::int64_t k)
{
  const auto f = ovtest::SmoothField(Dims);
  return c == 0 ? f(i, j, k) : (c == 1 ? f(j % 14, k, i % 14) : 1.0 - f(k, i % 14, j));
}

struct ThreeComponents
{
  std::vector<float> values;
  ov::Volume view;
};

ThreeComponents MakeThree(ov::Centering centering)
{
  ThreeComponents v;
  v.view.dims = Dims;
  v.view.type = ov::VoxelType::Float32;
  v.view.centering = centering;
  v.view.components = 3;
  v.values.resize(std::size_t(Dims[0] * Dims[1] * Dims[2] * 3));
  for (std::int64_t k = 0; k < Dims[2]; ++k)
  {
    for (std::int64_t j = 0; j < Dims[1]; ++j)
    {
      for (std::int64_t i = 0; i < Dims[0]; ++i)
      {
        for (int c = 0; c < 3; ++c)
        {
          v.values[v.view.Index(i, j, k) * 3 + std::size_t(c)] = float(Field(c, i, j, k));
        }
      }
    }
  }
  v.view.data = v.values.data();
  return v;
}

// Component c alone as a one-component volume.
ovtest::OwnedVolume MakeOne(int c, ov::Centering centering)
{
  return ovtest::MakeVolume(Dims, ov::VoxelType::Float32, centering,
    [c](std::int64_t i, std::int64_t j, std::int64_t k)
    { return double(float(Field(c, i, j, k))); });
}

// Three different functions (different ranges, colours, unit distances).
std::vector<ov::TransferFunction> Functions()
{
  return { ovtest::RampTF(0.0, 1.0, 0.55, 0.7, 1.0), ovtest::RampTF(0.1, 0.9, 0.4, 0.5, 2.0),
    ovtest::RampTF(0.0, 1.2, 0.6, 0.9, 0.5) };
}

ov::TransferFunction Independent(
  const std::vector<ov::TransferFunction>& fns, const std::vector<double>& weights, int tables = 0)
{
  ov::TransferFunction tf = fns[std::size_t(tables)];
  tf.SetComponents(fns, weights);
  return tf;
}

ov::TransferFunction Transparent()
{
  return ov::TransferFunction::FromNodes({ { 0, 1, 1, 1, 0 }, { 1, 1, 1, 1, 0 } }, 64);
}

ov::Image Draw(const ov::Volume& v, const ov::TransferFunction& tf, const ov::Camera& cam,
  const ov::RenderSettings& rs, std::uint64_t* nonEmpty = nullptr, int threads = 0)
{
  EXPECT_EQ(v.Validate(), "");
  EXPECT_EQ(tf.Validate(), "");
  ov::Octree tree;
  EXPECT_TRUE(tree.Build(v, &tf, threads));
  if (nonEmpty)
  {
    *nonEmpty = tree.NumberOfNonEmptyCells();
  }
  ov::Image img;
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
      // The reference path on both sides (one-component volumes may take the SIMD path).
      rs.precision = ov::Precision::Reference;
      rs.sampleDistance = 0.7;
      rs.firstHitOpacityThreshold = 0.1;
      rs.shading.enabled = lit;
      rs.shading.lights.push_back(ov::Light{});
      all.push_back(rs);
    }
  }
  return all;
}
} // namespace

// One component of weight 1 and the others of weight 0, or with fully transparent functions,
// render bit for bit as that component alone (a one-component volume with its function), with
// the same octree, in every mode, lit and not, point and cell data.
TEST(IndependentComponents, OneComponentAloneEqualsThatComponent)
{
  const auto fns = Functions();
  for (auto centering : { ov::Centering::Point, ov::Centering::Cell })
  {
    const ThreeComponents three = MakeThree(centering);
    for (int alone = 0; alone < 3; ++alone)
    {
      const ovtest::OwnedVolume one = MakeOne(alone, centering);
      std::vector<double> weights{ 0, 0, 0 };
      weights[std::size_t(alone)] = 1;
      std::vector<ov::TransferFunction> silenced = fns;
      for (int c = 0; c < 3; ++c)
      {
        if (c != alone)
        {
          silenced[std::size_t(c)] = Transparent();
        }
      }
      const ov::TransferFunction byWeight = Independent(fns, weights, alone);
      const ov::TransferFunction byOpacity = Independent(silenced, { 1, 1, 1 }, alone);
      const ov::Camera cam = ovtest::OrbitCamera(three.view, 35, 25, 44, 38, true);
      for (const ov::RenderSettings& rs : AllSettings())
      {
        std::uint64_t nOne = 0, nWeight = 0, nOpacity = 0;
        const ov::Image ref = Draw(one.view, fns[std::size_t(alone)], cam, rs, &nOne);
        const ov::Image a = Draw(three.view, byWeight, cam, rs, &nWeight);
        const ov::Image b = Draw(three.view, byOpacity, cam, rs, &nOpacity);
        const std::string what = "component " + std::to_string(alone) + " mode " +
          std::to_string(int(rs.mode)) + (rs.shading.enabled ? " lit" : "") +
          (centering == ov::Centering::Cell ? " cells" : " points");
        EXPECT_GT(ovtest::MaxAlpha(ref), 0.05) << what;
        const double tolerance = 0.0;
        EXPECT_LE(MaxDifference(a, ref), tolerance) << what << ", other weights 0";
        EXPECT_LE(MaxDifference(b, ref), tolerance) << what << ", others transparent";
        EXPECT_EQ(nWeight, nOne) << what;
        EXPECT_EQ(nOpacity, nOne) << what;
      }
    }
  }
}

// The octree's non-empty cells are the union of the components' own: a cell is empty only
// where every component of positive weight is transparent.
TEST(IndependentComponents, OctreeIsTheUnionOfTheComponents)
{
  const auto fns = Functions();
  for (auto centering : { ov::Centering::Point, ov::Centering::Cell })
  {
    const ThreeComponents three = MakeThree(centering);
    for (const std::vector<double>& weights :
      { std::vector<double>{ 1, 1, 1 }, std::vector<double>{ 0.5, 0, 0.25 } })
    {
      const ov::TransferFunction tf = Independent(fns, weights);
      ov::Octree all;
      ASSERT_TRUE(all.Build(three.view, &tf));
      std::vector<ov::Octree> single(3);
      for (int c = 0; c < 3; ++c)
      {
        const ovtest::OwnedVolume one = MakeOne(c, centering);
        ASSERT_TRUE(single[std::size_t(c)].Build(one.view, &fns[std::size_t(c)]));
      }
      const auto cd = three.view.CellDims();
      std::uint64_t expected = 0;
      for (std::int64_t z = 0; z < cd[2]; ++z)
      {
        for (std::int64_t y = 0; y < cd[1]; ++y)
        {
          for (std::int64_t x = 0; x < cd[0]; ++x)
          {
            bool any = false;
            for (int c = 0; c < 3; ++c)
            {
              any = any ||
                (weights[std::size_t(c)] > 0 && single[std::size_t(c)].IsCellNonEmpty(x, y, z));
            }
            ASSERT_EQ(all.IsCellNonEmpty(x, y, z), any) << x << " " << y << " " << z;
            expected += any ? 1 : 0;
          }
        }
      }
      EXPECT_EQ(all.NumberOfNonEmptyCells(), expected);
      EXPECT_GT(expected, 0u);
      EXPECT_LT(expected, std::uint64_t(cd[0] * cd[1] * cd[2]));
      // Reclassify to other functions equals a fresh build with them.
      auto other = fns;
      other[1] = ovtest::RampTF(0.1, 0.9, 0.8, 0.5, 2.0);
      const ov::TransferFunction tf2 = Independent(other, weights);
      ov::Octree fresh;
      ASSERT_TRUE(fresh.Build(three.view, &tf2));
      all.Reclassify(three.view, tf2);
      for (std::int64_t z = 0; z < cd[2]; ++z)
      {
        for (std::int64_t y = 0; y < cd[1]; ++y)
        {
          for (std::int64_t x = 0; x < cd[0]; ++x)
          {
            ASSERT_EQ(all.IsCellNonEmpty(x, y, z), fresh.IsCellNonEmpty(x, y, z));
          }
        }
      }
      EXPECT_EQ(tf.SameVisibility(tf2), false);
      EXPECT_EQ(tf.SameVisibility(tf), true);
    }
  }
}

// All components visible: octree on and off, and every thread count, give the same bits.
TEST(IndependentComponents, OctreeAndThreadsChangeNoBit)
{
  const auto fns = Functions();
  for (auto centering : { ov::Centering::Point, ov::Centering::Cell })
  {
    const ThreeComponents three = MakeThree(centering);
    const ov::TransferFunction tf = Independent(fns, { 1, 0.6, 0.8 });
    const ov::Camera cam = ovtest::OrbitCamera(three.view, -40, 15, 48, 40, true);
    for (ov::RenderSettings rs : AllSettings())
    {
      rs.numberOfThreads = 1;
      const ov::Image ref = Draw(three.view, tf, cam, rs, nullptr, 1);
      EXPECT_GT(ovtest::MaxAlpha(ref), 0.05);
      for (int threads : { 2, 3 })
      {
        rs.numberOfThreads = threads;
        rs.useOctree = true;
        EXPECT_EQ(MaxDifference(Draw(three.view, tf, cam, rs, nullptr, threads), ref), 0.0)
          << threads << " threads";
        rs.useOctree = false;
        EXPECT_EQ(MaxDifference(Draw(three.view, tf, cam, rs, nullptr, threads), ref), 0.0)
          << "octree off, " << threads << " threads";
      }
    }
  }
}

// The rule itself, on constant cells: two components of constant value with constant functions
// composite as one cell material of opacity sum(a^2) / sum(w a) and premultiplied colour
// sum(w a c) (VTK's GPU mapper's combination).
TEST(IndependentComponents, CombinationRule)
{
  const std::array<std::int64_t, 3> dims{ 6, 6, 6 };
  std::vector<float> values(std::size_t(dims[0] * dims[1] * dims[2] * 2), 0.5f);
  ov::Volume two;
  two.dims = dims;
  two.centering = ov::Centering::Cell;
  two.components = 2;
  two.data = values.data();
  const double a0 = 0.3, a1 = 0.15, w0 = 1.0, w1 = 0.5;
  // Colours whose combination stays in [0, 1] (the reference function clamps its colours).
  const std::array<double, 3> c0{ 0.8, 0.2, 0.1 }, c1{ 0.1, 0.4, 0.9 };
  auto constant = [](const std::array<double, 3>& c, double a)
  {
    return ov::TransferFunction::FromNodes(
      { { 0, c[0], c[1], c[2], a }, { 1, c[0], c[1], c[2], a } }, 16);
  };
  const ov::TransferFunction tf = Independent({ constant(c0, a0), constant(c1, a1) }, { w0, w1 });
  const double total = w0 * a0 + w1 * a1;
  const double alpha = (a0 * a0 + a1 * a1) / total;
  std::array<double, 3> colour{};
  for (int q = 0; q < 3; ++q)
  {
    colour[q] = (w0 * a0 * c0[q] + w1 * a1 * c1[q]) / alpha;
  }
  const ovtest::OwnedVolume one = ovtest::MakeVolume(dims, ov::VoxelType::Float32,
    ov::Centering::Cell, [](std::int64_t, std::int64_t, std::int64_t) { return 0.5; });
  const ov::TransferFunction ref = constant(colour, alpha);
  const ov::Camera cam = ovtest::OrbitCamera(two, 20, 30, 32, 32, false);
  ov::RenderSettings rs;
  const ov::Image a = Draw(two, tf, cam, rs);
  const ov::Image b = Draw(one.view, ref, cam, rs);
  EXPECT_GT(ovtest::MaxAlpha(b), 0.5);
  EXPECT_LE(MaxDifference(a, b), 1e-5);
}

// Independent functions that do not match the volume are refused with a message.
TEST(IndependentComponents, MismatchIsAnError)
{
  const ThreeComponents three = MakeThree(ov::Centering::Point);
  const auto fns = Functions();
  const ov::TransferFunction tf = Independent({ fns[0], fns[1] }, { 1, 1 });
  ov::Octree tree;
  ASSERT_TRUE(tree.Build(three.view, &tf));
  ov::Image img;
  const ov::Camera cam = ovtest::OrbitCamera(three.view, 0, 0, 8, 8, true);
  EXPECT_NE(ov::Render(three.view, tree, &tf, cam, ov::RenderSettings(), img).error, "");
  ov::TransferFunction bad = fns[0];
  bad.SetComponents({ fns[0] }, { 1 });
  EXPECT_NE(bad.Validate(), "");
  bad.SetComponents({ fns[0], fns[1] }, { 1, 2 });
  EXPECT_NE(bad.Validate(), "");
}
