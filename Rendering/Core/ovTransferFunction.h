// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file ovTransferFunction.h
 * @brief Colour and opacity tables for scalar voxels, with VTK's semantics.
 *
 * The tables hold N entries spaced evenly over [rangeMin, rangeMax]; between entries the
 * functions are linear, outside the range they are clamped to the end entries (VTK's default).
 * Colour is non-premultiplied RGB in [0,1] (SetTables clamps both tables to [0,1], NaN to 0);
 * opacity is the opacity of a path of length
 * unitDistance (world units) through material of that value, as vtkVolumeProperty's scalar
 * opacity with ScalarOpacityUnitDistance. A NaN scalar is fully transparent.
 */
#pragma once

#include "ovPreIntegration.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace ov
{

/**
 * What a ray composites per sample of point data at one step length: the colour and the opacity
 * of a whole step for every table entry (opacity corrected once, 1 - (1 - a)^(step / unit)),
 * and the opacity per unit distance for partial steps. At least two entries (a lone entry is
 * repeated), so every lookup has a right neighbour. Made by TransferFunction::Steps().
 */
struct StepTable
{
  double Min = 0.0;         ///< scalar of entry 0
  double Scale = 0.0;       ///< entries per scalar unit (0: everything maps to entry 0)
  double Last = 0.0;        ///< position of the last entry of the function (N - 1)
  std::size_t LastPair = 0; ///< last entry i that has an entry i + 1 in the tables
  double UnitDistance = 1.0;
  double StepLength = 1.0;
  std::vector<float> RGBA;    ///< r, g, b, opacity of one whole step, per entry
  std::vector<float> Opacity; ///< opacity per unit distance, per entry

  /// Entry i and weight w of scalar s (linear between i and i + 1); false for NaN.
  bool Lookup(double s, std::size_t& i, float& w) const
  {
    if (s != s)
    {
      return false;
    }
    double x = this->Scale == 0 ? 0.0 : (s - this->Min) * this->Scale;
    x = x < 0 ? 0 : (x > this->Last ? this->Last : x);
    i = static_cast<std::size_t>(x);
    if (i + 1 > this->LastPair)
    {
      i = this->LastPair;
    }
    w = float(x - double(i));
    return true;
  }
};

class TransferFunction
{
public:
  /// A control point of a piecewise-linear function: scalar, r, g, b, opacity.
  using Node = std::array<double, 5>;

  /// Samples the piecewise-linear function through `nodes` (sorted by scalar, at least one)
  /// at `resolution` (>= 2) entries over [nodes.front()[0], nodes.back()[0]].
  static TransferFunction FromNodes(
    const std::vector<Node>& nodes, int resolution = 1024, double unitDistance = 1.0);

  /// Sets the tables (rgb: 3*N values, opacity: N values, N >= 1) and prepares lookups.
  void SetTables(double rangeMin, double rangeMax, std::vector<float> rgb,
    std::vector<float> opacity, double unitDistance = 1.0);

  int Size() const { return static_cast<int>(this->Opacity.size()); }
  double RangeMin() const { return this->Min; }
  double RangeMax() const { return this->Max; }
  double UnitDistance() const { return this->Unit; }
  const std::vector<float>& RGB() const { return this->Rgb; }
  const std::vector<float>& OpacityTable() const { return this->Opacity; }

  /// Fractional table position of scalar s, clamped to [0, N-1]; NaN maps to -1 (transparent).
  double Position(double s) const
  {
    if (s != s)
    {
      return -1.0;
    }
    if (this->Scale == 0.0)
    {
      return 0.0;
    }
    const double x = (s - this->Min) * this->Scale;
    return x < 0 ? 0.0 : (x > this->Last ? this->Last : x);
  }

  /// The per-step table for samples `stepLength` apart (world units, > 0).
  StepTable Steps(double stepLength) const;

  /// The pre-integration tables of these tables (ovPreIntegration.h), built by SetTables.
  const PreIntegration& PreIntegrated() const { return this->Pre; }

  /// Interpolated opacity per unit distance at scalar s.
  float OpacityAt(double s) const;
  /// Interpolated colour at scalar s.
  std::array<float, 3> ColorAt(double s) const;

  /**
   * Conservative emptiness test: false only if the opacity is exactly 0 for every scalar in
   * [lo, hi], and on the table entry beyond each end (NaN bounds are ignored; lo > hi is an empty
   * interval). O(1) by a prefix count of the entries with positive opacity.
   */
  bool MayBeVisible(double lo, double hi) const;

  /**
   * The other side of MayBeVisible: true only if MayBeVisible(a, b) is true for every interval
   * [a, b] inside [lo, hi] with a <= b (every table entry MayBeVisible could look at for such an
   * interval has positive opacity). Lets the octree mark a block whose value range lies in the
   * visible part of the function non-empty without reading its voxels. O(1).
   */
  bool AlwaysVisible(double lo, double hi) const;

  /// Both tests in one lookup: 0 where MayBeVisible(lo, hi) is false, 2 where
  /// AlwaysVisible(lo, hi) is true, 1 otherwise.
  int Visibility(double lo, double hi) const;

  /// True if every entry has zero opacity.
  bool IsFullyTransparent() const { return this->PositivePrefix.back() == 0; }

  /// The table entries [i0, i1] that MayBeVisible() and AlwaysVisible() look at for [lo, hi]
  /// (lo <= hi, not NaN): every interval inside [lo, hi] looks at entries inside [i0, i1]. False
  /// for an empty table or interval.
  bool VisibilityWindow(double lo, double hi, std::size_t& i0, std::size_t& i1) const
  {
    return lo <= hi && this->EntryWindow(lo, hi, i0, i1);
  }
  /// Prefix count of the entries with opacity > 0 (N + 1 values, [i] = such entries below i):
  /// with the range and size, all that MayBeVisible() depends on.
  const std::vector<std::uint32_t>& PositivePrefixCounts() const { return this->PositivePrefix; }

  /// True when MayBeVisible() answers alike for every interval under both functions (same range
  /// and table size, opacity > 0 at the same entries): an octree classified with one is exactly
  /// the octree of the other, so a colour edit or a change of non-zero opacities needs no
  /// Octree::Reclassify().
  bool SameVisibility(const TransferFunction& other) const
  {
    if (this->Parts.size() != other.Parts.size() || this->Weights != other.Weights)
    {
      return false;
    }
    for (std::size_t c = 0; c < this->Parts.size(); ++c)
    {
      if (!this->Parts[c].SameVisibility(other.Parts[c]))
      {
        return false;
      }
    }
    return this->Min == other.Min && this->Max == other.Max && this->Scale == other.Scale &&
      this->PositivePrefix == other.PositivePrefix;
  }

  /**
   * Independent components (VTK's IndependentComponents on with a function per component, as
   * vtkVolumeProperty's GetRGBTransferFunction(c) / GetScalarOpacity(c) /
   * GetScalarOpacityUnitDistance(c) / GetComponentWeight(c)): component c of a volume with
   * Volume::components == Components().size() (2 to 4) is classified by Components()[c] and
   * weighted by ComponentWeights()[c] in [0, 1]; a component of weight 0 adds nothing. The
   * samples combine as VTK's GPU ray cast mapper combines them (ovClassify.h,
   * IndependentClassifier); the octree calls a cell empty only where every component of
   * positive weight has zero opacity. This function's own tables stay those given to
   * SetTables (unused by the classification). Empty vectors (the default): one function.
   */
  void SetComponents(std::vector<TransferFunction> functions, std::vector<double> weights);
  const std::vector<TransferFunction>& Components() const { return this->Parts; }
  const std::vector<double>& ComponentWeights() const { return this->Weights; }
  bool HasComponents() const { return !this->Parts.empty(); }

  /// Empty string when usable, else what is wrong.
  std::string Validate() const;

private:
  // The table entries [i0, i1] that bound the interpolant on [lo, hi] (lo <= hi, not NaN), one
  // entry of slack on each side; false for an empty table.
  bool EntryWindow(double lo, double hi, std::size_t& i0, std::size_t& i1) const;

  double Min = 0.0;
  double Max = 1.0;
  double Scale = 0.0;
  double Last = 0.0;
  double Unit = 1.0;
  std::vector<float> Rgb{ 1.f, 1.f, 1.f };
  std::vector<float> Opacity{ 0.f };
  std::vector<std::uint32_t> PositivePrefix{ 0, 0 }; // [i] = entries < i with opacity > 0
  PreIntegration Pre;
  std::vector<TransferFunction> Parts; // independent components (SetComponents)
  std::vector<double> Weights;
};

} // namespace ov
