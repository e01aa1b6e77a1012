// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file ovPreIntegration.h
 * @brief Pre-integrated classification of point data from 1-D tables (Engel et al. 2001).
 *
 * Between two samples the scalar is taken as linear along the ray, so the emission-absorption
 * integral over that segment depends only on the two scalar values and the segment's length.
 * With table position x (TransferFunction::Position), extinction sigma(x) = -ln(1 - a(x)) / u
 * per world unit and colour c(x), and the prefix integrals
 *   T(x) = int_0^x sigma,   K(x) = int_0^x c sigma,   P(x) = int_0^x c sigma T,
 * a segment of world length L from x_f (front) to x_b (back), k = L / (x_b - x_f), has
 *   optical depth  tau = k (T(x_b) - T(x_f))                        (exact, Bergner/Engel),
 *   opacity        alpha = 1 - exp(-tau),
 * and its premultiplied colour C = int_0^tau c(u) e^-u du in optical depth u along the segment.
 * With the first two moments of c over u,
 *   m0 = int c du = k (K_b - K_f),   m1 - m0 tau / 2 = int c (u - tau/2) du = k^2 Q,
 *   Q = int_{x_f}^{x_b} c sigma (T - (T_f + T_b) / 2) dx,
 * colour is fitted linearly in u and integrated exactly against e^-u:
 *   C = alpha m0 / tau + 12 k^2 Q G(tau),   G(tau) = (alpha (1 + tau/2) - tau) / tau^3,
 * which is exact when colour is constant or linear in optical depth over the segment; the
 * attenuation inside the segment (front material hiding back material) is thereby kept, which a
 * plain average of colour weighted by extinction loses. Segments that cross at most three table
 * intervals are integrated exactly interval by interval instead, and segments thicker than
 * SplitDepth() in optical depth are halved (the scalar stays linear on each half) up to
 * MaxSplits() times (a half behind an opaque half is skipped), then integrated interval by
 * interval. Against brute-force integration of the transfer function's tables the colour is
 * within 0.2/255 (worst of 3000 random segments on smooth, stepped, peaked and partly opaque
 * transfer functions; TestPreIntegration.cxx) and the opacity exact.
 *
 * Inside a table interval opacity and colour are linear (TransferFunction's definition). Where
 * the extinction and colour change little over an interval (SteepStep(), ColorStep()), they
 * are taken as constant there (their exact means); in the few steep intervals (a step of the
 * transfer function) the partial integrals use the exact primitive of -ln(1 - a) for linear a,
 * so a segment that ends inside a step, or stays inside one, is integrated as finely as the
 * table defines it. The limit x_b -> x_f is stable: it is the material at x, never a ratio of
 * vanishing differences.
 *
 * An opacity of 1 (per unit distance) has infinite extinction; -ln(1 - a) is capped at
 * MaxExtinction() (transmission e^-40 per unit distance: a path of 0.16 unit distances through
 * it is opaque to within 0.5/255). The cap also bounds the tables (T <= 40 N / u), which keeps
 * the cancellation in Q small: 0.025/255 at worst where the lower 60 % of the table is opaque.
 */
#pragma once

#include "ovTransferFunction.h"

#include <array>
#include <cstddef>
#include <vector>

namespace ov
{

class PreIntegration
{
public:
  /// A scalar's place in the tables, with the integrals from the start of its interval.
  struct Point
  {
    double x = 0;              ///< table position, j + f
    int j = 0;                 ///< interval, in [0, N-2]
    double t = 0;              ///< int_j^x sigma
    double k[3] = { 0, 0, 0 }; ///< int_j^x c sigma
    bool valid = false;        ///< false for NaN (transparent)
  };

  /// Builds the tables from the transfer function's tables and unit distance, O(N).
  void Build(const TransferFunction& tf);

  /// Number of table entries (>= 2 once built).
  int Size() const { return static_cast<int>(this->T.size()); }

  /// Table point of table position x (TransferFunction::Position; negative = NaN scalar).
  Point Locate(double x) const;

  /**
   * Opacity and premultiplied colour (rgba[0..2] <= rgba[3]) of a segment of world length
   * `length` along which the table position moves linearly from `front` to `back`. An invalid
   * (NaN) end makes the segment transparent.
   */
  void Segment(const Point& front, const Point& back, double length, double rgba[4]) const;

  /// The same integral by brute force: exact composition interval by interval over every
  /// table interval the segment crosses (for tests; O(|x_b - x_f|) work).
  void SegmentByIntervals(
    const Point& front, const Point& back, double length, double rgba[4]) const;

  /// Optical depth of the segment (the opacity part of Segment()).
  double OpticalDepth(const Point& front, const Point& back, double length) const;

  /// Segments deeper than this (optical depth) are halved before the moment fit. Measured
  /// against brute force on 20000 random segments of a transfer function with two sharp colour
  /// and opacity steps: worst colour error 1.06/255 with 1, 0.25/255 with 0.5 (RMS 0.098 and
  /// 0.017); 0.25 gains no more in the worst case.
  static constexpr double SplitDepth() { return 0.5; }
  static constexpr int MaxSplits() { return 8; }
  /// Cap of -ln(1 - a): the extinction per unit distance of opacity 1.
  static constexpr double MaxExtinction() { return 40.0; }
  /// Intervals over which -ln(1 - a) changes by more than this are integrated exactly inside;
  /// elsewhere the extinction is its interval mean (error below 1e-3 / 8 in optical depth per
  /// unit distance, under 0.1/255 for paths of 4 unit distances).
  static constexpr double SteepStep() { return 1e-3; }
  /// ... or over which a colour channel changes by more than this (0.25/255 at most otherwise).
  static constexpr double ColorStep() { return 2e-3; }

  /// Mean extinction (per world unit) and mean colour of interval j.
  double IntervalExtinction(int j) const { return this->D[std::size_t(j)]; }
  const float* IntervalColor(int j) const { return &this->C[3 * std::size_t(j)]; }

private:
  struct Moments
  {
    double dT;    // optical depth per unit k (sum of sigma dx)
    double dK[3]; // sum of c sigma dx
    double Q[3];  // int c sigma (T - Tmid) dx, forward in x
  };
  void MomentsBetween(const Point& lo, const Point& hi, Moments& m) const;
  void Material(int j, double f0, double f1, double& sigma, double color[3]) const;
  void Piece(
    const Point& front, const Point& back, double length, int splits, double rgba[4]) const;
  void Exact(const Point& front, const Point& back, double length, double rgba[4]) const;
  void Interval(
    int j, double f0, double f1, double length, bool fwd, int depth, double rgba[4]) const;

  double Last = 0;
  double Unit = 1;
  std::vector<float> A;             // per entry: opacity per unit distance
  std::vector<float> Rgb;           // per entry, 3 per: colour
  std::vector<double> L;            // per entry: -ln(1 - a), capped
  std::vector<unsigned char> Steep; // per interval
  std::vector<double> D;            // per interval: mean extinction, int_j sigma dx
  std::vector<double> E;            // per interval, 3 per: int_j c sigma dx
  std::vector<float> C;             // per interval, 3 per: E / D (0 where D = 0)
  std::vector<double> T;            // per entry: sum of D below
  std::vector<double> K;            // per entry, 3 per: sum of E below
  std::vector<double> P;            // per entry, 3 per: sum of E_m (T_m + D_m / 2) below
};

} // namespace ov
