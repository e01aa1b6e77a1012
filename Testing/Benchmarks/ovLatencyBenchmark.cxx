// SPDX-License-Identifier: BSD-3-Clause
// The mapper's work before the first ray and after an opacity edit, in the kernel alone (not a
// test): mapper_latency.py's scene (the ripple field, uint8, opacity from 150 up to 0.3 over
// 0..255, a 4096-entry table as the mapper makes it) through the calls vtkOctreeVolumeMapper's
// UpdateOctree makes: Octree::Build, StepField::Allocate and Ensure of the blocks the octree
// marks non-empty; then the three opacity edits (the opacity starts at 155, 160, 165):
// Octree::Reclassify and Ensure. Wall and process CPU time of each, best and median of the
// repeats, and a checksum of the results (non-empty cells, figures computed) so that two builds
// can be compared.
// Usage: ovLatencyBenchmark [--size N] [--threads T] [--repeat R] [--type uint8|uint16|float32]
//                           [--eager 1] (also the figures of every block, StepField::Build)
#include "ovBenchmarkScenes.h"

#include "ovOctree.h"
#include "ovParallel.h"
#include "ovStepField.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <time.h>
#include <vector>

namespace
{

using Clock = std::chrono::steady_clock;

double CpuMs()
{
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return 1e3 * double(ts.tv_sec) + 1e-6 * double(ts.tv_nsec);
}

struct Timer
{
  Clock::time_point t0 = Clock::now();
  double c0 = CpuMs();
  void Stop(double& wall, double& cpu)
  {
    wall = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    cpu = CpuMs() - c0;
  }
};

ov::TransferFunction Ramp(double start, double scale)
{
  // As mapper_latency.py: colour blue-green-orange, opacity 0 up to `start`, then to 0.3.
  std::vector<ov::TransferFunction::Node> nodes = { { 0, 0.1, 0.2, 0.9, 0.0 },
    { start, 0.2, 0.5, 0.7, 0.0 }, { 255, 1.0, 0.3, 0.1, 0.3 } };
  for (auto& n : nodes)
  {
    n[0] *= scale;
  }
  return ov::TransferFunction::FromNodes(nodes, 4096, 1.0);
}

struct Stat
{
  std::vector<double> wall, cpu;
  void Add(double w, double c)
  {
    wall.push_back(w);
    cpu.push_back(c);
  }
  static double Best(std::vector<double> v) { return *std::min_element(v.begin(), v.end()); }
  static double Median(std::vector<double> v)
  {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  }
};

} // namespace

int main(int argc, char** argv)
{
  std::int64_t n = 512;
  int threads = 2, repeat = 3, eager = 0;
  std::string type = "uint8";
  for (int a = 1; a + 1 < argc; a += 2)
  {
    const std::string k = argv[a];
    if (k == "--size")
      n = std::atoll(argv[a + 1]);
    else if (k == "--threads")
      threads = std::atoi(argv[a + 1]);
    else if (k == "--repeat")
      repeat = std::atoi(argv[a + 1]);
    else if (k == "--eager")
      eager = std::atoi(argv[a + 1]);
    else if (k == "--type")
      type = argv[a + 1];
  }
  const ov::VoxelType vt = type == "uint16" ? ov::VoxelType::UInt16
    : type == "float32"                     ? ov::VoxelType::Float32
                                            : ov::VoxelType::UInt8;
  // ovtest.ripple_field: ripples inside a ball, zero outside, in [0, 1] here.
  std::vector<double> xs(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i)
  {
    xs[std::size_t(i)] = n > 1 ? -1.0 + 2.0 * double(i) / double(n - 1) : 0.0;
  }
  const ovtest::OwnedVolume vol = ovbench::Generate(n, vt, ov::Centering::Point,
    [&](std::int64_t i, std::int64_t j, std::int64_t k)
    {
      const double x = xs[std::size_t(i)], y = xs[std::size_t(j)], z = xs[std::size_t(k)];
      const double r = std::sqrt(x * x + y * y + z * z);
      const double f = 0.5 + 0.5 * std::sin(9 * r) * std::cos(5 * x);
      return r < 1 ? std::clamp(f, 0.0, 1.0) : 0.0;
    });
  const double scale = vt == ov::VoxelType::Float32 ? 1.0 / 255.0 : ovbench::TypeScale(vt) / 255.0;
  const double voxels = double(n) * double(n) * double(n);
  std::printf("%lld^3 %s, %d threads, best / median of %d; load: ", static_cast<long long>(n),
    type.c_str(), threads, repeat);
  std::fflush(stdout);
  std::system("cat /proc/loadavg");

  Stat build, ensure, first;
  Stat edit[3], editEnsure[3];
  std::uint64_t nonEmpty = 0, revisited[3] = {}, read[3] = {}, editNonEmpty[3] = {};
  std::int64_t figures = 0, editFigures[3] = {};
  for (int r = 0; r < repeat; ++r)
  {
    ov::TransferFunction tf = Ramp(150, scale);
    ov::Octree tree;
    ov::StepField steps;
    auto need = [&](ov::StepField& s)
    {
      const int level = ov::StepField::Level;
      return s.Ensure(
        vol.view,
        [&tree, level](std::int64_t i, std::int64_t j, std::int64_t k)
        { return tree.Count(level, i, j, k) != 0; },
        threads);
    };
    double w, c, w2, c2;
    Timer t;
    tree.Build(vol.view, &tf, threads);
    t.Stop(w, c);
    build.Add(w, c);
    Timer t2;
    steps.Allocate(vol.view);
    figures = need(steps);
    t2.Stop(w2, c2);
    ensure.Add(w2, c2);
    first.Add(w + w2, c + c2);
    nonEmpty = tree.NumberOfNonEmptyCells();
    for (int e = 0; e < 3; ++e)
    {
      tf = Ramp(150 + 5 * (e + 1), scale);
      Timer te;
      tree.Reclassify(vol.view, tf, threads);
      te.Stop(w, c);
      edit[e].Add(w, c);
      revisited[e] = tree.LastRevisitedBlocks();
      read[e] = tree.LastReadBlocks();
      editNonEmpty[e] = tree.NumberOfNonEmptyCells();
      Timer te2;
      editFigures[e] = need(steps);
      te2.Stop(w, c);
      editEnsure[e].Add(w, c);
    }
  }
  auto line = [&](const char* what, const Stat& s, bool perVoxel)
  {
    std::printf("%-28s wall %8.1f / %8.1f ms  cpu %8.1f / %8.1f ms", what, Stat::Best(s.wall),
      Stat::Median(s.wall), Stat::Best(s.cpu), Stat::Median(s.cpu));
    if (perVoxel)
    {
      std::printf("  = %.2f ns/voxel wall (best)", 1e6 * Stat::Best(s.wall) / voxels);
    }
    std::printf("\n");
  };
  if (eager)
  {
    // For comparison: the figures of every block (StepField::Build).
    Stat all;
    for (int r = 0; r < repeat; ++r)
    {
      ov::StepField steps;
      double w, c;
      Timer t;
      steps.Build(vol.view, threads);
      t.Stop(w, c);
      all.Add(w, c);
    }
    line("step figures (all blocks)", all, true);
  }
  line("octree build", build, true);
  line("step figures (lazy)", ensure, true);
  line("before the rays (both)", first, true);
  std::printf("  non-empty cells %llu, figures computed %lld\n",
    static_cast<unsigned long long>(nonEmpty), static_cast<long long>(figures));
  const double blocks = voxels / 8;
  for (int e = 0; e < 3; ++e)
  {
    char label[64];
    std::snprintf(label, sizeof label, "edit %d: re-derivation", e + 1);
    line(label, edit[e], false);
    std::snprintf(label, sizeof label, "edit %d: step figures", e + 1);
    line(label, editEnsure[e], false);
    std::printf("  revisited %.2f %%, read %.2f %% of the blocks; non-empty cells %llu, figures "
                "computed %lld\n",
      100.0 * double(revisited[e]) / blocks, 100.0 * double(read[e]) / blocks,
      static_cast<unsigned long long>(editNonEmpty[e]), static_cast<long long>(editFigures[e]));
  }
  return 0;
}
