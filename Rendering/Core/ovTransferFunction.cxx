// SPDX-License-Identifier: BSD-3-Clause
#include "ovTransferFunction.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

namespace ov
{

//------------------------------------------------------------------------------
TransferFunction TransferFunction::FromNodes(
  const std::vector<Node>& nodes, int resolution, double unitDistance)
{
  TransferFunction tf;
  if (nodes.empty())
  {
    return tf;
  }
  resolution = std::max(resolution, 2);
  const double lo = nodes.front()[0];
  const double hi = std::max(nodes.back()[0], lo);
  std::vector<float> rgb(3 * std::size_t(resolution));
  std::vector<float> op(resolution);
  std::size_t seg = 0;
  for (int i = 0; i < resolution; ++i)
  {
    const double s = hi > lo ? lo + (hi - lo) * i / (resolution - 1) : lo;
    while (seg + 1 < nodes.size() && nodes[seg + 1][0] < s)
    {
      ++seg;
    }
    const Node& a = nodes[seg];
    const Node& b = nodes[std::min(seg + 1, nodes.size() - 1)];
    const double w = b[0] > a[0] ? std::clamp((s - a[0]) / (b[0] - a[0]), 0.0, 1.0) : 0.0;
    for (int c = 0; c < 3; ++c)
    {
      rgb[3 * i + c] = float(a[1 + c] + w * (b[1 + c] - a[1 + c]));
    }
    op[i] = float(a[4] + w * (b[4] - a[4]));
  }
  tf.SetTables(lo, hi, std::move(rgb), std::move(op), unitDistance);
  return tf;
}

//------------------------------------------------------------------------------
void TransferFunction::SetTables(double rangeMin, double rangeMax, std::vector<float> rgb,
  std::vector<float> opacity, double unitDistance)
{
  this->Min = rangeMin;
  this->Max = rangeMax;
  this->Rgb = std::move(rgb);
  this->Opacity = std::move(opacity);
  this->Unit = unitDistance;
  const std::size_t n = this->Opacity.size();
  this->Last = n > 0 ? double(n - 1) : 0.0;
  this->Scale = (rangeMax > rangeMin && n > 1) ? double(n - 1) / (rangeMax - rangeMin) : 0.0;
  if (!std::isfinite(this->Scale))
  {
    this->Scale = 0.0;
  }
  this->PositivePrefix.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
  {
    // Opacities are clamped to [0,1] here so that every later use can rely on it.
    float& o = this->Opacity[i];
    o = (o > 0.f) ? (o < 1.f ? o : 1.f) : 0.f; // NaN -> 0
    this->PositivePrefix[i + 1] = this->PositivePrefix[i] + (o > 0.f ? 1u : 0u);
  }
  if (this->Rgb.size() < 3 * n)
  {
    this->Rgb.resize(3 * n, 1.f);
  }
  // Colours too: a colour outside [0,1] (or NaN) would break premultiplied colour <= alpha.
  for (float& c : this->Rgb)
  {
    c = (c > 0.f) ? (c < 1.f ? c : 1.f) : 0.f; // NaN -> 0
  }
  // Pre-integration's tables change with these and only with these (about 0.3 ms for 4096).
  this->Pre.Build(this->Opacity, this->Rgb, this->Unit, this->Min, this->Scale, this->Last);
}

//------------------------------------------------------------------------------
StepTable TransferFunction::Steps(double stepLength) const
{
  StepTable t;
  const std::size_t n = this->Opacity.size();
  if (n == 0)
  {
    return t;
  }
  const std::size_t m = std::max<std::size_t>(n, 2); // a lone entry is repeated
  t.Min = this->Min;
  t.Scale = this->Scale;
  t.Last = this->Last;
  t.LastPair = m - 2;
  t.UnitDistance = this->Unit;
  t.StepLength = stepLength;
  t.RGBA.resize(4 * m);
  t.Opacity.resize(m);
  const double ratio = stepLength / this->Unit;
  for (std::size_t i = 0; i < m; ++i)
  {
    const std::size_t src = std::min(i, n - 1);
    const float op = this->Opacity[src];
    t.Opacity[i] = op;
    for (int q = 0; q < 3; ++q)
    {
      t.RGBA[4 * i + q] = this->Rgb[3 * src + q];
    }
    t.RGBA[4 * i + 3] = float(-std::expm1(ratio * std::log1p(-double(op))));
  }
  return t;
}

//------------------------------------------------------------------------------
float TransferFunction::OpacityAt(double s) const
{
  const double x = this->Position(s);
  if (x < 0 || this->Opacity.empty())
  {
    return 0.f;
  }
  const std::size_t i = std::min(std::size_t(x), this->Opacity.size() - 1);
  const std::size_t j = std::min(i + 1, this->Opacity.size() - 1);
  const float f = float(x - double(i));
  return this->Opacity[i] + f * (this->Opacity[j] - this->Opacity[i]);
}

//------------------------------------------------------------------------------
std::array<float, 3> TransferFunction::ColorAt(double s) const
{
  double x = this->Position(s);
  if (this->Opacity.empty())
  {
    return { 0.f, 0.f, 0.f };
  }
  x = x < 0 ? 0 : x;
  const std::size_t i = std::min(std::size_t(x), this->Opacity.size() - 1);
  const std::size_t j = std::min(i + 1, this->Opacity.size() - 1);
  const float f = float(x - double(i));
  std::array<float, 3> c{};
  for (int k = 0; k < 3; ++k)
  {
    c[k] = this->Rgb[3 * i + k] + f * (this->Rgb[3 * j + k] - this->Rgb[3 * i + k]);
  }
  return c;
}

//------------------------------------------------------------------------------
bool TransferFunction::MayBeVisible(double lo, double hi) const
{
  if (lo != lo)
  {
    lo = hi;
  }
  if (hi != hi)
  {
    hi = lo;
  }
  if (lo != lo || lo > hi)
  {
    return false;
  }
  std::size_t i0, i1;
  return this->EntryWindow(lo, hi, i0, i1) &&
    this->PositivePrefix[i1 + 1] > this->PositivePrefix[i0];
}

//------------------------------------------------------------------------------
bool TransferFunction::EntryWindow(double lo, double hi, std::size_t& i0, std::size_t& i1) const
{
  // Entries floor(x(lo)) .. ceil(x(hi)) bound the linear interpolant on [lo, hi]; one more entry
  // on each side keeps the test conservative for samples computed in single precision (the SIMD
  // path's table position is off by at most 1/64 of an entry, see FastPathApplies), so a sample
  // in an empty cell is exactly transparent in every path and skipping stays invisible.
  const std::size_t n = this->Opacity.size();
  if (n == 0)
  {
    return false;
  }
  // Positions are in [0, N-1]: floor and ceil by truncation (a libm call each without SSE4.1).
  const double p0 = this->Position(lo), p1 = this->Position(hi);
  const std::size_t f0 = std::size_t(p0), t1 = std::size_t(p1);
  const std::size_t c1 = t1 + (double(t1) < p1 ? 1 : 0);
  i0 = f0 >= 1 ? f0 - 1 : 0;
  i1 = std::min(c1 + 1, n - 1);
  return true;
}

//------------------------------------------------------------------------------
bool TransferFunction::AlwaysVisible(double lo, double hi) const
{
  // NaN bounds or an empty interval: nothing to promise.
  if (!(lo <= hi))
  {
    return false;
  }
  // A sub-interval's window lies inside [lo, hi]'s (Position is monotonic) and is never empty,
  // so if every entry of the big window is positive, so is one of every smaller window.
  std::size_t i0, i1;
  return this->EntryWindow(lo, hi, i0, i1) &&
    this->PositivePrefix[i1 + 1] - this->PositivePrefix[i0] == i1 + 1 - i0;
}

//------------------------------------------------------------------------------
int TransferFunction::Visibility(double lo, double hi) const
{
  if (!(lo <= hi))
  {
    return this->MayBeVisible(lo, hi) ? 1 : 0; // NaN bounds, empty interval
  }
  std::size_t i0, i1;
  if (!this->EntryWindow(lo, hi, i0, i1))
  {
    return 0;
  }
  const std::size_t positive = this->PositivePrefix[i1 + 1] - this->PositivePrefix[i0];
  return positive == 0 ? 0 : (positive == i1 + 1 - i0 ? 2 : 1);
}

//------------------------------------------------------------------------------
std::string TransferFunction::Validate() const
{
  std::ostringstream err;
  if (this->Opacity.empty())
  {
    err << "transfer function has no entries; ";
  }
  if (!std::isfinite(this->Min) || !std::isfinite(this->Max) || this->Max < this->Min)
  {
    err << "transfer function range is invalid; ";
  }
  if (!(this->Unit > 0) || !std::isfinite(this->Unit))
  {
    err << "unit distance must be finite and > 0; ";
  }
  if (this->Parts.size() == 1 || this->Parts.size() > 4 ||
    this->Weights.size() != this->Parts.size())
  {
    err << "independent components need 2 to 4 functions and one weight each; ";
  }
  for (std::size_t c = 0; c < this->Parts.size(); ++c)
  {
    const std::string e = this->Parts[c].Validate();
    if (!e.empty())
    {
      err << "component " << c << ": " << e;
    }
    if (this->Parts[c].HasComponents())
    {
      err << "component " << c << " has components of its own; ";
    }
    if (c < this->Weights.size() && !(this->Weights[c] >= 0 && this->Weights[c] <= 1))
    {
      err << "component " << c << "'s weight must lie in [0, 1]; ";
    }
  }
  return err.str();
}

//------------------------------------------------------------------------------
void TransferFunction::SetComponents(
  std::vector<TransferFunction> functions, std::vector<double> weights)
{
  this->Parts = std::move(functions);
  this->Weights = std::move(weights);
}

} // namespace ov
