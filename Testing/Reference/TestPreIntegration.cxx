// SPDX-License-Identifier: BSD-3-Clause
// The pre-integration tables (ovPreIntegration.h) against brute-force integration of the
// transfer function's own tables, and a linear ramp through a step against its closed form.
#include "ovPreIntegration.h"
#include "ovTransferFunction.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

namespace
{

using Node = ov::TransferFunction::Node;

// The segment's integral straight from the transfer function's tables, independent of the
// pre-integration tables: table interval by table interval along the segment, midpoint
// substeps inside each (8 where opacity and colour change by under 1/100 over the interval,
// 2048 in steps of the transfer function), opacity and colour interpolated linearly between
// entries as TransferFunction defines them, exact exponentials.
void BruteForce(const ov::TransferFunction& tf, double xf, double xb, double length, double rgba[4])
{
  rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0;
  const auto& op = tf.OpacityTable();
  const auto& rgb = tf.RGB();
  const int n = tf.Size();
  const double lo = std::min(xf, xb), hi = std::max(xf, xb), dx = hi - lo;
  const bool fwd = xb >= xf;
  const int j0 = std::min(int(lo), n - 2), j1 = std::min(int(hi), n - 2);
  for (int q = 0; q <= j1 - j0; ++q)
  {
    const int i = fwd ? j0 + q : j1 - q;
    const double f0 = std::max(lo, double(i)) - i, f1 = std::min(hi, double(i + 1)) - i;
    if (f1 < f0 || (f1 == f0 && dx > 0))
    {
      continue;
    }
    double change = std::fabs(op[i + 1] - op[i]);
    for (int c = 0; c < 3; ++c)
    {
      change = std::max(change, double(std::fabs(rgb[3 * (i + 1) + c] - rgb[3 * i + c])));
    }
    const int steps = change < 0.01 ? 8 : 2048;
    const double h = length * (dx > 0 ? (f1 - f0) / dx : 1.0) / steps;
    for (int k = 0; k < steps; ++k)
    {
      const double u = (k + 0.5) / steps;
      const double w = fwd ? f0 + (f1 - f0) * u : f1 - (f1 - f0) * u;
      const double a = op[i] + w * (op[i + 1] - op[i]);
      const double sigma =
        (a >= 1 ? ov::PreIntegration::MaxExtinction()
                : std::min(-std::log1p(-a), ov::PreIntegration::MaxExtinction())) /
        tf.UnitDistance();
      const double alpha = -std::expm1(-sigma * h);
      const double t = (1 - rgba[3]) * alpha;
      for (int c = 0; c < 3; ++c)
      {
        rgba[c] += t * (rgb[3 * i + c] + w * (rgb[3 * (i + 1) + c] - rgb[3 * i + c]));
      }
      rgba[3] += t;
    }
  }
}

struct Named
{
  const char* name;
  ov::TransferFunction tf;
};

std::vector<Named> TransferFunctions(int resolution)
{
  std::vector<Named> out;
  out.push_back({ "smooth ramp",
    ov::TransferFunction::FromNodes({ { 0, 0.1, 0.2, 0.9, 0.0 }, { 0.3, 0.2, 0.5, 1.0, 0.0 },
                                      { 0.65, 1.0, 0.8, 0.2, 0.3 }, { 1, 1.0, 0.2, 0.1, 0.6 } },
      resolution, 1.0) });
  out.push_back({ "sharp steps",
    ov::TransferFunction::FromNodes(
      { { 0, 0.9, 0.9, 0.9, 0.0 }, { 0.3, 0.9, 0.9, 0.9, 0.0 }, { 0.3002, 1.0, 0.1, 0.1, 0.7 },
        { 0.6, 1.0, 0.1, 0.1, 0.7 }, { 0.6002, 0.1, 0.3, 1.0, 0.05 }, { 1, 0.1, 0.3, 1.0, 0.05 } },
      resolution, 0.5) });
  out.push_back({ "narrow peak",
    ov::TransferFunction::FromNodes(
      { { 0, 0.2, 0.2, 0.2, 0.0 }, { 0.495, 0.2, 0.9, 0.2, 0.0 }, { 0.5, 1.0, 1.0, 0.3, 0.95 },
        { 0.505, 0.2, 0.2, 0.9, 0.0 }, { 1, 0.2, 0.2, 0.2, 0.0 } },
      resolution, 1.0) });
  out.push_back({ "opaque plateau below a faint range",
    ov::TransferFunction::FromNodes({ { 0, 1, 1, 1, 1.0 }, { 0.6, 1, 1, 1, 1.0 },
                                      { 0.6001, 0.2, 0.9, 0.3, 0.01 }, { 1, 0.9, 0.1, 0.3, 0.02 } },
      resolution, 0.25) });
  return out;
}

double Max4(const double a[4], const double b[4])
{
  double m = 0;
  for (int q = 0; q < 4; ++q)
  {
    m = std::max(m, std::fabs(a[q] - b[q]));
  }
  return m;
}

} // namespace

// Random segments of every length and direction (a quarter of them with nearly constant data),
// the table integral against brute force. Opacity is exact; colour carries the linear fit's
// error inside pieces of optical depth <= 1/2. Measured (8-bit units, worst / RMS over 3000
// segments): smooth ramp 0.09 / 0.012, sharp steps 0.17 / 0.019, narrow peak 0.11 / 0.004,
// opaque plateau 0.025 / 0.002.
TEST(PreIntegration, TablesEqualBruteForceIntegration)
{
  for (const Named& t : TransferFunctions(1024))
  {
    const ov::PreIntegration& pi = t.tf.PreIntegrated();
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> pos(0, t.tf.Size() - 1);
    std::uniform_real_distribution<double> len(0.01, 4);
    double worst = 0, sum = 0;
    int count = 0;
    for (int s = 0; s < 3000; ++s)
    {
      double xf = pos(rng), xb = pos(rng);
      if (s % 4 == 1)
      {
        xb = xf + (xb - xf) * 1e-3; // nearly constant data
      }
      const double length = len(rng) * t.tf.UnitDistance();
      double a[4], b[4];
      pi.Segment(pi.Locate(xf), pi.Locate(xb), length, a);
      BruteForce(t.tf, xf, xb, length, b);
      for (int q = 0; q < 3; ++q)
      {
        EXPECT_LE(a[q], a[3] + 1e-12) << t.name << ": premultiplied colour above alpha";
      }
      const double e = 255 * Max4(a, b);
      worst = std::max(worst, e);
      sum += e * e;
      ++count;
    }
    std::printf("%s: worst %.4f, RMS %.5f (8-bit units)\n", t.name, worst, std::sqrt(sum / count));
    EXPECT_LT(worst, 0.3) << t.name;
    EXPECT_LT(std::sqrt(sum / count), 0.03) << t.name;
  }
}

// As the two ends of a segment meet, the integral tends to the constant material's, smoothly:
// no division by the vanishing scalar difference.
TEST(PreIntegration, StableLimitAsTheEndsMeet)
{
  for (const Named& t : TransferFunctions(4096))
  {
    const ov::PreIntegration& pi = t.tf.PreIntegrated();
    for (double x : { 0.0, 17.25, 1228.5, 2047.999, 2048.0, 3000.75, 4095.0 })
    {
      const double length = 0.7 * t.tf.UnitDistance();
      double same[4];
      pi.Segment(pi.Locate(x), pi.Locate(x), length, same);
      for (double eps : { 1e-14, 1e-10, 1e-6, 1e-3 })
      {
        for (double sign : { -1.0, 1.0 })
        {
          const double xb = std::clamp(x + sign * eps, 0.0, 4095.0);
          double near[4];
          pi.Segment(pi.Locate(x), pi.Locate(xb), length, near);
          for (int q = 0; q < 4; ++q)
          {
            ASSERT_TRUE(std::isfinite(near[q])) << t.name << " x " << x << " eps " << eps;
          }
          // Within an interval the tables are constant; across an entry the two intervals mix
          // in proportion, so the change is at most the step between neighbours (bounded by
          // the brute-force comparison above).
          double bf[4];
          BruteForce(t.tf, x, xb, length, bf);
          EXPECT_LT(255 * Max4(near, bf), 255 * Max4(same, bf) + 0.5)
            << t.name << " x " << x << " eps " << eps;
        }
      }
    }
  }
}

// A linear scalar ramp through a step of the transfer function: opacity a0 and colour X below
// the step, a1 and Y above it, the step one table interval wide, placed on table entries. The
// closed form: tau = L (sigma0 (s0 - sf) + sigma1 (sb - s1) + the step interval's own share) /
// (sb - sf), colour X (1 - e^-tau0) + e^-tau0 (ramp) + e^-(tau0 + tau_ramp) Y (1 - e^-tau1).
TEST(PreIntegration, LinearRampThroughAStepIsExact)
{
  const int n = 4096;
  const double i0 = 1638; // the step between entries 1638 and 1639
  const double s0 = i0 / (n - 1), s1 = (i0 + 1) / (n - 1);
  const double a0 = 0.15, a1 = 0.85, unit = 0.8;
  const std::array<double, 3> X{ 0.9, 0.6, 0.1 }, Y{ 0.1, 0.3, 1.0 };
  for (bool constantColor : { true, false })
  {
    const auto& Yc = constantColor ? X : Y;
    const ov::TransferFunction tf = ov::TransferFunction::FromNodes(
      { { 0, X[0], X[1], X[2], a0 }, { s0, X[0], X[1], X[2], a0 }, { s1, Yc[0], Yc[1], Yc[2], a1 },
        { 1, Yc[0], Yc[1], Yc[2], a1 } },
      n, unit);
    const ov::PreIntegration& pi = tf.PreIntegrated();
    for (double length : { 0.25, 1.0, 4.0 })
    {
      for (bool up : { true, false })
      {
        const double sf = up ? 0.3 : 0.7, sb = up ? 0.7 : 0.3;
        // Closed form, the ramp interval by fine quadrature of its linear opacity and colour.
        const double k = length / std::fabs(sb - sf);
        const double sig0 = -std::log1p(-a0) / unit, sig1 = -std::log1p(-a1) / unit;
        const double lowLen = k * (s0 - std::min(sf, sb)), highLen = k * (std::max(sf, sb) - s1);
        double ramp[4] = { 0, 0, 0, 0 };
        const int m = 20000;
        for (int q = 0; q < m; ++q)
        {
          const double w = up ? (q + 0.5) / m : 1 - (q + 0.5) / m;
          const double a = a0 + w * (a1 - a0);
          const double al = -std::expm1(std::log1p(-a) / unit * k * (s1 - s0) / m);
          const double t = (1 - ramp[3]) * al;
          for (int c = 0; c < 3; ++c)
          {
            ramp[c] += t * (X[c] + w * (Yc[c] - X[c]));
          }
          ramp[3] += t;
        }
        const double firstLen = up ? lowLen : highLen, lastLen = up ? highLen : lowLen;
        const double sigF = up ? sig0 : sig1, sigB = up ? sig1 : sig0;
        const auto& cF = up ? X : Yc;
        const auto& cB = up ? Yc : X;
        const double aF = -std::expm1(-sigF * firstLen), aB = -std::expm1(-sigB * lastLen);
        double exact[4];
        for (int c = 0; c < 3; ++c)
        {
          exact[c] = cF[c] * aF + (1 - aF) * (ramp[c] + (1 - ramp[3]) * cB[c] * aB);
        }
        exact[3] = 1 - (1 - aF) * (1 - ramp[3]) * (1 - aB);
        double got[4];
        pi.Segment(pi.Locate(tf.Position(sf)), pi.Locate(tf.Position(sb)), length, got);
        const double err = 255 * Max4(got, exact);
        std::printf("ramp through a step, %s colour, L %.2f, %s: alpha %.6f (exact %.6f), error "
                    "%.5f (8-bit units)\n",
          constantColor ? "constant" : "changing", length, up ? "up" : "down", got[3], exact[3],
          err);
        // Opacity is exact (to the ramp interval's quadrature); colour is exact when it is
        // constant and within the linear fit's error when it steps (measured 0.04 at most).
        EXPECT_NEAR(got[3], exact[3], 2e-6);
        EXPECT_LT(err, constantColor ? 1e-3 : 0.1);
      }
    }
  }
}

// Rebuilding the tables costs well under a frame (printed, never asserted: the machine is
// shared). Measured: 4096 entries in 0.3-1 ms (loaded machine).
TEST(PreIntegration, BuildTime)
{
  const auto tfs = TransferFunctions(4096);
  ov::PreIntegration pi;
  const auto t0 = std::chrono::steady_clock::now();
  const int rounds = 20;
  for (int r = 0; r < rounds; ++r)
  {
    const ov::TransferFunction& tf = tfs[std::size_t(r) % tfs.size()].tf;
    pi.Build(tf.OpacityTable(), tf.RGB(), tf.UnitDistance(), tf.RangeMin(),
      (tf.Size() - 1) / (tf.RangeMax() - tf.RangeMin()), tf.Size() - 1);
  }
  const double ms =
    std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() /
    rounds;
  std::printf("pre-integration tables, 4096 entries: %.3f ms per build\n", ms);
  EXPECT_EQ(pi.Size(), 4096);
}
