// SPDX-License-Identifier: BSD-3-Clause
// The fuzzer's inputs as regression tests: every file of Testing/Fuzz/regressions (inputs that
// once broke an invariant) and of the checked-in corpus, decoded and checked exactly as the
// libFuzzer target does (ovFuzzCase.h), here with GCC and without clang; plus the kernel bugs
// the fuzzer found, written out as plain cases.
#include "ovFuzzCase.h"
#include "ovStress.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>

namespace
{

int ReplayFolder(const std::filesystem::path& dir)
{
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
  {
    std::ifstream in(entry.path(), std::ios::binary);
    const std::vector<std::uint8_t> bytes(
      (std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(ovfuzz::RunCase(bytes.data(), bytes.size()), "") << entry.path();
    ++n;
  }
  return n;
}

} // namespace

TEST(StressFuzz, RegressionInputs)
{
  EXPECT_GE(ReplayFolder(OV_FUZZ_DIR "/regressions"), 2);
}

TEST(StressFuzz, Corpus)
{
  EXPECT_GE(ReplayFolder(OV_FUZZ_DIR "/corpus"), 24);
}

// Found by the fuzzer: transfer-function colour tables outside [0,1] (raw SetTables) gave
// pixels of 3e32. Colours are clamped like opacities now, NaN to 0.
TEST(StressFuzz, TransferFunctionColoursOutsideUnitRange)
{
  const std::array<std::int64_t, 3> d{ 5, 4, 6 };
  auto sc = ovstress::MakeScene(d, ov::VoxelType::Float32, ov::Centering::Cell,
    ovtest::SmoothField(d), {}, { 1, 1, 1 }, { 0, 0, 0 });
  const float nan = std::numeric_limits<float>::quiet_NaN();
  sc.tf.SetTables(0, 1, { 3e32f, -2.f, nan, 0.5f, 7.f, 1.f }, { 0.5f, 1.f });
  for (float c : sc.tf.RGB())
  {
    EXPECT_TRUE(c >= 0.f && c <= 1.f) << c;
  }
  std::mt19937 rng(31);
  for (int q = 0; q < 20; ++q)
  {
    ovstress::CheckAll(sc, ovstress::RandomCamera(rng, sc.vol.view, 7, 6), {}, "raw colours");
  }
}

// Found by the fuzzer: gradient opacity beside a non-finite voxel: the gradient magnitude is
// NaN (inf - inf) and std::clamp passed it on to a NaN -> size_t conversion (undefined; UBSan
// reports it). It now reads the table's first entry, like a vanishing gradient. Shading beside
// it, with a light of intensity 2, must stay in [0,1] too.
TEST(StressFuzz, GradientOpacityBesideNonFiniteVoxels)
{
  const std::array<std::int64_t, 3> d{ 6, 6, 6 };
  for (auto c : { ov::Centering::Point, ov::Centering::Cell })
  {
    const auto sc = ovstress::MakeScene(d, ov::VoxelType::Float32, c,
      [](std::int64_t i, std::int64_t j, std::int64_t k)
      {
        return (i + j + k) % 5 == 0 ? std::numeric_limits<double>::infinity()
                                    : 0.1 * double(i + 2 * j + 3 * k);
      },
      ovstress::Ramp(0, 2, 0.0, 0.8), { 1, 1, 1 }, { 0, 0, 0 });
    ov::RenderSettings rs;
    rs.gradientOpacity.enabled = true;
    rs.gradientOpacity.rangeMax = 1;
    rs.gradientOpacity.table = { 0.2f, 1.f };
    rs.shading.enabled = true;
    rs.shading.ambient = 0.6f;
    rs.shading.diffuse = 0.9f;
    rs.shading.specular = 0.8f;
    ov::Light l;
    l.direction = { 0.3, 0.5, 1 };
    l.intensity = 2.f;
    rs.shading.lights.push_back(l);
    std::mt19937 rng(37);
    for (int q = 0; q < 20; ++q)
    {
      ovstress::CheckAll(
        sc, ovstress::RandomCamera(rng, sc.vol.view, 7, 6), rs, "gradient beside inf");
    }
  }
}
