// SPDX-License-Identifier: BSD-3-Clause
// Kernel micro-benchmark (not a test): frame time, throughput and octree costs per scene.
// Usage: ovCoreBenchmark [--size N] [--image W] [--frames F] [--threads T]
#include "ovBenchmarkScenes.h"

#include "ovOctree.h"
#include "ovParallel.h"
#include "ovRenderer.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>

namespace
{

using Clock = std::chrono::steady_clock;

double Ms(Clock::time_point a, Clock::time_point b)
{
  return std::chrono::duration<double, std::milli>(b - a).count();
}

double Median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

} // namespace

int main(int argc, char** argv)
{
  std::int64_t n = 256;
  int image = 512, frames = 5, threads = 0;
  for (int i = 1; i + 1 < argc; i += 2)
  {
    if (!std::strcmp(argv[i], "--size"))
      n = std::atoll(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--image"))
      image = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--frames"))
      frames = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--threads"))
      threads = std::atoi(argv[i + 1]);
  }
  std::printf("Kernel benchmark: %lld^3 float32 point scalars (rgba voxels: packed uint32 cells), "
              "%dx%d image, perspective orbit, sample distance 1 voxel, %d threads, median of %d "
              "frames\n\n",
    static_cast<long long>(n), image, image, ov::ResolveThreadCount(threads), frames);
  std::printf("| scene | non-empty cells | ms/frame | Mrays/s | Msamples/s | octree build ms "
              "| build ns/voxel | TF re-derive ms | voxel update ns | octree memory |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (int which = 0; which < 4; ++which)
  {
    ovbench::BenchScene s = which == 0 ? ovbench::SparseBlobs(n)
      : which == 1                     ? ovbench::Shell(n)
      : which == 2                     ? ovbench::Dense(n)
                                       : ovbench::Voxels(n);
    const ov::TransferFunction* tf = s.packed ? nullptr : &s.tf;
    ov::Octree tree;
    std::vector<double> build;
    for (int r = 0; r < 3; ++r)
    {
      const auto t0 = Clock::now();
      tree.Build(s.vol.view, tf, threads);
      build.push_back(Ms(t0, Clock::now()));
    }
    const double voxels = double(s.vol.view.NumberOfValues());
    double rederive = 0;
    if (!s.packed)
    {
      std::vector<double> times;
      for (int r = 0; r < 3; ++r)
      {
        const auto t0 = Clock::now();
        tree.Reclassify(s.vol.view, s.tf, threads);
        times.push_back(Ms(t0, Clock::now()));
      }
      rederive = Median(times);
    }
    // Single-voxel updates: write a value, update, restore, update (both timed).
    std::mt19937 rng(1);
    const int edits = 20000;
    const auto e0 = Clock::now();
    for (int e = 0; e < edits; ++e)
    {
      const std::int64_t i = rng() % n, j = rng() % n, k = rng() % n;
      const double old = ov::ValueAt(s.vol.view, i, j, k);
      s.vol.Set(i, j, k, s.packed ? double(ov::PackRGBA(1, 2, 3, 255)) : 1.0);
      tree.UpdateVoxel(s.vol.view, tf, i, j, k);
      s.vol.Set(i, j, k, old);
      tree.UpdateVoxel(s.vol.view, tf, i, j, k);
    }
    const double updateNs = Ms(e0, Clock::now()) * 1e6 / (2.0 * edits);

    ov::RenderSettings rs;
    rs.numberOfThreads = threads;
    rs.sampleDistance = 1.0;
    std::vector<double> times;
    ov::FrameStats stats;
    ov::Image img;
    for (int f = 0; f < frames; ++f)
    {
      const ov::Camera cam =
        ovtest::OrbitCamera(s.vol.view, 30.0 + 7 * f, 20.0, image, image, true, 1.6);
      const auto t0 = Clock::now();
      stats = ov::Render(s.vol.view, tree, tf, cam, rs, img);
      times.push_back(Ms(t0, Clock::now()));
    }
    const double ms = Median(times);
    std::printf("| %s | %.2f %% | %.1f | %.2f | %.1f | %.1f | %.2f | %s | %.0f | %.2f %% of 4-byte "
                "voxels |\n",
      s.name.c_str(), 100.0 * double(tree.NumberOfNonEmptyCells()) / voxels, ms,
      double(stats.raysCast) / (ms * 1e3), double(stats.samples) / (ms * 1e3), Median(build),
      Median(build) * 1e6 / voxels,
      s.packed ? "n/a" : (std::to_string(int(rederive * 10) / 10.0).substr(0, 5)).c_str(), updateNs,
      100.0 * double(tree.MemoryBytes()) / (4.0 * voxels));
    std::fflush(stdout);
  }
  return 0;
}
