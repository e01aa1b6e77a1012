// SPDX-License-Identifier: BSD-3-Clause
// Renders one of the benchmark scenes with the kernel alone and writes a PNG; prints the times.
// Usage: ovRenderScene [--scene blobs|shell|dense|voxels] [--size N] [--image W]
//                      [--mode ftb|btf|firsthit] [--threads T] [--out file.png]
#include "ovBenchmarkScenes.h"

#include "ovOctree.h"
#include "ovParallel.h"
#include "ovRenderer.h"

#include <png.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace
{

// Composites the premultiplied image over a dark vertical gradient and writes an 8-bit RGB PNG
// (flipped: the kernel's row 0 is the bottom).
bool WritePNG(const ov::Image& img, const std::string& path)
{
  FILE* fp = std::fopen(path.c_str(), "wb");
  if (!fp)
  {
    return false;
  }
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png)))
  {
    png_destroy_write_struct(&png, &info);
    std::fclose(fp);
    return false;
  }
  png_init_io(png, fp);
  png_set_IHDR(png, info, png_uint_32(img.width), png_uint_32(img.height), 8, PNG_COLOR_TYPE_RGB,
    PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  std::vector<png_byte> row(3 * std::size_t(img.width));
  for (int y = img.height - 1; y >= 0; --y)
  {
    const double g = 0.08 + 0.12 * double(y) / std::max(img.height - 1, 1);
    const double bg[3] = { g, g, g * 1.3 };
    for (int x = 0; x < img.width; ++x)
    {
      const float* p = &img.rgba[4 * (std::size_t(y) * img.width + x)];
      for (int c = 0; c < 3; ++c)
      {
        const double v = p[c] + (1.0 - p[3]) * bg[c];
        row[3 * std::size_t(x) + c] = png_byte(std::lround(255 * std::clamp(v, 0.0, 1.0)));
      }
    }
    png_write_row(png, row.data());
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(fp);
  return true;
}

} // namespace

int main(int argc, char** argv)
{
  std::string scene = "blobs", mode = "ftb", out = "octreevolume.png";
  std::int64_t n = 256;
  int image = 512, threads = 0;
  for (int i = 1; i + 1 < argc; i += 2)
  {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--scene")
      scene = v;
    else if (k == "--size")
      n = std::atoll(v.c_str());
    else if (k == "--image")
      image = std::atoi(v.c_str());
    else if (k == "--mode")
      mode = v;
    else if (k == "--threads")
      threads = std::atoi(v.c_str());
    else if (k == "--out")
      out = v;
    else
    {
      std::fprintf(stderr, "unknown option %s\n", k.c_str());
      return 2;
    }
  }
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  ovbench::BenchScene s = scene == "shell" ? ovbench::Shell(n)
    : scene == "dense"                     ? ovbench::Dense(n)
    : scene == "voxels"                    ? ovbench::Voxels(n)
                                           : ovbench::SparseBlobs(n);
  const auto t1 = Clock::now();
  const ov::TransferFunction* tf = s.packed ? nullptr : &s.tf;
  ov::Octree tree;
  if (!tree.Build(s.vol.view, tf, threads))
  {
    std::fprintf(stderr, "octree build failed\n");
    return 1;
  }
  const auto t2 = Clock::now();
  ov::RenderSettings rs;
  rs.numberOfThreads = threads;
  rs.mode = mode == "btf" ? ov::CompositingMode::BackToFront
    : mode == "firsthit"  ? ov::CompositingMode::FirstHit
                          : ov::CompositingMode::FrontToBack;
  rs.firstHitOpacityThreshold = s.packed ? 0.5 : 0.1;
  const ov::Camera cam = ovtest::OrbitCamera(s.vol.view, 35, 25, image, image, true, 1.6);
  ov::Image img;
  const ov::FrameStats st = ov::Render(s.vol.view, tree, tf, cam, rs, img);
  const auto t3 = Clock::now();
  if (!st.error.empty())
  {
    std::fprintf(stderr, "render failed: %s\n", st.error.c_str());
    return 1;
  }
  if (!WritePNG(img, out))
  {
    std::fprintf(stderr, "cannot write %s\n", out.c_str());
    return 1;
  }
  auto ms = [](Clock::time_point a, Clock::time_point b)
  { return std::chrono::duration<double, std::milli>(b - a).count(); };
  std::printf("scene '%s' %lld^3, %dx%d, mode %s, %d threads\n", s.name.c_str(),
    static_cast<long long>(n), image, image, mode.c_str(), ov::ResolveThreadCount(threads));
  std::printf("  scene generation %.0f ms, octree build %.1f ms, render %.1f ms "
              "(%llu rays, %llu samples)\n",
    ms(t0, t1), ms(t1, t2), ms(t2, t3), static_cast<unsigned long long>(st.raysCast),
    static_cast<unsigned long long>(st.samples));
  std::printf("  wrote %s\n", out.c_str());
  return 0;
}
