// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file ovFuzzCase.h
 * @brief One fuzz input, decoded and checked: bytes -> volume shape, spacing, origin, voxel
 * type and raw voxel bytes, transfer function (nodes or raw tables), camera (or a raw matrix),
 * opaque depth, settings (mode, step, thresholds, shading, gradient opacity, a clip plane,
 * cropping); a tiny image rendered with the octree on and off; the invariants: every value
 * finite and in [0,1], premultiplied colour <= alpha, depth in [0,1], octree on == off bit for
 * bit. Shared by the libFuzzer target (ovFuzzRender.cxx) and the stress suite, which replays
 * the checked-in corpus and every input that once failed (Testing/Fuzz/corpus/).
 *
 * Work per input is bounded (<= 10^3 voxels, <= 12x12 pixels, <= ~4k samples per ray): the
 * decoder keeps spacing anisotropy <= 1:1000 and the step >= 1/4096 of the box diagonal.
 */
#pragma once

#include "ovCamera.h"
#include "ovOctree.h"
#include "ovRenderer.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace ovfuzz
{

// Reads the input front to back; past its end every read gives zeros.
class Bytes
{
public:
  Bytes(const std::uint8_t* d, std::size_t n)
    : Data(d)
    , Size(n)
  {
  }
  std::uint8_t U8() { return this->Pos < this->Size ? this->Data[this->Pos++] : 0; }
  std::uint16_t U16() { return std::uint16_t(this->U8() | this->U8() << 8); }
  double F64()
  {
    std::uint64_t bits = 0;
    for (int i = 0; i < 8; ++i)
    {
      bits |= std::uint64_t(this->U8()) << (8 * i);
    }
    double v;
    std::memcpy(&v, &bits, 8);
    return v;
  }
  float F32()
  {
    std::uint32_t bits = 0;
    for (int i = 0; i < 4; ++i)
    {
      bits |= std::uint32_t(this->U8()) << (8 * i);
    }
    float v;
    std::memcpy(&v, &bits, 4);
    return v;
  }
  double Unit() { return this->U8() / 255.0; }
  // A magnitude 10^e, e in [lo, hi], with a mantissa in [1, 2).
  double Magnitude(int lo, int hi)
  {
    const int e = lo + int(this->U8() % std::uint8_t(hi - lo + 1));
    return std::pow(10.0, e) * (1.0 + this->Unit());
  }
  void Take(std::uint8_t* out, std::size_t n)
  {
    for (std::size_t i = 0; i < n; ++i)
    {
      out[i] = this->U8();
    }
  }

private:
  const std::uint8_t* Data;
  std::size_t Size;
  std::size_t Pos = 0;
};

inline std::string Fail(const char* what, std::size_t pixel, const float* rgba, float depth)
{
  char buf[256];
  std::snprintf(buf, sizeof(buf), "%s at pixel %zu: rgba %.9g %.9g %.9g %.9g depth %.9g", what,
    pixel, rgba[0], rgba[1], rgba[2], rgba[3], depth);
  return buf;
}

inline std::string CheckImage(const ov::Image& img)
{
  for (std::size_t p = 0; 4 * p < img.rgba.size(); ++p)
  {
    const float* c = &img.rgba[4 * p];
    for (int q = 0; q < 4; ++q)
    {
      if (!std::isfinite(c[q]) || c[q] < 0.f || c[q] > 1.f)
      {
        return Fail("value not finite or outside [0,1]", p, c, img.depth[p]);
      }
      if (q < 3 && c[q] > c[3])
      {
        return Fail("premultiplied colour above alpha", p, c, img.depth[p]);
      }
    }
    if (!std::isfinite(img.depth[p]) || img.depth[p] < 0.f || img.depth[p] > 1.f)
    {
      return Fail("depth not finite or outside [0,1]", p, c, img.depth[p]);
    }
  }
  return std::string();
}

/// Decodes one input, renders it with the octree on and off and checks the invariants; returns
/// what broke, or an empty string.
inline std::string RunCase(const std::uint8_t* input, std::size_t size)
{
  Bytes in(input, size);

  // Shape, type, placement.
  ov::Volume vol;
  for (auto& d : vol.dims)
  {
    d = 1 + in.U8() % 10;
  }
  vol.type = ov::VoxelType(in.U8() % 9);
  vol.centering =
    ov::IsPackedRGBA(vol.type) || in.U8() % 2 ? ov::Centering::Cell : ov::Centering::Point;
  const double scale = in.Magnitude(-6, 6);
  for (int a = 0; a < 3; ++a)
  {
    vol.spacing[a] = scale * in.Magnitude(0, 3) / 10.0; // anisotropy <= 1:1000
    const int e = in.U8() % 9;                          // |origin| up to ~1e8 spacings
    vol.origin[a] = (int(in.U8()) - 128) * std::pow(10.0, e) * vol.spacing[a];
  }
  std::vector<std::uint8_t> voxels(std::size_t(vol.NumberOfValues()) * ov::VoxelSize(vol.type));
  in.Take(voxels.data(), voxels.size());
  vol.data = voxels.data();

  // Transfer function: nodes (scalars raw or small), or raw tables.
  ov::TransferFunction tf;
  const int tfKind = in.U8() % 4;
  const double unit = in.Magnitude(-8, 8) * vol.spacing[0];
  if (tfKind == 3)
  {
    const int n = 1 + in.U8() % 16;
    std::vector<float> rgb(3 * std::size_t(n)), op(n);
    for (auto& v : rgb)
    {
      v = in.U8() % 8 == 0 ? in.F32() : float(in.Unit());
    }
    for (auto& v : op)
    {
      v = in.U8() % 8 == 0 ? in.F32() : float(in.Unit());
    }
    double lo = in.F64(), hi = in.F64();
    if (!std::isfinite(lo) || !std::isfinite(hi))
    {
      lo = 0;
      hi = 1;
    }
    tf.SetTables(std::min(lo, hi), std::max(lo, hi), rgb, op, unit);
  }
  else
  {
    std::vector<ov::TransferFunction::Node> nodes(1 + in.U8() % 6);
    for (auto& nd : nodes)
    {
      double s = tfKind == 0 ? in.F64() : (int(in.U8()) - 64) * std::pow(4.0, in.U8() % 16);
      nd = { std::isfinite(s) ? s : 0.0, in.Unit(), in.Unit(), in.Unit(),
        in.U8() % 4 == 0 ? 1.0 : in.Unit() * in.Unit() };
    }
    std::sort(nodes.begin(), nodes.end(), [](const auto& a, const auto& b) { return a[0] < b[0]; });
    tf = ov::TransferFunction::FromNodes(nodes, 2 + in.U16() % 2048, unit);
  }

  // Camera: around the box, inside it, far away, or a raw matrix.
  ov::Camera cam;
  cam.width = 1 + in.U8() % 12;
  cam.height = 1 + in.U8() % 12;
  const auto lo = vol.BoundsMin(), hi = vol.BoundsMax();
  ov::Vec3 c;
  double diag = 0;
  for (int a = 0; a < 3; ++a)
  {
    c[a] = 0.5 * (lo[a] + hi[a]) + (in.Unit() - 0.5) * (hi[a] - lo[a]);
    diag += (hi[a] - lo[a]) * (hi[a] - lo[a]);
  }
  diag = std::max(std::sqrt(diag), vol.spacing[0]);
  const int camKind = in.U8() % 16;
  if (camKind == 0)
  {
    for (auto& m : cam.viewProjection)
    {
      m = in.F64();
    }
  }
  else
  {
    ov::Vec3 d{ in.Unit() - 0.5, in.Unit() - 0.5, in.Unit() - 0.5 };
    const int axis = in.U8() % 4; // 3: oblique
    if (axis < 3)
    {
      d = { 0, 0, 0 };
      d[axis] = in.U8() % 2 ? 1 : -1;
    }
    double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!(n > 0))
    {
      d = { 0, 0, 1 };
      n = 1;
    }
    const double distances[] = { 0, 0.1, 0.5, 1, 2, 5, 1e3, 1e6 };
    const double dist = distances[in.U8() % 8] * diag;
    const ov::Vec3 eye{ c[0] + dist * d[0] / n, c[1] + dist * d[1] / n, c[2] + dist * d[2] / n };
    const ov::Vec3 target{ eye[0] - d[0] / n, eye[1] - d[1] / n, eye[2] - d[2] / n };
    const ov::Vec3 up = std::fabs(d[1] / n) > 0.9 ? ov::Vec3{ 1, 0, 0 } : ov::Vec3{ 0, 1, 0 };
    const double zNear = std::max(dist - diag, 1e-3 * diag) * (in.U8() % 4 == 0 ? in.Unit() : 1);
    const double zFar = dist + 2 * diag;
    const double aspect = double(cam.width) / cam.height;
    const ov::Mat4 proj = in.U8() % 2
      ? ov::Perspective(dist > 2 * diag ? std::atan(diag / dist) * 360 / M_PI : 1 + 120 * in.Unit(),
          aspect, std::max(zNear, 1e-9 * diag), zFar)
      : ov::Orthographic(diag * (0.05 + in.Unit()), aspect, zNear, zFar);
    cam.viewProjection = ov::Multiply(proj, ov::LookAt(eye, target, up));
  }
  std::vector<float> depth;
  if (in.U8() % 4 == 0)
  {
    depth.resize(std::size_t(cam.width) * cam.height);
    for (auto& z : depth)
    {
      z = in.U8() % 4 == 0 ? in.F32() : float(in.Unit());
    }
    cam.depthLimit = depth.data();
  }

  // Settings.
  ov::RenderSettings rs;
  rs.mode = ov::CompositingMode(in.U8() % 3);
  const double minSpacing = std::min({ vol.spacing[0], vol.spacing[1], vol.spacing[2] });
  rs.sampleDistance = std::max(minSpacing * std::ldexp(1.0, int(in.U8() % 12) - 6), diag / 4096);
  rs.earlyTerminationOpacity = in.U8() % 2 ? 1.0 : in.Unit();
  rs.firstHitOpacityThreshold = in.Unit();
  rs.voxelUnitDistance = in.Magnitude(-8, 8) * minSpacing;
  rs.interpolation = in.U8() % 2 ? ov::Interpolation::Linear : ov::Interpolation::Nearest;
  rs.leafLevel = int(in.U8() % 5) - 1;
  rs.numberOfThreads = 1;
  const std::uint8_t options = in.U8();
  if (options & 1)
  {
    rs.shading.enabled = true;
    rs.shading.ambient = float(in.Unit());
    rs.shading.diffuse = float(in.Unit());
    rs.shading.specular = float(in.Unit());
    rs.shading.specularPower = float(1 + 100 * in.Unit());
    ov::Light l;
    l.direction = { in.Unit() - 0.5, in.Unit() - 0.5, in.Unit() - 0.5 };
    l.intensity = float(2 * in.Unit());
    rs.shading.lights.push_back(l);
  }
  if (options & 2)
  {
    rs.gradientOpacity.enabled = true;
    rs.gradientOpacity.rangeMin = 0;
    rs.gradientOpacity.rangeMax = in.Magnitude(-6, 6);
    rs.gradientOpacity.table = { float(in.Unit()), float(in.Unit()), float(in.Unit()) };
  }
  if (options & 4)
  {
    ov::ClipPlane p;
    p.normal = { in.Unit() - 0.5, in.Unit() - 0.5, in.Unit() - 0.5 };
    p.offset = -(p.normal[0] * c[0] + p.normal[1] * c[1] + p.normal[2] * c[2]);
    rs.clipPlanes.push_back(p);
  }
  if (options & 8)
  {
    rs.cropping.enabled = true;
    for (int q = 0; q < 6; ++q)
    {
      const int a = q / 2;
      rs.cropping.planes[q] = lo[a] + in.Unit() * (hi[a] - lo[a]);
    }
    rs.cropping.flags = int(in.U16()) | int(in.U8() & 7) << 16 | 1 << 13;
  }

  ov::Octree tree;
  const bool packed = ov::IsPackedRGBA(vol.type);
  if (!tree.Build(vol, packed ? nullptr : &tf, 1))
  {
    return std::string();
  }
  ov::Image on, off;
  rs.useOctree = true;
  ov::Render(vol, tree, packed ? nullptr : &tf, cam, rs, on);
  const std::string bad = CheckImage(on);
  if (!bad.empty())
  {
    return bad;
  }
  rs.useOctree = false;
  ov::Render(vol, tree, packed ? nullptr : &tf, cam, rs, off);
  if (on.rgba != off.rgba || on.depth != off.depth)
  {
    return "octree on and off differ";
  }
  return std::string();
}

} // namespace ovfuzz
