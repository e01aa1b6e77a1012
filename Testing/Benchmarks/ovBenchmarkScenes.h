// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file ovBenchmarkScenes.h
 * @brief The kernel benchmark's scenes, also used by the default-scene renderer.
 *
 * Scalar scenes come as float32 (values in [0, 1]) or as an integer type scaled to its range
 * (uint8: 0..255, with the transfer function scaled alike), so 512^3 and 1024^3 uint8 volumes
 * can be measured. Generation is parallel and separable (per-axis tables), so a 1024^3 volume
 * takes seconds, not minutes.
 */
#pragma once

#include "ovParallel.h"
#include "ovTestScenes.h"

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace ovbench
{

struct BenchScene
{
  std::string name;
  ovtest::OwnedVolume vol;
  ov::TransferFunction tf;
  bool packed = false;
};

/// Scale of a scalar type: values in [0, 1] are stored as round(v * scale) (1 for floats).
inline double TypeScale(ov::VoxelType t)
{
  switch (t)
  {
    case ov::VoxelType::UInt8:
      return 255;
    case ov::VoxelType::UInt16:
      return 65535;
    case ov::VoxelType::Int16:
      return 32767;
    case ov::VoxelType::Int8:
      return 127;
    case ov::VoxelType::Int32:
      return 2147483647.0;
    default:
      return 1;
  }
}

/// A volume of n^3 values of `type`, value(i, j, k) in [0, 1] (or an RGBA word when packed),
/// filled in parallel one z-slice per task.
template <typename Fn>
ovtest::OwnedVolume Generate(std::int64_t n, ov::VoxelType type, ov::Centering centering, Fn value)
{
  ovtest::OwnedVolume v;
  v.view.dims = { n, n, n };
  v.view.type = type;
  v.view.centering = centering;
  v.bytes.resize(std::size_t(n * n * n) * ov::VoxelSize(type));
  v.view.data = v.bytes.data();
  const double scale = TypeScale(type);
  const bool integer =
    !ov::IsPackedRGBA(type) && type != ov::VoxelType::Float32 && type != ov::VoxelType::Float64;
  ov::ParallelFor(n, 0,
    [&](std::int64_t k)
    {
      for (std::int64_t j = 0; j < n; ++j)
      {
        for (std::int64_t i = 0; i < n; ++i)
        {
          const double x = value(i, j, k);
          v.Set(i, j, k, integer ? std::round(x * scale) : x);
        }
      }
    });
  return v;
}

/// `count` Gaussian blobs of radius `radius` (index units), separable: exp(-r^2) is the product
/// of one table per axis.
struct BlobField
{
  std::vector<std::vector<double>> ex, ey, ez;

  BlobField(std::int64_t n, int count, double radius, unsigned seed)
  {
    std::mt19937 rng(seed);
    for (int b = 0; b < count; ++b)
    {
      std::array<double, 3> c;
      for (int a = 0; a < 3; ++a)
      {
        c[a] = std::uniform_real_distribution<double>(radius, double(n) - radius)(rng);
      }
      auto table = [&](double centre)
      {
        std::vector<double> t(static_cast<std::size_t>(n));
        for (std::int64_t i = 0; i < n; ++i)
        {
          t[i] = std::exp(-(i - centre) * (i - centre) / (radius * radius));
        }
        return t;
      };
      this->ex.push_back(table(c[0]));
      this->ey.push_back(table(c[1]));
      this->ez.push_back(table(c[2]));
    }
  }
  double operator()(std::int64_t i, std::int64_t j, std::int64_t k) const
  {
    double v = 0;
    for (std::size_t b = 0; b < this->ex.size(); ++b)
    {
      v = std::max(v, this->ex[b][i] * this->ey[b][j] * this->ez[b][k]);
    }
    return v;
  }
};

/// A transfer function over the stored range of `type` for values in [lo, hi] of [0, 1].
inline ov::TransferFunction ScaledNodes(
  std::vector<ov::TransferFunction::Node> nodes, ov::VoxelType type, int resolution)
{
  const double scale = TypeScale(type);
  for (auto& node : nodes)
  {
    node[0] *= scale;
  }
  return ov::TransferFunction::FromNodes(nodes, resolution, 1.0);
}

/// ~1 % of the cells visible: a dozen small blobs.
inline BenchScene SparseBlobs(std::int64_t n, ov::VoxelType type = ov::VoxelType::Float32)
{
  BenchScene s;
  s.name = "sparse blobs";
  const BlobField blobs(n, 12, 0.055 * double(n), 7);
  s.vol = Generate(n, type, ov::Centering::Point, blobs);
  // As ovtest::RampTF(0, 1, 0.5, 0.3): transparent below half the peak.
  s.tf = ScaledNodes({ { 0, 0.1, 0.2, 0.9, 0.0 }, { 0.5, 0.2, 0.5, 1.0, 0.0 },
                       { 0.75, 1.0, 0.8, 0.2, 0.15 }, { 1, 1.0, 0.2, 0.1, 0.3 } },
    type, 1024);
  return s;
}

/// ~10 % of the cells visible: a thick spherical shell.
inline BenchScene Shell(std::int64_t n, ov::VoxelType type = ov::VoxelType::Float32)
{
  BenchScene s;
  s.name = "shell";
  const double c = 0.5 * double(n - 1), r = 0.38 * double(n), w = 0.022 * double(n);
  s.vol = Generate(n, type, ov::Centering::Point,
    [=](std::int64_t i, std::int64_t j, std::int64_t k)
    {
      const double dr = std::sqrt((i - c) * (i - c) + (j - c) * (j - c) + (k - c) * (k - c)) - r;
      return std::exp(-dr * dr / (w * w));
    });
  // As ovtest::RampTF(0, 1, 0.3, 0.1).
  s.tf = ScaledNodes({ { 0, 0.1, 0.2, 0.9, 0.0 }, { 0.3, 0.2, 0.5, 1.0, 0.0 },
                       { 0.65, 1.0, 0.8, 0.2, 0.05 }, { 1, 1.0, 0.2, 0.1, 0.1 } },
    type, 1024);
  return s;
}

/// 100 % of the cells visible: a smooth field with a little opacity everywhere (the sum of sines
/// of ovtest::SmoothField, as a product of per-axis tables).
inline BenchScene Dense(std::int64_t n, ov::VoxelType type = ov::VoxelType::Float32)
{
  BenchScene s;
  s.name = "dense";
  std::vector<double> sx(n), cy(n), sz(n);
  const double m = double(std::max<std::int64_t>(n - 1, 1));
  for (std::int64_t i = 0; i < n; ++i)
  {
    sx[i] = std::sin(5.1 * (i / m) + 1.3);
    cy[i] = std::cos(4.3 * (i / m) - 0.7);
    sz[i] = std::sin(3.7 * (i / m) + 2.1);
  }
  s.vol = Generate(n, type, ov::Centering::Point,
    [&](std::int64_t i, std::int64_t j, std::int64_t k)
    { return 0.5 + 0.5 * (sx[i] * cy[j] * sz[k]); });
  s.tf = ScaledNodes(
    { { 0, 0.1, 0.2, 0.8, 0.002 }, { 0.5, 0.3, 0.9, 0.4, 0.01 }, { 1, 1.0, 0.3, 0.1, 0.05 } }, type,
    1024);
  return s;
}

/// Packed RGBA voxels in the seed's style: a terrain of opaque voxels under a translucent cloud.
inline BenchScene Voxels(std::int64_t n)
{
  BenchScene s;
  s.name = "rgba voxels";
  s.packed = true;
  const BlobField cloud(n, 6, 0.08 * double(n), 3);
  s.vol = Generate(n, ov::VoxelType::RGBA32, ov::Centering::Cell,
    [&](std::int64_t i, std::int64_t j, std::int64_t k)
    {
      const double x = double(i) / n, z = double(k) / n;
      const double h = 0.15 + 0.08 * std::sin(9 * x) * std::cos(7 * z);
      if (double(j) / n < h)
      {
        return double(
          ov::PackRGBA(std::uint8_t(60 + 120 * x), std::uint8_t(140 + 80 * z), 60, 255));
      }
      const double c = cloud(i, j, k);
      return c > 0.5 ? double(ov::PackRGBA(240, 240, 255, std::uint8_t(40 * c))) : 0.0;
    });
  return s;
}

} // namespace ovbench
