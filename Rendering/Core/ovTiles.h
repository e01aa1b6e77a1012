// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file ovTiles.h
 * @brief Casting a frame's tiles and pixels: ray set-up, clip and crop stretches, one walk per
 * pixel with one voxel kind and one compositor, chosen once per frame.
 *
 * Internal to the kernel (ovRenderer.cxx and the SIMD path, ovFastPath.cxx, instantiate it).
 */
#pragma once

#include "ovClassify.h"
#include "ovCompositors.h"
#include "ovParallel.h"
#include "ovRenderFrame.h"
#include "ovRenderer.h"
#include "ovVoxels.h"
#include "ovWalker.h"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace ov
{

/// Window depth of the world point at distance t from `from` along `dir`.
float WindowDepth(const Frame& f, const Vec3& from, const Vec3& dir, double t);

/// The stretches of [0, r.length] that clip planes and cropping leave; returns how many (<= 7).
int RayIntervals(const Frame& f, GridRay& r, RayStretches& out);

/// The ray through pixel (px, py) in grid coordinates, clipped to the box, the far plane and
/// the opaque depth; false if it misses. nearP and dir: its world start and unit direction.
bool MakeRay(const Frame& f, int px, int py, GridRay& r, Vec3& nearP, Vec3& dir);

// Voxel kinds: how a ray's classifier is made. Point data samples a field (PointField) through
// a point classifier, post-classification by default; cell data and packed RGBA voxels classify
// whole cells.
template <typename T, template <class> class Classifier = PostClassifier>
struct PointKind
{
  template <typename Fn>
  static OV_HOT void WithClassifier(const Frame& f, const Voxels<T>& v, const GridRay& r, Fn&& fn)
  {
    PointField<T> field(f, v, r);
    Classifier<PointField<T>> cls(f, field);
    fn(cls);
  }
};

template <typename T>
struct CellKind
{
  template <typename Fn>
  static OV_HOT void WithClassifier(const Frame& f, const Voxels<T>& v, const GridRay& r, Fn&& fn)
  {
    CellClassifier<T> cls(f, v, r);
    fn(cls);
  }
};

template <class Kind, class Compositor, typename T>
void CastPixel(const Frame& f, const Voxels<T>& voxels, int px, int py, float* rgba, float* depth,
  double* value, FrameStats& stats)
{
  GridRay r;
  Vec3 nearP, dir;
  if (!MakeRay(f, px, py, r, nearP, dir))
  {
    return;
  }
  RayStretches stretches;
  const int n = RayIntervals(f, r, stretches);
  Compositor comp(f);
  RayCounters count;
  Kind::WithClassifier(
    f, voxels, r, [&](auto& cls) { WalkRay(f, r, stretches, n, cls, comp, count); });
  const Accum& acc = comp.acc;
  ++stats.raysCast;
  stats.samples += count.samples;
  stats.segments += count.segments;
  stats.steps += count.steps;
  // Rounding to float is monotone, so colour <= alpha survives it.
  rgba[0] = float(acc.c[0]);
  rgba[1] = float(acc.c[1]);
  rgba[2] = float(acc.c[2]);
  rgba[3] = float(acc.alpha);
  if (acc.t == acc.t && rgba[3] > 0)
  {
    *depth = WindowDepth(f, nearP, dir, r.tEntry + acc.t);
  }
  if constexpr (IsIntensity<Compositor>::value)
  {
    if (value)
    {
      *value = comp.Extreme;
    }
  }
}

// The tiles of the projected box: [x0, x1) x [y0, y1) in tiles of tileSize pixels.
struct TileGrid
{
  int x0, y0, x1, y1, tileSize, tilesX;
  std::int64_t count;
};

/// The frame's first work on tile `tile`, in its own task: clears the tile's pixels of `image`
/// (and its share of the pixels outside the grid), and with CoverBlocks' rectangles fills the
/// tile's Covered, CoverNear, CoverFar and TileCovered entries (ovRenderer.cxx).
void CoverTile(const Frame& f, const TileGrid& g, Image& image, std::int64_t tile);

/// The pixels of one tile that this renderer casts: all of its own tiles, and in another part's
/// tile (imagePartMargin > 0) those within the margin of one of its own.
struct TilePixels
{
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0; ///< the tile's pixels [x0, x1) x [y0, y1)
  bool own = true;                    ///< the tile is this renderer's
  bool any = false;                   ///< some pixel of the tile is cast

  TilePixels(const Frame& f, const TileGrid& g, std::int64_t tile)
    : Ts(g.tileSize)
    , Parts(f.Settings.imageParts)
    , Part(f.Settings.imagePart)
    , Margin(f.Settings.imagePartMargin)
  {
    const int tx = int(tile % g.tilesX), ty = int(tile / g.tilesX);
    this->x0 = g.x0 + tx * this->Ts;
    this->y0 = g.y0 + ty * this->Ts;
    this->x1 = std::min(this->x0 + this->Ts, g.x1);
    this->y1 = std::min(this->y0 + this->Ts, g.y1);
    this->own = this->Parts <= 1 ||
      ImagePartOfTile(this->x0 / this->Ts, this->y0 / this->Ts, this->Parts) == this->Part;
    // Another renderer's part is left empty; a tile whose rays all meet nothing is not cast.
    this->any =
      (this->own || this->Margin > 0) && (!f.TileCovered || f.TileCovered[std::size_t(tile)]);
    this->F = &f;
  }

  bool Casts(int px, int py) const
  {
    if (!this->F->PixelCovered(px, py))
    {
      return false;
    }
    if (this->own)
    {
      return true;
    }
    for (int dy = -this->Margin; dy <= this->Margin; dy += this->Margin)
    {
      for (int dx = -this->Margin; dx <= this->Margin; dx += this->Margin)
      {
        const int qx = px + dx, qy = py + dy;
        if (qx >= 0 && qy >= 0 &&
          ImagePartOfTile(qx / this->Ts, qy / this->Ts, this->Parts) == this->Part)
        {
          return true;
        }
      }
    }
    return false;
  }

private:
  int Ts, Parts, Part, Margin;
  const Frame* F = nullptr;
};

// Casts every pixel of tile `tile` that this renderer casts, with one voxel kind and one
// compositor.
template <class Kind, class Compositor, typename T>
OV_HOT void CastTile(const Frame& f, const Voxels<T>& voxels, const TileGrid& g, Image& image,
  FrameStats& st, std::int64_t tile)
{
  CoverTile(f, g, image, tile);
  const TilePixels tp(f, g, tile);
  if (!tp.any)
  {
    return;
  }
  for (int py = tp.y0; py < tp.y1; ++py)
  {
    for (int px = tp.x0; px < tp.x1; ++px)
    {
      if (tp.Casts(px, py))
      {
        const std::size_t p = std::size_t(py) * f.Width + px;
        CastPixel<Kind, Compositor>(f, voxels, px, py, &image.rgba[4 * p], &image.depth[p],
          image.value.empty() ? nullptr : &image.value[p], st);
      }
    }
  }
}

/// A compositor type as a value, for DispatchMode.
template <class C>
struct CompositorTag
{
  using Type = C;
};

/// Calls fn(CompositorTag<C>{}) with C the compositor of `mode`: the one mode test of a frame.
template <typename Fn>
void DispatchMode(CompositingMode mode, Fn&& fn)
{
  switch (mode)
  {
    case CompositingMode::BackToFront:
      fn(CompositorTag<BackToFront>{});
      break;
    case CompositingMode::FirstHit:
      fn(CompositorTag<FirstHit>{});
      break;
    case CompositingMode::MaximumIntensity:
      fn(CompositorTag<MaximumIntensity>{});
      break;
    case CompositingMode::MinimumIntensity:
      fn(CompositorTag<MinimumIntensity>{});
      break;
    case CompositingMode::FrontToBack:
    default:
      fn(CompositorTag<FrontToBack>{});
      break;
  }
}

/// Casts the frame's tiles in parallel with one voxel kind and the frame's compositor.
template <class Kind, typename T>
void CastTilesInMode(const Frame& f, const Voxels<T>& voxels, const TileGrid& g, Image& image,
  std::vector<FrameStats>& tileStats)
{
  DispatchMode(f.Settings.mode,
    [&](auto tag)
    {
      using C = typename decltype(tag)::Type;
      ParallelFor(g.count, f.Settings.numberOfThreads,
        [&](std::int64_t tile)
        { CastTile<Kind, C>(f, voxels, g, image, tileStats[std::size_t(tile)], tile); });
    });
}

} // namespace ov
