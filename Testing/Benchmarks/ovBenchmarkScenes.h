// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file ovBenchmarkScenes.h
 * @brief The kernel benchmark's scenes, also used by the default-scene renderer.
 */
#pragma once

#include "ovTestScenes.h"

#include <string>

namespace ovbench
{

struct BenchScene
{
  std::string name;
  ovtest::OwnedVolume vol;
  ov::TransferFunction tf;
  bool packed = false;
};

/// ~1 % of the cells visible: a dozen small blobs.
inline BenchScene SparseBlobs(std::int64_t n)
{
  const std::array<std::int64_t, 3> d{ n, n, n };
  BenchScene s;
  s.name = "sparse blobs";
  s.vol = ovtest::MakeVolume(
    d, ov::VoxelType::Float32, ov::Centering::Point, ovtest::Blobs(d, 12, 0.055 * double(n), 7));
  s.tf = ovtest::RampTF(0, 1, 0.5, 0.3, 1.0);
  return s;
}

/// ~10 % of the cells visible: a thick spherical shell.
inline BenchScene Shell(std::int64_t n)
{
  const std::array<std::int64_t, 3> d{ n, n, n };
  BenchScene s;
  s.name = "shell";
  const double c = 0.5 * double(n - 1), r = 0.38 * double(n), w = 0.022 * double(n);
  s.vol = ovtest::MakeVolume(d, ov::VoxelType::Float32, ov::Centering::Point,
    [=](std::int64_t i, std::int64_t j, std::int64_t k)
    {
      const double dr = std::sqrt((i - c) * (i - c) + (j - c) * (j - c) + (k - c) * (k - c)) - r;
      return std::exp(-dr * dr / (w * w));
    });
  s.tf = ovtest::RampTF(0, 1, 0.3, 0.1, 1.0);
  return s;
}

/// 100 % of the cells visible: a smooth field with a little opacity everywhere.
inline BenchScene Dense(std::int64_t n)
{
  const std::array<std::int64_t, 3> d{ n, n, n };
  BenchScene s;
  s.name = "dense";
  s.vol =
    ovtest::MakeVolume(d, ov::VoxelType::Float32, ov::Centering::Point, ovtest::SmoothField(d));
  s.tf = ov::TransferFunction::FromNodes(
    { { 0, 0.1, 0.2, 0.8, 0.002 }, { 0.5, 0.3, 0.9, 0.4, 0.01 }, { 1, 1.0, 0.3, 0.1, 0.05 } }, 1024,
    1.0);
  return s;
}

/// Packed RGBA voxels in the seed's style: a terrain of opaque voxels under a translucent cloud.
inline BenchScene Voxels(std::int64_t n)
{
  const std::array<std::int64_t, 3> d{ n, n, n };
  BenchScene s;
  s.name = "rgba voxels";
  s.packed = true;
  auto cloud = ovtest::Blobs(d, 6, 0.08 * double(n), 3);
  s.vol = ovtest::MakeVolume(d, ov::VoxelType::RGBA32, ov::Centering::Cell,
    [=](std::int64_t i, std::int64_t j, std::int64_t k)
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
