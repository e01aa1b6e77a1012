// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file ovTestScenes.h
 * @brief Volumes, transfer functions and cameras shared by the kernel tests and benchmarks.
 */
#pragma once

#include "ovCamera.h"
#include "ovRenderer.h"
#include "ovVolume.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <random>
#include <vector>

namespace ovtest
{

/// A volume view together with the memory it points into.
struct OwnedVolume
{
  ov::Volume view;
  std::vector<std::uint8_t> bytes;

  OwnedVolume() = default;
  OwnedVolume(const OwnedVolume& o)
    : view(o.view)
    , bytes(o.bytes)
  {
    this->view.data = this->bytes.data();
  }
  OwnedVolume& operator=(const OwnedVolume& o)
  {
    this->view = o.view;
    this->bytes = o.bytes;
    this->view.data = this->bytes.data();
    return *this;
  }

  /// Writes voxel (i,j,k) from a double (scalars, rounded/cast) or an RGBA word (packed).
  void Set(std::int64_t i, std::int64_t j, std::int64_t k, double value)
  {
    const std::size_t idx = this->view.Index(i, j, k);
    std::uint8_t* p = this->bytes.data() + idx * ov::VoxelSize(this->view.type);
    auto put = [p](auto v) { std::memcpy(p, &v, sizeof(v)); };
    switch (this->view.type)
    {
      case ov::VoxelType::UInt8:
        put(std::uint8_t(value));
        break;
      case ov::VoxelType::Int8:
        put(std::int8_t(value));
        break;
      case ov::VoxelType::UInt16:
        put(std::uint16_t(value));
        break;
      case ov::VoxelType::Int16:
        put(std::int16_t(value));
        break;
      case ov::VoxelType::Int32:
        put(std::int32_t(value));
        break;
      case ov::VoxelType::Float32:
        put(float(value));
        break;
      case ov::VoxelType::Float64:
        put(value);
        break;
      case ov::VoxelType::RGBA32:
        put(std::uint32_t(value));
        break;
      case ov::VoxelType::RGBA64:
        // Auxiliary data in the high half must not change the picture.
        put(std::uint64_t(std::uint32_t(value)) | (std::uint64_t(0xdeadbeefu) << 32));
        break;
    }
  }
};

using ValueFn = std::function<double(std::int64_t, std::int64_t, std::int64_t)>;

inline OwnedVolume MakeVolume(std::array<std::int64_t, 3> dims, ov::VoxelType type,
  ov::Centering centering, const ValueFn& fn, std::array<double, 3> spacing = { 1, 1, 1 },
  std::array<double, 3> origin = { 0, 0, 0 })
{
  OwnedVolume v;
  v.view.dims = dims;
  v.view.type = type;
  v.view.centering = centering;
  v.view.spacing = spacing;
  v.view.origin = origin;
  v.bytes.assign(std::size_t(dims[0] * dims[1] * dims[2]) * ov::VoxelSize(type), 0);
  v.view.data = v.bytes.data();
  for (std::int64_t k = 0; k < dims[2]; ++k)
  {
    for (std::int64_t j = 0; j < dims[1]; ++j)
    {
      for (std::int64_t i = 0; i < dims[0]; ++i)
      {
        v.Set(i, j, k, fn(i, j, k));
      }
    }
  }
  return v;
}

/// A smooth field in [0, 1] over the unit cube (sum of a few sines), as a function of indices.
inline ValueFn SmoothField(std::array<std::int64_t, 3> dims)
{
  return [dims](std::int64_t i, std::int64_t j, std::int64_t k)
  {
    const double x = double(i) / std::max<std::int64_t>(dims[0] - 1, 1);
    const double y = double(j) / std::max<std::int64_t>(dims[1] - 1, 1);
    const double z = double(k) / std::max<std::int64_t>(dims[2] - 1, 1);
    const double v = std::sin(5.1 * x + 1.3) * std::cos(4.3 * y - 0.7) * std::sin(3.7 * z + 2.1);
    return 0.5 + 0.5 * v;
  };
}

/// `count` Gaussian blobs of radius ~`radius` (index units); values in [0, 1].
inline ValueFn Blobs(std::array<std::int64_t, 3> dims, int count, double radius, unsigned seed)
{
  std::mt19937 rng(seed);
  std::vector<std::array<double, 3>> centres(count);
  for (auto& c : centres)
  {
    for (int a = 0; a < 3; ++a)
    {
      c[a] = std::uniform_real_distribution<double>(radius, double(dims[a]) - radius)(rng);
    }
  }
  return [centres, radius](std::int64_t i, std::int64_t j, std::int64_t k)
  {
    double v = 0;
    for (const auto& c : centres)
    {
      const double dx = i - c[0], dy = j - c[1], dz = k - c[2];
      v = std::max(v, std::exp(-(dx * dx + dy * dy + dz * dz) / (radius * radius)));
    }
    return v;
  };
}

/// A transfer function that is transparent below `threshold` and ramps up above it.
inline ov::TransferFunction RampTF(double lo, double hi, double threshold, double maxOpacity,
  double unitDistance = 1.0, int resolution = 1024)
{
  const double t = lo + threshold * (hi - lo);
  return ov::TransferFunction::FromNodes(
    {
      { lo, 0.1, 0.2, 0.9, 0.0 },
      { t, 0.2, 0.5, 1.0, 0.0 },
      { 0.5 * (t + hi), 1.0, 0.8, 0.2, 0.5 * maxOpacity },
      { hi, 1.0, 0.2, 0.1, maxOpacity },
    },
    resolution, unitDistance);
}

/// A camera orbiting the volume's centre at a distance of ~2.2 box diagonals.
inline ov::Camera OrbitCamera(const ov::Volume& vol, double azimuthDeg, double elevationDeg,
  int width, int height, bool perspective, double distanceFactor = 2.2)
{
  const auto lo = vol.BoundsMin(), hi = vol.BoundsMax();
  const ov::Vec3 c{ 0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2]) };
  const double diag = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) +
    (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2]));
  const double az = azimuthDeg * M_PI / 180, el = elevationDeg * M_PI / 180;
  const double dist = distanceFactor * std::max(diag, 1e-300);
  const ov::Vec3 eye{ c[0] + dist * std::cos(el) * std::sin(az), c[1] + dist * std::sin(el),
    c[2] + dist * std::cos(el) * std::cos(az) };
  const double aspect = double(width) / height;
  const ov::Mat4 view = ov::LookAt(eye, c, { 0, 1, 0 });
  const double zn = std::max(dist - diag, dist * 1e-3), zf = dist + diag;
  const ov::Mat4 proj = perspective ? ov::Perspective(30.0, aspect, zn, zf)
                                    : ov::Orthographic(0.6 * diag, aspect, zn, zf);
  ov::Camera cam;
  cam.viewProjection = ov::Multiply(proj, view);
  cam.width = width;
  cam.height = height;
  return cam;
}

/// Orthographic camera looking down -z onto the box of `vol`; half the visible height is
/// `halfHeight` world units.
inline ov::Camera TopDown(const ov::Volume& vol, int w, int h, double halfHeight)
{
  const auto lo = vol.BoundsMin(), hi = vol.BoundsMax();
  const ov::Vec3 c{ 0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), hi[2] + 10 };
  ov::Camera cam;
  cam.viewProjection =
    ov::Multiply(ov::Orthographic(halfHeight, double(w) / h, 1, 30 + hi[2] - lo[2]),
      ov::LookAt(c, { c[0], c[1], lo[2] }, { 0, 1, 0 }));
  cam.width = w;
  cam.height = h;
  return cam;
}

/// Largest absolute difference of any channel of any pixel.
inline double MaxDifference(const ov::Image& a, const ov::Image& b)
{
  double m = 0;
  for (std::size_t i = 0; i < a.rgba.size() && i < b.rgba.size(); ++i)
  {
    m = std::max(m, double(std::fabs(a.rgba[i] - b.rgba[i])));
  }
  return m;
}

/// Largest opacity in the image.
inline double MaxAlpha(const ov::Image& img)
{
  double m = 0;
  for (std::size_t p = 3; p < img.rgba.size(); p += 4)
  {
    m = std::max(m, double(img.rgba[p]));
  }
  return m;
}

} // namespace ovtest
