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
 * Scalars outside the table's range take the end entries' material (TransferFunction clamps):
 * a piece that leaves the range is cut where it crosses the end, the part outside is constant.
 *
 * An opacity of 1 (per unit distance) has infinite extinction; -ln(1 - a) is capped at
 * MaxExtinction() (transmission e^-40 per unit distance: a path of 0.16 unit distances through
 * it is opaque to within 0.5/255). The cap also bounds the tables (T <= 40 N / u), which keeps
 * the cancellation in Q small: 0.025/255 at worst where the lower 60 % of the table is opaque.
 */
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace ov
{

class PreIntegration
{
public:
  /// A scalar's place in the tables, with the integrals from the start of its interval.
  struct Point
  {
    double x;    ///< table position, j + f, in [0, N-1]
    double xr;   ///< the position before clamping (outside [0, N-1]: the end entry's material)
    int j;       ///< interval, in [0, N-2]
    double t;    ///< int_j^x sigma
    double k[3]; ///< int_j^x c sigma
    double T;    ///< int_0^x sigma
    double K[3]; ///< int_0^x c sigma
    double P[3]; ///< int_0^x c sigma T
    bool valid = false; ///< false for NaN (transparent); the rest is set only when valid
  };

  /**
   * Builds the tables, O(N log N) (the sensitivity's range-maximum table) and about 0.3 ms for
   * N = 4096: opacity per unit distance and colour per entry (N entries, 3 N colours), the unit
   * distance, and the scalar-to-table mapping x = clamp((s - rangeMin) * scale, 0, last) of
   * TransferFunction::Position. TransferFunction::SetTables calls it.
   */
  void Build(const std::vector<float>& opacity, const std::vector<float>& rgb, double unitDistance,
    double rangeMin, double scale, double last);

  /// Number of table entries (>= 2 once built).
  int Size() const { return static_cast<int>(this->T.size()); }

  /// Table point of table position x (TransferFunction::Position; negative = NaN scalar).
  Point Locate(double x) const
  {
    Point p;
    this->LocateInto(x, p);
    return p;
  }

  /// Locate() into an existing point (no copy; the walker's hot path).
  void LocateInto(double x, Point& p) const
  {
    if (x != x || this->D.empty())
    {
      p.valid = false;
      return;
    }
    p.valid = true;
    p.xr = x;
    p.x = x < 0 ? 0.0 : (x > this->Last ? this->Last : x);
    const int last = int(this->D.size()) - 1;
    const int j = static_cast<int>(p.x);
    p.j = j > last ? last : j;
    const std::size_t i = std::size_t(p.j);
    const double f = p.x - p.j;
    if (this->Steep[i])
    {
      this->SteepPartial(p, f);
    }
    else
    {
      p.t = f * this->D[i];
      for (int c = 0; c < 3; ++c)
      {
        p.k[c] = f * this->E[3 * i + c];
      }
    }
    // Colour is constant inside the piece, so int_j^x c sigma T = k (T_j + t / 2).
    const double Tj = this->T[i];
    p.T = Tj + p.t;
    const double mid = Tj + 0.5 * p.t;
    for (int c = 0; c < 3; ++c)
    {
      p.K[c] = this->K[3 * i + c] + p.k[c];
      p.P[c] = this->P[3 * i + c] + p.k[c] * mid;
    }
  }

  /// Table point of scalar s (NaN: invalid, i.e. transparent).
  Point LocateScalar(double s) const
  {
    Point p;
    this->LocateScalarInto(s, p);
    return p;
  }
  void LocateScalarInto(double s, Point& p) const
  {
    if (s != s)
    {
      p.valid = false;
      return;
    }
    this->LocateInto(this->Scale == 0 ? 0.0 : (s - this->Min) * this->Scale, p);
  }

  /**
   * How fast the classification changes over the scalars [lo, hi]: the largest
   * |d sigma / ds| + sigma |dc / ds| over the table intervals that cover [lo, hi] (per world
   * unit per scalar unit; colour in [0, 1]). An error delta in the scalar costs at most about
   * Sensitivity * delta in optical depth per world unit. O(1). NaN bounds are ignored; 0 for an
   * empty interval.
   */
  double Sensitivity(double lo, double hi) const;

  /**
   * Opacity and premultiplied colour (rgba[0..2] <= rgba[3]) of a segment of world length
   * `length` along which the table position moves linearly from `front` to `back`. An invalid
   * (NaN) end makes the segment transparent.
   */
  void Segment(const Point& front, const Point& back, double length, double rgba[4]) const
  {
    rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0;
    if (!front.valid || !back.valid || !(length > 0))
    {
      return;
    }
    if (front.xr != front.x || back.xr != back.x)
    {
      this->Clamped(front, back, length, rgba); // leaves the table's range
      return;
    }
    const std::size_t jf = std::size_t(front.j), jb = std::size_t(back.j);
    const bool steep = this->Steep[jf] || this->Steep[jb];
    if (jf == jb && !steep)
    {
      // Constant material.
      const double tau = length * this->D[jf];
      const double alpha = Alpha(tau);
      for (int c = 0; c < 3; ++c)
      {
        rgba[c] = alpha * double(this->C[3 * jf + c]);
      }
      rgba[3] = alpha;
      return;
    }
    const bool fwd = back.x > front.x;
    const Point& lo = fwd ? front : back;
    const Point& hi = fwd ? back : front;
    const double dx = hi.x - lo.x;
    if (dx >= FastSpan() && !steep)
    {
      // The common case: moments from the prefix values at the ends.
      const double dT = hi.T - lo.T;
      const double k = length / dx;
      const double tau = k * dT;
      if (!(tau > 0))
      {
        return;
      }
      if (tau <= SplitDepth())
      {
        double dK[3], Q[3];
        const double mid = 0.5 * (lo.T + hi.T);
        for (int c = 0; c < 3; ++c)
        {
          dK[c] = hi.K[c] - lo.K[c];
          Q[c] = (hi.P[c] - lo.P[c]) - mid * dK[c];
        }
        this->Fit(tau, k, dT, dK, Q, fwd, rgba);
        return;
      }
    }
    this->Piece(front, back, length, MaxSplits(), rgba);
  }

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
  /// Segments spanning at least this many table intervals take their moments from the prefix
  /// values at their ends (cheap); shorter ones from table entries and end pieces, which keeps
  /// Q free of the cancellation a difference of prefix values suffers when k = L / dx is large.
  static constexpr double FastSpan() { return 8.0; }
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
  // 1 - e^-tau: a polynomial up to SplitDepth() (error below 1e-11), expm1 beyond.
  static double Alpha(double tau)
  {
    if (!(tau <= SplitDepth()))
    {
      return tau > 0 ? -std::expm1(-tau) : 0.0;
    }
    double a = 1.0 / 3628800;
    for (double c : { -1.0 / 362880, 1.0 / 40320, -1.0 / 5040, 1.0 / 720, -1.0 / 120, 1.0 / 24,
           -1.0 / 6, 0.5, -1.0 })
    {
      a = a * tau + c;
    }
    return tau > 0 ? -(a * tau) : 0.0;
  }
  // G(tau) = (alpha (1 + tau / 2) - tau) / tau^3, from its series up to SplitDepth() (the
  // closed form cancels for small tau): coefficients (-1)^(m+1) (2 - m) / (2 m!) of tau^(m-3).
  static double G(double tau)
  {
    if (!(tau <= SplitDepth()))
    {
      const double alpha = -std::expm1(-tau);
      return (alpha * (1 + 0.5 * tau) - tau) / (tau * tau * tau);
    }
    double g = 1.0 / 95800320;
    for (double c : { -1.0 / 8870400, 1.0 / 907200, -1.0 / 103680, 1.0 / 13440, -1.0 / 2016,
           1.0 / 360, -1.0 / 80, 1.0 / 24, -1.0 / 12 })
    {
      g = g * tau + c;
    }
    return g;
  }
  // The linear fit of colour in optical depth (file comment), clamped to [0, alpha].
  void Fit(double tau, double k, double dT, const double dK[3], const double Q[3], bool fwd,
    double rgba[4]) const
  {
    const double alpha = Alpha(tau);
    const double slope = 12 * k * k * G(tau) * (fwd ? 1.0 : -1.0);
    const double mean = alpha / dT;
    for (int c = 0; c < 3; ++c)
    {
      const double v = mean * dK[c] + slope * Q[c];
      rgba[c] = v > 0 ? (v < alpha ? v : alpha) : 0.0;
    }
    rgba[3] = alpha;
  }
  void SteepPartial(Point& p, double f) const;
  void Clamped(const Point& front, const Point& back, double length, double rgba[4]) const;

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
  double Min = 0, Scale = 0; // scalar -> table position
  // Range maxima of the per-interval sensitivity: level q holds the maximum of intervals
  // [i, i + 2^q), so any range is the maximum of two overlapping power-of-two ranges.
  std::vector<std::vector<float>> SensitivityMax;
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
