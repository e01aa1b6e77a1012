// SPDX-License-Identifier: BSD-3-Clause
// Kernel micro-benchmark (not a test): frame time, throughput and octree costs per scene.
// Usage: ovCoreBenchmark [--size N] [--image W] [--frames F] [--threads T]
//                        [--scenes blobs,shell,dense,voxels] [--type float32|uint8|uint16]
//                        [--sample-distance D] [--edits E] [--precision auto|reference]
//                        [--leaf L] [--shade 0|1] [--pieces P] [--compare 0|1]
//                        [--termination A] [--adaptive 0|1] [--sharp 0|1] [--hash 0|1]
// --shade 1: Phong shading with one light; --pieces P: the volume cut into P slabs along x with
// one ghost layer (as MPI ranks hold it; two when shaded with shortened steps), each rendered on
// the whole volume's sample grid (PieceBox, SampleAnchor) one after another and blended in
// visibility order (times and samples are the pieces' sums); --compare 1: also the RMSE and largest
// difference (/255, premultiplied RGBA) of the last frame against the double reference path on the
// whole volume; --termination: the early-termination opacity (default 0.99; 1 makes pieces blend to
// the whole exactly);
// --adaptive 1: the mapper's shortened steps (a StepField of the whole volume; pieces: each
// piece's StepField::BuildPart, combined, as the representation's all-reduce); --sharp 1: the shell
// through a sharp transfer function (opacity 0 to 0.6 over a fifth of the values, as
// ShortenedSteps' sharp shell), where steps shorten; --hash 1: also a 64-bit hash of all frames'
// bits (colour, opacity and depth), to show that a change to the kernel leaves the images
// bit-identical (compare the hashes of two builds on the same SIMD target).
#include "ovBenchmarkScenes.h"

#include "ovFastPath.h"
#include "ovOctree.h"
#include "ovParallel.h"
#include "ovRenderer.h"
#include "ovStepField.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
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

// FNV-1a over the bits of the image's floats (colour, opacity, depth).
std::uint64_t ImageHash(const ov::Image& img)
{
  std::uint64_t h = 1469598103934665603ull;
  auto add = [&h](const std::vector<float>& v)
  {
    for (const float x : v)
    {
      std::uint32_t b;
      std::memcpy(&b, &x, sizeof(b));
      for (int i = 0; i < 4; ++i)
      {
        h = (h ^ ((b >> (8 * i)) & 0xffu)) * 1099511628211ull;
      }
    }
  };
  add(img.rgba);
  add(img.depth);
  return h;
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

// A slab [i0, i1] of x points of s (one piece), with the ghost layers [g0, g1].
struct Piece
{
  ovtest::OwnedVolume vol;
  ov::Octree tree;
  ov::RenderSettings rs;
  double x0 = 0, x1 = 0; // owned x range, data coordinates
};

// With rs.adaptiveSteps: the whole's figures from the pieces' parts (`combined`, which the
// pieces' settings point to).
std::vector<Piece> MakePieces(const ovbench::BenchScene& s, int count, const ov::RenderSettings& rs,
  const ov::TransferFunction* tf, int threads, ov::StepField& combined)
{
  combined.Clear();
  // Shaded shortened steps: gradients one voxel around substeps up to 3/8 of a step past the
  // face.
  const std::int64_t ghost = rs.adaptiveSteps && rs.shading.enabled ? 2 : 1;
  const ov::Volume& v = s.vol.view;
  const auto lo = v.BoundsMin(), hi = v.BoundsMax();
  std::vector<Piece> out(std::size_t(std::max(count, 1)));
  const std::int64_t n = v.dims[0];
  for (int p = 0; p < int(out.size()); ++p)
  {
    Piece& pc = out[std::size_t(p)];
    const std::int64_t i0 = (n - 1) * p / int(out.size()), i1 = (n - 1) * (p + 1) / int(out.size());
    const std::int64_t g0 = std::max<std::int64_t>(i0 - ghost, 0);
    const std::int64_t g1 = std::min(i1 + ghost, n - 1);
    pc.vol = ovtest::MakeVolume({ g1 - g0 + 1, v.dims[1], v.dims[2] }, v.type, v.centering,
      [&](std::int64_t i, std::int64_t j, std::int64_t k) { return ov::ValueAt(v, i + g0, j, k); },
      v.spacing, { v.origin[0] + double(g0) * v.spacing[0], v.origin[1], v.origin[2] });
    pc.tree.Build(pc.vol.view, tf, threads);
    if (rs.adaptiveSteps)
    {
      ov::StepField part;
      part.BuildPart(pc.vol.view, { g0, 0, 0 }, v.CellDims(), threads);
      if (!combined.IsBuilt())
      {
        combined = std::move(part);
      }
      else
      {
        combined.Combine(part);
      }
    }
    pc.x0 = v.origin[0] + double(i0) * v.spacing[0];
    pc.x1 = v.origin[0] + double(i1) * v.spacing[0];
    pc.rs = rs;
    pc.rs.sampleAnchor.enabled = true;
    pc.rs.sampleAnchor.bounds = { lo[0], hi[0], lo[1], hi[1], lo[2], hi[2] };
    if (out.size() > 1)
    {
      pc.rs.piece.enabled = true;
      pc.rs.piece.bounds = { pc.x0, pc.x1, lo[1], hi[1], lo[2], hi[2] };
    }
  }
  for (Piece& pc : out)
  {
    pc.rs.adaptiveSteps = rs.adaptiveSteps ? &combined : nullptr;
  }
  return out;
}

// The pieces' images blended front to back, nearest slab to the eye (x) first: a ray crosses the
// slabs in that order.
ov::Image Blend(const std::vector<Piece>& pieces, const std::vector<ov::Image>& images, double eyeX)
{
  std::vector<std::size_t> order(pieces.size());
  for (std::size_t p = 0; p < order.size(); ++p)
  {
    order[p] = p;
  }
  auto dist = [&](std::size_t p) {
    return std::max({ pieces[p].x0 - eyeX, eyeX - pieces[p].x1, 0.0 });
  };
  std::stable_sort(
    order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return dist(a) < dist(b); });
  ov::Image out = images[order[0]];
  for (std::size_t q = 1; q < order.size(); ++q)
  {
    const ov::Image& back = images[order[q]];
    for (std::size_t i = 0; i < out.rgba.size(); i += 4)
    {
      const float t = 1.f - out.rgba[i + 3];
      for (int c = 0; c < 4; ++c)
      {
        out.rgba[i + c] += t * back.rgba[i + c];
      }
    }
  }
  return out;
}

} // namespace

int main(int argc, char** argv)
{
  std::int64_t n = 256;
  int image = 512, frames = 5, threads = 0, edits = 20000, leaf = -1, shade = 0, pieces = 0,
      compare = 0, adaptive = 0, sharp = 0, hash = 0;
  double sampleDistance = 1.0, termination = 0.99;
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
    else if (k == "--shade")
      shade = std::atoi(v.c_str());
    else if (k == "--pieces")
      pieces = std::atoi(v.c_str());
    else if (k == "--compare")
      compare = std::atoi(v.c_str());
    else if (k == "--termination")
      termination = std::atof(v.c_str());
    else if (k == "--adaptive")
      adaptive = std::atoi(v.c_str());
    else if (k == "--sharp")
      sharp = std::atoi(v.c_str());
    else if (k == "--hash")
      hash = std::atoi(v.c_str());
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
              "frames, SIMD target %s%s%s, %d pieces\n\n",
    static_cast<long long>(n), ov::VoxelTypeName(type), image, image, sampleDistance, cores, frames,
    ov::FastPathTarget(), shade ? ", shaded" : "", adaptive ? ", shortened steps" : "",
    std::max(pieces, 1));
  std::printf(
    "| scene | non-empty cells | ms/frame | CPU ms/frame | Mrays/s | Msamples/s | ns/sample/core "
    "| octree build ms | build ns/voxel | TF re-derive ms | re-derive / frame "
    "| voxel update ns | octree memory | step figures ms: all / lazy (share of blocks) |%s\n",
    compare ? " RMSE vs reference /255 | max /255 |" : "", hash ? " frames' hash |" : "");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|%s%s\n",
    compare ? "---|---|" : "", hash ? "---|" : "");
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
    if (sharp && which == 1)
    {
      s.tf = ovbench::ScaledNodes(
        { { 0, 0.1, 0.2, 0.9, 0 }, { 0.3, 0.2, 0.5, 1.0, 0 }, { 0.4, 1.0, 0.8, 0.2, 0.3 },
          { 0.5, 1.0, 0.2, 0.1, 0.6 }, { 1, 1.0, 0.2, 0.1, 0.6 } },
        type, 1024);
      s.name = "shell, sharp transfer function";
    }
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
    // The adaptive-step figures: all blocks (StepField::Build), and lazily those the octree marks
    // non-empty (Allocate + Ensure, as the mapper's first frame).
    char stepText[96] = "n/a";
    {
      std::vector<double> all, lazy;
      double share = 0;
      bool ok = true;
      for (int r = 0; r < 3 && ok; ++r)
      {
        ov::StepField field;
        auto t0 = Clock::now();
        ok = field.Build(s.vol.view, threads);
        all.push_back(Ms(t0, Clock::now()));
        ov::StepField part;
        t0 = Clock::now();
        ok = ok && part.Allocate(s.vol.view);
        const int level = ov::StepField::Level;
        const std::int64_t got = ok
          ? part.Ensure(
              s.vol.view,
              [&tree, level](std::int64_t i, std::int64_t j, std::int64_t k)
              { return tree.Count(level, i, j, k) != 0; },
              threads)
          : 0;
        lazy.push_back(Ms(t0, Clock::now()));
        const auto& b = part.BlockDims();
        share = ok ? double(got) / double(b[0] * b[1] * b[2]) : 0;
      }
      if (ok)
      {
        std::snprintf(stepText, sizeof(stepText), "%.1f / %.1f (%.1f %%)", Median(all),
          Median(lazy), 100.0 * share);
      }
    }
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
    rs.earlyTerminationOpacity = termination;
    if (shade)
    {
      rs.shading.enabled = true;
      rs.shading.lights.push_back({ { 0.4, 0.6, 1.0 }, { 1.f, 1.f, 1.f }, 1.f });
    }
    ov::StepField field;
    if (adaptive && !s.packed && field.Build(s.vol.view))
    {
      rs.adaptiveSteps = &field;
    }
    std::vector<Piece> parts;
    ov::StepField combined;
    if (pieces > 0)
    {
      parts = MakePieces(s, pieces, rs, tf, threads, combined);
    }
    std::vector<double> times, cpu;
    ov::FrameStats stats;
    ov::Image img;
    double eyeX = 0;
    ov::Camera cam;
    std::uint64_t framesHash = 1469598103934665603ull;
    for (int f = 0; f < frames; ++f)
    {
      const double azimuth = 30.0 + 7 * f;
      cam = ovtest::OrbitCamera(s.vol.view, azimuth, 20.0, image, image, true, 1.6);
      {
        // The camera's x, as OrbitCamera places it.
        const auto lo = s.vol.view.BoundsMin(), hi = s.vol.view.BoundsMax();
        double d2 = 0;
        for (int a = 0; a < 3; ++a)
        {
          d2 += (hi[a] - lo[a]) * (hi[a] - lo[a]);
        }
        eyeX = 0.5 * (lo[0] + hi[0]) +
          1.6 * std::sqrt(d2) * std::cos(20.0 * M_PI / 180) * std::sin(azimuth * M_PI / 180);
      }
      const auto t0 = Clock::now();
      const double c0 = CpuMs();
      if (parts.empty())
      {
        stats = ov::Render(s.vol.view, tree, tf, cam, rs, img);
      }
      else
      {
        std::vector<ov::Image> imgs(parts.size());
        stats = ov::FrameStats();
        stats.fastPath = true;
        for (std::size_t p = 0; p < parts.size(); ++p)
        {
          const ov::FrameStats sp =
            ov::Render(parts[p].vol.view, parts[p].tree, tf, cam, parts[p].rs, imgs[p]);
          stats.raysCast += sp.raysCast;
          stats.samples += sp.samples;
          stats.fastPath = stats.fastPath && sp.fastPath;
        }
        img = Blend(parts, imgs, eyeX);
      }
      cpu.push_back(CpuMs() - c0);
      times.push_back(Ms(t0, Clock::now()));
      if (hash)
      {
        framesHash = (framesHash ^ ImageHash(img)) * 1099511628211ull;
      }
    }
    char compareText[96] = "";
    if (compare)
    {
      // The double path on the whole volume (on the pieces' sample grid: the anchor is the box).
      ov::RenderSettings rr = rs;
      rr.precision = ov::Precision::Reference;
      if (!parts.empty())
      {
        rr.sampleAnchor = parts[0].rs.sampleAnchor;
      }
      ov::Image ref;
      ov::Render(s.vol.view, tree, tf, cam, rr, ref);
      double sum = 0, worst = 0;
      for (std::size_t i = 0; i < ref.rgba.size(); ++i)
      {
        const double e = 255.0 * double(img.rgba[i] - ref.rgba[i]);
        sum += e * e;
        worst = std::max(worst, std::fabs(e));
      }
      std::snprintf(compareText, sizeof(compareText), " %.4f | %.4f |",
        std::sqrt(sum / double(std::max<std::size_t>(ref.rgba.size(), 1))), worst);
    }
    char hashText[32] = "";
    if (hash)
    {
      std::snprintf(
        hashText, sizeof(hashText), " %016llx |", static_cast<unsigned long long>(framesHash));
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
      "%% of 4-byte voxels | %s |%s%s\n",
      s.name.c_str(), stats.fastPath ? "" : " (reference path)",
      100.0 * double(tree.NumberOfNonEmptyCells()) / voxels, ms, cpuMs,
      double(stats.raysCast) / (ms * 1e3), double(stats.samples) / (ms * 1e3), nsPerSample,
      Median(build), Median(build) * 1e6 / voxels, rederiveText, ratioText, updateNs,
      100.0 * double(tree.MemoryBytes()) / (4.0 * voxels), stepText, compareText, hashText);
    std::fflush(stdout);
  }
  return 0;
}
