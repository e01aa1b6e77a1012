// SPDX-License-Identifier: BSD-3-Clause
// Build, counts, incremental edits and transfer-function re-derivation of the dense octree.
#include "ovOctree.h"

#include "ovTestScenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace
{

using ovtest::OwnedVolume;

// Brute-force emptiness of one cell.
bool CellVisible(const ov::Volume& v, const ov::TransferFunction* tf, std::int64_t x,
  std::int64_t y, std::int64_t z)
{
  if (ov::IsPackedRGBA(v.type))
  {
    return ov::AlphaOf(std::uint32_t(ov::ValueAt(v, x, y, z))) > 0;
  }
  double lo = 1e300, hi = -1e300;
  const int span = v.centering == ov::Centering::Point ? 2 : 1;
  for (int c = 0; c < span * span * span; ++c)
  {
    const std::int64_t i = std::min(x + (c % span), v.dims[0] - 1);
    const std::int64_t j = std::min(y + (c / span) % span, v.dims[1] - 1);
    const std::int64_t k = std::min(z + c / (span * span), v.dims[2] - 1);
    const double s = ov::ValueAt(v, i, j, k);
    if (s == s)
    {
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
  }
  return lo <= hi && tf->MayBeVisible(lo, hi);
}

// Every count of every level equals a brute-force count of the non-empty cells below it.
void ExpectConsistent(const ov::Octree& tree, const ov::Volume& v, const ov::TransferFunction* tf)
{
  const auto cd = v.CellDims();
  ASSERT_EQ(tree.Dimensions(0), cd);
  std::uint64_t total = 0;
  std::vector<std::vector<std::uint64_t>> expect(tree.NumberOfLevels());
  for (int L = 0; L < tree.NumberOfLevels(); ++L)
  {
    const auto d = tree.Dimensions(L);
    expect[L].assign(std::size_t(d[0] * d[1] * d[2]), 0);
  }
  for (std::int64_t z = 0; z < cd[2]; ++z)
  {
    for (std::int64_t y = 0; y < cd[1]; ++y)
    {
      for (std::int64_t x = 0; x < cd[0]; ++x)
      {
        const bool on = CellVisible(v, tf, x, y, z);
        ASSERT_EQ(tree.IsCellNonEmpty(x, y, z), on) << x << "," << y << "," << z;
        total += on;
        for (int L = 0; L < tree.NumberOfLevels(); ++L)
        {
          const auto d = tree.Dimensions(L);
          expect[L][std::size_t(((z >> L) * d[1] + (y >> L)) * d[0] + (x >> L))] += on;
        }
      }
    }
  }
  for (int L = 0; L < tree.NumberOfLevels(); ++L)
  {
    const auto d = tree.Dimensions(L);
    for (std::int64_t z = 0; z < d[2]; ++z)
    {
      for (std::int64_t y = 0; y < d[1]; ++y)
      {
        for (std::int64_t x = 0; x < d[0]; ++x)
        {
          ASSERT_EQ(tree.Count(L, x, y, z), expect[L][std::size_t((z * d[1] + y) * d[0] + x)])
            << "level " << L;
        }
      }
    }
  }
  const auto top = tree.Dimensions(tree.NumberOfLevels() - 1);
  EXPECT_EQ(top, (std::array<std::int64_t, 3>{ 1, 1, 1 }));
  EXPECT_EQ(tree.NumberOfNonEmptyCells(), total);
}

// Same non-empty cells and counts.
void ExpectSameTree(const ov::Octree& a, const ov::Octree& b)
{
  ASSERT_EQ(a.NumberOfLevels(), b.NumberOfLevels());
  for (int L = 0; L < a.NumberOfLevels(); ++L)
  {
    const auto d = a.Dimensions(L);
    ASSERT_EQ(d, b.Dimensions(L));
    for (std::int64_t z = 0; z < d[2]; ++z)
      for (std::int64_t y = 0; y < d[1]; ++y)
        for (std::int64_t x = 0; x < d[0]; ++x)
          ASSERT_EQ(a.Count(L, x, y, z), b.Count(L, x, y, z)) << "level " << L;
  }
}

struct Shape
{
  std::array<std::int64_t, 3> dims;
  ov::VoxelType type;
  ov::Centering centering;
};

void PrintTo(const Shape& s, std::ostream* os)
{
  *os << ov::VoxelTypeName(s.type) << (s.centering == ov::Centering::Point ? " point " : " cell ")
      << s.dims[0] << "x" << s.dims[1] << "x" << s.dims[2];
}

class OctreeTest : public ::testing::TestWithParam<Shape>
{
};

} // namespace

TEST_P(OctreeTest, BuildCountsMatchBruteForce)
{
  const Shape s = GetParam();
  const bool packed = ov::IsPackedRGBA(s.type);
  const double scale =
    (s.type == ov::VoxelType::UInt8 || s.type == ov::VoxelType::Int8) ? 100 : 1000;
  auto field = ovtest::Blobs(s.dims, 5, 3.0, 11);
  const OwnedVolume vol = ovtest::MakeVolume(s.dims, s.type, s.centering,
    [&](std::int64_t i, std::int64_t j, std::int64_t k)
    {
      const double v = field(i, j, k);
      return packed ? (v > 0.3 ? double(ov::PackRGBA(10, 20, 30, std::uint8_t(255 * v))) : 0.0)
                    : v * scale;
    });
  const ov::TransferFunction tf = ovtest::RampTF(0, scale, 0.4, 0.5);
  for (int threads : { 1, 3 })
  {
    ov::Octree tree;
    ASSERT_TRUE(tree.Build(vol.view, packed ? nullptr : &tf, threads));
    ExpectConsistent(tree, vol.view, &tf);
  }
}

TEST_P(OctreeTest, IncrementalEditsEqualRebuild)
{
  const Shape s = GetParam();
  const bool packed = ov::IsPackedRGBA(s.type);
  OwnedVolume vol = ovtest::MakeVolume(
    s.dims, s.type, s.centering, [](std::int64_t, std::int64_t, std::int64_t) { return 0.0; });
  const ov::TransferFunction tf = ovtest::RampTF(0, 100, 0.3, 0.5);
  ov::Octree tree;
  ASSERT_TRUE(tree.Build(vol.view, packed ? nullptr : &tf));
  std::mt19937 rng(5);
  for (int edit = 0; edit < 300; ++edit)
  {
    const std::int64_t i = rng() % s.dims[0], j = rng() % s.dims[1], k = rng() % s.dims[2];
    const bool on = rng() % 3 != 0;
    const double value = packed
      ? (on ? double(ov::PackRGBA(1, 2, 3, std::uint8_t(1 + rng() % 255))) : 0.0)
      : (on ? double(31 + rng() % 69) : double(rng() % 30));
    vol.Set(i, j, k, value);
    tree.UpdateVoxel(vol.view, &tf, i, j, k);
    if (edit % 50 == 49)
    {
      ov::Octree fresh;
      ASSERT_TRUE(fresh.Build(vol.view, packed ? nullptr : &tf));
      ExpectSameTree(tree, fresh);
      ExpectConsistent(tree, vol.view, &tf);
    }
  }
  // Values far outside the range seen at build time must still be classified conservatively.
  if (!packed && s.type != ov::VoxelType::UInt8 && s.type != ov::VoxelType::Int8)
  {
    ov::TransferFunction wide = ovtest::RampTF(0, 20000, 0.5, 1.0);
    ov::Octree t2;
    ASSERT_TRUE(t2.Build(vol.view, &wide));
    vol.Set(0, 0, 0, 19000);
    t2.UpdateVoxel(vol.view, &wide, 0, 0, 0);
    EXPECT_TRUE(t2.IsCellNonEmpty(0, 0, 0));
    t2.Reclassify(vol.view, wide);
    ExpectConsistent(t2, vol.view, &wide);
  }
}

TEST_P(OctreeTest, ReclassifyEqualsRebuild)
{
  const Shape s = GetParam();
  if (ov::IsPackedRGBA(s.type))
  {
    // Packed colours do not depend on a transfer function: re-derivation must change nothing.
    const OwnedVolume vol = ovtest::MakeVolume(s.dims, s.type, s.centering,
      [](std::int64_t i, std::int64_t j, std::int64_t k)
      { return (i + 2 * j + 3 * k) % 3 == 0 ? double(ov::PackRGBA(9, 9, 9, 77)) : 0.0; });
    ov::Octree tree, fresh;
    ASSERT_TRUE(tree.Build(vol.view, nullptr));
    ASSERT_TRUE(fresh.Build(vol.view, nullptr));
    tree.Reclassify(vol.view, ovtest::RampTF(0, 1, 0.99, 1));
    ExpectSameTree(tree, fresh);
    ExpectConsistent(tree, vol.view, nullptr);
    return;
  }
  const OwnedVolume vol = ovtest::MakeVolume(s.dims, s.type, s.centering,
    [&](std::int64_t i, std::int64_t j, std::int64_t k)
    { return 100 * ovtest::SmoothField(s.dims)(i, j, k); });
  ov::TransferFunction tf = ovtest::RampTF(0, 100, 0.2, 0.5);
  ov::Octree tree;
  ASSERT_TRUE(tree.Build(vol.view, &tf));
  const std::size_t bytes = tree.MemoryBytes();
  for (double threshold : { 0.9, 0.5, 0.05, 0.99, 0.0, 0.7 })
  {
    tf = ovtest::RampTF(0, 100, threshold, 0.5);
    tree.Reclassify(vol.view, tf, 2);
    ov::Octree fresh;
    ASSERT_TRUE(fresh.Build(vol.view, &tf));
    ExpectSameTree(tree, fresh);
    ExpectConsistent(tree, vol.view, &tf);
    EXPECT_EQ(tree.MemoryBytes(), bytes) << "re-derivation must not reallocate";
  }
  // A band in the middle of the range: cells on both sides become empty.
  tf = ov::TransferFunction::FromNodes({ { 0, 1, 1, 1, 0 }, { 40, 1, 1, 1, 0 }, { 45, 1, 1, 1, 1 },
                                         { 50, 1, 1, 1, 0 }, { 100, 1, 1, 1, 0 } },
    256);
  tree.Reclassify(vol.view, tf);
  ov::Octree fresh;
  ASSERT_TRUE(fresh.Build(vol.view, &tf));
  ExpectSameTree(tree, fresh);
}

INSTANTIATE_TEST_SUITE_P(Shapes, OctreeTest,
  ::testing::Values(Shape{ { 17, 9, 23 }, ov::VoxelType::Float32, ov::Centering::Point },
    Shape{ { 16, 16, 16 }, ov::VoxelType::UInt8, ov::Centering::Point },
    Shape{ { 21, 6, 11 }, ov::VoxelType::Int16, ov::Centering::Cell },
    Shape{ { 9, 14, 5 }, ov::VoxelType::Float64, ov::Centering::Point },
    Shape{ { 8, 8, 8 }, ov::VoxelType::UInt16, ov::Centering::Cell },
    Shape{ { 12, 5, 7 }, ov::VoxelType::Int32, ov::Centering::Point },
    Shape{ { 11, 3, 2 }, ov::VoxelType::Int8, ov::Centering::Cell },
    Shape{ { 19, 13, 7 }, ov::VoxelType::RGBA32, ov::Centering::Cell },
    Shape{ { 10, 10, 3 }, ov::VoxelType::RGBA64, ov::Centering::Cell },
    Shape{ { 1, 1, 1 }, ov::VoxelType::RGBA32, ov::Centering::Cell },
    Shape{ { 1, 7, 1 }, ov::VoxelType::Float32, ov::Centering::Point }),
  [](const ::testing::TestParamInfo<Shape>& info)
  {
    const Shape& s = info.param;
    return std::string(ov::VoxelTypeName(s.type)) +
      (s.centering == ov::Centering::Point ? "_point_" : "_cell_") + std::to_string(s.dims[0]) +
      "x" + std::to_string(s.dims[1]) + "x" + std::to_string(s.dims[2]);
  });

TEST(Octree, MemoryOverheadWithinBudget)
{
  const std::array<std::int64_t, 3> dims{ 128, 96, 80 };
  for (auto type : { ov::VoxelType::Float32, ov::VoxelType::RGBA32 })
  {
    const auto centering = ov::IsPackedRGBA(type) ? ov::Centering::Cell : ov::Centering::Point;
    const OwnedVolume vol = ovtest::MakeVolume(
      dims, type, centering, [](std::int64_t, std::int64_t, std::int64_t) { return 0.0; });
    const ov::TransferFunction tf = ovtest::RampTF(0, 1, 0.5, 1);
    ov::Octree tree;
    ASSERT_TRUE(tree.Build(vol.view, &tf));
    const double overhead = double(tree.MemoryBytes()) / (4.0 * double(vol.view.NumberOfValues()));
    EXPECT_LE(overhead, 0.15) << ov::VoxelTypeName(type);
    EXPECT_GT(overhead, 0.01);
  }
}

TEST(Octree, RejectsInvalidInput)
{
  ov::Volume v;
  v.data = nullptr;
  ov::Octree tree;
  EXPECT_FALSE(tree.Build(v, nullptr));
  float value = 1;
  v.data = &value;
  EXPECT_FALSE(tree.Build(v, nullptr)) << "scalars need a transfer function";
  v.spacing = { 1, -1, 1 };
  const ov::TransferFunction tf = ovtest::RampTF(0, 1, 0.5, 1);
  EXPECT_FALSE(tree.Build(v, &tf));
  EXPECT_FALSE(tree.IsBuilt());
}

TEST(Octree, BuildReportsProgressAndEqualsSilentBuild)
{
  const std::array<std::int64_t, 3> d{ 40, 33, 29 };
  const OwnedVolume vol =
    ovtest::MakeVolume(d, ov::VoxelType::Float32, ov::Centering::Point, ovtest::SmoothField(d));
  const ov::TransferFunction tf = ovtest::RampTF(0, 1, 0.5, 1);
  std::vector<double> reports;
  ov::Octree withProgress, silent;
  ASSERT_TRUE(withProgress.Build(vol.view, &tf, 2, [&](double f) { reports.push_back(f); }));
  ASSERT_TRUE(silent.Build(vol.view, &tf, 2));
  ExpectSameTree(withProgress, silent);
  ASSERT_GE(reports.size(), 10u);
  EXPECT_EQ(reports.back(), 1.0);
  for (std::size_t i = 1; i < reports.size(); ++i)
  {
    EXPECT_GE(reports[i], reports[i - 1]);
  }
}

// Cells with no value but NaN are empty under every transfer function, also inside a block whose
// value range lies where the function is visible throughout (Build decides such blocks with one
// test, Reclassify without reading voxels).
TEST(Octree, CellsWithoutValuesStayEmptyUnderFullyVisibleFunctions)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::array<std::int64_t, 3> d{ 23, 17, 9 };
  const ov::TransferFunction everywhere =
    ov::TransferFunction::FromNodes({ { 0, 1, 1, 1, 0.5 }, { 100, 1, 1, 1, 0.2 } }, 256);
  const ov::TransferFunction ramp = ovtest::RampTF(0, 100, 0.3, 0.5);
  const ov::TransferFunction band =
    ov::TransferFunction::FromNodes({ { 0, 1, 1, 1, 0 }, { 40, 1, 1, 1, 0 }, { 45, 1, 1, 1, 1 },
                                      { 50, 1, 1, 1, 0 }, { 100, 1, 1, 1, 0 } },
      256);
  for (auto centering : { ov::Centering::Point, ov::Centering::Cell })
  {
    std::mt19937 rng(3);
    OwnedVolume vol = ovtest::MakeVolume(d, ov::VoxelType::Float32, centering,
      [&](std::int64_t i, std::int64_t j, std::int64_t k)
      {
        // A NaN box that holds whole cells of point data, scattered NaN and infinities.
        if (i >= 4 && i <= 7 && j >= 5 && j <= 8 && k >= 2 && k <= 5)
        {
          return nan;
        }
        const unsigned r = rng() % 100;
        return r < 4 ? nan : (r == 4 ? inf : (r == 5 ? -inf : double(rng() % 101)));
      });
    for (const ov::TransferFunction* tf : { &everywhere, &ramp, &band })
    {
      ov::Octree tree;
      ASSERT_TRUE(tree.Build(vol.view, tf, 2));
      ExpectConsistent(tree, vol.view, tf);
      EXPECT_FALSE(tree.IsCellNonEmpty(5, 6, 3)) << "a cell of NaN values only";
      for (const ov::TransferFunction* next : { &everywhere, &band, &ramp })
      {
        ov::Octree again;
        ASSERT_TRUE(again.Build(vol.view, tf));
        again.Reclassify(vol.view, *next, 2);
        ExpectConsistent(again, vol.view, next);
      }
    }
    // An edit that leaves a cell without values in a row that had none.
    ov::Octree tree;
    ASSERT_TRUE(tree.Build(vol.view, &ramp));
    for (std::int64_t k = 0; k < 2; ++k)
      for (std::int64_t j = 12; j < 14; ++j)
        for (std::int64_t i = 14; i < 16; ++i)
        {
          vol.Set(i, j, k, nan);
          tree.UpdateVoxel(vol.view, &ramp, i, j, k);
        }
    tree.Reclassify(vol.view, everywhere);
    ExpectConsistent(tree, vol.view, &everywhere);
  }
}

// Reclassify revisits only the cells whose range covers a table entry whose opacity changed
// between zero and positive since the last classification: after any sequence of random edits
// (small threshold moves, random runs of zero opacity, a change of range, voxel updates made with
// a third function) it equals a rebuild exactly, NaN and infinities included, both with the
// table of range codes (a volume of >= 2^16 level-1 cells) and without.
TEST(Octree, IncrementalReclassifyEqualsRebuildOnRandomEdits)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::mt19937 rng(29);
  // A random function over [lo, hi]: runs of zero and positive opacity.
  auto randomTF = [&](double lo, double hi)
  {
    std::vector<float> op(256), rgb(3 * 256, 1.f);
    std::size_t i = 0;
    while (i < op.size())
    {
      const std::size_t run = 1 + rng() % 40;
      const float value = rng() % 2 ? 0.f : 0.1f + 0.01f * float(rng() % 50);
      for (std::size_t e = i; e < std::min(op.size(), i + run); ++e)
      {
        op[e] = value;
      }
      i += run;
    }
    ov::TransferFunction tf;
    tf.SetTables(lo, hi, rgb, op);
    return tf;
  };
  struct Case
  {
    std::array<std::int64_t, 3> dims;
    ov::Centering centering;
  };
  for (const Case& c : { Case{ { 84, 83, 82 }, ov::Centering::Point },
         Case{ { 23, 17, 30 }, ov::Centering::Point }, Case{ { 40, 31, 9 }, ov::Centering::Cell } })
  {
    OwnedVolume vol = ovtest::MakeVolume(c.dims, ov::VoxelType::Float32, c.centering,
      [&](std::int64_t i, std::int64_t j, std::int64_t k)
      {
        const unsigned r = rng() % 1000;
        if (r < 3)
        {
          return r == 0 ? nan : (r == 1 ? inf : -inf);
        }
        return 100 * ovtest::SmoothField(c.dims)(i, j, k);
      });
    ov::TransferFunction tf = ovtest::RampTF(0, 100, 0.5, 0.5);
    ov::Octree tree;
    ASSERT_TRUE(tree.Build(vol.view, &tf, 2));
    std::uint64_t blocks = 1;
    for (int a = 0; a < 3; ++a)
    {
      blocks *= std::uint64_t(tree.Dimensions(1)[std::size_t(a)]);
    }
    for (int edit = 0; edit < 14; ++edit)
    {
      const int kind = edit % 7;
      if (kind == 0 || kind == 1)
      {
        // Where the opacity starts moves a little (a user dragging a node).
        tf = ovtest::RampTF(0, 100, 0.5 + 0.02 * (edit + 1), 0.5);
      }
      else if (kind == 2 || kind == 3)
      {
        tf = randomTF(0, 100);
      }
      else if (kind == 4)
      {
        tf = randomTF(-20, 90); // another range: every cell is revisited
      }
      else if (kind == 5)
      {
        // Voxels changed and updated with a third function, then an edit.
        const ov::TransferFunction other = randomTF(0, 100);
        for (int e = 0; e < 30; ++e)
        {
          const std::int64_t i = rng() % c.dims[0], j = rng() % c.dims[1], k = rng() % c.dims[2];
          vol.Set(i, j, k, e % 10 == 0 ? nan : double(rng() % 101));
          tree.UpdateVoxel(vol.view, &other, i, j, k);
        }
        tf = randomTF(0, 100);
      }
      else
      {
        // The same visibility with other opacities: nothing to revisit.
        std::vector<float> op = tf.OpacityTable();
        for (float& o : op)
        {
          o = o > 0 ? 0.5f * o + 0.01f : 0.f;
        }
        ov::TransferFunction same;
        same.SetTables(tf.RangeMin(), tf.RangeMax(), tf.RGB(), op);
        tf = same;
      }
      const ov::Octree before = tree;
      tree.Reclassify(vol.view, tf, 1 + edit % 2);
      ov::Octree fresh;
      ASSERT_TRUE(fresh.Build(vol.view, &tf));
      ExpectSameTree(tree, fresh);
      ExpectConsistent(tree, vol.view, &tf);
      // LastReclassifyGained: exactly whether a cell empty before is non-empty now.
      bool gained = false;
      const auto cd = tree.Dimensions(0);
      for (std::int64_t z = 0; z < cd[2] && !gained; ++z)
      {
        for (std::int64_t y = 0; y < cd[1] && !gained; ++y)
        {
          for (std::int64_t x = 0; x < cd[0] && !gained; ++x)
          {
            gained = tree.IsCellNonEmpty(x, y, z) && !before.IsCellNonEmpty(x, y, z);
          }
        }
      }
      EXPECT_EQ(tree.LastReclassifyGained(), gained) << "edit " << edit;
      if (edit == 0 || edit == 1)
      {
        // (After the previous ramp: the opacity only starts higher.)
        EXPECT_FALSE(tree.LastReclassifyGained())
          << "the opacity starts higher: cells emptied only";
      }
      EXPECT_LE(tree.LastReadBlocks(), tree.LastRevisitedBlocks());
      EXPECT_LE(tree.LastRevisitedBlocks(), blocks);
      if (kind == 1 || edit == 0)
      {
        // (After another ramp of the same table size: comparable entry by entry.)
        EXPECT_LT(tree.LastRevisitedBlocks(), blocks / 2)
          << "a small threshold move revisits only the cells near the old and new edge";
      }
      if (kind == 4)
      {
        EXPECT_EQ(tree.LastRevisitedBlocks(), blocks) << "another range: every cell";
      }
      if (kind == 6)
      {
        EXPECT_EQ(tree.LastRevisitedBlocks(), 0u) << "visibility unchanged";
      }
    }
  }
}

// AlwaysVisible(lo, hi) promises MayBeVisible on every sub-interval, and is false wherever a
// value of [lo, hi] alone is transparent.
TEST(TransferFunction, AlwaysVisibleHoldsOnEverySubInterval)
{
  std::mt19937 rng(17);
  for (int f = 0; f < 20; ++f)
  {
    // Runs of zero and positive opacity.
    std::vector<ov::TransferFunction::Node> nodes;
    for (int i = 0; i <= 12; ++i)
    {
      nodes.push_back({ 10.0 * i, 1, 1, 1, rng() % 3 == 0 ? 0.0 : 0.1 + 0.1 * (rng() % 5) });
    }
    const ov::TransferFunction tf = ov::TransferFunction::FromNodes(nodes, 64 + int(rng() % 200));
    int always = 0;
    for (int t = 0; t < 400; ++t)
    {
      double lo = -10 + 140.0 * (rng() % 10000) / 10000.0;
      double hi = lo + 40.0 * (rng() % 10000) / 10000.0 * (rng() % 4 == 0 ? 0.01 : 1.0);
      if (!tf.AlwaysVisible(lo, hi))
      {
        continue;
      }
      ++always;
      ASSERT_TRUE(tf.MayBeVisible(lo, hi));
      for (int u = 0; u < 50; ++u)
      {
        const double a = lo + (hi - lo) * (rng() % 1001) / 1000.0;
        const double b = a + (hi - a) * (rng() % 1001) / 1000.0;
        ASSERT_TRUE(tf.MayBeVisible(a, b))
          << "[" << a << ", " << b << "] in [" << lo << ", " << hi << "]";
        ASSERT_TRUE(tf.MayBeVisible(a, a));
      }
    }
    EXPECT_GT(always, 0) << "function " << f << " never tested";
    // A transparent point inside the interval rules the promise out.
    for (int t = 0; t < 200; ++t)
    {
      const double v = 120.0 * (rng() % 10000) / 10000.0;
      if (!tf.MayBeVisible(v, v))
      {
        EXPECT_FALSE(tf.AlwaysVisible(v - 1, v + 1));
        EXPECT_FALSE(tf.AlwaysVisible(v, v));
      }
    }
  }
  const ov::TransferFunction tf = ovtest::RampTF(0, 1, 0.5, 1);
  EXPECT_FALSE(tf.AlwaysVisible(0.9, 0.1)) << "empty interval";
  EXPECT_FALSE(tf.AlwaysVisible(std::nan(""), 1));
}

// Integer voxels of up to 16 bits take per-value tables (build and re-derivation): equal to the
// brute force and to a rebuild for every type and centering, odd sizes, both threads counts,
// with the table of range codes (>= 2^16 level-1 cells) and without, and with voxels edited to
// values outside the range seen at the build (the tables then ask the function).
TEST(Octree, IntegerVoxelsByValueTablesEqualBruteForce)
{
  std::mt19937 rng(41);
  auto randomTF = [&](double lo, double hi)
  {
    std::vector<float> op(300), rgb(3 * 300, 1.f);
    for (std::size_t i = 0; i < op.size();)
    {
      const std::size_t run = 1 + rng() % 50;
      const float value = rng() % 2 ? 0.f : 0.2f;
      for (std::size_t e = i; e < std::min(op.size(), i + run); ++e)
      {
        op[e] = value;
      }
      i += run;
    }
    ov::TransferFunction tf;
    tf.SetTables(lo, hi, rgb, op);
    return tf;
  };
  struct Case
  {
    std::array<std::int64_t, 3> dims;
    ov::VoxelType type;
    ov::Centering centering;
    double lo, hi; // value range of the field
  };
  for (const Case& c : { Case{ { 41, 33, 29 }, ov::VoxelType::UInt8, ov::Centering::Point, 0, 255 },
         Case{ { 84, 83, 82 }, ov::VoxelType::UInt8, ov::Centering::Point, 3, 250 },
         Case{ { 37, 30, 21 }, ov::VoxelType::Int8, ov::Centering::Point, -120, 110 },
         Case{ { 36, 25, 27 }, ov::VoxelType::Int8, ov::Centering::Cell, -128, 127 },
         Case{ { 45, 31, 20 }, ov::VoxelType::UInt16, ov::Centering::Point, 100, 2000 },
         Case{ { 40, 29, 33 }, ov::VoxelType::Int16, ov::Centering::Cell, -900, 700 },
         Case{ { 1, 40, 60 }, ov::VoxelType::UInt8, ov::Centering::Point, 0, 200 } })
  {
    OwnedVolume vol = ovtest::MakeVolume(c.dims, c.type, c.centering,
      [&](std::int64_t i, std::int64_t j, std::int64_t k)
      {
        const double f = ovtest::SmoothField(c.dims)(i, j, k);
        return std::round(c.lo + (c.hi - c.lo) * std::clamp(f, 0.0, 1.0));
      });
    ov::TransferFunction tf = ovtest::RampTF(c.lo, c.hi, 0.5, 0.5);
    for (int threads : { 1, 2 })
    {
      ov::Octree tree;
      ASSERT_TRUE(tree.Build(vol.view, &tf, threads));
      ExpectConsistent(tree, vol.view, &tf);
    }
    ov::Octree tree;
    ASSERT_TRUE(tree.Build(vol.view, &tf, 2));
    for (int edit = 0; edit < 8; ++edit)
    {
      if (edit == 5)
      {
        // Values beyond the build's range (as far as the type allows), updated in place.
        const double far = c.type == ov::VoxelType::UInt8 ? 255
          : c.type == ov::VoxelType::Int8                 ? -128
                                                          : c.hi + 3000;
        for (int e = 0; e < 20; ++e)
        {
          const std::int64_t i = rng() % c.dims[0], j = rng() % c.dims[1], k = rng() % c.dims[2];
          vol.Set(i, j, k, e % 2 ? far : c.lo);
          tree.UpdateVoxel(vol.view, &tf, i, j, k);
        }
      }
      tf = edit % 3 == 0 ? ovtest::RampTF(c.lo, c.hi, 0.5 + 0.03 * edit, 0.5)
                         : randomTF(c.lo - 10, c.hi + 10 * (edit % 2));
      const ov::Octree before = tree;
      tree.Reclassify(vol.view, tf, 1 + edit % 2);
      ov::Octree fresh;
      ASSERT_TRUE(fresh.Build(vol.view, &tf));
      ExpectSameTree(tree, fresh);
      ExpectConsistent(tree, vol.view, &tf);
      // LastReclassifyGained: exactly whether a cell empty before is non-empty now.
      bool gained = false;
      const auto cd = tree.Dimensions(0);
      for (std::int64_t z = 0; z < cd[2] && !gained; ++z)
      {
        for (std::int64_t y = 0; y < cd[1] && !gained; ++y)
        {
          for (std::int64_t x = 0; x < cd[0] && !gained; ++x)
          {
            gained = tree.IsCellNonEmpty(x, y, z) && !before.IsCellNonEmpty(x, y, z);
          }
        }
      }
      EXPECT_EQ(tree.LastReclassifyGained(), gained) << "edit " << edit;
    }
  }
}
