// SPDX-License-Identifier: BSD-3-Clause
#include "ovRenderer.h"

#include "ovFastPath.h"
#include "ovParallel.h"
#include "ovRenderFrame.h"
#include "ovTiles.h"
#include "ovVoxels.h"
#include "ovWalker.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <type_traits>

namespace ov
{

namespace
{

// Pixel rectangle [x0,x1) x [y0,y1) that can see the box (the whole image if unsure).
void ProjectedRect(const Frame& f, int& x0, int& y0, int& x1, int& y1)
{
  x0 = 0;
  y0 = 0;
  x1 = f.Width;
  y1 = f.Height;
  const Vec3 lo = f.Vol->BoundsMin(), hi = f.Vol->BoundsMax();
  double minX = 1e300, minY = 1e300, maxX = -1e300, maxY = -1e300;
  for (int c = 0; c < 8; ++c)
  {
    const Vec3 p{ (c & 1) ? hi[0] : lo[0], (c & 2) ? hi[1] : lo[1], (c & 4) ? hi[2] : lo[2] };
    double clip[4];
    for (int i = 0; i < 4; ++i)
    {
      clip[i] = f.ViewProj[4 * i] * p[0] + f.ViewProj[4 * i + 1] * p[1] +
        f.ViewProj[4 * i + 2] * p[2] + f.ViewProj[4 * i + 3];
    }
    if (!(clip[3] > 0) || !std::isfinite(clip[3]))
    {
      return; // a corner behind the eye: the projection is not the corners' hull
    }
    const double sx = (clip[0] / clip[3] * 0.5 + 0.5) * f.Width;
    const double sy = (clip[1] / clip[3] * 0.5 + 0.5) * f.Height;
    minX = std::min(minX, sx);
    maxX = std::max(maxX, sx);
    minY = std::min(minY, sy);
    maxY = std::max(maxY, sy);
  }
  if (!std::isfinite(minX + maxX + minY + maxY))
  {
    return;
  }
  // One pixel of margin covers rounding; pixel p is cast when its centre may be inside.
  x0 = int(std::clamp(std::floor(minX) - 1, 0.0, double(f.Width)));
  y0 = int(std::clamp(std::floor(minY) - 1, 0.0, double(f.Height)));
  x1 = int(std::clamp(std::ceil(maxX) + 1, 0.0, double(f.Width)));
  y1 = int(std::clamp(std::ceil(maxY) + 1, 0.0, double(f.Height)));
}

/**
 * Nothing spent on rays that meet nothing: projects every non-empty block of a coarse octree
 * level (at most 2^15 blocks) onto the image and marks the pixels inside each block's bounding
 * rectangle (one pixel wider for rounding): here the rectangles and the lists of them per row of
 * tiles (serial), then each tile's task marks its pixels in f.Covered and its flag in
 * f.TileCovered (CoverTile). A ray through an unmarked pixel crosses only empty blocks, so every
 * sample it could take is exactly transparent (the octree's emptiness is conservative by a table
 * entry): skipping it changes no bit. Leaves both null (cast everything) when a block reaches
 * behind the eye (its projection is not its corners' hull) or when most blocks are non-empty
 * (nothing to gain).
 */
bool CoverBlocks(Frame& f, const Octree& tree, const TileGrid& g)
{
  if (!f.Tree || !tree.IsBuilt() || g.count == 0)
  {
    return false;
  }
  int level = std::min(2, tree.NumberOfLevels() - 1);
  auto blocks = [&](int L)
  {
    const auto& d = tree.Dimensions(L);
    return double(d[0]) * double(d[1]) * double(d[2]);
  };
  while (level + 1 < tree.NumberOfLevels() && blocks(level) > 32768)
  {
    ++level;
  }
  const auto& d = tree.Dimensions(level);
  std::int64_t nonEmpty = 0;
  for (std::int64_t z = 0; z < d[2]; ++z)
  {
    for (std::int64_t y = 0; y < d[1]; ++y)
    {
      for (std::int64_t x = 0; x < d[0]; ++x)
      {
        nonEmpty += tree.Count(level, x, y, z) > 0 ? 1 : 0;
      }
    }
  }
  if (double(nonEmpty) > 0.5 * blocks(level))
  {
    return false;
  }
  // Every non-empty block's rectangle and depth range (serial: a few thousand blocks).
  using Rect = Frame::CoverRect;
  std::vector<Rect> rects;
  rects.reserve(std::size_t(nonEmpty));
  const Volume& vol = *f.Vol;
  const std::int64_t size = std::int64_t(1) << level;
  for (std::int64_t z = 0; z < d[2]; ++z)
  {
    for (std::int64_t y = 0; y < d[1]; ++y)
    {
      for (std::int64_t x = 0; x < d[0]; ++x)
      {
        if (tree.Count(level, x, y, z) == 0)
        {
          continue;
        }
        const std::int64_t b[3] = { x, y, z };
        double lo[3], hi[3];
        for (int a = 0; a < 3; ++a)
        {
          lo[a] = vol.origin[a] + vol.spacing[a] * double(b[a] * size);
          hi[a] =
            vol.origin[a] + vol.spacing[a] * double(std::min((b[a] + 1) * size, f.CellDims[a]));
        }
        double minX = 1e300, minY = 1e300, maxX = -1e300, maxY = -1e300, minZ = 1e300,
               maxZ = -1e300;
        for (int c = 0; c < 8; ++c)
        {
          const double p[3] = { (c & 1) ? hi[0] : lo[0], (c & 2) ? hi[1] : lo[1],
            (c & 4) ? hi[2] : lo[2] };
          double clip[4];
          for (int i = 0; i < 4; ++i)
          {
            clip[i] = f.ViewProj[4 * i] * p[0] + f.ViewProj[4 * i + 1] * p[1] +
              f.ViewProj[4 * i + 2] * p[2] + f.ViewProj[4 * i + 3];
          }
          if (!(clip[3] > 0) || !std::isfinite(clip[3]))
          {
            return false; // the block reaches behind the eye: cast everything
          }
          const double sx = (clip[0] / clip[3] * 0.5 + 0.5) * f.Width;
          const double sy = (clip[1] / clip[3] * 0.5 + 0.5) * f.Height;
          minX = std::min(minX, sx);
          maxX = std::max(maxX, sx);
          minY = std::min(minY, sy);
          maxY = std::max(maxY, sy);
          minZ = std::min(minZ, clip[2] / clip[3]);
          maxZ = std::max(maxZ, clip[2] / clip[3]);
        }
        if (!std::isfinite(minX + maxX + minY + maxY + minZ + maxZ))
        {
          return false;
        }
        // Depth is monotone along a ray and linear in the box's eye-space z, so the ray meets
        // the block between the corners' smallest and largest z/w; rounded outwards to float.
        // Pixel p's ray passes through the pixel centre p + 1/2.
        Rect r;
        r.zNear = std::nextafter(float(minZ), -HUGE_VALF);
        r.zFar = std::nextafter(float(maxZ), HUGE_VALF);
        r.x0 = int(std::clamp(std::floor(minX) - 1, 0.0, double(f.Width)));
        r.y0 = int(std::clamp(std::floor(minY) - 1, 0.0, double(f.Height)));
        r.x1 = int(std::clamp(std::ceil(maxX) + 1, 0.0, double(f.Width)));
        r.y1 = int(std::clamp(std::ceil(maxY) + 1, 0.0, double(f.Height)));
        if (r.x0 < r.x1 && r.y0 < r.y1)
        {
          rects.push_back(r);
        }
      }
    }
  }
  // Each rectangle listed under the rows of tiles it reaches (a counting pass, then the lists):
  // a tile looks only at its row's rectangles. Rows outside the grid are never cast.
  const int ts = g.tileSize;
  const int tileRows = int(g.count / std::max(g.tilesX, 1));
  std::vector<std::int32_t> start(std::size_t(tileRows) + 1, 0);
  auto rowsOf = [&](const Rect& r, int& a, int& b)
  {
    const int ya = std::max(r.y0, g.y0), yb = std::min(r.y1, g.y1);
    a = ya < yb ? (ya - g.y0) / ts : 0;
    b = ya < yb ? (yb - 1 - g.y0) / ts + 1 : 0;
  };
  for (const Rect& r : rects)
  {
    int a, b;
    rowsOf(r, a, b);
    for (int ty = a; ty < b; ++ty)
    {
      ++start[std::size_t(ty) + 1];
    }
  }
  for (int ty = 0; ty < tileRows; ++ty)
  {
    start[std::size_t(ty) + 1] += start[std::size_t(ty)];
  }
  std::vector<std::int32_t> list(std::size_t(start.back()));
  std::vector<std::int32_t> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < rects.size(); ++i)
  {
    int a, b;
    rowsOf(rects[i], a, b);
    for (int ty = a; ty < b; ++ty)
    {
      list[std::size_t(fill[std::size_t(ty)]++)] = std::int32_t(i);
    }
  }
  // Left unset: each tile's task writes its own pixels' entries (CoverTile) before it reads them.
  const std::size_t pixels = std::size_t(f.Width) * std::size_t(f.Height);
  f.Covered.reset(new std::uint8_t[pixels]);
  f.CoverNear.reset(new float[pixels]);
  f.CoverFar.reset(new float[pixels]);
  f.TileCovered.reset(new std::uint8_t[std::size_t(g.count)]);
  f.CoverRects = std::move(rects);
  f.CoverRowStart = std::move(start);
  f.CoverRowRects = std::move(list);
  return true;
}

} // namespace

// The tile's pixels cleared and, with CoverBlocks' rectangles, its coverage: the pixels inside
// each rectangle of its row of tiles marked, with the smallest near and largest far depth (min
// and max: the same for any order, so for any thread count). Pixels outside the grid are cleared
// by the tiles too: the first and last tile of each row the columns left and right of the grid
// in its rows, and tile t the rows above and below the grid numbered t, t + count, ...
void CoverTile(const Frame& f, const TileGrid& g, Image& image, std::int64_t tile)
{
  const int ts = g.tileSize;
  const int tx = int(tile % g.tilesX), ty = int(tile / g.tilesX);
  const int xa = g.x0 + tx * ts, ya = g.y0 + ty * ts;
  const int xb = std::min(xa + ts, g.x1), yb = std::min(ya + ts, g.y1);
  const std::size_t width = std::size_t(f.Width);
  auto clear = [&](int y, int x0, int x1)
  {
    if (x0 < x1)
    {
      const std::size_t q0 = std::size_t(y) * width + std::size_t(x0),
                        q1 = q0 + std::size_t(x1 - x0);
      std::fill(image.rgba.begin() + 4 * q0, image.rgba.begin() + 4 * q1, 0.f);
      std::fill(image.depth.begin() + q0, image.depth.begin() + q1, 1.f);
    }
  };
  for (int y = ya; y < yb; ++y)
  {
    clear(y, xa, xb);
    if (tx == 0)
    {
      clear(y, 0, g.x0);
    }
    if (tx == g.tilesX - 1)
    {
      clear(y, g.x1, f.Width);
    }
  }
  const std::int64_t outside = std::int64_t(g.y0) + (f.Height - g.y1);
  for (std::int64_t r = tile; r < outside; r += g.count)
  {
    clear(int(r < g.y0 ? r : g.y1 + (r - g.y0)), 0, f.Width);
  }
  if (!f.Covered)
  {
    return;
  }
  std::uint8_t* covered = f.Covered.get();
  float* zn = f.CoverNear.get();
  float* zf = f.CoverFar.get();
  for (int y = ya; y < yb; ++y)
  {
    const std::size_t q0 = std::size_t(y) * width + std::size_t(xa), q1 = q0 + std::size_t(xb - xa);
    std::fill(covered + q0, covered + q1, std::uint8_t(0));
    std::fill(zn + q0, zn + q1, HUGE_VALF);
    std::fill(zf + q0, zf + q1, -HUGE_VALF);
  }
  bool any = false;
  const std::int32_t* list = f.CoverRowRects.data();
  for (std::int32_t i = f.CoverRowStart[std::size_t(ty)]; i < f.CoverRowStart[std::size_t(ty) + 1];
       ++i)
  {
    const Frame::CoverRect& r = f.CoverRects[std::size_t(list[i])];
    const int x0 = std::max(r.x0, xa), x1 = std::min(r.x1, xb);
    const int y0 = std::max(r.y0, ya), y1 = std::min(r.y1, yb);
    if (x0 >= x1 || y0 >= y1)
    {
      continue;
    }
    any = true;
    for (int py = y0; py < y1; ++py)
    {
      const std::size_t row = std::size_t(py) * width;
      for (int px = x0; px < x1; ++px)
      {
        const std::size_t q = row + std::size_t(px);
        covered[q] = 1;
        zn[q] = std::min(zn[q], r.zNear);
        zf[q] = std::max(zf[q], r.zFar);
      }
    }
  }
  f.TileCovered[std::size_t(tile)] = any ? 1 : 0;
}

namespace
{

// Calls fn(b, k, empty) for every block b (in slab k) of the step field, in parallel over slabs:
// empty by the octree when `treeOk` (its level of the field's blocks), else by the block's value
// range under the frame's transfer function. False (fn's results are then to be dropped) if a
// block whose figures are needed, non-empty by the octree or any block without it, is not computed
// (a lazy field, StepField::Ensure, not ensured for this octree): its steps stay fixed.
template <typename Fn>
bool ForEachStepBlock(
  const Frame& f, const StepField& field, const Octree& octree, bool treeOk, Fn&& fn)
{
  if (!treeOk && !field.IsComplete())
  {
    return false;
  }
  const auto& dims = field.BlockDims();
  std::atomic<bool> missing{ false };
  ParallelFor(dims[2], f.Settings.numberOfThreads,
    [&](std::int64_t k)
    {
      for (std::int64_t j = 0; j < dims[1]; ++j)
      {
        for (std::int64_t i = 0; i < dims[0]; ++i)
        {
          const std::size_t b = field.Index(i, j, k);
          const bool empty = treeOk ? octree.Count(StepField::Level, i, j, k) == 0
                                    : !f.TF->MayBeVisible(field.Min(b), field.Max(b));
          if (!empty && !field.Has(b))
          {
            missing = true;
            continue;
          }
          fn(b, k, empty);
        }
      }
    });
  return !missing;
}

// Adaptive steps (ovSegmentWalk.h): the step of every block of the step field for this frame's
// transfer function and nominal step, EmptyBlock where the block is empty. Emptiness comes from
// the octree whenever it is built (UseOctree on or off alike), else from the block's value range.
// Left empty (fixed steps) without a matching field or with a sample anchor.
void PrepareAdaptiveSteps(Frame& f, const Octree& octree, double minSpacing)
{
  const StepField* field = f.Settings.adaptiveSteps;
  const int level = StepField::Level;
  // A built octree decides emptiness with UseOctree on and off alike; one too small to have the
  // field's level disables adaptive steps in both cases.
  const bool built = octree.IsBuilt() && octree.Dimensions(0) == f.CellDims;
  const bool treeOk = built && octree.NumberOfLevels() > level;
  if (!field || !field->Matches(*f.Vol) || f.Settings.sampleAnchor.enabled || (built && !treeOk))
  {
    return;
  }
  const auto& dims = field->BlockDims();
  std::vector<signed char> shift(std::size_t(dims[0] * dims[1] * dims[2]), Frame::EmptyBlock);
  const PreIntegration& pi = f.TF->PreIntegrated();
  const double h = f.Settings.sampleDistance;
  if (ForEachStepBlock(f, *field, octree, treeOk,
        [&](std::size_t b, std::int64_t, bool empty)
        {
          shift[b] = empty ? Frame::EmptyBlock
                           : static_cast<signed char>(field->ShiftFor(b, pi, h, minSpacing));
        }))
  {
    f.StepLevel = level;
    f.BlockDims = dims;
    f.BlockShift = std::move(shift);
  }
}

// Shortened and lengthened steps of point sampling (ovFastPath.cxx): per block of the step field
// the number of samples a nominal step takes there (1, 2, 4), or minus the number of nominal
// steps that may merge into one there (-2, -4), from the data and the transfer function alone;
// 1 where the block is empty (by the octree whenever it is built, UseOctree on or off alike), so
// that samples the octree skips stay single samples in a transparent block either way.
void PrepareFineSteps(Frame& f, const Octree& octree, double minSpacing)
{
  const StepField* field = f.Settings.adaptiveSteps;
  const int level = StepField::Level;
  const bool built = octree.IsBuilt() && octree.Dimensions(0) == f.CellDims;
  const bool treeOk = built && octree.NumberOfLevels() > level;
  if (!field || !field->Matches(*f.Vol) || f.Settings.sampleAnchor.enabled || (built && !treeOk) ||
    f.Settings.mode == CompositingMode::FirstHit)
  {
    return;
  }
  const auto& dims = field->BlockDims();
  std::vector<std::int32_t> fine(std::size_t(dims[0] * dims[1] * dims[2]), 1);
  const PreIntegration& pi = f.TF->PreIntegrated();
  const double h = f.Settings.sampleDistance;
  bool any = false;
  std::vector<unsigned char> anyRow(std::size_t(dims[2]), 0);
  if (!ForEachStepBlock(f, *field, octree, treeOk,
        [&](std::size_t b, std::int64_t k, bool empty)
        {
          if (!empty)
          {
            fine[b] = 1 << -field->FineShiftFor(b, pi, h, minSpacing);
            if (fine[b] == 1)
            {
              // Lengthened steps: -2 or -4 where 2 or 4 nominal steps may merge into one.
              const int coarse = field->CoarseShiftFor(b, pi, h, minSpacing);
              fine[b] = coarse > 0 ? -(1 << coarse) : 1;
            }
            anyRow[std::size_t(k)] |= fine[b] != 1 ? 1 : 0;
          }
        }))
  {
    return;
  }
  for (unsigned char r : anyRow)
  {
    any = any || r != 0;
  }
  if (any)
  {
    f.StepLevel = level;
    f.BlockDims = dims;
    f.FineSteps = std::move(fine);
    for (int a = 0; a < 3; ++a)
    {
      f.BlockCells[a] = std::int32_t(f.CellDims[a]);
    }
  }
}

// Shortened and lengthened steps of a piece of a larger volume (sampleAnchor, the whole's box):
// from a step field of the whole's blocks whose figures are the whole's (StepField::BuildPart of
// every piece, combined), so every piece takes the steps the whole volume takes. The piece's place
// in the whole comes from the anchor box (whole cells = its size / spacing, offset = the piece's
// origin from its corner, both integral). A block is empty where its value range is transparent
// (the whole's octree decides alike: a block's value range is the union of its cells', and
// MayBeVisible of a union of overlapping ranges is the union of theirs). False (fixed steps) if the
// field is not such a field (a piece's own field, StepField::Build or Allocate: its blocks are not
// the whole's) or does not fit.
bool PreparePieceFineSteps(Frame& f, double minSpacing)
{
  const StepField* field = f.Settings.adaptiveSteps;
  if (!field || !field->ForPieces() || !f.Settings.sampleAnchor.enabled ||
    f.Settings.mode == CompositingMode::FirstHit || !field->IsComplete())
  {
    return false;
  }
  std::array<std::int32_t, 3> offset{ 0, 0, 0 };
  for (int a = 0; a < 3; ++a)
  {
    // GridAnchorLo/Hi: the whole's box in this piece's grid coordinates.
    const double o = -f.GridAnchorLo[a], w = f.GridAnchorHi[a] - f.GridAnchorLo[a];
    const double ro = std::round(o), rw = std::round(w);
    if (std::fabs(o - ro) > 1e-6 || std::fabs(w - rw) > 1e-6 || ro < 0 ||
      std::int64_t(rw) != field->CellDims()[a] || ro + double(f.CellDims[a]) > rw + 0.5)
    {
      return false;
    }
    offset[a] = std::int32_t(ro);
  }
  const auto& dims = field->BlockDims();
  std::vector<std::int32_t> fine(std::size_t(dims[0] * dims[1] * dims[2]), 1);
  const PreIntegration& pi = f.TF->PreIntegrated();
  const double h = f.Settings.sampleDistance;
  std::atomic<bool> any{ false };
  ParallelFor(dims[2], f.Settings.numberOfThreads,
    [&](std::int64_t k)
    {
      bool rowAny = false;
      for (std::int64_t j = 0; j < dims[1]; ++j)
      {
        for (std::int64_t i = 0; i < dims[0]; ++i)
        {
          const std::size_t b = field->Index(i, j, k);
          if (field->Has(b) && f.TF->MayBeVisible(field->Min(b), field->Max(b)))
          {
            // As PrepareFineSteps: shortened, else lengthened (-2, -4) where allowed.
            fine[b] = 1 << -field->FineShiftFor(b, pi, h, minSpacing);
            if (fine[b] == 1)
            {
              const int coarse = field->CoarseShiftFor(b, pi, h, minSpacing);
              fine[b] = coarse > 0 ? -(1 << coarse) : 1;
            }
            rowAny = rowAny || fine[b] != 1;
          }
        }
      }
      if (rowAny)
      {
        any = true;
      }
    });
  if (!any)
  {
    return true;
  }
  f.StepLevel = StepField::Level;
  f.BlockDims = dims;
  f.FineSteps = std::move(fine);
  f.BlockOffset = offset;
  for (int a = 0; a < 3; ++a)
  {
    f.BlockCells[a] = std::int32_t(field->CellDims()[a]);
  }
  // Half a step: a sample whose step reaches a non-empty cell is in a run, and so is the owner of
  // a lengthened group whose centre (the end of the owner's step, see ovFastPath.cxx) lies in one.
  f.FineWiden = 0.5 * h;
  return true;
}

RenderSettings Sanitized(RenderSettings s, const Volume& vol)
{
  const double minSpacing = std::min({ vol.spacing[0], vol.spacing[1], vol.spacing[2] });
  if (!(s.sampleDistance > 0) || !std::isfinite(s.sampleDistance))
  {
    s.sampleDistance = minSpacing;
  }
  // Steps far below a voxel only burn time; keep at least 1/1024 of the smallest spacing.
  s.sampleDistance = std::max(s.sampleDistance, minSpacing / 1024);
  s.earlyTerminationOpacity = std::isfinite(s.earlyTerminationOpacity)
    ? std::clamp(s.earlyTerminationOpacity, 1e-6, 1.0)
    : 0.99;
  s.firstHitOpacityThreshold = std::isfinite(s.firstHitOpacityThreshold)
    ? std::clamp(s.firstHitOpacityThreshold, 0.0, 1.0)
    : 0.0;
  if (!(s.voxelUnitDistance > 0) || !std::isfinite(s.voxelUnitDistance))
  {
    s.voxelUnitDistance = 1.0;
  }
  s.tileSize = std::clamp(s.tileSize, 1, 1024);
  s.imageParts = std::max(s.imageParts, 1);
  s.imagePart = std::clamp(s.imagePart, 0, s.imageParts - 1);
  s.imagePartMargin = std::clamp(s.imagePartMargin, 0, s.tileSize);
  // Planes that are not finite would make every ray NaN: drop them.
  std::vector<ClipPlane> planes;
  for (const ClipPlane& p : s.clipPlanes)
  {
    if (std::isfinite(p.normal[0] + p.normal[1] + p.normal[2] + p.offset))
    {
      planes.push_back(p);
    }
  }
  s.clipPlanes = planes;
  for (int a = 0; a < 3; ++a)
  {
    double& lo = s.cropping.planes[2 * a];
    double& hi = s.cropping.planes[2 * a + 1];
    if (!std::isfinite(lo) || !std::isfinite(hi))
    {
      s.cropping.enabled = false;
    }
    if (lo > hi)
    {
      std::swap(lo, hi);
    }
  }
  return s;
}

} // namespace

//------------------------------------------------------------------------------
float WindowDepth(const Frame& f, const Vec3& from, const Vec3& dir, double t)
{
  const Vec3 p{ from[0] + t * dir[0], from[1] + t * dir[1], from[2] + t * dir[2] };
  Vec3 ndc;
  if (!TransformPoint(f.ViewProj, p, 1.0, ndc))
  {
    return 1.f;
  }
  return float(std::clamp(0.5 * ndc[2] + 0.5, 0.0, 1.0));
}

// Clips [a, b] to the piece box; records in r the ends that are faces shared with a
// neighbouring piece (see PieceBox). False if nothing of the ray is left.
bool ClipToPiece(const Frame& f, GridRay& r, double& a, double& b)
{
  r.freeStart = a;
  r.freeEnd = b;
  double pa = -std::numeric_limits<double>::infinity();
  double pb = std::numeric_limits<double>::infinity();
  int entryFace = -1, exitFace = -1;
  for (int axis = 0; axis < 3; ++axis)
  {
    const double lo = f.GridPieceLo[axis], hi = f.GridPieceHi[axis];
    if (r.d[axis] == 0)
    {
      if (r.o[axis] < lo || r.o[axis] > hi)
      {
        return false;
      }
      continue;
    }
    const double tlo = (lo - r.o[axis]) / r.d[axis], thi = (hi - r.o[axis]) / r.d[axis];
    const bool up = r.d[axis] > 0;
    const double tin = up ? tlo : thi, tout = up ? thi : tlo;
    if (tin > pa)
    {
      pa = tin;
      entryFace = 2 * axis + (up ? 0 : 1);
    }
    if (tout < pb)
    {
      pb = tout;
      exitFace = 2 * axis + (up ? 1 : 0);
    }
  }
  if (pa > a)
  {
    a = pa;
    if (f.PieceFaceShared[std::size_t(entryFace)])
    {
      r.pieceStart = pa;
    }
  }
  if (pb < b)
  {
    b = pb;
    if (f.PieceFaceShared[std::size_t(exitFace)])
    {
      r.pieceEnd = pb;
    }
  }
  return b > a;
}

//------------------------------------------------------------------------------
int RayIntervals(const Frame& f, GridRay& r, RayStretches& out)
{
  // The clip planes' interval along the whole line, then the box's part of it (and the whole
  // dataset's, the anchor box's).
  double a = -std::numeric_limits<double>::infinity();
  double b = std::numeric_limits<double>::infinity();
  for (const auto& p : f.GridPlanes)
  {
    const double s0 = p.normal[0] * r.o[0] + p.normal[1] * r.o[1] + p.normal[2] * r.o[2] + p.offset;
    const double s1 = p.normal[0] * r.d[0] + p.normal[1] * r.d[1] + p.normal[2] * r.d[2];
    if (s1 == 0)
    {
      if (s0 < 0)
      {
        return 0;
      }
      continue;
    }
    const double t = -s0 / s1;
    if (s1 > 0)
    {
      a = std::max(a, t);
    }
    else
    {
      b = std::min(b, t);
    }
  }
  r.wholeStart = std::max(a, r.anchor);
  r.wholeEnd = std::min(b, r.anchorEnd);
  a = std::max(a, 0.0);
  b = std::min(b, r.length);
  if (!(b > a) || (f.Piece && !ClipToPiece(f, r, a, b)))
  {
    return 0;
  }
  if (!f.Settings.cropping.enabled)
  {
    out[0] = { a, b };
    return 1;
  }
  // Break at every cropping plane the ray crosses, keep the pieces whose region is flagged.
  double cuts[8];
  int n = 0;
  cuts[n++] = a;
  for (int q = 0; q < 6; ++q)
  {
    const int axis = q / 2;
    if (r.d[axis] != 0)
    {
      const double t = (f.GridCrop[q] - r.o[axis]) / r.d[axis];
      if (t > a && t < b)
      {
        cuts[n++] = t;
      }
    }
  }
  cuts[n++] = b;
  for (int q = 1; q < n; ++q) // insertion sort of at most 8 values
  {
    for (int j = q; j > 0 && cuts[j] < cuts[j - 1]; --j)
    {
      std::swap(cuts[j], cuts[j - 1]);
    }
  }
  int count = 0;
  for (int q = 0; q + 1 < n; ++q)
  {
    if (!(cuts[q + 1] > cuts[q]))
    {
      continue;
    }
    const double mid = 0.5 * (cuts[q] + cuts[q + 1]);
    int region = 0, scale = 1;
    for (int axis = 0; axis < 3; ++axis, scale *= 3)
    {
      const double x = r.o[axis] + mid * r.d[axis];
      const int i = x < f.GridCrop[2 * axis] ? 0 : (x <= f.GridCrop[2 * axis + 1] ? 1 : 2);
      region += i * scale;
    }
    if (!((f.Settings.cropping.flags >> region) & 1))
    {
      continue;
    }
    if (count > 0 && out[count - 1][1] == cuts[q])
    {
      out[count - 1][1] = cuts[q + 1];
    }
    else
    {
      out[count++] = { cuts[q], cuts[q + 1] };
    }
  }
  return count;
}

//------------------------------------------------------------------------------
bool MakeRay(const Frame& f, int px, int py, GridRay& r, Vec3& nearP, Vec3& dir)
{
  const double x = 2.0 * (px + 0.5) / f.Width - 1.0;
  const double y = 2.0 * (py + 0.5) / f.Height - 1.0;
  Vec3 farP;
  if (!TransformPoint(f.InvViewProj, { x, y, -1.0 }, 1.0, nearP) ||
    !TransformPoint(f.InvViewProj, { x, y, 1.0 }, 1.0, farP))
  {
    return false;
  }
  dir = { farP[0] - nearP[0], farP[1] - nearP[1], farP[2] - nearP[2] };
  const double worldLen = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
  if (!(worldLen > 0) || !std::isfinite(worldLen))
  {
    return false;
  }
  for (auto& v : dir)
  {
    v /= worldLen;
  }
  double tEnd = worldLen;
  if (f.DepthLimit)
  {
    const double z = f.DepthLimit[std::size_t(py) * f.Width + px];
    Vec3 hit;
    if (z < 1.0 && TransformPoint(f.InvViewProj, { x, y, 2.0 * z - 1.0 }, 1.0, hit))
    {
      const double th =
        (hit[0] - nearP[0]) * dir[0] + (hit[1] - nearP[1]) * dir[1] + (hit[2] - nearP[2]) * dir[2];
      tEnd = std::min(tEnd, std::max(th, 0.0));
    }
  }
  Vec3 og, dg;
  for (int a = 0; a < 3; ++a)
  {
    og[a] = (nearP[a] - f.Vol->origin[a]) * f.InvSpacing[a];
    dg[a] = dir[a] * f.InvSpacing[a];
  }
  double t0 = 0.0, t1 = tEnd;
  if (!ClipRay(og, dg, { 0, 0, 0 }, f.Extent, t0, t1) || !(t1 > t0))
  {
    return false;
  }
  t1 = std::min(t1, tEnd);
  if (!(t1 > t0))
  {
    return false;
  }
  for (int a = 0; a < 3; ++a)
  {
    r.o[a] = og[a] + t0 * dg[a];
    r.d[a] = dg[a];
    r.toEye[a] = -dir[a];
    // A ray that moves less than 2^-40 of a cell on an axis over its whole length lies in a
    // lattice plane up to the rounding of the camera's inverse: make that exact, or the two
    // walking orders see the cells on opposite sides of the plane (front-to-back != back-to-front).
    if (std::fabs(dg[a]) * (t1 - t0) < 0x1p-40)
    {
      r.d[a] = 0.0;
    }
  }
  r.tEntry = t0;
  r.length = t1 - t0;
  r.anchor = 0.0;
  r.anchorEnd = r.length;
  r.walkFrom = 0.0;
  r.walkTo = r.length;
  if (f.CoverNear)
  {
    // Where the ray can first and last meet a non-empty block, one smallest spacing wider (in
    // empty space, so no non-empty cell is cut by the rounding of these distances).
    const std::size_t p = std::size_t(py) * f.Width + px;
    Vec3 a, b;
    if (TransformPoint(f.InvViewProj, { x, y, double(f.CoverNear[p]) }, 1.0, a) &&
      TransformPoint(f.InvViewProj, { x, y, double(f.CoverFar[p]) }, 1.0, b))
    {
      auto along = [&](const Vec3& q)
      {
        return (q[0] - nearP[0]) * dir[0] + (q[1] - nearP[1]) * dir[1] +
          (q[2] - nearP[2]) * dir[2] - t0;
      };
      r.walkFrom = std::clamp(along(a) - f.MinSpacing, 0.0, r.length);
      r.walkTo = std::clamp(along(b) + f.MinSpacing, r.walkFrom, r.length);
    }
  }
  if (f.Settings.sampleAnchor.enabled)
  {
    // Samples on the grid of the anchor box (the whole dataset when this volume is one piece).
    double a0 = 0.0, a1 = worldLen;
    if (ClipRay(og, dg, f.GridAnchorLo, f.GridAnchorHi, a0, a1))
    {
      // (An entry rounded past this box's, on the anchor box's face, keeps anchor 0.)
      r.anchor = a0 <= t0 ? a0 - t0 : 0.0;
      r.anchorEnd = std::max(std::min(a1, tEnd) - t0, r.anchor);
    }
  }

  return true;
}

//------------------------------------------------------------------------------
void Image::Resize(int w, int h)
{
  this->width = std::max(w, 0);
  this->height = std::max(h, 0);
  const std::size_t n = std::size_t(this->width) * std::size_t(this->height);
  this->rgba.assign(4 * n, 0.f);
  this->depth.assign(n, 1.f);
  this->value.clear();
}

namespace
{

// Image::Resize in two parts: the size (vectors keep their memory), then the clearing spread
// over the frame's threads (serial, the 20 bytes per pixel held two threads back on the sparse
// scene; a frame with tiles clears each tile's pixels in the tile's own task, CoverTile).
void SizeImage(Image& image, int w, int h)
{
  image.width = std::max(w, 0);
  image.height = std::max(h, 0);
  const std::size_t n = std::size_t(image.width) * std::size_t(image.height);
  image.rgba.resize(4 * n);
  image.depth.resize(n);
  image.value.clear();
}

void ClearImage(Image& image, int threads)
{
  const std::size_t width = std::size_t(image.width);
  constexpr int rows = 32;
  ParallelFor((image.height + rows - 1) / rows, threads,
    [&](std::int64_t i)
    {
      const std::size_t y0 = std::size_t(i) * rows;
      const std::size_t y1 = std::min(y0 + rows, std::size_t(image.height));
      std::fill(image.rgba.begin() + 4 * y0 * width, image.rgba.begin() + 4 * y1 * width, 0.f);
      std::fill(image.depth.begin() + y0 * width, image.depth.begin() + y1 * width, 1.f);
    });
}

} // namespace

//------------------------------------------------------------------------------
FrameStats Render(const Volume& volume, const Octree& octree, const TransferFunction* tf,
  const Camera& camera, const RenderSettings& settings, Image& image)
{
  FrameStats stats;
  // Cleared at once on the early returns, else in the frame's one parallel pass (CoverTile).
  SizeImage(image, camera.width, camera.height);
  auto fail = [&]()
  {
    ClearImage(image, 1);
    return stats;
  };
  if (IsIntensityMode(settings.mode))
  {
    image.value.assign(image.depth.size(), std::numeric_limits<double>::quiet_NaN());
  }
  if (camera.width <= 0 || camera.height <= 0)
  {
    stats.error = "empty viewport";
    return fail();
  }
  stats.error = volume.Validate();
  if (stats.error.empty() && !IsPackedRGBA(volume.type))
  {
    stats.error = tf ? tf->Validate() : std::string("scalar volume without transfer function");
  }
  if (stats.error.empty() && IsIntensityMode(settings.mode) &&
    (IsPackedRGBA(volume.type) || volume.color != DependentColor::None))
  {
    stats.error = "intensity projections take one-component scalars";
  }
  if (stats.error.empty() && tf && tf->HasComponents() &&
    (volume.components != int(tf->Components().size()) || IsPackedRGBA(volume.type) ||
      volume.color != DependentColor::None))
  {
    stats.error = "independent components: " + std::to_string(tf->Components().size()) +
      " functions for a volume of " + std::to_string(volume.components) + " components";
  }
  if (stats.error.empty() && settings.transfer2D)
  {
    stats.error = settings.transfer2D->Validate(volume);
    if (stats.error.empty() &&
      (volume.color != DependentColor::None || (tf && tf->HasComponents())))
    {
      stats.error = "2-D transfer function: one scalar per voxel only";
    }
  }
  if (stats.error.empty() && settings.useOctree &&
    (!octree.IsBuilt() || octree.Dimensions(0) != volume.CellDims()))
  {
    stats.error = "octree not built for this volume";
  }
  Frame f;
  f.ViewProj = camera.viewProjection;
  if (stats.error.empty() && !Invert(camera.viewProjection, f.InvViewProj))
  {
    stats.error = "view-projection matrix is singular or not finite";
  }
  if (!stats.error.empty())
  {
    return fail();
  }

  f.Vol = &volume;
  // The intensity projections visit every cell: a block without opacity may hold the extreme.
  f.Tree = settings.useOctree && !IsIntensityMode(settings.mode) ? &octree : nullptr;
  f.TF = tf;
  f.Settings = Sanitized(settings, volume);
  f.Width = camera.width;
  f.Height = camera.height;
  f.DepthLimit = camera.depthLimit;
  f.Extent = volume.GridExtent();
  f.CellDims = volume.CellDims();
  for (int a = 0; a < 3; ++a)
  {
    f.InvSpacing[a] = 1.0 / volume.spacing[a];
  }
  f.MinSpacing = std::min({ volume.spacing[0], volume.spacing[1], volume.spacing[2] });
  if (tf)
  {
    f.Steps = tf->Steps(f.Settings.sampleDistance);
    f.UnitDistance = tf->UnitDistance();
    for (std::size_t c = 0; c < tf->Components().size(); ++c)
    {
      f.ComponentSteps.push_back(tf->Components()[c].Steps(f.Settings.sampleDistance));
      f.ComponentWeights.push_back(float(tf->ComponentWeights()[c]));
    }
  }
  // Level 2 (4^3-cell blocks) measured fastest on sparse, shell and dense 128^3 scenes: fewer
  // traversal steps outweigh the samples taken in empty cells of non-empty blocks.
  f.LeafLevel = settings.leafLevel >= 0 ? settings.leafLevel : 2;
  for (int a = 0; a < 256; ++a)
  {
    f.LogTransmit[a] = std::log1p(-a / 255.0) / f.Settings.voxelUnitDistance;
  }

  // Clip and cropping planes move to grid coordinates: x = origin + spacing * u.
  for (const ClipPlane& p : f.Settings.clipPlanes)
  {
    ClipPlane g;
    g.offset = p.offset;
    for (int a = 0; a < 3; ++a)
    {
      g.normal[a] = p.normal[a] * volume.spacing[a];
      g.offset += p.normal[a] * volume.origin[a];
    }
    f.GridPlanes.push_back(g);
  }
  for (int q = 0; q < 6; ++q)
  {
    const int a = q / 2;
    f.GridCrop[q] = (f.Settings.cropping.planes[q] - volume.origin[a]) * f.InvSpacing[a];
    const double anchor = (f.Settings.sampleAnchor.bounds[q] - volume.origin[a]) * f.InvSpacing[a];
    (q % 2 == 0 ? f.GridAnchorLo : f.GridAnchorHi)[a] = anchor;
  }
  f.Piece = f.Settings.piece.enabled;
  for (int q = 0; q < 6 && f.Piece; ++q)
  {
    const int a = q / 2;
    const double bound = f.Settings.piece.bounds[q];
    (q % 2 == 0 ? f.GridPieceLo : f.GridPieceHi)[a] = (bound - volume.origin[a]) * f.InvSpacing[a];
    // A face strictly inside the whole dataset's box has a neighbour beyond it.
    const double* whole = f.Settings.sampleAnchor.bounds.data();
    f.PieceFaceShared[std::size_t(q)] =
      f.Settings.sampleAnchor.enabled && (q % 2 == 0 ? bound > whole[q] : bound < whole[q]);
  }

  // The 2-D function classifies the composited modes (the projections keep the 1-D tables) and
  // replaces gradient opacity, as in VTK's TF_2D mode.
  f.T2D = IsIntensityMode(f.Settings.mode) ? nullptr : f.Settings.transfer2D;
  if (f.T2D)
  {
    f.Settings.gradientOpacity.enabled = false;
    f.Settings.preIntegration = false;
  }
  const Shading& sh = f.Settings.shading;
  const GradientOpacity& go = f.Settings.gradientOpacity;
  f.NeedGradient = sh.enabled || go.enabled;
  for (const Light& l : sh.lights)
  {
    const double n = std::sqrt(l.direction[0] * l.direction[0] + l.direction[1] * l.direction[1] +
      l.direction[2] * l.direction[2]);
    if (n > 0 && std::isfinite(n))
    {
      Frame::PreparedLight pl{ { l.direction[0] / n, l.direction[1] / n, l.direction[2] / n },
        { l.color[0] * l.intensity, l.color[1] * l.intensity, l.color[2] * l.intensity } };
      f.Lights.push_back(pl);
    }
  }
  if (go.enabled && !go.table.empty())
  {
    f.GradientTable = go.table;
    if (f.GradientTable.size() == 1)
    {
      f.GradientTable.push_back(f.GradientTable[0]);
    }
    const double span = go.rangeMax - go.rangeMin;
    f.GradientScale = span > 0 ? double(f.GradientTable.size() - 1) / span : 0.0;
  }
  const double minSpacing = std::min({ volume.spacing[0], volume.spacing[1], volume.spacing[2] });
  // Dependent colours (two components, or RGBA point data) and independent components are
  // point-sampled.
  const bool preIntegrate = f.Settings.preIntegration && tf && !IsIntensityMode(f.Settings.mode) &&
    volume.centering == Centering::Point && !IsPackedRGBA(volume.type) &&
    volume.color == DependentColor::None && f.ComponentSteps.empty();
  if (preIntegrate)
  {
    PrepareAdaptiveSteps(f, octree, minSpacing);
  }
  else if (tf && !f.T2D && volume.centering == Centering::Point && !IsPackedRGBA(volume.type) &&
    volume.color == DependentColor::None)
  {
    if (!PreparePieceFineSteps(f, minSpacing))
    {
      PrepareFineSteps(f, octree, minSpacing);
    }
  }
  const double valueSpan =
    IsPackedRGBA(volume.type) || !tf ? 1.0 : std::max(tf->RangeMax() - tf->RangeMin(), 1e-300);
  f.FlatGradient = 1e-12 * valueSpan / minSpacing;

  f.UseFast = !f.T2D && FastPathApplies(f, octree);
  if (!f.UseFast)
  {
    f.FineSteps.clear(); // the reference path samples at the nominal step
  }
  if (f.UseFast && settings.leafLevel < 0)
  {
    // The SIMD path samples so much cheaper than it walks that coarser segments win: 16^3-cell
    // blocks measured 25-40 % faster than 4^3 on the sparse and shell 256^3 scenes (1 thread),
    // the same on dense.
    f.LeafLevel = 4;
  }
  if (f.UseFast && !f.FineSteps.empty())
  {
    // A sample the octree skips must lie in an empty block of the step field, where it stays a
    // single (transparent) sample as without the octree: leaves no finer than those blocks.
    f.LeafLevel = std::max(f.LeafLevel, StepField::Level);
  }

  if (f.Tree)
  {
    // One byte per leaf of the point walks' level instead of climbing the pyramid at every
    // traversal step (same segments); at most 2^18 leaves (256 KiB: level 4 of 1024^3).
    f.Leaves.Build(*f.Tree, f.LeafLevel, std::int64_t(1) << 18, f.Settings.numberOfThreads);
  }

  int x0, y0, x1, y1;
  ProjectedRect(f, x0, y0, x1, y1);
  const int ts = f.Settings.tileSize;
  const int parts = f.Settings.imageParts;
  if (parts > 1)
  {
    // Tiles on the image's own grid, so every part agrees on which tile a pixel is in.
    x0 -= x0 % ts;
    y0 -= y0 % ts;
  }
  const int tilesX = (x1 - x0 + ts - 1) / ts;
  const int tilesY = (y1 - y0 + ts - 1) / ts;
  const std::int64_t tiles = std::int64_t(std::max(tilesX, 0)) * std::max(tilesY, 0);
  std::vector<FrameStats> tileStats(static_cast<std::size_t>(tiles));
  const TileGrid grid{ x0, y0, x1, y1, ts, tilesX, tiles };
  // The image is cleared, and the pixels' coverage filled, by the tiles' own tasks (CoverTile):
  // one parallel pass per frame, whose first tiles are cast while the other threads still start.
  CoverBlocks(f, octree, grid);
  if (tiles == 0)
  {
    ClearImage(image, f.Settings.numberOfThreads);
  }
  DispatchVoxels(volume,
    [&](const auto& voxels)
    {
      using T = typename std::decay_t<decltype(voxels)>::Stored;
      if constexpr (!IsPackedStorage<T>) // packed RGBA is always cell data
      {
        if (f.UseFast && CastTilesFast(f, grid, image, tileStats))
        {
          stats.fastPath = true;
          return;
        }
        if (volume.centering == Centering::Point)
        {
          if constexpr (IsTuple<T>)
          {
            if (volume.color != DependentColor::None)
            {
              CastTilesInMode<PointKind<T, DependentClassifier>>(f, voxels, grid, image, tileStats);
              return;
            }
            if (!f.ComponentSteps.empty())
            {
              CastTilesInMode<PointKind<T, IndependentClassifier>>(
                f, voxels, grid, image, tileStats);
              return;
            }
          }
          if (f.T2D)
          {
            CastTilesInMode<PointKind<T, Transfer2DClassifier>>(f, voxels, grid, image, tileStats);
            return;
          }
          if (preIntegrate)
          {
            CastTilesInMode<PointKind<T, PreIntegratedClassifier>>(
              f, voxels, grid, image, tileStats);
            return;
          }
          CastTilesInMode<PointKind<T>>(f, voxels, grid, image, tileStats);
          return;
        }
      }
      CastTilesInMode<CellKind<T>>(f, voxels, grid, image, tileStats);
    });
  for (const auto& st : tileStats)
  {
    stats.raysCast += st.raysCast;
    stats.samples += st.samples;
    stats.segments += st.segments;
    stats.steps += st.steps;
  }
  stats.tilesCast = 0;
  for (std::int64_t tile = 0; tile < tiles; ++tile)
  {
    const int tx = x0 / ts + int(tile % tilesX), ty = y0 / ts + int(tile / tilesX);
    stats.tilesCast += ImagePartOfTile(tx, ty, parts) == f.Settings.imagePart ? 1 : 0;
  }
  return stats;
}

} // namespace ov
