// SPDX-License-Identifier: BSD-3-Clause
#include "ovPreIntegration.h"

#include <algorithm>
#include <cmath>

namespace ov
{

namespace
{

// -ln(1 - a), capped (opacity 1 would be infinite).
inline double Extinction(double a)
{
  return a >= 1 ? PreIntegration::MaxExtinction()
                : std::min(-std::log1p(-a), PreIntegration::MaxExtinction());
}

// Mean of -ln(1 - a) over a linear from a0 to a1, capped, and where its weight lies: the
// centroid in [0, 1] of the extinction along the piece (colour, linear too, is then exactly
// c(centroid) on average). From the primitives of -ln(1 - a) and -a ln(1 - a) in w = 1 - a,
//   Q1 = w ln w - w,   Q2 = w ln w - w - w^2 ln w / 2 + w^2 / 4;
// near a0 = a1 (where the primitives' differences cancel) from the midpoint and the linear
// approximation of the extinction instead.
void MeanExtinction(double a0, double a1, double& mean, double& centroid)
{
  const double cap = PreIntegration::MaxExtinction();
  const double da = a1 - a0;
  if (a0 >= 1 && a1 >= 1)
  {
    mean = cap;
    centroid = 0.5;
    return;
  }
  const double l0 = Extinction(a0), l1 = Extinction(a1);
  if (std::fabs(da) < 1e-3)
  {
    const double m = 0.5 * (a0 + a1);
    const double w = 1 - m;
    mean = std::min(Extinction(m) + da * da / (24 * w * w), cap);
    const double s = l0 + l1;
    centroid = s > 0 ? (l0 + 2 * l1) / (3 * s) : 0.5;
    return;
  }
  auto q1 = [](double w, double lw) { return w > 0 ? w * lw - w : 0.0; };
  auto q2 = [](double w, double lw)
  { return w > 0 ? w * lw - w - 0.5 * w * w * lw + 0.25 * w * w : 0.0; };
  const double w0 = 1 - a0, w1 = 1 - a1;
  const double lw0 = std::log1p(-a0), lw1 = std::log1p(-a1);
  // int_{a0}^{a1} -ln(1 - a) da = Q1(w1) - Q1(w0) in a (d/da = -d/dw, and -ln(1-a) = -ln w).
  const double i1 = q1(w1, lw1) - q1(w0, lw0);
  const double i2 = q2(w1, lw1) - q2(w0, lw0);
  mean = std::min(i1 / da, cap);
  centroid = i1 != 0 ? std::clamp((i2 - a0 * i1) / (da * i1), 0.0, 1.0) : 0.5;
}

} // namespace

//------------------------------------------------------------------------------
void PreIntegration::Build(const std::vector<float>& op, const std::vector<float>& rgb,
  double unitDistance, double rangeMin, double scale, double last)
{
  const std::size_t src = std::max<std::size_t>(op.size(), 1);
  const std::size_t n = std::max<std::size_t>(src, 2); // a lone entry is repeated
  this->Unit = unitDistance > 0 && std::isfinite(unitDistance) ? unitDistance : 1.0;
  this->Min = rangeMin;
  this->Scale = std::isfinite(scale) ? scale : 0.0;
  (void)last; // the tables' own last entry bounds positions (Locate clamps)
  this->Last = double(n - 1);
  this->A.resize(n);
  this->Rgb.resize(3 * n);
  this->L.resize(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    const std::size_t s = std::min(i, src - 1);
    this->A[i] = op.empty() ? 0.f : op[s];
    for (int c = 0; c < 3; ++c)
    {
      this->Rgb[3 * i + c] = rgb.size() < 3 * (s + 1) ? 1.f : rgb[3 * s + c];
    }
    this->L[i] = Extinction(this->A[i]);
  }
  this->Steep.assign(n - 1, 0);
  this->D.assign(n - 1, 0.0);
  this->E.assign(3 * (n - 1), 0.0);
  this->C.assign(3 * (n - 1), 0.f);
  this->T.assign(n, 0.0);
  this->K.assign(3 * n, 0.0);
  this->P.assign(3 * n, 0.0);
  for (std::size_t j = 0; j + 1 < n; ++j)
  {
    const double a0 = this->A[j], a1 = this->A[j + 1];
    double dc = 0;
    for (int c = 0; c < 3; ++c)
    {
      dc = std::max(dc, double(std::fabs(this->Rgb[3 * j + 3 + c] - this->Rgb[3 * j + c])));
    }
    const bool opaque = a0 > 0 || a1 > 0;
    this->Steep[j] = opaque &&
        ((a0 != a1 && std::fabs(this->L[j + 1] - this->L[j]) > SteepStep()) || dc > ColorStep())
      ? 1
      : 0;
    double mean = 0, centroid = 0.5;
    if (a0 > 0 || a1 > 0)
    {
      MeanExtinction(a0, a1, mean, centroid);
    }
    const double sigma = mean / this->Unit;
    this->D[j] = sigma;
    for (int c = 0; c < 3; ++c)
    {
      const double c0 = this->Rgb[3 * j + c], c1 = this->Rgb[3 * j + 3 + c];
      this->C[3 * j + c] = sigma > 0 ? float(c0 + (c1 - c0) * centroid) : 0.f;
      this->E[3 * j + c] = sigma * double(this->C[3 * j + c]);
    }
    this->T[j + 1] = this->T[j] + sigma;
    for (int c = 0; c < 3; ++c)
    {
      const double e = this->E[3 * j + c];
      this->K[3 * (j + 1) + c] = this->K[3 * j + c] + e;
      this->P[3 * (j + 1) + c] = this->P[3 * j + c] + e * (this->T[j] + 0.5 * sigma);
    }
  }
  // Sensitivity per interval, then its range-maximum levels.
  std::vector<float> g(n - 1, 0.f);
  for (std::size_t j = 0; j + 1 < n; ++j)
  {
    double dc = 0;
    for (int c = 0; c < 3; ++c)
    {
      dc = std::max(dc, double(std::fabs(this->Rgb[3 * j + 3 + c] - this->Rgb[3 * j + c])));
    }
    const double sigma = std::max(this->L[j], this->L[j + 1]) / this->Unit;
    g[j] = float((std::fabs(this->L[j + 1] - this->L[j]) / this->Unit + sigma * dc) * this->Scale);
  }
  this->SensitivityMax.assign(1, std::move(g));
  for (std::size_t w = 1; 2 * w <= n - 1; w *= 2)
  {
    const std::vector<float>& prev = this->SensitivityMax.back();
    std::vector<float> next(prev.size() - w);
    for (std::size_t i = 0; i < next.size(); ++i)
    {
      next[i] = std::max(prev[i], prev[i + w]);
    }
    this->SensitivityMax.push_back(std::move(next));
  }
}

//------------------------------------------------------------------------------
void PreIntegration::Material(int j, double f0, double f1, double& sigma, double color[3]) const
{
  const std::size_t i = std::size_t(j);
  const double a0 = this->A[i], da = double(this->A[i + 1]) - a0;
  if (!this->Steep[i])
  {
    sigma = this->D[i];
    for (int c = 0; c < 3; ++c)
    {
      color[c] = this->C[3 * i + c];
    }
    return;
  }
  const double b0 = a0 + f0 * da, b1 = a0 + f1 * da;
  double mean, centroid;
  MeanExtinction(b0, b1, mean, centroid);
  sigma = mean / this->Unit;
  centroid = f0 + (f1 - f0) * centroid;
  for (int c = 0; c < 3; ++c)
  {
    const double c0 = this->Rgb[3 * i + c], c1 = this->Rgb[3 * i + 3 + c];
    color[c] = c0 + (c1 - c0) * centroid;
  }
}

//------------------------------------------------------------------------------
void PreIntegration::SteepPartial(Point& p, double f) const
{
  double sigma, col[3];
  this->Material(p.j, 0.0, f, sigma, col);
  p.t = f * sigma;
  for (int c = 0; c < 3; ++c)
  {
    p.k[c] = p.t * col[c];
  }
}

//------------------------------------------------------------------------------
double PreIntegration::Sensitivity(double lo, double hi) const
{
  if (lo != lo)
  {
    lo = hi;
  }
  if (hi != hi)
  {
    hi = lo;
  }
  if (lo != lo || lo > hi || this->D.empty())
  {
    return 0.0;
  }
  auto position = [&](double s)
  {
    const double x = this->Scale == 0 ? 0.0 : (s - this->Min) * this->Scale;
    return x < 0 ? 0.0 : (x > this->Last ? this->Last : x);
  };
  // The intervals floor(x(lo)) .. ceil(x(hi)) - 1 hold every scalar of [lo, hi].
  const std::size_t last = this->D.size() - 1;
  const std::size_t i0 = std::min(std::size_t(std::floor(position(lo))), last);
  const std::size_t i1 =
    std::max(std::min(std::size_t(std::ceil(position(hi))), last + 1), i0 + 1) - 1;
  std::size_t q = 0;
  while ((std::size_t(2) << q) <= i1 - i0 + 1)
  {
    ++q;
  }
  const std::vector<float>& m = this->SensitivityMax[q];
  return std::max(m[i0], m[i1 + 1 - (std::size_t(1) << q)]);
}

//------------------------------------------------------------------------------
double PreIntegration::OpticalDepth(const Point& front, const Point& back, double length) const
{
  if (!front.valid || !back.valid || !(length > 0))
  {
    return 0.0;
  }
  if (front.j == back.j)
  {
    double sigma, col[3];
    this->Material(front.j, std::min(front.x, back.x) - front.j,
      std::max(front.x, back.x) - front.j, sigma, col);
    return length * sigma;
  }
  const bool fwd = back.x > front.x;
  const Point& lo = fwd ? front : back;
  const Point& hi = fwd ? back : front;
  Moments m;
  this->MomentsBetween(lo, hi, m);
  return length * m.dT / (hi.x - lo.x);
}

//------------------------------------------------------------------------------
void PreIntegration::Clamped(
  const Point& front, const Point& back, double length, double rgba[4]) const
{
  // Cut the piece where its (unclamped) position crosses 0 and Last; each part is either
  // inside the table (linear between its clamped ends) or outside (the end entry, constant).
  const double a = front.xr, b = back.xr;
  double cuts[4] = { 0, 0, 0, 1 };
  int n = 1;
  for (double edge : { 0.0, this->Last })
  {
    const double u = (edge - a) / (b - a);
    if (u > 0 && u < 1)
    {
      cuts[n++] = u;
    }
  }
  cuts[n++] = 1;
  if (n == 4 && cuts[2] < cuts[1])
  {
    std::swap(cuts[1], cuts[2]);
  }
  for (int q = 0; q + 1 < n; ++q)
  {
    Point p0, p1;
    this->LocateInto(a + (b - a) * cuts[q], p0);
    this->LocateInto(a + (b - a) * cuts[q + 1], p1);
    // Inside the parts the clamped positions are exact; mark them unclamped for Segment.
    p0.xr = p0.x;
    p1.xr = p1.x;
    double part[4];
    this->Segment(p0, p1, length * (cuts[q + 1] - cuts[q]), part);
    const double w = 1 - rgba[3];
    for (int c = 0; c < 4; ++c)
    {
      rgba[c] += w * part[c];
    }
  }
}

//------------------------------------------------------------------------------
void PreIntegration::MomentsBetween(const Point& lo, const Point& hi, Moments& m) const
{
  const std::size_t l = std::size_t(lo.j), h = std::size_t(hi.j);
  // Three pieces in x: the rest of interval l, the whole intervals l+1 .. h-1 (from the prefix
  // tables), the start of interval h. Colour is taken as constant inside each end piece (its
  // own Q is 0); the pieces' Q about the segment's middle follow by shifting each piece's
  // centre (parallel axes).
  double t1 = this->D[l] - lo.t, front[3];
  const double t3 = hi.t;
  if (this->Steep[l])
  {
    // Directly rather than as the interval's total less the part before lo (both exact for
    // linear opacity; this keeps the piece's colour free of the difference's rounding).
    double sigma;
    this->Material(lo.j, lo.x - lo.j, 1.0, sigma, front);
    t1 = (1 - (lo.x - lo.j)) * sigma;
  }
  const double t2 = this->T[h] - this->T[l + 1];
  m.dT = t1 + t2 + t3;
  const double half = 0.5 * m.dT;
  const double s1 = 0.5 * t1 - half, s2 = t1 + 0.5 * t2 - half, s3 = t1 + t2 + 0.5 * t3 - half;
  const double mid2 = 0.5 * (this->T[l + 1] + this->T[h]);
  for (int c = 0; c < 3; ++c)
  {
    const double k1 = this->Steep[l] ? t1 * front[c] : this->E[3 * l + c] - lo.k[c];
    const double k3 = hi.k[c];
    const double k2 = this->K[3 * h + c] - this->K[3 * (l + 1) + c];
    const double q2 = (this->P[3 * h + c] - this->P[3 * (l + 1) + c]) - mid2 * k2;
    m.dK[c] = k1 + k2 + k3;
    m.Q[c] = q2 + s1 * k1 + s2 * k2 + s3 * k3;
  }
}

//------------------------------------------------------------------------------
void PreIntegration::Piece(
  const Point& front, const Point& back, double length, int splits, double rgba[4]) const
{
  const bool steepEnds = this->Steep[std::size_t(front.j)] || this->Steep[std::size_t(back.j)];
  if (front.j == back.j || (steepEnds && std::abs(front.j - back.j) <= 2))
  {
    this->Exact(front, back, length, rgba);
    return;
  }
  const bool fwd = back.x > front.x;
  const Point& lo = fwd ? front : back;
  const Point& hi = fwd ? back : front;
  const double dx = hi.x - lo.x;
  Moments m;
  if (dx >= FastSpan())
  {
    m.dT = hi.T - lo.T;
    const double mid = 0.5 * (lo.T + hi.T);
    for (int c = 0; c < 3; ++c)
    {
      m.dK[c] = hi.K[c] - lo.K[c];
      m.Q[c] = (hi.P[c] - lo.P[c]) - mid * m.dK[c];
    }
  }
  else
  {
    this->MomentsBetween(lo, hi, m);
  }
  const double k = length / dx;
  const double tau = k * m.dT;
  if (!(tau > 0))
  {
    rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0;
    return;
  }
  if (tau > SplitDepth())
  {
    if (splits == 0)
    {
      // Still thick after MaxSplits() halvings (only where the extinction grows without bound
      // towards opacity 1): interval by interval.
      this->Exact(front, back, length, rgba);
      return;
    }
    // The scalar is linear along the segment, so its middle is at the middle table position.
    const Point mid = this->Locate(0.5 * (front.x + back.x));
    double a[4], b[4] = { 0, 0, 0, 0 };
    this->Piece(front, mid, 0.5 * length, splits - 1, a);
    if (a[3] < 1 - 1e-9) // nothing shows through an opaque front half
    {
      this->Piece(mid, back, 0.5 * length, splits - 1, b);
    }
    for (int q = 0; q < 4; ++q)
    {
      rgba[q] = a[q] + (1 - a[3]) * b[q];
    }
    return;
  }
  this->Fit(tau, k, m.dT, m.dK, m.Q, fwd, rgba);
}

//------------------------------------------------------------------------------
void PreIntegration::Exact(
  const Point& front, const Point& back, double length, double rgba[4]) const
{
  rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0;
  const double lo = std::min(front.x, back.x), hi = std::max(front.x, back.x);
  const double dx = hi - lo;
  const bool fwd = back.x >= front.x;
  const int j0 = fwd ? front.j : back.j, j1 = fwd ? back.j : front.j;
  for (int q = 0; q <= j1 - j0; ++q)
  {
    const int j = fwd ? j0 + q : j1 - q;
    const double f0 = std::max(lo, double(j)) - j, f1 = std::min(hi, double(j + 1)) - j;
    if (f1 < f0 || (f1 == f0 && dx > 0))
    {
      continue;
    }
    // The piece's share of the segment's length (all of it when the scalar does not change).
    const double share = dx > 0 ? (f1 - f0) / dx : 1.0;
    this->Interval(j, f0, f1, length * share, fwd, 0, rgba);
  }
}

//------------------------------------------------------------------------------
void PreIntegration::Interval(
  int j, double f0, double f1, double length, bool fwd, int depth, double rgba[4]) const
{
  double sigma, col[3];
  this->Material(j, f0, f1, sigma, col);
  const double tau = length * sigma;
  // Inside a steep interval colour and extinction change along the piece: a piece thicker than
  // 1/4 in optical depth is halved, front half first (towards opacity 1 the extinction grows
  // without bound, so the halving follows it down to 2^-20 of the interval).
  if (tau > 0.25 && depth < 20 && this->Steep[std::size_t(j)] && f1 > f0 && rgba[3] < 1 - 1e-9)
  {
    const double m = 0.5 * (f0 + f1);
    this->Interval(j, fwd ? f0 : m, fwd ? m : f1, 0.5 * length, fwd, depth + 1, rgba);
    this->Interval(j, fwd ? m : f0, fwd ? f1 : m, 0.5 * length, fwd, depth + 1, rgba);
    return;
  }
  const double alpha = -std::expm1(-tau);
  const double w = (1 - rgba[3]) * alpha;
  for (int c = 0; c < 3; ++c)
  {
    rgba[c] += w * col[c];
  }
  rgba[3] += w;
}

//------------------------------------------------------------------------------
void PreIntegration::SegmentByIntervals(
  const Point& front, const Point& back, double length, double rgba[4]) const
{
  rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0;
  if (!front.valid || !back.valid || !(length > 0) || this->D.empty())
  {
    return;
  }
  this->Exact(front, back, length, rgba);
}

} // namespace ov
