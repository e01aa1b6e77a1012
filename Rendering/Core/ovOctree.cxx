// SPDX-License-Identifier: BSD-3-Clause
#include "ovOctree.h"

#include "ovParallel.h"
#include "ovVoxels.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <type_traits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace ov
{

namespace
{
constexpr double Inf = std::numeric_limits<double>::infinity();

// Sets bit i (of words[i / 64]) for each of the n code pairs (lo[i], hi[i]) with lo[i] <= a and
// hi[i] >= b, clears the others; 16 pairs at a time where SSE2 is there.
void MarkInside(const std::uint8_t* lo, const std::uint8_t* hi, int n, std::uint8_t a,
  std::uint8_t b, std::uint64_t* words)
{
  std::fill(words, words + (n + 63) / 64, std::uint64_t(0));
  int i = 0;
#if defined(__SSE2__)
  const __m128i va = _mm_set1_epi8(char(a)), vb = _mm_set1_epi8(char(b));
  for (; i + 16 <= n; i += 16)
  {
    const __m128i l = _mm_loadu_si128(reinterpret_cast<const __m128i*>(lo + i));
    const __m128i h = _mm_loadu_si128(reinterpret_cast<const __m128i*>(hi + i));
    const __m128i inside =
      _mm_and_si128(_mm_cmpeq_epi8(_mm_min_epu8(l, va), l), _mm_cmpeq_epi8(_mm_max_epu8(h, vb), h));
    words[i >> 6] |= std::uint64_t(std::uint32_t(_mm_movemask_epi8(inside))) << (i & 63);
  }
#endif
  for (; i < n; ++i)
  {
    if (lo[i] <= a && hi[i] >= b)
    {
      words[i >> 6] |= std::uint64_t(1) << (i & 63);
    }
  }
}

void Widen(double v, double& lo, double& hi)
{
  // NaN fails both comparisons and so never widens a range.
  if (v < lo)
  {
    lo = v;
  }
  if (v > hi)
  {
    hi = v;
  }
}
} // namespace

//------------------------------------------------------------------------------
void Octree::CountLevel::Set(std::size_t i, std::uint64_t value)
{
  switch (this->Width)
  {
    case 1:
      this->Bytes[i] = std::uint8_t(value);
      break;
    case 2:
    {
      const std::uint16_t v = std::uint16_t(value);
      std::memcpy(&this->Bytes[2 * i], &v, 2);
      break;
    }
    default:
    {
      const std::uint32_t v = std::uint32_t(value);
      std::memcpy(&this->Bytes[4 * i], &v, 4);
      break;
    }
  }
}

//------------------------------------------------------------------------------
void Octree::Clear()
{
  this->LevelDims.clear();
  this->Mask.clear();
  this->Counts.clear();
  this->RangeLo.clear();
  this->RangeHi.clear();
  this->RowNoValue.clear();
  this->CoarseLo.clear();
  this->CoarseHi.clear();
  this->CoarseDirty.clear();
  this->ClassifiedKnown = false;
  this->ClassifiedPrefix.clear();
  this->Coarse = 1;
}

//------------------------------------------------------------------------------
void Octree::Allocate(const std::array<std::int64_t, 3>& cellDims, bool withRanges)
{
  this->LevelDims.clear();
  this->LevelDims.push_back(cellDims);
  std::array<std::int64_t, 3> d = cellDims;
  // Level 1 always exists (the mask lives there), even for a single cell.
  do
  {
    for (auto& v : d)
    {
      v = (v + 1) / 2;
    }
    this->LevelDims.push_back(d);
  } while (d[0] > 1 || d[1] > 1 || d[2] > 1);

  auto cells = [](const std::array<std::int64_t, 3>& v)
  { return static_cast<std::size_t>(v[0] * v[1] * v[2]); };
  this->Mask.assign(cells(this->LevelDims[1]), 0);
  this->Counts.resize(this->LevelDims.size() > 2 ? this->LevelDims.size() - 2 : 0);
  for (std::size_t L = 2; L < this->LevelDims.size(); ++L)
  {
    // A level-L cell holds at most 8^L level-0 cells.
    const double maxCount = std::pow(8.0, double(L));
    CountLevel& c = this->Counts[L - 2];
    c.Width = maxCount <= 255 ? 1 : (maxCount <= 65535 ? 2 : 4);
    c.Bytes.assign(cells(this->LevelDims[L]) * std::size_t(c.Width), 0);
  }
  if (withRanges)
  {
    this->Coarse = std::max(1, std::min(CoarseLevel, int(this->LevelDims.size()) - 1));
    const std::size_t coarse = cells(this->LevelDims[std::size_t(this->Coarse)]);
    // Whole bricks (RangeIndex); the entries of a brick beyond the grid are never used.
    const std::size_t brick = std::size_t(1) << (3 * (this->Coarse - 1));
    this->RangeLo.assign(coarse * brick, 0);
    this->RangeHi.assign(coarse * brick, 0);
    this->RowNoValue.assign(std::size_t(this->LevelDims[1][1] * this->LevelDims[1][2]), 0);
    this->CoarseLo.assign(coarse, 255);
    this->CoarseHi.assign(coarse, 0);
    this->CoarseDirty.assign(coarse, 0);
  }
  else
  {
    this->RangeLo.clear();
    this->RangeHi.clear();
    this->RowNoValue.clear();
    this->CoarseLo.clear();
    this->CoarseHi.clear();
    this->CoarseDirty.clear();
    this->Coarse = 1;
  }
}

//------------------------------------------------------------------------------
void Octree::QuantizeRange(double lo, double hi, std::uint8_t& qlo, std::uint8_t& qhi) const
{
  // Codes: 0 = -inf, 255 = +inf, c in 1..254 = ValueMin + c*w. A bin of slack on each side keeps
  // the stored range a superset of the true one whatever the rounding.
  if (!(lo <= hi))
  {
    qlo = 255; // empty: only NaN values
    qhi = 0;
    return;
  }
  if (!(this->QuantInverse > 0))
  {
    qlo = 0;
    qhi = 255;
    return;
  }
  // The inverse bin width instead of a division per block: a rounding error of far less than
  // the bin of slack on each side.
  const double ulo = (lo - this->ValueMin) * this->QuantInverse;
  const double uhi = (hi - this->ValueMin) * this->QuantInverse;
  // floor and ceil of non-negative values by truncation (a libm call each without SSE4.1).
  if (ulo >= 2)
  {
    qlo = ulo >= 255 ? std::uint8_t(254) : std::uint8_t(int(ulo) - 1);
  }
  else
  {
    qlo = 0;
  }
  if (uhi <= 253)
  {
    const int t = uhi > 0 ? int(uhi) : 0;
    qhi = std::uint8_t(std::max(t + (double(t) < uhi ? 1 : 0) + 1, 1));
  }
  else
  {
    qhi = 255;
  }
}

//------------------------------------------------------------------------------
void Octree::DequantizeRange(std::uint8_t qlo, std::uint8_t qhi, double& lo, double& hi) const
{
  if (qlo > qhi)
  {
    lo = Inf;
    hi = -Inf;
    return;
  }
  const double w = (this->ValueMax - this->ValueMin) / 255.0;
  lo = qlo == 0 ? -Inf : this->ValueMin + qlo * w;
  hi = qhi == 255 ? Inf : this->ValueMin + qhi * w;
}

//------------------------------------------------------------------------------
std::uint8_t Octree::ClassifyBlock(const Volume& volume, const TransferFunction* tf,
  std::int64_t bx, std::int64_t by, std::int64_t bz, bool storeRange, bool* noValue)
{
  const auto& cd = this->LevelDims[0];
  const bool point = volume.centering == Centering::Point;
  double blockLo = Inf, blockHi = -Inf;
  // The cells of the block that `visible(lo, hi)` calls non-empty, from the values v the cells
  // read (3^3 points, or 2^3 cell values); widens blockLo/blockHi to the values' range if asked.
  // With `whole`, one Visibility test over the union of the cells' ranges decides all of them
  // where it is transparent or visible throughout (as Build does), else each cell decides.
  auto cellMask =
    [&](const double(&v)[3][3][3], auto&& visible, bool widenBlock, const TransferFunction* whole)
  {
    std::uint8_t mask = 0, valued = 0;
    double cellLo[8], cellHi[8];
    double allLo = Inf, allHi = -Inf;
    for (int cz = 0; cz < 2; ++cz)
    {
      for (int cy = 0; cy < 2; ++cy)
      {
        for (int cx = 0; cx < 2; ++cx)
        {
          if (2 * bx + cx >= cd[0] || 2 * by + cy >= cd[1] || 2 * bz + cz >= cd[2])
          {
            continue;
          }
          const int bit = cx | cy << 1 | cz << 2;
          if (this->Packed)
          {
            if (AlphaOf(std::uint32_t(v[cz][cy][cx])) > 0)
            {
              mask |= std::uint8_t(1u << bit);
            }
            continue;
          }
          double lo = Inf, hi = -Inf;
          if (point)
          {
            for (int c = 0; c < 8; ++c)
            {
              Widen(v[cz + (c >> 2)][cy + ((c >> 1) & 1)][cx + (c & 1)], lo, hi);
            }
          }
          else
          {
            Widen(v[cz][cy][cx], lo, hi);
          }
          if (!(lo <= hi))
          {
            if (noValue)
            {
              *noValue = true;
            }
            continue; // no value but NaN: empty under every function
          }
          if (widenBlock)
          {
            Widen(lo, blockLo, blockHi);
            Widen(hi, blockLo, blockHi);
          }
          valued |= std::uint8_t(1u << bit);
          cellLo[bit] = lo;
          cellHi[bit] = hi;
          allLo = std::min(allLo, lo);
          allHi = std::max(allHi, hi);
        }
      }
    }
    if (this->Packed || !valued)
    {
      return mask;
    }
    const int visibility = whole ? whole->Visibility(allLo, allHi) : 1;
    if (visibility != 1)
    {
      return visibility == 2 ? valued : std::uint8_t(0);
    }
    for (int bit = 0; bit < 8; ++bit)
    {
      if (((valued >> bit) & 1u) && visible(cellLo[bit], cellHi[bit]))
      {
        mask |= std::uint8_t(1u << bit);
      }
    }
    return mask;
  };
  std::uint8_t mask = 0;
  DispatchVoxels(volume,
    [&](const auto& vox)
    {
      using T = typename std::decay_t<decltype(vox)>::Stored;
      double v[3][3][3];
      if constexpr (IsTuple<T>)
      {
        if (tf && tf->HasComponents())
        {
          // Independent components: a cell is empty only where every component of positive
          // weight is transparent over the values it reads. No value range is kept (Reclassify
          // reads these blocks again).
          const auto& parts = tf->Components();
          const auto& weights = tf->ComponentWeights();
          const int n = std::min(vox.Components(), int(parts.size()));
          for (int c = 0; c < n; ++c)
          {
            if (!(weights[std::size_t(c)] > 0) || mask == 0xff)
            {
              continue;
            }
            if (point)
            {
              vox.template ComponentBlock<3>(c, 2 * bx, 2 * by, 2 * bz, v);
            }
            else
            {
              vox.template ComponentBlock<2>(c, 2 * bx, 2 * by, 2 * bz, v);
            }
            const TransferFunction& part = parts[std::size_t(c)];
            mask |= cellMask(
              v, [&](double lo, double hi) { return part.MayBeVisible(lo, hi); }, false, nullptr);
          }
          blockLo = -Inf;
          blockHi = Inf;
          return;
        }
      }
      // Load the values the block's cells read once: 3^3 points, or 2^3 cell values.
      if (point)
      {
        vox.template Block<3>(2 * bx, 2 * by, 2 * bz, v);
      }
      else
      {
        vox.template Block<2>(2 * bx, 2 * by, 2 * bz, v);
      }
      mask = cellMask(
        v, [&](double lo, double hi) { return tf && tf->MayBeVisible(lo, hi); }, true, tf);
    });
  if (storeRange && !this->Packed)
  {
    const std::size_t r = this->RangeIndex(bx, by, bz);
    this->QuantizeRange(blockLo, blockHi, this->RangeLo[r], this->RangeHi[r]);
  }
  return mask;
}

//------------------------------------------------------------------------------
std::uint8_t Octree::ChildrenInside(std::int64_t bx, std::int64_t by, std::int64_t bz) const
{
  const auto& cd = this->LevelDims[0];
  // Bits x | y << 1 | z << 2 of the children that exist along each axis.
  const unsigned x = 2 * bx + 1 < cd[0] ? 0x55u * 3u : 0x55u; // 0xff or 0x55
  const unsigned y = 2 * by + 1 < cd[1] ? 0xffu : 0x33u;
  const unsigned z = 2 * bz + 1 < cd[2] ? 0xffu : 0x0fu;
  return std::uint8_t(x & y & z);
}

//------------------------------------------------------------------------------
bool Octree::CodeWindows(
  const TransferFunction& tf, std::uint32_t (&start)[256], std::uint32_t (&end)[256]) const
{
  // A code pair's range [lo, hi] (DequantizeRange) takes lo from the low code and hi from the
  // high one, and its window of entries i0 from lo and i1 from hi (VisibilityWindow).
  for (int c = 0; c < 256; ++c)
  {
    double lo, hi;
    this->DequantizeRange(std::uint8_t(c), std::uint8_t(c), lo, hi);
    std::size_t i0, i1, j0, j1;
    if (!tf.VisibilityWindow(lo, lo, i0, i1) || !tf.VisibilityWindow(hi, hi, j0, j1))
    {
      return false;
    }
    start[c] = std::uint32_t(i0);
    end[c] = std::uint32_t(j1 + 1);
  }
  return true;
}

//------------------------------------------------------------------------------
std::vector<std::uint8_t> Octree::CodeVisibility(const TransferFunction* tf) const
{
  std::vector<std::uint8_t> table;
  if (!tf || this->Mask.size() < (std::size_t(1) << 16))
  {
    return table;
  }
  table.assign(std::size_t(1) << 16, 0);
  std::uint32_t start[256], end[256];
  const bool windows = !tf->HasComponents() && this->CodeWindows(*tf, start, end);
  const std::vector<std::uint32_t>& prefix = tf->PositivePrefixCounts();
  for (int lo = 0; lo < 256; ++lo)
  {
    for (int hi = lo; hi < 256; ++hi)
    {
      std::uint8_t v;
      if (windows)
      {
        // TransferFunction::Visibility from the codes' windows.
        const std::uint32_t positive = prefix[end[hi]] - prefix[start[lo]];
        v = std::uint8_t(positive == 0 ? 0 : (positive == end[hi] - start[lo] ? 2 : 1));
      }
      else
      {
        double a, b;
        this->DequantizeRange(std::uint8_t(lo), std::uint8_t(hi), a, b);
        v = std::uint8_t(tf->Visibility(a, b));
      }
      table[std::size_t(lo * 256 + hi)] = v;
    }
  }
  return table; // lo > hi (no value): 0
}

//------------------------------------------------------------------------------
template <typename V>
bool Octree::ClassifyRow(const V& vox, bool point, const TransferFunction* tf, std::int64_t row,
  const std::uint8_t* codeVisibility)
{
  const auto& n = vox.Dims();
  const auto& cd = this->LevelDims[0];
  const auto& d1 = this->LevelDims[1];
  const std::int64_t by = row % d1[1], bz = row / d1[1];
  const std::int64_t ncx = cd[0];
  // Values in single precision where every value of the type is a float (twice the vector
  // width), else in double.
  using T = typename V::Stored;
  using R =
    std::conditional_t<std::is_same_v<T, float> || (std::is_integral_v<T> && sizeof(T) <= 2), float,
      double>;
  constexpr R inf = std::numeric_limits<R>::infinity();
  // Value ranges of the cells of the (up to) four cell rows of this block row: q = cy + 2 cz.
  thread_local std::vector<R> scratch;
  scratch.resize(std::size_t(8 * ncx + 2 * n[0]));
  R* const lo = scratch.data();
  R* const hi = lo + 4 * ncx;
  R* const colLo = hi + 4 * ncx;
  R* const colHi = colLo + n[0];
  bool present[4];
  for (int q = 0; q < 4; ++q)
  {
    const std::int64_t cy = 2 * by + (q & 1), cz = 2 * bz + (q >> 1);
    present[q] = cy < cd[1] && cz < cd[2];
    if (!present[q])
    {
      continue;
    }
    R* const l = lo + q * ncx;
    R* const h = hi + q * ncx;
    if (point)
    {
      // A cell's range spans its eight corners: first across the four point rows around the
      // cell row (NaN never wins a comparison, so it is left out as Widen leaves it out), then
      // across each pair of neighbouring columns.
      const std::int64_t y1 = std::min(cy + 1, n[1] - 1), z1 = std::min(cz + 1, n[2] - 1);
      const auto r0 = vox.Row(cy, cz);
      const auto r1 = vox.Row(y1, cz);
      const auto r2 = vox.Row(cy, z1);
      const auto r3 = vox.Row(y1, z1);
      for (std::int64_t x = 0; x < n[0]; ++x)
      {
        const R a = R(r0[x]), b = R(r1[x]), c = R(r2[x]), d = R(r3[x]);
        R mn = inf, mx = -inf;
        mn = a < mn ? a : mn;
        mx = a > mx ? a : mx;
        mn = b < mn ? b : mn;
        mx = b > mx ? b : mx;
        mn = c < mn ? c : mn;
        mx = c > mx ? c : mx;
        mn = d < mn ? d : mn;
        mx = d > mx ? d : mx;
        colLo[x] = mn;
        colHi[x] = mx;
      }
      const std::int64_t last = n[0] - 1;
      for (std::int64_t x = 0; x < ncx; ++x)
      {
        const std::int64_t x1 = x < last ? x + 1 : last;
        l[x] = std::min(colLo[x], colLo[x1]);
        h[x] = std::max(colHi[x], colHi[x1]);
      }
    }
    else
    {
      const auto r = vox.Row(cy, cz);
      for (std::int64_t x = 0; x < ncx; ++x)
      {
        const R v = R(r[x]);
        const bool value = v == v;
        l[x] = value ? v : inf;
        h[x] = value ? v : -inf;
      }
    }
  }

  bool noValue = false;
  for (std::int64_t bx = 0; bx < d1[0]; ++bx)
  {
    std::uint8_t valued = 0;
    double blockLo = Inf, blockHi = -Inf;
    for (int c = 0; c < 8; ++c)
    {
      const int q = c >> 1;
      const std::int64_t cx = 2 * bx + (c & 1);
      if (!present[q] || cx >= ncx)
      {
        continue;
      }
      const double cl = double(lo[q * ncx + cx]), ch = double(hi[q * ncx + cx]);
      if (cl <= ch)
      {
        valued |= std::uint8_t(1u << c);
        blockLo = std::min(blockLo, cl);
        blockHi = std::max(blockHi, ch);
      }
      else
      {
        noValue = true;
      }
    }
    // One test per block decides all its cells where the block's range lies entirely in the
    // visible or in the transparent part of the function; only the blocks on the edge test each
    // cell.
    const std::size_t b = this->MaskIndex(bx, by, bz);
    const std::size_t rb = this->RangeIndex(bx, by, bz);
    this->QuantizeRange(blockLo, blockHi, this->RangeLo[rb], this->RangeHi[rb]);
    std::uint8_t mask = 0;
    // The stored range holds the block's: where it is transparent or visible throughout, so is
    // the block's (else each cell decides).
    const int visibility = !tf || !valued ? 0
      : codeVisibility ? codeVisibility[this->RangeLo[rb] * 256 + this->RangeHi[rb]]
                       : tf->Visibility(blockLo, blockHi);
    if (visibility > 0)
    {
      if (visibility == 2)
      {
        mask = valued;
      }
      else
      {
        for (int c = 0; c < 8; ++c)
        {
          if ((valued >> c) & 1u)
          {
            const std::size_t i = std::size_t((c >> 1) * ncx + 2 * bx + (c & 1));
            if (tf->MayBeVisible(double(lo[i]), double(hi[i])))
            {
              mask |= std::uint8_t(1u << c);
            }
          }
        }
      }
    }
    this->Mask[b] = mask;
  }
  return noValue;
}

//------------------------------------------------------------------------------
// Integer voxels of up to 16 bits. Everything the octree asks of a value range [lo, hi] splits
// into a part that depends on lo alone and one that depends on hi alone: the window of table
// entries that MayBeVisible and Visibility look at (TransferFunction::VisibilityWindow's i0 and
// i1) and the two quantised range codes (QuantizeRange). Tables over the values hold both halves,
// so a cell or block is judged with a few loads instead of floating-point work, with the same
// answers. Values outside [Base, Base + Size) (voxels edited after the build) ask the function.
struct Octree::ValueTables
{
  std::int64_t Base = 0, Size = 0;
  const TransferFunction* TF = nullptr;
  // Entries [Start[v], End[v]) for an interval that starts (Start) or ends (End) at Base + v,
  // and the positive-entry prefix counts there.
  std::vector<std::uint32_t> Start, End, PStart, PEnd;
  std::vector<std::uint8_t> CodeLo,
    CodeHi; // QuantizeRange's codes of a range starting/ending there

  // Worth it where the volume has several values per table entry.
  static bool Applies(const Volume& volume, double lo, double hi)
  {
    const double span = hi - lo + 1;
    return span >= 1 && span <= 65536 && double(volume.NumberOfValues()) >= 8 * span;
  }
  bool Make(const Octree& tree, const TransferFunction& tf, bool codes)
  {
    this->TF = &tf;
    this->Base = std::int64_t(tree.ValueMin);
    this->Size = std::int64_t(tree.ValueMax) - this->Base + 1;
    const std::size_t size = std::size_t(this->Size);
    this->Start.resize(size);
    this->End.resize(size);
    this->PStart.resize(size);
    this->PEnd.resize(size);
    this->CodeLo.resize(codes ? size : 0);
    this->CodeHi.resize(codes ? size : 0);
    const std::vector<std::uint32_t>& prefix = tf.PositivePrefixCounts();
    for (std::size_t v = 0; v < size; ++v)
    {
      const double value = double(this->Base + std::int64_t(v));
      std::size_t i0, i1;
      if (!tf.VisibilityWindow(value, value, i0, i1))
      {
        return false;
      }
      this->Start[v] = std::uint32_t(i0);
      this->End[v] = std::uint32_t(i1 + 1);
      this->PStart[v] = prefix[i0];
      this->PEnd[v] = prefix[i1 + 1];
      if (codes)
      {
        tree.QuantizeRange(value, value, this->CodeLo[v], this->CodeHi[v]);
      }
    }
    return true;
  }
  bool In(std::int64_t v) const
  {
    return std::uint64_t(v - this->Base) < std::uint64_t(this->Size);
  }
  // TransferFunction::MayBeVisible(lo, hi) and Visibility(lo, hi), lo <= hi.
  bool Visible(std::int64_t lo, std::int64_t hi) const
  {
    if (this->In(lo) && this->In(hi))
    {
      return this->PEnd[std::size_t(hi - this->Base)] > this->PStart[std::size_t(lo - this->Base)];
    }
    return this->TF->MayBeVisible(double(lo), double(hi));
  }
  int Visibility(std::int64_t lo, std::int64_t hi) const
  {
    if (this->In(lo) && this->In(hi))
    {
      const std::size_t l = std::size_t(lo - this->Base), h = std::size_t(hi - this->Base);
      const std::uint32_t positive = this->PEnd[h] - this->PStart[l];
      return positive == 0 ? 0 : (positive == this->End[h] - this->Start[l] ? 2 : 1);
    }
    return this->TF->Visibility(double(lo), double(hi));
  }
};

//------------------------------------------------------------------------------
template <typename V>
void Octree::ClassifyRowInt(const V& vox, bool point, std::int64_t row, const ValueTables& t)
{
  using T = typename V::Stored;
  // Copies, so that the loops below (stores of T) need not reload them: they vectorise.
  const std::array<std::int64_t, 3> n = vox.Dims();
  const std::array<std::int64_t, 3> cd = this->LevelDims[0];
  const std::array<std::int64_t, 3> d1 = this->LevelDims[1];
  const std::int64_t by = row % d1[1], bz = row / d1[1];
  const std::int64_t ncx = cd[0], n0 = n[0];
  // Value ranges of the cells of the (up to) four cell rows of this block row (q = cy + 2 cz),
  // and their union over the rows, in the voxels' type.
  thread_local std::vector<T> scratch;
  scratch.resize(std::size_t(10 * ncx + 2 * n[0]));
  T* const lo = scratch.data();
  T* const hi = lo + 4 * ncx;
  T* const unionLo = hi + 4 * ncx;
  T* const unionHi = unionLo + ncx;
  T* const colLo = unionHi + ncx;
  T* const colHi = colLo + n[0];
  bool present[4];
  for (int q = 0; q < 4; ++q)
  {
    const std::int64_t cy = 2 * by + (q & 1), cz = 2 * bz + (q >> 1);
    present[q] = cy < cd[1] && cz < cd[2]; // always for q = 0
    if (!present[q])
    {
      continue;
    }
    T* const l = lo + q * ncx;
    T* const h = hi + q * ncx;
    if (point)
    {
      // A cell's range spans its eight corners: across the four point rows around the cell row,
      // then across each pair of neighbouring columns.
      const std::int64_t y1 = std::min(cy + 1, n[1] - 1), z1 = std::min(cz + 1, n[2] - 1);
      const T* const r0 = vox.Row(cy, cz);
      const T* const r1 = vox.Row(y1, cz);
      const T* const r2 = vox.Row(cy, z1);
      const T* const r3 = vox.Row(y1, z1);
      for (std::int64_t x = 0; x < n0; ++x)
      {
        const T a = r0[x], b = r1[x], c = r2[x], d = r3[x];
        colLo[x] = std::min(std::min(a, b), std::min(c, d));
        colHi[x] = std::max(std::max(a, b), std::max(c, d));
      }
      const std::int64_t pairs = std::min(ncx, n0 - 1); // cells with a point on the right
      for (std::int64_t x = 0; x < pairs; ++x)
      {
        l[x] = std::min(colLo[x], colLo[x + 1]);
        h[x] = std::max(colHi[x], colHi[x + 1]);
      }
      for (std::int64_t x = pairs; x < ncx; ++x)
      {
        l[x] = colLo[x];
        h[x] = colHi[x];
      }
    }
    else
    {
      const T* const r = vox.Row(cy, cz);
      std::copy(r, r + ncx, l);
      std::copy(r, r + ncx, h);
    }
    if (q == 0)
    {
      std::copy(l, l + ncx, unionLo);
      std::copy(h, h + ncx, unionHi);
    }
    else
    {
      for (std::int64_t x = 0; x < ncx; ++x)
      {
        unionLo[x] = std::min(l[x], unionLo[x]);
        unionHi[x] = std::max(h[x], unionHi[x]);
      }
    }
  }

  // Every value lies in [Base, Base + Size): the build's value range. (Locals throughout: the
  // byte stores below may alias anything, so members would be reloaded at every block.)
  const std::int64_t base = t.Base;
  const std::uint32_t* const start = t.Start.data();
  const std::uint32_t* const end = t.End.data();
  const std::uint32_t* const pStart = t.PStart.data();
  const std::uint32_t* const pEnd = t.PEnd.data();
  const std::uint8_t* const codeOfLo = t.CodeLo.data();
  const std::uint8_t* const codeOfHi = t.CodeHi.data();
  const std::size_t b0 = this->MaskIndex(0, by, bz);
  std::uint8_t* const mask = this->Mask.data() + b0;
  // The row's codes: a run of 2^s in each brick along x, bricks 8^s apart (RangeIndex).
  const std::size_t r0 = this->RangeIndex(0, by, bz);
  std::uint8_t* const codeLo = this->RangeLo.data() + r0;
  std::uint8_t* const codeHi = this->RangeHi.data() + r0;
  const int brickShift = this->Coarse - 1;
  const std::int64_t brickMask = (std::int64_t(1) << brickShift) - 1;
  // The children inside the grid: all but in the last block of the row (x) and on the grid's
  // far faces (y, z).
  const std::uint8_t insideYZ = this->ChildrenInside(0, by, bz);
  const std::int64_t blocks = d1[0];
  const std::int64_t pairs = ncx / 2; // blocks with both x children
  for (std::int64_t bx = 0; bx < blocks; ++bx)
  {
    const std::int64_t x0 = 2 * bx;
    const bool two = bx < pairs;
    const std::int64_t x1 = two ? x0 + 1 : x0;
    const std::int64_t l = std::int64_t(std::min(unionLo[x0], unionLo[x1])) - base;
    const std::int64_t h = std::int64_t(std::max(unionHi[x0], unionHi[x1])) - base;
    const std::size_t rb = std::size_t(((bx >> brickShift) << (3 * brickShift)) | (bx & brickMask));
    codeLo[rb] = codeOfLo[l];
    codeHi[rb] = codeOfHi[h];
    // One test over the block's exact range decides all its cells where it is transparent or
    // visible throughout; only blocks on the edge test each cell.
    const std::uint32_t positive = pEnd[h] - pStart[l];
    std::uint8_t m = 0;
    if (positive == end[h] - start[l])
    {
      m = two ? insideYZ : std::uint8_t(insideYZ & 0x55u);
    }
    else if (positive > 0)
    {
      for (int q = 0; q < 4; ++q)
      {
        if (!present[q])
        {
          continue;
        }
        const T* const ql = lo + q * ncx + x0;
        const T* const qh = hi + q * ncx + x0;
        if (pEnd[std::int64_t(qh[0]) - base] > pStart[std::int64_t(ql[0]) - base])
        {
          m |= std::uint8_t(1u << (q << 1));
        }
        if (two && pEnd[std::int64_t(qh[1]) - base] > pStart[std::int64_t(ql[1]) - base])
        {
          m |= std::uint8_t(2u << (q << 1));
        }
      }
    }
    mask[bx] = m;
  }
}

//------------------------------------------------------------------------------
template <typename V>
std::uint8_t Octree::ClassifyBlockInt(const V& vox, bool point, std::int64_t bx, std::int64_t by,
  std::int64_t bz, const ValueTables& t) const
{
  using T = typename V::Stored;
  const auto& n = vox.Dims();
  if (point)
  {
    // The block's centre point is a corner of each of its cells (clamped, as below, on an axis
    // of one point): where that one value is visible, so is every cell, with no other read.
    const T centre = vox.Row(std::min(2 * by + 1, n[1] - 1),
      std::min(2 * bz + 1, n[2] - 1))[std::min(2 * bx + 1, n[0] - 1)];
    if (t.Visible(std::int64_t(centre), std::int64_t(centre)))
    {
      return this->ChildrenInside(bx, by, bz);
    }
  }
  // The points (or cell values) the block's cells read, indices clamped to the grid: a clamped
  // cell outside the grid reads a subset of its neighbour's values, so the union over all eight
  // is the block's range, and only the cells inside take a bit.
  const int span = point ? 3 : 2;
  std::int64_t xs[3], ys[3], zs[3];
  for (int d = 0; d < span; ++d)
  {
    xs[d] = std::min(2 * bx + d, n[0] - 1);
    ys[d] = std::min(2 * by + d, n[1] - 1);
    zs[d] = std::min(2 * bz + d, n[2] - 1);
  }
  T p[3][3][3];
  for (int dz = 0; dz < span; ++dz)
  {
    for (int dy = 0; dy < span; ++dy)
    {
      const T* const r = vox.Row(ys[dy], zs[dz]);
      for (int dx = 0; dx < span; ++dx)
      {
        p[dz][dy][dx] = r[xs[dx]];
      }
    }
  }
  std::int64_t cellLo[8], cellHi[8];
  std::int64_t blockLo = std::numeric_limits<std::int64_t>::max();
  std::int64_t blockHi = std::numeric_limits<std::int64_t>::lowest();
  for (int c = 0; c < 8; ++c)
  {
    const int cx = c & 1, cy = (c >> 1) & 1, cz = c >> 2;
    T mn = p[cz][cy][cx], mx = mn;
    if (point)
    {
      for (int k = 1; k < 8; ++k)
      {
        const T v = p[cz + (k >> 2)][cy + ((k >> 1) & 1)][cx + (k & 1)];
        mn = v < mn ? v : mn;
        mx = v > mx ? v : mx;
      }
    }
    cellLo[c] = mn;
    cellHi[c] = mx;
    blockLo = std::min(blockLo, cellLo[c]);
    blockHi = std::max(blockHi, cellHi[c]);
  }
  const std::uint8_t inside = this->ChildrenInside(bx, by, bz);
  const int visibility = t.Visibility(blockLo, blockHi);
  if (visibility != 1)
  {
    return visibility == 2 ? inside : std::uint8_t(0);
  }
  std::uint8_t mask = 0;
  for (int c = 0; c < 8; ++c)
  {
    if (((inside >> c) & 1u) && t.Visible(cellLo[c], cellHi[c]))
    {
      mask |= std::uint8_t(1u << c);
    }
  }
  return mask;
}

//------------------------------------------------------------------------------
void Octree::BuildCounts(int threads, int from)
{
  for (std::size_t L = std::size_t(std::max(from, 2)); L < this->LevelDims.size(); ++L)
  {
    const auto d = this->LevelDims[L];
    const auto c = this->LevelDims[L - 1];
    CountLevel& out = this->Counts[L - 2];
    if (L == 2)
    {
      // Level 2 (the largest) straight from the mask rows: a popcount per child, one byte per
      // count (at most 64).
      ParallelFor(d[1] * d[2], threads,
        [&](std::int64_t row)
        {
          const std::int64_t y = row % d[1];
          const std::int64_t z = row / d[1];
          const std::uint8_t* m[4] = {};
          for (int q = 0; q < 4; ++q)
          {
            const std::int64_t cy = 2 * y + (q & 1), cz = 2 * z + (q >> 1);
            m[q] = cy < c[1] && cz < c[2] ? this->Mask.data() + LinearIndex(c, 0, cy, cz) : nullptr;
          }
          std::uint8_t* o = out.Bytes.data() + LinearIndex(d, 0, y, z);
          const std::int64_t pairs = c[0] / 2; // level-2 cells with both x children
          for (std::int64_t x = 0; x < d[0]; ++x)
          {
            int sum = 0;
            for (const std::uint8_t* r : m)
            {
              if (r)
              {
                sum += PopCount8(r[2 * x]) + (x < pairs ? PopCount8(r[2 * x + 1]) : 0);
              }
            }
            o[x] = std::uint8_t(sum);
          }
        });
      continue;
    }
    ParallelFor(d[1] * d[2], threads,
      [&](std::int64_t row)
      {
        const std::int64_t y = row % d[1];
        const std::int64_t z = row / d[1];
        for (std::int64_t x = 0; x < d[0]; ++x)
        {
          std::uint64_t sum = 0;
          for (int k = 0; k < 8; ++k)
          {
            const std::int64_t cx = 2 * x + (k & 1), cy = 2 * y + ((k >> 1) & 1),
                               cz = 2 * z + (k >> 2);
            if (cx >= c[0] || cy >= c[1] || cz >= c[2])
            {
              continue;
            }
            const std::size_t ci = LinearIndex(c, cx, cy, cz);
            sum += this->Counts[L - 3].Get(ci);
          }
          out.Set(LinearIndex(d, x, y, z), sum);
        }
      });
  }
}

//------------------------------------------------------------------------------
void Octree::AddToCoarseCounts(std::int64_t bx, std::int64_t by, std::int64_t bz, int delta)
{
  for (int L = 2; L <= this->Coarse; ++L)
  {
    const int sh = L - 1;
    CountLevel& level = this->Counts[std::size_t(L - 2)];
    const std::size_t c =
      LinearIndex(this->LevelDims[std::size_t(L)], bx >> sh, by >> sh, bz >> sh);
    level.Set(c, std::uint64_t(std::int64_t(level.Get(c)) + delta));
  }
}

//------------------------------------------------------------------------------
void Octree::BuildCoarse(int threads)
{
  const auto& dK = this->LevelDims[std::size_t(this->Coarse)];
  const auto& d1 = this->LevelDims[1];
  const int s = this->Coarse - 1;
  ParallelFor(dK[1] * dK[2], threads,
    [&](std::int64_t row)
    {
      const std::int64_t cy = row % dK[1], cz = row / dK[1];
      const std::int64_t y1 = std::min((cy + 1) << s, d1[1]), z1 = std::min((cz + 1) << s, d1[2]);
      for (std::int64_t cx = 0; cx < dK[0]; ++cx)
      {
        const std::int64_t x0 = cx << s, x1 = std::min((cx + 1) << s, d1[0]);
        // Blocks of no value (lo code > hi code) take no part.
        unsigned lo = 255, hi = 0;
        for (std::int64_t bz = cz << s; bz < z1; ++bz)
        {
          for (std::int64_t by = cy << s; by < y1; ++by)
          {
            // The brick's run of this row (RangeIndex): consecutive for consecutive bx.
            const std::size_t r0 = this->RangeIndex(x0, by, bz);
            for (std::int64_t bx = x0; bx < x1; ++bx)
            {
              const unsigned l = this->RangeLo[r0 + std::size_t(bx - x0)];
              const unsigned h = this->RangeHi[r0 + std::size_t(bx - x0)];
              const bool valued = l <= h;
              lo = valued && l < lo ? l : lo;
              hi = valued && h > hi ? h : hi;
            }
          }
        }
        const std::size_t c = LinearIndex(dK, cx, cy, cz);
        this->CoarseLo[c] = std::uint8_t(lo);
        this->CoarseHi[c] = std::uint8_t(hi);
        this->CoarseDirty[c] = 0;
      }
    });
}

//------------------------------------------------------------------------------
void Octree::RememberClassification(const TransferFunction* tf)
{
  this->ClassifiedKnown = tf && !tf->HasComponents();
  if (this->ClassifiedKnown)
  {
    this->ClassifiedMin = tf->RangeMin();
    this->ClassifiedMax = tf->RangeMax();
    this->ClassifiedPrefix = tf->PositivePrefixCounts();
  }
  else
  {
    this->ClassifiedPrefix.clear();
  }
}

//------------------------------------------------------------------------------
namespace
{
// Runs fn(row) for rows [0, n) in parallel, in up to `chunks` consecutive pieces, reporting the
// fraction from `from` to `to` after each piece (on the calling thread).
template <typename Fn>
void ChunkedParallelFor(std::int64_t n, int threads, const std::function<void(double)>& progress,
  double from, double to, Fn&& fn)
{
  const std::int64_t chunks = progress ? std::min<std::int64_t>(n, 10) : 1;
  for (std::int64_t c = 0; c < chunks; ++c)
  {
    const std::int64_t b = n * c / chunks, e = n * (c + 1) / chunks;
    ParallelFor(e - b, threads, [&](std::int64_t i) { fn(b + i); });
    if (progress)
    {
      progress(from + (to - from) * double(c + 1) / double(chunks));
    }
  }
}
} // namespace

//------------------------------------------------------------------------------
bool Octree::Build(const Volume& volume, const TransferFunction* tf, int threads,
  const std::function<void(double)>& progress)
{
  this->Clear();
  if (!volume.Validate().empty() || (!IsPackedRGBA(volume.type) && !tf))
  {
    return false;
  }
  this->Packed = IsPackedRGBA(volume.type);
  this->Allocate(volume.CellDims(), !this->Packed);
  if (!this->Packed)
  {
    // The finite value range anchors the quantised per-block ranges.
    const auto& n = volume.dims;
    const std::int64_t rows = n[1] * n[2];
    std::vector<double> rowMin(rows, Inf), rowMax(rows, -Inf);
    DispatchVoxels(volume,
      [&](const auto& vox)
      {
        ChunkedParallelFor(rows, threads, progress, 0.0, 0.3,
          [&](std::int64_t r)
          {
            const auto p = vox.Row(r % n[1], r / n[1]); // a pointer, or a view (Tuple)
            using T = typename std::decay_t<decltype(vox)>::Stored;
            if constexpr (std::is_integral_v<T> && !IsPackedStorage<T>)
            {
              // Every integer is finite (and double() is monotonic): a branch-free min/max in the
              // type (vectorised).
              T mn = std::numeric_limits<T>::max(), mx = std::numeric_limits<T>::lowest();
              for (std::int64_t i = 0; i < n[0]; ++i)
              {
                const T v = p[i];
                mn = v < mn ? v : mn;
                mx = v > mx ? v : mx;
              }
              rowMin[r] = double(mn);
              rowMax[r] = double(mx);
              return;
            }
            double lo = Inf, hi = -Inf;
            for (std::int64_t i = 0; i < n[0]; ++i)
            {
              const double v = AsDouble(p[i]);
              if (std::isfinite(v))
              {
                Widen(v, lo, hi);
              }
            }
            rowMin[r] = lo;
            rowMax[r] = hi;
          });
      });
    this->ValueMin = *std::min_element(rowMin.begin(), rowMin.end());
    this->ValueMax = *std::max_element(rowMax.begin(), rowMax.end());
    if (!(this->ValueMin <= this->ValueMax))
    {
      this->ValueMin = this->ValueMax = 0.0;
    }
    const double w = (this->ValueMax - this->ValueMin) / 255.0;
    this->QuantInverse = w > 0 && std::isfinite(w) ? 1.0 / w : 0.0;
  }

  const auto d1 = this->LevelDims[1];
  const bool point = volume.centering == Centering::Point;
  // Integers of up to 16 bits: per-value tables (ValueTables) instead of the code table.
  ValueTables values;
  const bool small = volume.components == 1 && volume.scalarComponent == 0 &&
    (volume.type == VoxelType::UInt8 || volume.type == VoxelType::Int8 ||
      volume.type == VoxelType::UInt16 || volume.type == VoxelType::Int16);
  const bool byValue = !this->Packed && small && !tf->HasComponents() &&
    ValueTables::Applies(volume, this->ValueMin, this->ValueMax) &&
    values.Make(*this, *tf, /*codes=*/true);
  const std::vector<std::uint8_t> codes =
    byValue ? std::vector<std::uint8_t>() : this->CodeVisibility(tf);
  DispatchVoxels(volume,
    [&](const auto& vox)
    {
      using Stored = typename std::decay_t<decltype(vox)>::Stored;
      auto classifyRow = [&](std::int64_t row)
      {
        if constexpr (std::is_integral_v<Stored> && sizeof(Stored) <= 2)
        {
          if (byValue)
          {
            this->ClassifyRowInt(vox, point, row, values);
            this->RowNoValue[std::size_t(row)] = 0; // every integer is a value
            return;
          }
        }
        if constexpr (std::is_arithmetic_v<Stored> && !IsPackedStorage<Stored>)
        {
          this->RowNoValue[std::size_t(row)] =
            this->ClassifyRow(vox, point, tf, row, codes.empty() ? nullptr : codes.data());
        }
        else
        {
          const std::int64_t by = row % d1[1];
          const std::int64_t bz = row / d1[1];
          bool noValue = false;
          for (std::int64_t bx = 0; bx < d1[0]; ++bx)
          {
            this->Mask[this->MaskIndex(bx, by, bz)] =
              this->ClassifyBlock(volume, tf, bx, by, bz, /*storeRange=*/true, &noValue);
          }
          if (!this->Packed)
          {
            this->RowNoValue[std::size_t(row)] = noValue;
          }
        }
      };
      // Rows in groups of a brick's height (RangeIndex), so that no two threads write the
      // same cache lines of the range codes.
      const std::int64_t height = std::int64_t(1) << (this->Coarse - 1);
      const std::int64_t groups = (d1[1] + height - 1) / height;
      ChunkedParallelFor(groups * d1[2], threads, progress, 0.3, 0.95,
        [&](std::int64_t g)
        {
          const std::int64_t bz = g / groups, y0 = (g % groups) * height;
          const std::int64_t y1 = std::min(y0 + height, d1[1]);
          for (std::int64_t by = y0; by < y1; ++by)
          {
            classifyRow(bz * d1[1] + by);
          }
        });
    });
  this->BuildCounts(threads);
  if (!this->Packed)
  {
    this->BuildCoarse(threads);
    this->RememberClassification(tf);
  }
  if (progress)
  {
    progress(1.0);
  }
  return true;
}

//------------------------------------------------------------------------------
void Octree::Reclassify(const Volume& volume, const TransferFunction& tf, int threads)
{
  this->Revisited = this->ReadBlocks = 0;
  this->Gained = !this->IsBuilt();
  if (!this->IsBuilt() || this->Packed)
  {
    return;
  }
  const bool components = tf.HasComponents();
  // The table entries whose opacity changed between zero and positive since the last
  // classification, as a prefix count; empty when that is unknown or the tables are not
  // comparable entry by entry (another range or size): then every cell is revisited.
  std::vector<std::uint32_t> changes;
  // Whether the entries of positive opacity now are a subset (shrank) or a superset (grew) of
  // those of the last classification: then a cell that was empty (visible) stays so.
  bool shrank = false, grew = false;
  const std::vector<std::uint32_t>& now = tf.PositivePrefixCounts();
  if (!components && this->ClassifiedKnown && tf.RangeMin() == this->ClassifiedMin &&
    tf.RangeMax() == this->ClassifiedMax && now.size() == this->ClassifiedPrefix.size())
  {
    const std::vector<std::uint32_t>& was = this->ClassifiedPrefix;
    changes.assign(now.size(), 0);
    shrank = grew = true;
    for (std::size_t i = 0; i + 1 < now.size(); ++i)
    {
      const bool positiveNow = now[i + 1] != now[i], positiveWas = was[i + 1] != was[i];
      changes[i + 1] = changes[i] + (positiveNow != positiveWas ? 1u : 0u);
      shrank = shrank && (positiveWas || !positiveNow);
      grew = grew && (positiveNow || !positiveWas);
    }
  }
  // A pair of range codes judged: bits 0-1 its visibility under tf (0 transparent, 1 mixed,
  // 2 visible throughout), bit 2 set where MayBeVisible may answer otherwise than at the last
  // classification for an interval inside the codes' range. Such an interval looks only at
  // entries inside the range's window (TransferFunction::VisibilityWindow), so where no entry
  // there changed, every cell inside keeps its classification exactly.
  auto judge = [&](int qlo, int qhi) -> int
  {
    if (qlo > qhi)
    {
      return 0; // no value but NaN: empty whatever the function
    }
    if (components)
    {
      return 1 | 4; // independent components keep no value range: every block is read
    }
    double lo, hi;
    this->DequantizeRange(std::uint8_t(qlo), std::uint8_t(qhi), lo, hi);
    bool changed = true;
    if (!changes.empty())
    {
      std::size_t i0, i1;
      changed = tf.VisibilityWindow(lo, hi, i0, i1) && changes[i1 + 1] > changes[i0];
    }
    return tf.Visibility(lo, hi) | (changed ? 4 : 0);
  };
  std::vector<std::uint8_t> table;
  if (!components && this->Mask.size() >= (std::size_t(1) << 16))
  {
    table.assign(std::size_t(1) << 16, 0);
    std::uint32_t start[256], end[256];
    if (this->CodeWindows(tf, start, end))
    {
      // judge() from the codes' windows: the same answers at a few loads each.
      for (int lo = 0; lo < 256; ++lo)
      {
        for (int hi = lo; hi < 256; ++hi)
        {
          const std::uint32_t s = start[lo], e = end[hi];
          const std::uint32_t positive = now[e] - now[s];
          const bool changed = changes.empty() || changes[e] > changes[s];
          table[std::size_t(lo * 256 + hi)] =
            std::uint8_t((positive == 0 ? 0 : (positive == e - s ? 2 : 1)) | (changed ? 4 : 0));
        }
      }
    }
    else
    {
      for (int lo = 0; lo < 256; ++lo)
      {
        for (int hi = lo; hi < 256; ++hi)
        {
          table[std::size_t(lo * 256 + hi)] = std::uint8_t(judge(lo, hi));
        }
      }
    }
  }
  auto lookup = [&](std::uint8_t qlo, std::uint8_t qhi)
  { return table.empty() ? judge(qlo, qhi) : int(table[std::size_t(qlo * 256 + qhi)]); };
  // The rectangle [0, changedLo] x [changedHi, 255] of code pairs that holds every pair whose
  // cells may have changed (bit 2 of the table): a pair outside it needs no look-up, and a
  // brick's 512 pairs are tested against it 16 at a time (MarkInside). Without the table, every
  // pair is inside.
  std::uint8_t changedLo = 255, changedHi = 0;
  if (!table.empty())
  {
    int a = -1, z = 256;
    for (int lo = 0; lo < 256; ++lo)
    {
      for (int hi = lo; hi < 256; ++hi)
      {
        if (table[std::size_t(lo * 256 + hi)] & 4)
        {
          a = std::max(a, lo);
          z = std::min(z, hi);
          break; // hi larger: no smaller hi for this lo
        }
      }
    }
    if (a < 0)
    {
      changedLo = 0;
      changedHi = 255; // nothing changed: only the pair (0, 255), which the look-up rejects
    }
    else
    {
      changedLo = std::uint8_t(a);
      changedHi = std::uint8_t(z);
    }
  }

  const auto& d1 = this->LevelDims[1];
  const auto& dK = this->LevelDims[std::size_t(this->Coarse)];
  const int s = this->Coarse - 1;
  const bool point = volume.centering == Centering::Point;
  // Per row of coarse cells: level-1 cells revisited, read, and whether a mask changed.
  std::vector<std::uint64_t> revisited(std::size_t(dK[1] * dK[2]), 0);
  std::vector<std::uint64_t> read(revisited.size(), 0);
  std::vector<std::uint8_t> recounted(revisited.size(), 0);
  DispatchVoxels(volume,
    [&](const auto& vox)
    {
      using Stored = typename std::decay_t<decltype(vox)>::Stored;
      constexpr bool smallInteger = std::is_integral_v<Stored> && sizeof(Stored) <= 2;
      // Integers of up to 16 bits: blocks read in their type and judged by value tables.
      ValueTables values;
      bool byValue = false;
      if constexpr (smallInteger)
      {
        byValue = !components && ValueTables::Applies(volume, this->ValueMin, this->ValueMax) &&
          values.Make(*this, tf, /*codes=*/false);
      }
      auto classify = [&](std::int64_t bx, std::int64_t by, std::int64_t bz) -> std::uint8_t
      {
        if constexpr (smallInteger)
        {
          if (byValue)
          {
            return this->ClassifyBlockInt(vox, point, bx, by, bz, values);
          }
        }
        return this->ClassifyBlock(volume, &tf, bx, by, bz, /*storeRange=*/false);
      };
      // Asks for the line of the point that ClassifyBlockInt reads first (point data: the
      // centre, which decides most blocks alone; cell data: the first value) a few blocks ahead
      // of its read: the blocks read lie scattered along the moved iso-band, and the reads one
      // at a time would wait on memory for each.
      auto prefetch = [&](std::int64_t bx, std::int64_t by, std::int64_t bz)
      {
        if constexpr (smallInteger)
        {
          if (byValue)
          {
            const auto& n = vox.Dims();
            const int c = point ? 1 : 0;
            __builtin_prefetch(
              vox.Row(std::min(2 * by + c, n[1] - 1), std::min(2 * bz + c, n[2] - 1)) +
              std::min(2 * bx + c, n[0] - 1));
          }
        }
        (void)bx;
        (void)by;
        (void)bz;
      };
      ParallelFor(dK[1] * dK[2], threads,
        [&](std::int64_t row)
        {
          const std::int64_t cy = row % dK[1], cz = row / dK[1];
          const std::int64_t y1 = std::min((cy + 1) << s, d1[1]);
          const std::int64_t z1 = std::min((cz + 1) << s, d1[2]);
          std::uint64_t nRevisited = 0, nRead = 0;
          // The blocks of a coarse cell to read from the voxels, read after its walk (prefetch).
          std::vector<std::array<std::int64_t, 3>> pending;
          std::uint64_t words[8]; // a brick's candidate entries (at most 512), one bit each
          for (std::int64_t cx = 0; cx < dK[0]; ++cx)
          {
            const std::size_t c = LinearIndex(dK, cx, cy, cz);
            const bool dirty = this->CoarseDirty[c] != 0;
            if (!dirty && !(lookup(this->CoarseLo[c], this->CoarseHi[c]) & 4))
            {
              continue; // no cell inside can have changed
            }
            const std::int64_t x0 = cx << s, x1 = std::min((cx + 1) << s, d1[0]);
            const std::int64_t y0 = cy << s, z0 = cz << s;
            bool changed = false, gained = false;
            // The brick's codes (RangeIndex): entry i is block (x0, y0, z0) + (i & m, i >> s
            // & m, i >> 2s), x fastest. Those whose pair lies outside the rectangle of changed
            // pairs are unchanged; so are those outside the grid (a border brick's unused
            // entries).
            const std::size_t base = c << (3 * s);
            const std::uint8_t* const codeLo = this->RangeLo.data() + base;
            const std::uint8_t* const codeHi = this->RangeHi.data() + base;
            const int entries = 1 << (3 * s);
            if (dirty)
            {
              std::fill(words, words + (entries + 63) / 64, ~std::uint64_t(0));
            }
            else
            {
              MarkInside(codeLo, codeHi, entries, changedLo, changedHi, words);
            }
            const std::int64_t m = (std::int64_t(1) << s) - 1;
            for (int w = 0; w < (entries + 63) / 64; ++w)
            {
              for (std::uint64_t bits = words[w]; bits != 0; bits &= bits - 1)
              {
                const int i = 64 * w + __builtin_ctzll(bits);
                if (i >= entries)
                {
                  break;
                }
                const std::int64_t bx = x0 + (i & m), by = y0 + ((i >> s) & m),
                                   bz = z0 + (i >> (2 * s));
                if (bx >= x1 || by >= y1 || bz >= z1)
                {
                  continue;
                }
                const int j = lookup(codeLo[i], codeHi[i]);
                if (!dirty && !(j & 4))
                {
                  continue;
                }
                ++nRevisited;
                // A block whose range is visible throughout holds only non-empty cells, unless
                // one of them has no value at all (NaN only).
                const bool full = !this->RowNoValue[std::size_t(bz * d1[1] + by)];
                const std::size_t b = this->MaskIndex(bx, by, bz);
                const int visibility = j & 3;
                const std::uint8_t was = this->Mask[b];
                std::uint8_t mask;
                if (visibility == 0)
                {
                  mask = 0;
                }
                else if (full && visibility == 2)
                {
                  mask = this->ChildrenInside(bx, by, bz);
                }
                else if (!dirty &&
                  ((shrank && was == 0) || (grew && was == this->ChildrenInside(bx, by, bz))))
                {
                  continue; // empty (or all visible) before, and so now
                }
                else
                {
                  pending.push_back({ bx, by, bz });
                  continue;
                }
                if (mask != was)
                {
                  // The counts of levels 2..Coarse above it lie in this coarse cell.
                  changed = true;
                  gained = gained || (mask & ~was) != 0;
                  this->AddToCoarseCounts(bx, by, bz, PopCount8(mask) - PopCount8(was));
                  this->Mask[b] = mask;
                }
              }
            }
            constexpr std::size_t Ahead = 4;
            for (std::size_t i = 0; i < std::min(Ahead, pending.size()); ++i)
            {
              prefetch(pending[i][0], pending[i][1], pending[i][2]);
            }
            for (std::size_t i = 0; i < pending.size(); ++i)
            {
              if (i + Ahead < pending.size())
              {
                const auto& a = pending[i + Ahead];
                prefetch(a[0], a[1], a[2]);
              }
              const std::int64_t bx = pending[i][0], by = pending[i][1], bz = pending[i][2];
              const std::size_t b = this->MaskIndex(bx, by, bz);
              const std::uint8_t was = this->Mask[b];
              const std::uint8_t mask = classify(bx, by, bz);
              if (mask != was)
              {
                changed = true;
                gained = gained || (mask & ~was) != 0;
                this->AddToCoarseCounts(bx, by, bz, PopCount8(mask) - PopCount8(was));
                this->Mask[b] = mask;
              }
            }
            nRead += pending.size();
            pending.clear();
            this->CoarseDirty[c] = 0;
            if (changed)
            {
              recounted[std::size_t(row)] |= std::uint8_t(gained ? 3 : 1);
            }
          }
          revisited[std::size_t(row)] = nRevisited;
          read[std::size_t(row)] = nRead;
        });
    });
  for (std::size_t r = 0; r < revisited.size(); ++r)
  {
    this->Revisited += revisited[r];
    this->ReadBlocks += read[r];
  }
  this->Gained = false;
  bool anyChanged = false;
  for (const std::uint8_t r : recounted)
  {
    anyChanged = anyChanged || (r & 1) != 0;
    this->Gained = this->Gained || (r & 2) != 0;
  }
  if (anyChanged)
  {
    this->BuildCounts(threads, this->Coarse + 1);
  }
  this->RememberClassification(&tf);
}

//------------------------------------------------------------------------------
void Octree::UpdateVoxel(
  const Volume& volume, const TransferFunction* tf, std::int64_t i, std::int64_t j, std::int64_t k)
{
  if (!this->IsBuilt())
  {
    return;
  }
  const auto& cd = this->LevelDims[0];
  // Cells that read value (i,j,k): the value's own cell, and for point data the cells on its
  // lower side too.
  const int back = volume.centering == Centering::Point ? 1 : 0;
  std::array<std::int64_t, 3> lo{}, hi{};
  const std::array<std::int64_t, 3> p{ i, j, k };
  for (int a = 0; a < 3; ++a)
  {
    lo[a] = std::max<std::int64_t>(p[a] - back, 0) >> 1;
    hi[a] = std::min<std::int64_t>(p[a], cd[a] - 1) >> 1;
  }
  for (std::int64_t bz = lo[2]; bz <= hi[2]; ++bz)
  {
    for (std::int64_t by = lo[1]; by <= hi[1]; ++by)
    {
      for (std::int64_t bx = lo[0]; bx <= hi[0]; ++bx)
      {
        const std::size_t b = this->MaskIndex(bx, by, bz);
        const std::uint8_t before = this->Mask[b];
        bool noValue = false;
        const std::uint8_t after = this->ClassifyBlock(volume, tf, bx, by, bz, true, &noValue);
        this->Mask[b] = after;
        if (!this->Packed)
        {
          if (noValue)
          {
            this->RowNoValue[std::size_t(bz * this->LevelDims[1][1] + by)] = 1;
          }
          // The coarse range still holds the block's, and the next Reclassify revisits the
          // coarse cell whatever changed (the block may have been classified with another
          // function than the last Build or Reclassify).
          const std::size_t c = this->CoarseIndexOf(bx, by, bz);
          const std::size_t r = this->RangeIndex(bx, by, bz);
          if (this->RangeLo[r] <= this->RangeHi[r])
          {
            this->CoarseLo[c] = std::min(this->CoarseLo[c], this->RangeLo[r]);
            this->CoarseHi[c] = std::max(this->CoarseHi[c], this->RangeHi[r]);
          }
          this->CoarseDirty[c] = 1;
        }
        const int delta = PopCount8(after) - PopCount8(before);
        if (delta == 0)
        {
          continue;
        }
        for (std::size_t L = 2; L < this->LevelDims.size(); ++L)
        {
          const int s = int(L) - 1;
          const std::size_t c = LinearIndex(this->LevelDims[L], bx >> s, by >> s, bz >> s);
          CountLevel& level = this->Counts[L - 2];
          level.Set(c, std::uint64_t(std::int64_t(level.Get(c)) + delta));
        }
      }
    }
  }
}

//------------------------------------------------------------------------------
std::uint64_t Octree::NumberOfNonEmptyCells() const
{
  if (!this->IsBuilt())
  {
    return 0;
  }
  return this->Count(this->NumberOfLevels() - 1, 0, 0, 0);
}

//------------------------------------------------------------------------------
std::size_t Octree::MemoryBytes() const
{
  std::size_t bytes = this->Mask.size() + this->RangeLo.size() + this->RangeHi.size() +
    this->RowNoValue.size() + this->CoarseLo.size() + this->CoarseHi.size() +
    this->CoarseDirty.size() + this->ClassifiedPrefix.size() * sizeof(std::uint32_t);
  for (const auto& c : this->Counts)
  {
    bytes += c.Bytes.size();
  }
  return bytes;
}

} // namespace ov
