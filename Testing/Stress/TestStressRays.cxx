// SPDX-License-Identifier: BSD-3-Clause
// Degenerate rays: axis-parallel, along cell edges, through lattice corners, grazing and inside
// faces, starting on a face; cameras inside the volume, far away and with the near plane inside.
#include "ovStress.h"

#include "ovTraversal.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace
{

using ovstress::CheckAll;
using ovstress::CheckPixels;

// Degenerate grid-space rays: origins on lattice points, edges and faces (or a hair off them),
// directions with zero components, small integer directions (through lattice corners) and
// near-parallel directions.
struct GridRay
{
  std::array<double, 3> o, d;
};

GridRay DegenerateRay(std::mt19937& rng, const std::array<std::int64_t, 3>& n)
{
  std::uniform_real_distribution<double> U(0, 1);
  GridRay r;
  for (int a = 0; a < 3; ++a)
  {
    const int kind = int(rng() % 4);
    const double cell = double(std::int64_t(rng() % std::uint64_t(n[a] + 1)));
    r.o[a] = kind == 0 ? cell : (kind == 1 ? U(rng) * double(n[a]) : cell + (U(rng) - 0.5) * 1e-12);
    const int dk = int(rng() % 5);
    r.d[a] = dk == 0
      ? 0.0
      : (dk == 1 ? double(int(rng() % 5) - 2) : (dk == 2 ? (U(rng) - 0.5) * 1e-9 : U(rng) * 2 - 1));
  }
  if (r.d[0] == 0 && r.d[1] == 0 && r.d[2] == 0)
  {
    r.d[rng() % 3] = rng() % 2 ? 1 : -1;
  }
  // Start outside the box half the time: step back along the ray.
  if (rng() % 2)
  {
    const double back = 1 + double(n[0] + n[1] + n[2]);
    for (int a = 0; a < 3; ++a)
    {
      r.o[a] -= back * r.d[a];
    }
  }
  return r;
}

// Walks `count` degenerate rays through every cell (no octree) and checks that the segments
// cover the clipped ray without gaps or overlaps, move between neighbouring cells only, lie in
// their cells, and that the octree walk returns the same non-empty cells bit for bit.
// Returns the number of rays that entered the box.
std::uint64_t WalkDegenerateRays(
  const std::array<std::int64_t, 3>& n, std::uint64_t count, unsigned seed, const ov::Octree* tree)
{
  std::mt19937 rng(seed);
  std::uint64_t entered = 0, failures = 0;
  const ov::Vec3 hi{ double(n[0]), double(n[1]), double(n[2]) };
  for (std::uint64_t q = 0; q < count && failures < 5; ++q)
  {
    const GridRay r = DegenerateRay(rng, n);
    double t0 = 0, t1 = 1e300;
    if (!ov::ClipRay(r.o, r.d, { 0, 0, 0 }, hi, t0, t1) || !(t1 > t0))
    {
      continue;
    }
    ++entered;
    ov::CellIterator all(nullptr, n, r.o, r.d, t0, t1);
    double t = t0;
    std::array<std::int64_t, 3> last{ -9, -9, -9 };
    std::vector<ov::Segment> segs;
    bool ok = true;
    std::ostringstream why;
    while (auto s = all.Next())
    {
      for (int a = 0; a < 3; ++a)
      {
        if (s->cell[a] < 0 || s->cell[a] >= n[a])
        {
          ok = false;
          why << "cell outside the grid; ";
        }
        if (last[0] != -9 && std::llabs(s->cell[a] - last[a]) > 1)
        {
          ok = false;
          why << "jump between cells; ";
        }
        // The middle of the stretch lies in the cell (to a rounding error of the position).
        const double m = r.o[a] + 0.5 * (s->t0 + s->t1) * r.d[a];
        const double tol = 1e-9 * (1 + std::fabs(r.o[a]) + std::fabs(t1 * r.d[a]));
        if (m < double(s->cell[a]) - tol || m > double(s->cell[a] + 1) + tol)
        {
          ok = false;
          why << "stretch outside its cell on axis " << a << " (" << m << " vs " << s->cell[a]
              << "); ";
        }
      }
      if (s->t0 != t)
      {
        ok = false;
        why << "gap or overlap " << s->t0 - t << "; ";
      }
      t = s->t1;
      last = s->cell;
      segs.push_back(*s);
    }
    // The clip widens its far distance by 2 gamma(3) (ovRay.h); the walk stops at the grid's
    // own exit, which may be that little earlier, never more.
    if (!(std::fabs(t - t1) <= 1e-14 * (std::fabs(t0) + std::fabs(t1)) + 1e-300))
    {
      ok = false;
      why << "walk ends at " << t << ", clipped ray at " << t1 << " (short by " << t1 - t << "); ";
    }
    if (tree)
    {
      ov::CellIterator leap(tree, n, r.o, r.d, t0, t1);
      std::size_t k = 0;
      while (auto s = leap.Next())
      {
        while (k < segs.size() &&
          !tree->IsCellNonEmpty(segs[k].cell[0], segs[k].cell[1], segs[k].cell[2]))
        {
          ++k;
        }
        if (k >= segs.size() || segs[k].cell != s->cell || segs[k].t0 != s->t0 ||
          segs[k].t1 != s->t1)
        {
          ok = false;
          why << "octree walk differs from the cell walk; ";
          break;
        }
        ++k;
      }
    }
    if (!ok)
    {
      ++failures;
      ADD_FAILURE() << "ray o=(" << r.o[0] << "," << r.o[1] << "," << r.o[2] << ") d=(" << r.d[0]
                    << "," << r.d[1] << "," << r.d[2] << ") t=[" << t0 << "," << t1
                    << "]: " << why.str();
    }
  }
  return entered;
}

ov::Octree CheckerTree(const std::array<std::int64_t, 3>& n, ovtest::OwnedVolume& vol)
{
  vol = ovtest::MakeVolume(n, ov::VoxelType::RGBA32, ov::Centering::Cell,
    [](std::int64_t i, std::int64_t j, std::int64_t k)
    { return ((i / 3 + j / 2 + k) % 3 == 0) ? double(ov::PackRGBA(200, 100, 50, 128)) : 0.0; });
  ov::Octree tree;
  EXPECT_TRUE(tree.Build(vol.view, nullptr));
  return tree;
}

} // namespace

// Tens of thousands of degenerate rays through odd grid shapes.
TEST(StressTraversal, DegenerateRaysCoverTheirClippedLength)
{
  const std::array<std::int64_t, 3> shapes[] = { { 1, 1, 1 }, { 1, 7, 7 }, { 9, 1, 1 },
    { 4096, 2, 2 }, { 17, 5, 33 }, { 64, 64, 64 } };
  const std::uint64_t rays = ovstress::LongMode() ? 400000 : 8000;
  unsigned seed = 1;
  for (const auto& n : shapes)
  {
    ovtest::OwnedVolume vol;
    const ov::Octree tree = CheckerTree(n, vol);
    const std::uint64_t entered = WalkDegenerateRays(n, rays, seed++, &tree);
    EXPECT_GT(entered, rays / 5) << n[0] << "x" << n[1] << "x" << n[2];
  }
}

// Orthographic views whose rays run exactly along cell edges and inside the box's face planes,
// from all six sides, for cell and point data.
TEST(StressRays, RaysAlongCellEdgesAndFaces)
{
  for (auto centering : { ov::Centering::Cell, ov::Centering::Point })
  {
    for (const std::array<std::int64_t, 3>& d : { std::array<std::int64_t, 3>{ 6, 5, 7 },
           std::array<std::int64_t, 3>{ 1, 6, 6 }, std::array<std::int64_t, 3>{ 9, 2, 2 } })
    {
      const auto sc = ovstress::MakeScene(d, ov::VoxelType::Float32, centering,
        ovtest::SmoothField(d), ovstress::Ramp(0, 1, 0.2, 0.7), { 0.5, 1.0, 2.0 }, { -1, 2, 3 });
      for (int axis = 0; axis < 3; ++axis)
      {
        for (bool flip : { false, true })
        {
          const ov::Camera cam = ovstress::LatticeCamera(sc.vol.view, axis, 2, flip);
          ov::RenderSettings rs;
          rs.sampleDistance = 0.25;
          const ov::Image img = CheckAll(sc, cam, rs,
            "lattice axis " + std::to_string(axis) + (flip ? " flipped" : "") + " dims " +
              std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]),
            axis == 0);
          if (centering == ov::Centering::Cell && d[axis] > 1)
          {
            // Interior lattice lines see the volume; the pixels two lines out see nothing.
            const int cx = img.width / 2, cy = img.height / 2;
            EXPECT_GT(img.rgba[4 * (std::size_t(cy) * img.width + cx) + 3], 0.f);
            EXPECT_EQ(img.rgba[3], 0.f);
          }
        }
      }
    }
  }
}

// Rays through lattice corners: the centre pixel of an odd-sized image aims at a lattice point
// along small integer directions, e.g. (1, 1, 1), which pass through a corner every step.
TEST(StressRays, RaysThroughLatticeCorners)
{
  const std::array<std::int64_t, 3> d{ 12, 10, 11 };
  const auto sc = ovstress::MakeScene(d, ov::VoxelType::UInt8, ov::Centering::Cell,
    [](std::int64_t i, std::int64_t j, std::int64_t k)
    { return double((i * 7 + j * 3 + k) % 200); },
    ovstress::Ramp(0, 255, 0.1, 0.5), { 1, 1, 1 }, { 0, 0, 0 });
  std::mt19937 rng(7);
  int cameras = 0;
  for (int q = 0; q < 300; ++q)
  {
    ov::Vec3 dir;
    do
    {
      dir = { double(int(rng() % 5) - 2), double(int(rng() % 5) - 2), double(int(rng() % 5) - 2) };
    } while (dir[0] == 0 && dir[1] == 0 && dir[2] == 0);
    const ov::Vec3 target{ double(rng() % 13), double(rng() % 11), double(rng() % 12) };
    const double dist = 40;
    const double len = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    const ov::Vec3 eye{ target[0] - dist * dir[0] / len, target[1] - dist * dir[1] / len,
      target[2] - dist * dir[2] / len };
    const bool persp = q % 2 == 0;
    const ov::Camera cam = ovstress::LookCamera(
      eye, target, ovstress::UpFor(dir), persp, persp ? 20.0 : 6.0, 1.0, 80.0, 7, 7);
    CheckAll(sc, cam, {}, "corner camera " + std::to_string(q), q % 50 == 0);
    ++cameras;
  }
  EXPECT_EQ(cameras, 300);
}

// Cameras all around, inside, far away (up to 1e6 box diagonals) and with the near plane
// inside the box, on volumes of every awkward shape: thousands of cameras and rays in all.
TEST(StressRays, RandomCamerasOnAwkwardShapes)
{
  struct Shape
  {
    std::array<std::int64_t, 3> dims;
    std::array<double, 3> spacing;
  };
  const Shape shapes[] = { { { 1, 1, 1 }, { 1, 1, 1 } }, { { 1, 9, 9 }, { 1, 1, 1 } },
    { { 9, 1, 1 }, { 1, 1, 1 } }, { { 4096, 2, 2 }, { 1, 1, 1 } }, { { 13, 7, 5 }, { 1, 1, 1 } },
    { { 8, 8, 8 }, { 1, 1000, 1 } }, { { 6, 7, 8 }, { 1e-6, 2e-6, 1e-6 } },
    { { 6, 7, 8 }, { 1e6, 1e6, 3e6 } } };
  const int cameras = ovstress::LongMode() ? 2000 : 120;
  unsigned seed = 11;
  for (const Shape& sh : shapes)
  {
    for (auto centering : { ov::Centering::Cell, ov::Centering::Point })
    {
      const auto sc = ovstress::MakeScene(sh.dims, ov::VoxelType::Float32, centering,
        ovtest::SmoothField(sh.dims), ovstress::Ramp(0, 1, 0.1, 0.6), sh.spacing, { 3, -2, 1 },
        std::min({ sh.spacing[0], sh.spacing[1], sh.spacing[2] }));
      std::mt19937 rng(seed++);
      for (int q = 0; q < cameras; ++q)
      {
        const ov::Camera cam = ovstress::RandomCamera(rng, sc.vol.view, 9, 8);
        ov::RenderSettings rs;
        rs.sampleDistance = 0.5 * std::min({ sh.spacing[0], sh.spacing[1], sh.spacing[2] });
        CheckAll(sc, cam, rs,
          "shape " + std::to_string(sh.dims[0]) + "x" + std::to_string(sh.dims[1]) + "x" +
            std::to_string(sh.dims[2]) + " camera " + std::to_string(q),
          q % 40 == 0);
        if (::testing::Test::HasFailure())
        {
          return;
        }
      }
    }
  }
}

// A ray starting exactly on a face (near plane in the face plane), rays grazing a face at
// 1e-9 rad, and a near plane halfway into the box: compared with the analytic Beer-Lambert
// value of a constant slab.
TEST(StressRays, StartOnFaceGrazingAndNearPlaneInside)
{
  const std::array<std::int64_t, 3> d{ 10, 10, 10 };
  for (auto centering : { ov::Centering::Cell, ov::Centering::Point })
  {
    const double a = 0.05;
    const auto sc = ovstress::MakeScene(d, ov::VoxelType::Float32, centering,
      [](std::int64_t, std::int64_t, std::int64_t) { return 0.5; },
      { { 0, 1, 1, 1, a }, { 1, 1, 1, 1, a } }, { 1, 1, 1 }, { 0, 0, 0 });
    const double depth = centering == ov::Centering::Cell ? 10.0 : 9.0;
    for (double nearInside : { 0.0, 0.5 * depth })
    {
      // Eye 10 above the top face; the near plane at 10 + nearInside.
      const ov::Vec3 eye{ 5, 5, depth + 10 };
      const ov::Camera cam =
        ovstress::LookCamera(eye, { 5, 5, 0 }, { 0, 1, 0 }, false, 1.0, 10 + nearInside, 40, 5, 5);
      ov::RenderSettings rs;
      rs.earlyTerminationOpacity = 1;
      rs.sampleDistance = 0.37;
      const ov::Image img = CheckAll(sc, cam, rs, "start on face / near inside");
      const double expected = 1 - std::pow(1 - a, depth - nearInside);
      for (std::size_t p = 3; p < img.rgba.size(); p += 4)
      {
        EXPECT_NEAR(img.rgba[p], expected, 2e-6) << "near inside " << nearInside;
      }
    }
    // Grazing: nearly parallel to the top face, just below it, crossing the whole box in x.
    for (double tilt : { 1e-9, 1e-12, 0.0 })
    {
      const ov::Vec3 eye{ -20, 5, depth - 0.25 };
      const ov::Vec3 target{ 5, 5, depth - 0.25 - 25 * tilt };
      const ov::Camera cam =
        ovstress::LookCamera(eye, target, { 0, 0, 1 }, false, 0.1, 1, 60, 3, 3);
      ov::RenderSettings rs;
      rs.earlyTerminationOpacity = 1;
      rs.sampleDistance = 0.5;
      const ov::Image img = CheckAll(sc, cam, rs, "grazing");
      const double len = centering == ov::Centering::Cell ? 10.0 : 9.0;
      EXPECT_NEAR(img.rgba[4 * 4 + 3], 1 - std::pow(1 - a, len), 2e-6) << "tilt " << tilt;
    }
  }
}
