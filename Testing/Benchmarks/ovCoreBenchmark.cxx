// SPDX-License-Identifier: BSD-3-Clause
// Kernel micro-benchmark (not a test): frame time, throughput and octree costs per scene.
// Usage: ovCoreBenchmark [--size N] [--image W] [--frames F] [--threads T]
//                        [--scenes blobs,shell,dense,voxels] [--type float32|uint8|uint16]
//                        [--sample-distance D] [--edits E] [--precision auto|reference]
//                        [--leaf L]
#include "ovBenchmarkScenes.h"

#include "ovFastPath.h"
#include "ovOctree.h"
#include "ovParallel.h"
#include "ovRenderer.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <time.h>

namespace
{

using Clock = std::chrono::steady_clock;

double Ms(Clock::time_point a, Clock::time_point b)
{
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// CPU time of the whole process (all threads), in ms: on a shared machine it counts only what
// this process ran, where wall time also counts the other jobs.
double CpuMs()
{
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return 1e3 * double(ts.tv_sec) + 1e-6 * double(ts.tv_nsec);
}

double Median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

ov::VoxelType ParseType(const std::string& s)
{
  if (s == "uint8")
    return ov::VoxelType::UInt8;
  if (s == "uint16")
    return ov::VoxelType::UInt16;
  if (s == "int16")
    return ov::VoxelType::Int16;
  if (s == "float64")
    return ov::VoxelType::Float64;
  return ov::VoxelType::Float32;
}

} // namespace

int main(int argc, char** argv)
{
  std::int64_t n = 256;
  int image = 512, frames = 5, threads = 0, edits = 20000, leaf = -1;
  double sampleDistance = 1.0;
  std::string scenes = "blobs,shell,dense,voxels", typeName = "float32", precision = "auto";
  for (int i = 1; i + 1 < argc; i += 2)
  {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--size")
      n = std::atoll(v.c_str());
    else if (k == "--image")
      image = std::atoi(v.c_str());
    else if (k == "--frames")
      frames = std::max(1, std::atoi(v.c_str()));
    else if (k == "--threads")
      threads = std::atoi(v.c_str());
    else if (k == "--scenes")
      scenes = v;
    else if (k == "--type")
      typeName = v;
    else if (k == "--sample-distance")
      sampleDistance = std::atof(v.c_str());
    else if (k == "--edits")
      edits = std::atoi(v.c_str());
    else if (k == "--precision")
      precision = v;
    else if (k == "--leaf")
      leaf = std::atoi(v.c_str());
    else
    {
      std::fprintf(stderr, "unknown option %s\n", k.c_str());
      return 2;
    }
  }
  const ov::VoxelType type = ParseType(typeName);
  const int cores = ov::ResolveThreadCount(threads);
  std::printf("Kernel benchmark: %lld^3 %s point scalars (rgba voxels: packed uint32 cells), "
              "%dx%d image, perspective orbit, sample distance %g voxel, %d threads, median of %d "
              "frames, SIMD target %s\n\n",
    static_cast<long long>(n), ov::VoxelTypeName(type), image, image, sampleDistance, cores, frames,
    ov::FastPathTarget());
  std::printf(
    "| scene | non-empty cells | ms/frame | CPU ms/frame | Mrays/s | Msamples/s | ns/sample/core "
    "| octree build ms | build ns/voxel | TF re-derive ms | re-derive / frame "
    "| voxel update ns | octree memory |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  const char* names[] = { "blobs", "shell", "dense", "voxels" };
  for (int which = 0; which < 4; ++which)
  {
    if (("," + scenes + ",").find(std::string(",") + names[which] + ",") == std::string::npos)
    {
      continue;
    }
    ovbench::BenchScene s = which == 0 ? ovbench::SparseBlobs(n, type)
      : which == 1                     ? ovbench::Shell(n, type)
      : which == 2                     ? ovbench::Dense(n, type)
                                       : ovbench::Voxels(n);
    const ov::TransferFunction* tf = s.packed ? nullptr : &s.tf;
    ov::Octree tree;
    std::vector<double> build;
    for (int r = 0; r < 3; ++r)
    {
      tree = ov::Octree(); // a build from nothing, as after a data change
      const auto t0 = Clock::now();
      tree.Build(s.vol.view, tf, threads);
      build.push_back(Ms(t0, Clock::now()));
    }
    const double voxels = double(s.vol.view.NumberOfValues());
    double rederive = 0, revisited = 0, read = 0;
    if (!s.packed)
    {
      // A transfer-function edit: the opacity ramp moved a little (as a user drags a node).
      std::vector<ov::TransferFunction> edited;
      for (double shift : { 0.01, -0.01, 0.0 })
      {
        std::vector<float> op = s.tf.OpacityTable();
        const int m = int(op.size()), d = int(std::lround(shift * m));
        std::vector<float> moved(op.size());
        for (int e = 0; e < m; ++e)
        {
          moved[e] = op[std::clamp(e - d, 0, m - 1)];
        }
        ov::TransferFunction t;
        t.SetTables(s.tf.RangeMin(), s.tf.RangeMax(), s.tf.RGB(), moved, s.tf.UnitDistance());
        edited.push_back(t);
      }
      std::vector<double> times;
      for (const auto& t : edited)
      {
        const auto t0 = Clock::now();
        tree.Reclassify(s.vol.view, t, threads);
        times.push_back(Ms(t0, Clock::now()));
        revisited += double(tree.LastRevisitedBlocks()) / double(edited.size());
        read += double(tree.LastReadBlocks()) / double(edited.size());
      }
      rederive = Median(times);
    }
    // Single-voxel updates: write a value, update, restore, update (both timed).
    std::mt19937 rng(1);
    const auto e0 = Clock::now();
    for (int e = 0; e < edits; ++e)
    {
      const std::int64_t i = rng() % n, j = rng() % n, k = rng() % n;
      const double old = ov::ValueAt(s.vol.view, i, j, k);
      s.vol.Set(i, j, k, s.packed ? double(ov::PackRGBA(1, 2, 3, 255)) : s.tf.RangeMax());
      tree.UpdateVoxel(s.vol.view, tf, i, j, k);
      s.vol.Set(i, j, k, old);
      tree.UpdateVoxel(s.vol.view, tf, i, j, k);
    }
    const double updateNs = edits > 0 ? Ms(e0, Clock::now()) * 1e6 / (2.0 * edits) : 0.0;

    ov::RenderSettings rs;
    rs.numberOfThreads = threads;
    rs.sampleDistance = sampleDistance;
    rs.precision = precision == "reference" ? ov::Precision::Reference : ov::Precision::Auto;
    rs.leafLevel = leaf;
    std::vector<double> times, cpu;
    ov::FrameStats stats;
    ov::Image img;
    for (int f = 0; f < frames; ++f)
    {
      const ov::Camera cam =
        ovtest::OrbitCamera(s.vol.view, 30.0 + 7 * f, 20.0, image, image, true, 1.6);
      const auto t0 = Clock::now();
      const double c0 = CpuMs();
      stats = ov::Render(s.vol.view, tree, tf, cam, rs, img);
      cpu.push_back(CpuMs() - c0);
      times.push_back(Ms(t0, Clock::now()));
    }
    const double ms = Median(times);
    const double cpuMs = Median(cpu);
    const double nsPerSample = stats.samples > 0 ? cpuMs * 1e6 / double(stats.samples) : 0.0;
    char rederiveText[64] = "n/a", ratioText[64] = "n/a";
    if (!s.packed)
    {
      // The share of level-1 cells (2^3 cells) revisited and read from the voxels, per edit.
      const double blocks = voxels / 8;
      std::snprintf(rederiveText, sizeof(rederiveText), "%.1f (%.1f %% revisited, %.1f %% read)",
        rederive, 100.0 * revisited / blocks, 100.0 * read / blocks);
      std::snprintf(ratioText, sizeof(ratioText), "%.1f %%", 100.0 * rederive / ms);
    }
    std::printf(
      "| %s%s | %.2f %% | %.1f | %.1f | %.2f | %.1f | %.1f | %.1f | %.2f | %s | %s | %.0f | %.2f "
      "%% of 4-byte voxels |\n",
      s.name.c_str(), stats.fastPath ? "" : " (reference path)",
      100.0 * double(tree.NumberOfNonEmptyCells()) / voxels, ms, cpuMs,
      double(stats.raysCast) / (ms * 1e3), double(stats.samples) / (ms * 1e3), nsPerSample,
      Median(build), Median(build) * 1e6 / voxels, rederiveText, ratioText, updateNs,
      100.0 * double(tree.MemoryBytes()) / (4.0 * voxels));
    std::fflush(stdout);
  }
  return 0;
}
