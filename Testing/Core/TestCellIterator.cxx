// SPDX-License-Identifier: BSD-3-Clause
// The octree walk against two independent references: a cell-by-cell walk, and a brute-force
// slab test of every cell of the grid.
#include "ovOctree.h"
#include "ovRay.h"
#include "ovTraversal.h"

#include "ovTestScenes.h"

#include <gtest/gtest.h>

#include <map>
#include <random>

namespace
{

using ovtest::OwnedVolume;

struct RayCase
{
  std::array<double, 3> o, d;
  double t0, t1;
};

// Clustered random occupancy so that empty blocks of every size exist.
OwnedVolume RandomOccupancy(std::array<std::int64_t, 3> dims, double fill, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<std::array<double, 4>> balls(6);
  for (auto& b : balls)
  {
    b = { u(rng) * dims[0], u(rng) * dims[1], u(rng) * dims[2], 1 + u(rng) * 4 };
  }
  return ovtest::MakeVolume(dims, ov::VoxelType::RGBA32, ov::Centering::Cell,
    [&](std::int64_t i, std::int64_t j, std::int64_t k)
    {
      bool in = u(rng) < fill * 0.05;
      for (const auto& b : balls)
      {
        const double dx = i + 0.5 - b[0], dy = j + 0.5 - b[1], dz = k + 0.5 - b[2];
        in = in || (dx * dx + dy * dy + dz * dz < b[3] * b[3] && u(rng) < fill);
      }
      return in ? double(ov::PackRGBA(200, 100, 50, 128)) : 0.0;
    });
}

// Rays of every awkward kind, already clipped to the grid box.
std::vector<RayCase> MakeRays(const std::array<std::int64_t, 3>& dims, unsigned seed, int count)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::uniform_int_distribution<int> pick(0, 5);
  const ov::Vec3 hi{ double(dims[0]), double(dims[1]), double(dims[2]) };
  std::vector<RayCase> rays;
  while (int(rays.size()) < count)
  {
    RayCase r{};
    const int kind = pick(rng);
    for (int a = 0; a < 3; ++a)
    {
      r.o[a] = -0.5 * hi[a] + 2 * hi[a] * u(rng);
    }
    ov::Vec3 target;
    for (int a = 0; a < 3; ++a)
    {
      target[a] = hi[a] * u(rng);
    }
    if (kind == 1 || kind == 2)
    {
      // Through lattice points: integer origin and target, so the ray meets edges and corners.
      for (int a = 0; a < 3; ++a)
      {
        r.o[a] = std::round(r.o[a]);
        target[a] = std::round(target[a]);
      }
    }
    for (int a = 0; a < 3; ++a)
    {
      r.d[a] = target[a] - r.o[a];
    }
    if (kind == 3)
    {
      // Axis-parallel: one or two zero components, possibly on a cell boundary plane.
      const int keep = int(u(rng) * 3);
      for (int a = 0; a < 3; ++a)
      {
        if (a != keep && (u(rng) < 0.7))
        {
          r.d[a] = 0;
          if (u(rng) < 0.5)
          {
            r.o[a] = std::round(target[a]);
          }
          else
          {
            r.o[a] = target[a];
          }
        }
      }
    }
    if (kind == 4)
    {
      // Starting inside the volume.
      for (int a = 0; a < 3; ++a)
      {
        r.o[a] = hi[a] * u(rng);
      }
    }
    if (kind == 5)
    {
      // Diagonal exactly through the grid's corners.
      r.o = { -1.0, -1.0 * hi[1] / hi[0], -1.0 * hi[2] / hi[0] };
      r.d = { hi[0], hi[1], hi[2] };
      if (u(rng) < 0.5)
      {
        r.o = { hi[0] + 1.0, hi[1] + hi[1] / hi[0], hi[2] + hi[2] / hi[0] };
        r.d = { -hi[0], -hi[1], -hi[2] };
      }
    }
    if (r.d[0] == 0 && r.d[1] == 0 && r.d[2] == 0)
    {
      continue;
    }
    r.t0 = 0;
    r.t1 = 1e30;
    if (!ov::ClipRay(r.o, r.d, { 0, 0, 0 }, hi, r.t0, r.t1) || !(r.t1 > r.t0))
    {
      continue;
    }
    rays.push_back(r);
  }
  return rays;
}

std::vector<ov::Segment> Walk(
  const ov::Octree* tree, const std::array<std::int64_t, 3>& dims, const RayCase& r, int level = 0)
{
  std::vector<ov::Segment> out;
  ov::CellIterator it(tree, dims, r.o, r.d, r.t0, r.t1, level);
  while (auto s = it.Next())
  {
    out.push_back(*s);
    if (out.size() > 100000)
    {
      break; // a runaway walk; the test will fail on the count
    }
  }
  return out;
}

class CellIteratorTest : public ::testing::TestWithParam<std::array<std::int64_t, 3>>
{
};

} // namespace

// Leaping over empty blocks must reproduce the cell-by-cell walk exactly (same cells, same
// distances bit for bit), restricted to the non-empty cells.
TEST_P(CellIteratorTest, LeapingEqualsCellByCellWalk)
{
  const auto dims = GetParam();
  for (unsigned seed = 1; seed <= 3; ++seed)
  {
    const OwnedVolume vol = RandomOccupancy(dims, 0.3 * seed, seed);
    ov::Octree tree;
    ASSERT_TRUE(tree.Build(vol.view, nullptr, 2));
    for (const auto& r : MakeRays(dims, 100 + seed, 600))
    {
      const auto leap = Walk(&tree, dims, r);
      const auto all = Walk(nullptr, dims, r);
      std::vector<ov::Segment> expected;
      for (const auto& s : all)
      {
        if (tree.IsCellNonEmpty(s.cell[0], s.cell[1], s.cell[2]))
        {
          expected.push_back(s);
        }
      }
      ASSERT_EQ(leap.size(), expected.size());
      for (std::size_t i = 0; i < leap.size(); ++i)
      {
        ASSERT_EQ(leap[i].cell, expected[i].cell);
        ASSERT_EQ(leap[i].t0, expected[i].t0);
        ASSERT_EQ(leap[i].t1, expected[i].t1);
      }
    }
  }
}

// The cell-by-cell walk against a slab test of every cell: every cell the ray crosses with
// positive length appears exactly once, in order, with matching entry and exit; nothing the ray
// does not touch appears; consecutive segments are contiguous and span the clipped ray.
TEST_P(CellIteratorTest, MatchesBruteForceInBothDirections)
{
  const auto dims = GetParam();
  const OwnedVolume vol = RandomOccupancy(dims, 0.5, 7);
  ov::Octree tree;
  ASSERT_TRUE(tree.Build(vol.view, nullptr, 1));
  int checkedRays = 0;
  for (const auto& fwd : MakeRays(dims, 42, 400))
  {
    for (int dir = 0; dir < 2; ++dir)
    {
      RayCase r = fwd;
      if (dir == 1)
      {
        for (int a = 0; a < 3; ++a)
        {
          r.o[a] = fwd.o[a] + fwd.t1 * fwd.d[a];
          r.d[a] = -fwd.d[a];
        }
        r.t0 = 0;
        r.t1 = fwd.t1 - fwd.t0;
      }
      const double scale = std::max(std::fabs(r.t1), 1.0);
      const double tol = 1e-9 * scale;
      std::map<std::array<std::int64_t, 3>, std::pair<double, double>> brute;
      for (std::int64_t k = 0; k < dims[2]; ++k)
      {
        for (std::int64_t j = 0; j < dims[1]; ++j)
        {
          for (std::int64_t i = 0; i < dims[0]; ++i)
          {
            double a = r.t0, b = r.t1;
            if (ov::ClipRay(r.o, r.d, { double(i), double(j), double(k) },
                  { double(i + 1), double(j + 1), double(k + 1) }, a, b))
            {
              brute[{ i, j, k }] = { a, b };
            }
          }
        }
      }
      const auto all = Walk(nullptr, dims, r);
      if (all.empty())
      {
        // Only a ray that merely touches the box's edge (widened clip) may find no cell.
        EXPECT_LT(r.t1 - r.t0, tol);
        continue;
      }
      EXPECT_NEAR(all.front().t0, r.t0, tol);
      EXPECT_NEAR(all.back().t1, r.t1, tol);
      std::map<std::array<std::int64_t, 3>, int> seen;
      for (std::size_t s = 0; s < all.size(); ++s)
      {
        const auto& seg = all[s];
        ASSERT_GT(seg.t1, seg.t0);
        if (s > 0)
        {
          ASSERT_EQ(seg.t0, all[s - 1].t1) << "segments must be contiguous";
        }
        ASSERT_EQ(++seen[seg.cell], 1) << "cell visited twice";
        auto b = brute.find(seg.cell);
        if (b == brute.end() && seg.t1 - seg.t0 < tol)
        {
          continue; // a rounding-level touch of an edge the slab test rounds the other way
        }
        ASSERT_NE(b, brute.end()) << "walk entered a cell the ray does not touch " << seg.cell[0]
                                  << "," << seg.cell[1] << "," << seg.cell[2] << " seg " << seg.t0
                                  << ".." << seg.t1 << " ray o " << r.o[0] << "," << r.o[1] << ","
                                  << r.o[2] << " d " << r.d[0] << "," << r.d[1] << "," << r.d[2]
                                  << " t " << r.t0 << ".." << r.t1;
        EXPECT_NEAR(seg.t0, b->second.first, tol);
        EXPECT_NEAR(seg.t1, b->second.second, tol);
      }
      for (const auto& [cell, span] : brute)
      {
        // A crossed cell is one whose interior the ray passes through; a ray lying in a face
        // shared by two cells touches both and the walk may take either.
        bool interior = span.second - span.first > 1e-7 * scale;
        for (int a = 0; a < 3; ++a)
        {
          const double mid = r.o[a] + 0.5 * (span.first + span.second) * r.d[a];
          interior = interior && mid > double(cell[a]) + 1e-12 && mid < double(cell[a] + 1) - 1e-12;
        }
        if (interior)
        {
          EXPECT_EQ(seen.count(cell), 1u)
            << "walk missed a crossed cell " << cell[0] << "," << cell[1] << "," << cell[2]
            << " span " << span.first << ".." << span.second << " ray o " << r.o[0] << "," << r.o[1]
            << "," << r.o[2] << " d " << r.d[0] << "," << r.d[1] << "," << r.d[2] << " t " << r.t0
            << ".." << r.t1 << " walk " << all.size();
        }
      }
      // And the leaping walk hands out exactly the non-empty crossed cells.
      const auto leap = Walk(&tree, dims, r);
      std::size_t n = 0;
      for (const auto& seg : all)
      {
        n += tree.IsCellNonEmpty(seg.cell[0], seg.cell[1], seg.cell[2]) ? 1 : 0;
      }
      EXPECT_EQ(leap.size(), n);
      ++checkedRays;
    }
  }
  EXPECT_GT(checkedRays, 700);
}

// Walking blocks of 2^L cells: the leaping walk equals the block-by-block walk restricted to the
// non-empty blocks, and every non-empty cell's stretch lies inside a reported block's stretch.
TEST_P(CellIteratorTest, LeafLevelsWalkNonEmptyBlocks)
{
  const auto dims = GetParam();
  const OwnedVolume vol = RandomOccupancy(dims, 0.4, 3);
  ov::Octree tree;
  ASSERT_TRUE(tree.Build(vol.view, nullptr));
  for (int level = 1; level <= 3; ++level)
  {
    for (const auto& r : MakeRays(dims, 7 + level, 300))
    {
      const auto leap = Walk(&tree, dims, r, level);
      std::vector<ov::Segment> expected;
      for (const auto& s : Walk(nullptr, dims, r, level))
      {
        const int L = std::min(level, tree.NumberOfLevels() - 1);
        if (tree.Count(L, s.cell[0], s.cell[1], s.cell[2]) > 0)
        {
          expected.push_back(s);
        }
      }
      ASSERT_EQ(leap.size(), expected.size()) << "level " << level;
      for (std::size_t i = 0; i < leap.size(); ++i)
      {
        ASSERT_EQ(leap[i].cell, expected[i].cell);
        ASSERT_EQ(leap[i].t0, expected[i].t0);
        ASSERT_EQ(leap[i].t1, expected[i].t1);
      }
      std::size_t b = 0;
      for (const auto& c : Walk(&tree, dims, r, 0))
      {
        const double mid = 0.5 * (c.t0 + c.t1);
        while (b < leap.size() && leap[b].t1 <= mid)
        {
          ++b;
        }
        ASSERT_LT(b, leap.size()) << "a non-empty cell outside every block";
        ASSERT_GE(mid, leap[b].t0);
        const int L = std::min(level, tree.NumberOfLevels() - 1);
        for (int a = 0; a < 3; ++a)
        {
          ASSERT_EQ(c.cell[a] >> L, leap[b].cell[a]);
        }
      }
    }
  }
}

// The reversed constructor is the forward walk of the flipped ray: the same cells in reverse
// order, with forward distances (t1 - s of the flipped walk's s) and that walk's own lengths.
TEST_P(CellIteratorTest, ReversedWalksTheFlippedRayBackwards)
{
  const auto dims = GetParam();
  const OwnedVolume vol = RandomOccupancy(dims, 0.4, 11);
  ov::Octree tree;
  ASSERT_TRUE(tree.Build(vol.view, nullptr, 1));
  const ov::Octree* trees[] = { nullptr, &tree };
  for (const ov::Octree* t : trees)
  {
    for (int level : { 0, 2 })
    {
      for (const auto& r : MakeRays(dims, 77, 300))
      {
        RayCase flipped = r;
        for (int a = 0; a < 3; ++a)
        {
          flipped.o[a] = r.o[a] + r.t1 * r.d[a];
          flipped.d[a] = -r.d[a];
        }
        flipped.t0 = 0;
        flipped.t1 = r.t1 - r.t0;
        const auto expected = Walk(t, dims, flipped, level);
        ov::CellIterator it = ov::CellIterator::Reversed(t, dims, r.o, r.d, r.t0, r.t1, level);
        std::size_t i = 0;
        while (auto s = it.Next())
        {
          ASSERT_LT(i, expected.size());
          const ov::Segment& e = expected[i++];
          ASSERT_EQ(s->cell, e.cell);
          ASSERT_EQ(s->t0, r.t1 - e.t1);
          ASSERT_EQ(s->t1, r.t1 - e.t0);
          ASSERT_EQ(s->length, e.t1 - e.t0);
          ASSERT_LT(s->t0, s->t1 + 1e-12 * std::max(1.0, std::fabs(r.t1)));
        }
        EXPECT_EQ(i, expected.size());
        // Forward walks report their own distances and t1 - t0 as the length.
        for (const auto& s : Walk(t, dims, r, level))
        {
          ASSERT_EQ(s.length, s.t1 - s.t0);
        }
      }
    }
  }
}

// The per-leaf codes (LeafCodes) only replace the climb through the pyramid: with them every
// walk, forward and reversed, merged or not, gives the same segments bit for bit and the same
// number of steps; codes of another level or octree are ignored.
TEST_P(CellIteratorTest, LeafCodesWalkAsTheClimb)
{
  const auto dims = GetParam();
  for (unsigned seed = 1; seed <= 2; ++seed)
  {
    const OwnedVolume vol = RandomOccupancy(dims, 0.35 * seed, 40 + seed);
    ov::Octree tree, other;
    ASSERT_TRUE(tree.Build(vol.view, nullptr, 2));
    ASSERT_TRUE(other.Build(vol.view, nullptr, 1));
    for (int level = 0; level <= 4; ++level)
    {
      ov::LeafCodes codes, wrong;
      ASSERT_TRUE(codes.Build(tree, level, std::int64_t(1) << 20, 2));
      ASSERT_TRUE(wrong.Build(other, level, std::int64_t(1) << 20, 1));
      EXPECT_FALSE(codes.Build(tree, level, 0, 1)) << "over the leaf limit";
      ASSERT_TRUE(codes.Build(tree, level, std::int64_t(1) << 20, 2));
      for (const auto& r : MakeRays(dims, 500 + level + 10 * seed, 300))
      {
        for (const bool merge : { false, true })
        {
          for (const bool reversed : { false, true })
          {
            auto make = [&](const ov::LeafCodes* c)
            {
              return reversed
                ? ov::CellIterator::Reversed(&tree, dims, r.o, r.d, r.t0, r.t1, level, merge, c)
                : ov::CellIterator(&tree, dims, r.o, r.d, r.t0, r.t1, level, merge, c);
            };
            ov::CellIterator plain = make(nullptr), coded = make(&codes), ignored = make(&wrong);
            std::size_t n = 0;
            while (true)
            {
              const auto a = plain.Next(), b = coded.Next(), c = ignored.Next();
              ASSERT_EQ(a.has_value(), b.has_value()) << "level " << level << " segment " << n;
              ASSERT_EQ(a.has_value(), c.has_value());
              if (!a)
              {
                break;
              }
              ASSERT_EQ(a->cell, b->cell);
              ASSERT_EQ(a->t0, b->t0);
              ASSERT_EQ(a->t1, b->t1);
              ASSERT_EQ(a->length, b->length);
              ASSERT_EQ(a->t0, c->t0);
              ASSERT_EQ(a->t1, c->t1);
              ASSERT_LT(++n, 100000u);
            }
            ASSERT_EQ(plain.Steps(), coded.Steps());
          }
        }
      }
    }
  }
}

// NextCell(), the cell walk's cheaper Next(): the same segments bit for bit and the same steps,
// forward and reversed, without codes, with this level's codes and with coarser levels' (the
// shortened climb), with another octree's (ignored), and on the reference walk (no octree).
TEST_P(CellIteratorTest, NextCellWalksAsNext)
{
  const auto dims = GetParam();
  for (unsigned seed = 1; seed <= 3; ++seed)
  {
    const OwnedVolume vol = RandomOccupancy(dims, 0.3 * seed, 70 + seed);
    ov::Octree tree, other;
    ASSERT_TRUE(tree.Build(vol.view, nullptr, 2));
    ASSERT_TRUE(other.Build(vol.view, nullptr, 1));
    std::vector<ov::LeafCodes> codes(6);
    for (int level = 0; level <= 4; ++level)
    {
      ASSERT_TRUE(codes[std::size_t(level)].Build(tree, level, std::int64_t(1) << 20, 2));
    }
    ASSERT_TRUE(codes[5].Build(other, 2, std::int64_t(1) << 20, 1));
    std::uint64_t leaps = 0;
    for (const auto& r : MakeRays(dims, 900 + seed, 300))
    {
      for (const bool reversed : { false, true })
      {
        for (int c = -2; c < 6; ++c)
        {
          const ov::Octree* t = c == -2 ? nullptr : &tree;
          const ov::LeafCodes* lc = c < 0 ? nullptr : &codes[std::size_t(c)];
          auto make = [&]()
          {
            return reversed
              ? ov::CellIterator::Reversed(t, dims, r.o, r.d, r.t0, r.t1, 0, false, lc)
              : ov::CellIterator(t, dims, r.o, r.d, r.t0, r.t1, 0, false, lc);
          };
          ov::CellIterator plain = make(), fast = make();
          std::size_t n = 0;
          while (true)
          {
            const auto a = plain.Next(), b = fast.NextCell();
            ASSERT_EQ(a.has_value(), b.has_value()) << "codes " << c << " segment " << n;
            if (!a)
            {
              break;
            }
            ASSERT_EQ(a->cell, b->cell);
            ASSERT_EQ(a->t0, b->t0);
            ASSERT_EQ(a->t1, b->t1);
            ASSERT_EQ(a->length, b->length);
            ASSERT_LT(++n, 100000u);
          }
          ASSERT_EQ(plain.Steps(), fast.Steps()) << "codes " << c;
          leaps += plain.Steps() - n;
        }
      }
    }
    if (dims[0] * dims[1] * dims[2] > 8)
    {
      EXPECT_GT(leaps, 0u) << "the rays must cross empty cells";
    }
  }
}

TEST(CellIterator, EmptyVolumeIsLeaptInOneStep)
{
  const std::array<std::int64_t, 3> dims{ 64, 64, 64 };
  const OwnedVolume vol = ovtest::MakeVolume(dims, ov::VoxelType::RGBA32, ov::Centering::Cell,
    [](std::int64_t, std::int64_t, std::int64_t) { return 0.0; });
  ov::Octree tree;
  ASSERT_TRUE(tree.Build(vol.view, nullptr));
  ov::CellIterator it(&tree, dims, { -1, 0.5, 0.5 }, { 1, 0.01, 0.02 }, 1.0, 65.0);
  EXPECT_FALSE(it.Next().has_value());
  EXPECT_EQ(it.Steps(), 1u);
  ov::CellIterator cells(&tree, dims, { -1, 0.5, 0.5 }, { 1, 0.01, 0.02 }, 1.0, 65.0);
  EXPECT_FALSE(cells.NextCell().has_value());
  EXPECT_EQ(cells.Steps(), 1u);
}

INSTANTIATE_TEST_SUITE_P(Shapes, CellIteratorTest,
  ::testing::Values(std::array<std::int64_t, 3>{ 16, 16, 16 },
    std::array<std::int64_t, 3>{ 13, 7, 22 }, std::array<std::int64_t, 3>{ 1, 9, 5 },
    std::array<std::int64_t, 3>{ 33, 1, 1 }, std::array<std::int64_t, 3>{ 1, 1, 1 }),
  [](const ::testing::TestParamInfo<std::array<std::int64_t, 3>>& info)
  {
    const auto& d = info.param;
    return std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]);
  });
