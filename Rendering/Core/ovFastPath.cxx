// SPDX-License-Identifier: BSD-3-Clause
// The SIMD single-precision sampling path (see ovFastPath.h). Compiled once per SIMD target by
// Highway's foreach_target; the best target is chosen at run time.
#include "ovFastPath.h"

#include "ovClassify.h"
#include "ovSampling.h"
#include "ovTiles.h"
#include "ovVoxels.h"
#include "ovWalker.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>

// SSSE3 lacks what the path uses cheaply (pmulld, roundps); without SSE4 it falls back to the
// reference path, as on the scalar target.
#ifndef HWY_DISABLED_TARGETS
#define HWY_DISABLED_TARGETS (HWY_SSSE3)
#endif

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "ovFastPath.cxx"
#include <hwy/foreach_target.h> // IWYU pragma: keep

#include <hwy/cache_control.h>
#include <hwy/contrib/math/math-inl.h>
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace ov
{
namespace HWY_NAMESPACE
{
namespace hn = hwy::HWY_NAMESPACE;

#if HWY_TARGET != HWY_SCALAR

// The compositors' blending rules, compiled for this target (see ovCompositors.h).
#include "ovBlend.inl"

// The per-sample lambdas are inlined into the sample loop: called, their vectors travel through
// memory (measured: the classification was an out-of-line call). Not forced in sanitizer builds
// (ASan, TSan, libFuzzer), whose compile of this file it made many times slower.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define OV_SANITIZED_BUILD 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define OV_SANITIZED_BUILD 1
#endif
#endif
#ifdef OV_SANITIZED_BUILD
#define OV_INLINE_LAMBDA
#else
#define OV_INLINE_LAMBDA __attribute__((always_inline))
#endif

using DF = hn::ScalableTag<float>;
using DI = hn::RebindToSigned<DF>;
using DU = hn::RebindToUnsigned<DF>;
using VF = hn::Vec<DF>;
using VI = hn::Vec<DI>;

// Loads v[idx] and v[idx + 1] for every lane: lo gets the first, hi the second of each pair.
// AVX-512: one 64-bit load per lane into a stack buffer, read back as two vectors (measured on
// Zen 4: the microcoded 512-bit gathers were most of the dense sample loop's cycles; these loads
// took it from 38.6 to 35.3 cycles per sample, same values, README "Kernel benchmark"). Other
// targets: two 64-bit gathers (half as many loads as two 32-bit gathers).
template <typename T>
HWY_INLINE void GatherPairs64(const T* base, VI idx, VF& lo, VF& hi)
{
  static_assert(sizeof(T) == 4, "pairs of 32-bit values");
  const DF df;
  const hn::Repartition<std::int64_t, DF> d64;
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
  constexpr int n = int(HWY_LANES(float));
  const DI di;
  alignas(64) std::int32_t at[n];
  alignas(64) std::int64_t pair[n];
  hn::Store(idx, di, at);
  for (int l = 0; l < n; ++l)
  {
    std::memcpy(&pair[l], base + at[l], sizeof(std::int64_t));
  }
  const auto a = hn::Load(d64, pair);
  const auto b = hn::Load(d64, pair + n / 2);
#else
  const hn::Half<DI> dh;
  const auto* p = reinterpret_cast<const std::int64_t*>(base);
  const auto a =
    hn::GatherOffset(d64, p, hn::ShiftLeft<2>(hn::PromoteTo(d64, hn::LowerHalf(dh, idx))));
  const auto b =
    hn::GatherOffset(d64, p, hn::ShiftLeft<2>(hn::PromoteTo(d64, hn::UpperHalf(dh, idx))));
#endif
  if constexpr (std::is_same_v<T, float>)
  {
    lo = hn::ConcatEven(df, hn::BitCast(df, b), hn::BitCast(df, a));
    hi = hn::ConcatOdd(df, hn::BitCast(df, b), hn::BitCast(df, a));
  }
  else
  {
    const DI di;
    lo = hn::ConvertTo(df, hn::ConcatEven(di, hn::BitCast(di, b), hn::BitCast(di, a)));
    hi = hn::ConvertTo(df, hn::ConcatOdd(di, hn::BitCast(di, b), hn::BitCast(di, a)));
  }
}

// Loads the two x-neighbours (i, i + 1) of the values at element offsets `off`. 32-bit types:
// pairs by 64-bit gathers (never past the row, as i + 1 < dims[0] unless x is one point thin).
// 8- and 16-bit types: one 32-bit gather per pair; a gather near the end of the array is moved
// back so it never reads past the last byte, and the wanted bytes are shifted down.
template <typename T>
HWY_INLINE void GatherPair(const Voxels<T>& vox, VI off, bool thinX, VF& lo, VF& hi)
{
  const DF df;
  const DI di;
  const DU du;
  if constexpr (std::is_same_v<T, float> || std::is_same_v<T, std::int32_t>)
  {
    if (thinX)
    {
      lo = std::is_same_v<T, float>
        ? hn::BitCast(
            df, hn::GatherIndex(di, reinterpret_cast<const std::int32_t*>(vox.Base()), off))
        : hn::ConvertTo(
            df, hn::GatherIndex(di, reinterpret_cast<const std::int32_t*>(vox.Base()), off));
      hi = lo;
      return;
    }
    GatherPairs64(vox.Base(), off, lo, hi);
  }
  else
  {
    constexpr int bytes = int(sizeof(T));
    const auto* base = reinterpret_cast<const std::uint8_t*>(vox.Base());
    const std::int32_t maxByte = std::int32_t(vox.Count() * sizeof(T)) - 4;
    const VI byteOff = bytes == 1 ? off : hn::ShiftLeft<1>(off);
    const VI clamped = hn::Min(byteOff, hn::Set(di, maxByte));
    const VI w = hn::GatherOffset(di, reinterpret_cast<const std::int32_t*>(base), clamped);
    // Bit position of the first wanted value inside the word.
    const auto shift = hn::BitCast(du, hn::ShiftLeft<3>(hn::Sub(byteOff, clamped)));
    const auto wu = hn::BitCast(du, w);
    constexpr int bits = 8 * bytes;
    auto value = [&](decltype(shift) at)
    {
      if constexpr (std::is_signed_v<T>)
      {
        // Move the value to the top, then sign-extend it down.
        const auto up = hn::Sub(hn::Set(du, 32 - bits), at);
        const VI top = hn::BitCast(di, hn::operator<<(wu, up));
        return hn::ConvertTo(df, hn::ShiftRight<32 - bits>(top));
      }
      else
      {
        const auto v = hn::And(hn::operator>>(wu, at), hn::Set(du, (1u << bits) - 1u));
        return hn::ConvertTo(df, hn::BitCast(di, v));
      }
    };
    lo = value(shift);
    hi = thinX ? lo : value(hn::Add(shift, hn::Set(du, bits)));
  }
}

HWY_INLINE VF Lerp(VF a, VF b, VF w)
{
  return hn::MulAdd(w, hn::Sub(b, a), a);
}

// Lanes of a ray packet: a block of PacketW x PacketH pixels, one ray per lane.
constexpr int kLanes = int(HWY_LANES(float));
constexpr int PacketW = kLanes >= 4 ? 4 : kLanes;
constexpr int PacketH = kLanes / PacketW;

/// The per-lane state of a ray in a packet: the ray, its sample grid and its runs of samples in
/// non-empty blocks (SampleRuns), and its partial first and last steps (reference classifier).
template <typename T>
struct LaneRay
{
  GridRay Ray;
  Vec3 NearP, Dir;
  RayStretches Stretches;
  std::optional<SampleGrid> Grid;
  std::optional<SampleRuns> Runs;
  std::int64_t Lo = 0, Hi = 0; // current run [Lo, Hi)
  bool Exhausted = true;

  // Colour and opacity of the partial step k (0 or Count - 1) by the reference classifier.
  void Partial(const Frame& f, const Voxels<T>& vox, std::int64_t k, float rgba[4]) const
  {
    PointField<T> field(f, vox, this->Ray);
    PostClassifier<PointField<T>> ref(f, field);
    if (!ref.Step(*this->Grid, k, this->Grid->At(k), rgba))
    {
      rgba[3] = 0.f;
    }
  }

  void NextRun()
  {
    this->Exhausted = !this->Runs->Next(this->Lo, this->Hi);
    if (this->Exhausted)
    {
      this->Lo = this->Hi = 0;
    }
  }
};

/**
 * Casts a packet of rays (one per lane) through point data in float: every lane takes its own
 * sample k at the same time, so neighbouring rays read neighbouring corners (the gathers hit the
 * first-level cache) and each lane's compositing chain runs beside the others'. A lane takes
 * exactly the samples its own walk would (its runs), blends them with the rule of the frame's
 * compositor in double, and stops by its own early termination, so its pixel depends on its ray
 * alone. Partial steps (a stretch's first and last sample) come from the reference classifier.
 */
template <class Compositor, typename T>
void CastPacket(const Frame& f, const Voxels<T>& vox, const int (&px)[kLanes],
  const int (&py)[kLanes], const bool (&cast)[kLanes], Image& image, FrameStats& st)
{
  constexpr bool rev = Compositor::Reverse;
  constexpr bool firstHit = Compositor::RawOpacity;
  const DF df;
  const DI di;
  const hn::Repartition<double, DF> dd;
  const hn::Half<DF> dh;
  using VD = hn::Vec<decltype(dd)>;

  LaneRay<T> lane[kLanes];
  alignas(64) float base[kLanes], anchor[kLanes], o[3][kLanes], d[3][kLanes], eye[3][kLanes];
  alignas(64) std::int32_t lo[kLanes], hi[kLanes], last[kLanes], live[kLanes];
  // Shortened steps: each lane's ray in double (grid coordinates) and the distance of its sample
  // 0 (see fineBlocks), and whether its first / last step is partial (a piece's step at a shared
  // face is whole, as in the whole volume, and is shortened like any other).
  alignas(64) double oD[3][kLanes], dD[3][kLanes], tD[kLanes];
  alignas(64) std::int32_t cutLo[kLanes], cutHi[kLanes];
  // Sample indices are the steps' indices on the ray's grid (from the anchor: the whole's entry
  // in a piece, the box's otherwise), so a lane's sample k is its own sample k - first; the
  // whole's ray has its (partial) first and last steps at wFirst and wLast. Lengthened steps
  // group the steps by these indices, as the whole volume does.
  alignas(64) std::int32_t first[kLanes], wFirst[kLanes], wLast[kLanes];
  const double h = f.Settings.sampleDistance;
  const bool fineAny = !f.FineSteps.empty();
  bool anyLive = false;
  for (int l = 0; l < kLanes; ++l)
  {
    LaneRay<T>& L = lane[l];
    live[l] = 0;
    lo[l] = hi[l] = last[l] = -1;
    first[l] = wFirst[l] = 0;
    wLast[l] = -1;
    cutLo[l] = cutHi[l] = 1;
    base[l] = anchor[l] = 0;
    tD[l] = 0;
    for (int a = 0; a < 3; ++a)
    {
      o[a][l] = d[a][l] = eye[a][l] = 0;
      oD[a][l] = dD[a][l] = 0;
    }
    if (!cast[l] || !MakeRay(f, px[l], py[l], L.Ray, L.NearP, L.Dir))
    {
      continue;
    }
    ++st.raysCast;
    // One stretch: clip planes narrow the ray, a piece clips it to its box (FastPathApplies
    // declines cropping); on a face shared with a neighbouring piece the stretch ends where the
    // whole steps this piece owns end, as WalkSamples takes them.
    double t0 = 0, t1 = 0;
    if (RayIntervals(f, L.Ray, L.Stretches) != 1)
    {
      continue;
    }
    t0 = L.Stretches[0][0];
    t1 = L.Stretches[0][1];
    const double s0 = t0, s1 = t1;
    if (!Compositor::MidpointGrid && !WholeStepsAtPieceFaces(f, L.Ray, t0, t1))
    {
      continue;
    }
    cutLo[l] = s0 == L.Ray.pieceStart && t0 > L.Ray.freeStart ? 0 : 1;
    cutHi[l] = s1 == L.Ray.pieceEnd && t1 < L.Ray.freeEnd ? 0 : 1;
    const SampleGrid& g = L.Grid.emplace(t0, t1, h, L.Ray.anchor, Compositor::MidpointGrid);
    if (g.Count <= 0 || double(g.Count) > 4194304.0)
    {
      continue; // nothing to sample (k must stay exact in float: 2^22)
    }
    // The stretch's first step is step J0 - 1 of the grid (midpoint grids, first hits, have no
    // lengthened steps and keep their own indices).
    const std::int64_t g0 = Compositor::MidpointGrid ? 0 : g.J0 - 1;
    std::int64_t w0 = g0, w1 = g0 + g.Count - 1;
    if (fineAny && f.Settings.sampleAnchor.enabled)
    {
      // The whole's ray on the same grid (the same anchor, hence the same indices).
      const SampleGrid whole(L.Ray.wholeStart, L.Ray.wholeEnd, h, L.Ray.anchor);
      if (whole.Count > 0 && whole.A == g.A)
      {
        w0 = std::min(whole.J0 - 1, g0);
        w1 = std::max(whole.J0 - 1 + whole.Count - 1, g0 + g.Count - 1);
      }
    }
    if (double(w1) + 8 > 4194304.0)
    {
      continue;
    }
    L.Runs.emplace(f, L.Ray, g, rev);
    L.NextRun();
    if (L.Exhausted)
    {
      continue;
    }
    live[l] = 1;
    anyLive = true;
    // Sample k at A + (J0 + k - first -+ 1/2) H: the first in double, the others k - first
    // steps on in float (distances from this stretch's first sample, not from a far anchor,
    // keep float's error relative to the ray's length inside the volume; k - first is exact).
    first[l] = std::int32_t(g0);
    wFirst[l] = std::int32_t(w0);
    wLast[l] = std::int32_t(w1);
    base[l] = float(-g0);
    anchor[l] = float(g.A + (double(g.J0) + (Compositor::MidpointGrid ? 0.5 : -0.5)) * h);
    lo[l] = std::int32_t(L.Lo + g0);
    hi[l] = std::int32_t(L.Hi + g0);
    last[l] = std::int32_t(g0 + g.Count - 1);
    tD[l] = g.A + (double(g.J0 - g0) + (Compositor::MidpointGrid ? 0.5 : -0.5)) * h;
    for (int a = 0; a < 3; ++a)
    {
      oD[a][l] = L.Ray.o[a];
      dD[a][l] = L.Ray.d[a];
      o[a][l] = float(L.Ray.o[a]);
      d[a][l] = float(L.Ray.d[a]);
      eye[a][l] = float(L.Ray.toEye[a]);
    }
  }
  if (!anyLive)
  {
    return;
  }
  const VF vBase = hn::Load(df, base), vAnchor = hn::Load(df, anchor), vH = hn::Set(df, float(h));
  VF vO[3], vD[3], vEye[3];
  for (int a = 0; a < 3; ++a)
  {
    vO[a] = hn::Load(df, o[a]);
    vD[a] = hn::Load(df, d[a]);
    vEye[a] = hn::Load(df, eye[a]);
  }
  const VI vLast = hn::Load(di, last), vFirst = hn::Load(di, first);
  const VI vWFirst = hn::Load(di, wFirst), vWLast = hn::Load(di, wLast);
  VI vLo = hn::Load(di, lo), vHi = hn::Load(di, hi);
  auto liveMask = hn::Ne(hn::Load(di, live), hn::Zero(di));
  // Accumulators in double: the two halves of the lanes.
  const VD one = hn::Set(dd, 1.0), zero = hn::Zero(dd);
  VD c[2][3] = { { zero, zero, zero }, { zero, zero, zero } };
  VD alpha[2] = { zero, zero };
  const VD stopAt = hn::Set(dd, firstHit ? 2.0 : f.Settings.earlyTerminationOpacity);
  const VF threshold = hn::Set(df, float(f.Settings.firstHitOpacityThreshold));
  VI depthK = hn::Set(di, -1); // sample index of each lane's depth point
  const auto& cells = f.CellDims;
  const auto& n = vox.Dims();
  const std::int32_t sy = std::int32_t(vox.RowStride()), sz = std::int32_t(vox.SliceStride());
  const VI dy = hn::Set(di, n[1] > 1 ? sy : 0), dz = hn::Set(di, n[2] > 1 ? sz : 0);
  const bool thinX = n[0] == 1;
  const FastTables& tb = f.Fast;
  const float* opacityTable = firstHit ? tb.O.data() : tb.A.data();
  // Shortened steps (Frame::FineSteps): per block of 2^StepLevel cells, the number of samples a
  // nominal step takes; their opacities from the tables of h / 2 and h / 4 (FastTables::A).
  const std::int32_t* fine = f.FineSteps.empty() ? nullptr : f.FineSteps.data();
  const int fineLevel = f.StepLevel;
  const std::int32_t fbx = std::int32_t(f.BlockDims[0]), fby = std::int32_t(f.BlockDims[1]);
  const std::int32_t pairs = tb.PairsPerStep;
  const VI vCutLo = hn::Load(di, cutLo), vCutHi = hn::Load(di, cutHi);

  // The step-field block of every lane's nominal sample vk, from its position in double (the
  // same block, bar ties within ~1e-13 of a cell, wherever the ray starts: in the whole volume
  // or in a piece of it, whose cell 0 is the whole's cell BlockOffset): the decision is
  // discontinuous at block faces, so float positions (off by up to ~1e-5 of a cell between a
  // piece and the whole) would split a few steps differently.
  auto fineBlocks = [&](VI vk)
  {
    const hn::Half<DI> dhi;
    VI block = hn::Zero(di);
    VI ci[3];
    VD kd[2] = { hn::PromoteTo(dd, hn::LowerHalf(dhi, vk)),
      hn::PromoteTo(dd, hn::UpperHalf(dhi, vk)) };
    for (int q = 0; q < 3; ++q)
    {
      hn::Vec<hn::Half<DI>> c[2];
      for (int half = 0; half < 2; ++half)
      {
        const int h0 = half * kLanes / 2;
        const VD t = hn::MulAdd(kd[half], hn::Set(dd, h), hn::Load(dd, tD + h0));
        const VD p = hn::MulAdd(t, hn::Load(dd, dD[q] + h0), hn::Load(dd, oD[q] + h0));
        // The cell on the whole's grid (BlockCells), also beyond the piece.
        const VD pc =
          hn::Min(hn::Max(hn::Add(hn::Floor(p), hn::Set(dd, f.BlockOffset[q])), hn::Zero(dd)),
            hn::Set(dd, double(f.BlockCells[q] - 1)));
        c[half] = hn::DemoteTo(dhi, pc);
      }
      ci[q] = hn::ShiftRightSame(hn::Combine(di, c[1], c[0]), fineLevel);
    }
    block =
      hn::Add(ci[0], hn::Mul(hn::Add(ci[1], hn::Mul(ci[2], hn::Set(di, fby))), hn::Set(di, fbx)));
    return block;
  };
  // The same blocks, cheaper: from the float positions (t: the samples' float distances) where
  // no active lane lies within 2^-8 of a cell of a block face (float positions are off by at
  // most 2^-11 of a cell, FastPathApplies: there the float block is the exact one), else from
  // fineBlocks.
  auto stepBlocks = [&](VF t, VI vk, decltype(hn::Eq(vk, vk)) active)
  {
    VI ci[3];
    auto near = hn::Lt(vk, hn::Set(di, std::numeric_limits<std::int32_t>::min())); // none
    for (int q = 0; q < 3; ++q)
    {
      const VF p = hn::MulAdd(t, vD[q], vO[q]);
      const VF fl = hn::Floor(p);
      const VF w = hn::Sub(p, fl);
      const VI c = hn::Min(
        hn::Max(hn::Add(hn::ConvertTo(di, fl), hn::Set(di, f.BlockOffset[q])), hn::Zero(di)),
        hn::Set(di, f.BlockCells[q] - 1));
      const VI m = hn::And(c, hn::Set(di, (1 << fineLevel) - 1));
      const auto lo =
        hn::And(hn::Eq(m, hn::Zero(di)), hn::RebindMask(di, hn::Lt(w, hn::Set(df, 0x1p-8f))));
      const auto hi = hn::And(hn::Eq(m, hn::Set(di, (1 << fineLevel) - 1)),
        hn::RebindMask(di, hn::Gt(w, hn::Set(df, 1.f - 0x1p-8f))));
      near = hn::Or(near, hn::Or(lo, hi));
      ci[q] = hn::ShiftRightSame(c, fineLevel);
    }
    if (!hn::AllFalse(di, hn::And(near, active)))
    {
      return fineBlocks(vk);
    }
    return hn::Add(
      ci[0], hn::Mul(hn::Add(ci[1], hn::Mul(ci[2], hn::Set(di, fby))), hn::Set(di, fbx)));
  };

  // Trilinear value of every lane at cells ci with weights w; the nearest corner's value (as
  // PointField's nearest interpolation: the corner on the side of each weight >= 1/2) if
  // `nearest`.
  auto interpolate = [&](const VI ci[3], const VF w[3], bool nearest) OV_INLINE_LAMBDA
  {
    const VI off =
      hn::Add(hn::Add(ci[0], hn::Mul(ci[1], hn::Set(di, sy))), hn::Mul(ci[2], hn::Set(di, sz)));
    VF v[8];
    GatherPair(vox, off, thinX, v[0], v[1]);
    GatherPair(vox, hn::Add(off, dy), thinX, v[2], v[3]);
    GatherPair(vox, hn::Add(off, dz), thinX, v[4], v[5]);
    GatherPair(vox, hn::Add(hn::Add(off, dy), dz), thinX, v[6], v[7]);
    if (nearest)
    {
      const VF half = hn::Set(df, 0.5f);
      const auto ux = hn::Ge(w[0], half), uy = hn::Ge(w[1], half), uz = hn::Ge(w[2], half);
      const VF y0 =
        hn::IfThenElse(uy, hn::IfThenElse(ux, v[3], v[2]), hn::IfThenElse(ux, v[1], v[0]));
      const VF y1 =
        hn::IfThenElse(uy, hn::IfThenElse(ux, v[7], v[6]), hn::IfThenElse(ux, v[5], v[4]));
      return hn::IfThenElse(uz, y1, y0);
    }
    const VF x00 = Lerp(v[0], v[1], w[0]), x10 = Lerp(v[2], v[3], w[0]);
    const VF x01 = Lerp(v[4], v[5], w[0]), x11 = Lerp(v[6], v[7], w[0]);
    return Lerp(Lerp(x00, x10, w[1]), Lerp(x01, x11, w[1]), w[2]);
  };

  // Lighting (Frame::NeedGradient): the gradient by central differences one voxel apart,
  // one-sided at the box faces, as PointField::Gradient takes it (values at positions clamped
  // to the box), then gradient opacity and Phong shading as ApplyLighting, lane by lane.
  const bool lit = f.NeedGradient;
  const bool nearestValues = f.Settings.interpolation == Interpolation::Nearest;
  const RenderSettings& rset = f.Settings;
  const Shading& shade = rset.shading;
  const bool gradOpacity = rset.gradientOpacity.enabled && !f.GradientTable.empty();
  const std::int32_t gradLast = std::int32_t(f.GradientTable.size()) - 1;
  auto valueAt = [&](const VF p[3])
  {
    VI ci[3];
    VF w[3];
    for (int q = 0; q < 3; ++q)
    {
      const VF pa = hn::Min(hn::Max(p[q], hn::Zero(df)), hn::Set(df, float(f.Extent[q])));
      ci[q] = hn::Min(hn::ConvertTo(di, pa), hn::Set(di, std::int32_t(cells[q] - 1)));
      w[q] =
        hn::Min(hn::Max(hn::Sub(pa, hn::ConvertTo(df, ci[q])), hn::Zero(df)), hn::Set(df, 1.f));
    }
    return interpolate(ci, w, false); // gradients from trilinear values, as PointField's
  };
  auto lightUp = [&](const VF p[3], VF rgb[3], VF& op)
  {
    VF g[3];
    for (int q = 0; q < 3; ++q)
    {
      VF at[3] = { p[0], p[1], p[2] };
      const VF lo = hn::Max(hn::Sub(p[q], hn::Set(df, 1.f)), hn::Zero(df));
      const VF hi = hn::Min(hn::Add(p[q], hn::Set(df, 1.f)), hn::Set(df, float(f.Extent[q])));
      at[q] = hi;
      const VF vHi = valueAt(at);
      at[q] = lo;
      const VF vLo = valueAt(at);
      const VF span = hn::Sub(hi, lo);
      g[q] = hn::IfThenElseZero(hn::Gt(span, hn::Zero(df)),
        hn::Div(hn::Sub(vHi, vLo), hn::Mul(span, hn::Set(df, float(f.Vol->spacing[q])))));
    }
    const VF mag = hn::Sqrt(hn::MulAdd(g[0], g[0], hn::MulAdd(g[1], g[1], hn::Mul(g[2], g[2]))));
    if (gradOpacity)
    {
      // A NaN magnitude reads the first entry, as a vanishing gradient does.
      const VF u = hn::Mul(hn::Sub(mag, hn::Set(df, float(rset.gradientOpacity.rangeMin))),
        hn::Set(df, float(f.GradientScale)));
      const VF x =
        hn::IfThenElseZero(hn::Gt(u, hn::Zero(df)), hn::Min(u, hn::Set(df, float(gradLast))));
      const VI i = hn::Min(hn::ConvertTo(di, x), hn::Set(di, gradLast - 1));
      const VF e0 = hn::GatherIndex(df, f.GradientTable.data(), i);
      const VF e1 = hn::GatherIndex(df, f.GradientTable.data(), hn::Add(i, hn::Set(di, 1)));
      op = hn::Mul(op, Lerp(e0, e1, hn::Sub(x, hn::ConvertTo(df, i))));
    }
    if (!shade.enabled)
    {
      return;
    }
    const auto flat = hn::Not(hn::Gt(mag, hn::Set(df, float(f.FlatGradient))));
    const VF inv = hn::Div(hn::Set(df, -1.f), mag);
    const VF nx = hn::Mul(g[0], inv), ny = hn::Mul(g[1], inv), nz = hn::Mul(g[2], inv);
    VF diffuse[3] = { hn::Zero(df), hn::Zero(df), hn::Zero(df) };
    VF specular[3] = { hn::Zero(df), hn::Zero(df), hn::Zero(df) };
    for (const auto& light : f.Lights)
    {
      const VF lx = hn::Set(df, float(light.dir[0])), ly = hn::Set(df, float(light.dir[1])),
               lz = hn::Set(df, float(light.dir[2]));
      const VF nl = hn::IfThenElse(
        flat, hn::Set(df, 1.f), hn::MulAdd(nx, lx, hn::MulAdd(ny, ly, hn::Mul(nz, lz))));
      const auto faces = hn::Gt(nl, hn::Zero(df));
      if (hn::AllFalse(df, faces))
      {
        continue;
      }
      VF spec = hn::Zero(df);
      if (shade.specular > 0)
      {
        const VF hx = hn::Add(lx, vEye[0]), hy = hn::Add(ly, vEye[1]), hz = hn::Add(lz, vEye[2]);
        const VF hl = hn::Sqrt(hn::MulAdd(hx, hx, hn::MulAdd(hy, hy, hn::Mul(hz, hz))));
        const VF nh = hn::IfThenElseZero(hn::Gt(hl, hn::Zero(df)),
          hn::Div(hn::MulAdd(nx, hx, hn::MulAdd(ny, hy, hn::Mul(nz, hz))), hl));
        const auto shines = hn::AndNot(flat, hn::Gt(nh, hn::Zero(df)));
        if (!hn::AllFalse(df, shines))
        {
          const VF power = hn::Mul(hn::Set(df, shade.specularPower),
            hn::Log(df, hn::IfThenElse(shines, nh, hn::Set(df, 1.f))));
          spec = hn::IfThenElseZero(shines, hn::Exp(df, power));
        }
      }
      const VF nlUsed = hn::IfThenElseZero(faces, nl);
      spec = hn::IfThenElseZero(faces, spec);
      for (int q = 0; q < 3; ++q)
      {
        diffuse[q] = hn::MulAdd(nlUsed, hn::Set(df, light.rgb[q]), diffuse[q]);
        specular[q] = hn::MulAdd(spec, hn::Set(df, light.rgb[q]), specular[q]);
      }
    }
    for (int q = 0; q < 3; ++q)
    {
      const VF v = hn::MulAdd(rgb[q],
        hn::MulAdd(hn::Set(df, shade.diffuse), diffuse[q], hn::Set(df, shade.ambient)),
        hn::Mul(hn::Set(df, shade.specular), specular[q]));
      // Emission in [0,1]; NaN -> 0.
      rgb[q] = hn::IfThenElseZero(hn::Gt(v, hn::Zero(df)), hn::Min(v, hn::Set(df, 1.f)));
    }
  };
  const float invUnit = float(1.0 / f.UnitDistance);

  // Value, colour and opacity at distance t of every lane (opacities from the table at offset
  // aOff, unlit; lit: from the opacity per unit distance over a step of `length`).
  auto classify = [&](VF t, VI aOff, VF length, VF rgb[3], VF& a) OV_INLINE_LAMBDA
  {
    VI ci[3];
    VF w[3], p[3];
    for (int q = 0; q < 3; ++q)
    {
      p[q] = hn::MulAdd(t, vD[q], vO[q]);
      ci[q] = hn::Min(hn::Max(hn::ConvertTo(di, hn::Floor(p[q])), hn::Zero(di)),
        hn::Set(di, std::int32_t(cells[q] - 1)));
      w[q] =
        hn::Min(hn::Max(hn::Sub(p[q], hn::ConvertTo(df, ci[q])), hn::Zero(df)), hn::Set(df, 1.f));
    }
    const VF s = interpolate(ci, w, nearestValues);
    // Table position as StepTable::Lookup; NaN is transparent.
    VF x = hn::Mul(hn::Sub(s, hn::Set(df, tb.Min)), hn::Set(df, tb.Scale));
    x = hn::Min(hn::Max(x, hn::Zero(df)), hn::Set(df, tb.Last));
    const VI i = hn::Min(hn::ConvertTo(di, x), hn::Set(di, tb.LastPair));
    const VI i2 = hn::ShiftLeft<1>(i);
    const VF u = hn::Sub(x, hn::ConvertTo(df, i));
    auto entry = [&](const float* table, VI at) OV_INLINE_LAMBDA
    {
      VF e0, e1;
      GatherPairs64(table, at, e0, e1);
      return Lerp(e0, e1, u);
    };
    rgb[0] = entry(tb.R.data(), i2);
    rgb[1] = entry(tb.G.data(), i2);
    rgb[2] = entry(tb.B.data(), i2);
    if (!lit)
    {
      a = hn::IfThenElseZero(hn::Eq(s, s), entry(opacityTable, hn::Add(i2, aOff)));
      return;
    }
    // Lit: the opacity per unit distance, lit, then corrected for the step's length
    // (PathAlpha); first hits take it uncorrected.
    VF op = hn::IfThenElseZero(hn::Eq(s, s), entry(tb.O.data(), i2));
    const auto visible = hn::Gt(op, hn::Zero(df));
    if (hn::AllFalse(df, visible))
    {
      a = hn::Zero(df);
      return;
    }
    lightUp(p, rgb, op);
    op = hn::IfThenElseZero(hn::And(visible, hn::Gt(op, hn::Zero(df))), op);
    if (firstHit)
    {
      a = op;
      return;
    }
    const VF opc = hn::Min(op, hn::Set(df, 1.f));
    const auto opaque = hn::Ge(opc, hn::Set(df, 1.f));
    const VF logT = hn::Log1p(df, hn::Neg(hn::IfThenElseZero(hn::Not(opaque), opc)));
    a = hn::IfThenElse(opaque, hn::Set(df, 1.f),
      hn::Neg(hn::Expm1(df, hn::Mul(hn::Mul(length, hn::Set(df, invUnit)), logT))));
  };

  // Blends a sample of the lanes in `mask` (their sample index vk), with early termination.
  auto blend = [&](VF rgb[3], VF a, decltype(hn::Eq(vLast, vLast)) mask, VI vk) OV_INLINE_LAMBDA
  {
    const auto fActive = hn::RebindMask(df, mask);
    auto contributes = hn::And(fActive, hn::Gt(a, hn::Zero(df)));
    if (firstHit)
    {
      contributes = hn::And(contributes, hn::Ge(a, threshold));
    }
    if (hn::AllFalse(df, contributes))
    {
      return;
    }
    const VF aUsed = hn::IfThenElseZero(contributes, a);
    const VD ah[2] = { hn::PromoteTo(dd, hn::LowerHalf(dh, aUsed)),
      hn::PromoteTo(dd, hn::UpperHalf(dh, aUsed)) };
    auto depthMask = hn::RebindMask(di, contributes);
    if (!rev)
    {
      depthMask = hn::And(depthMask, hn::Lt(depthK, hn::Zero(di))); // the first one
    }
    depthK = hn::IfThenElse(depthMask, vk, depthK);
    for (int half = 0; half < 2; ++half)
    {
      VD rgbh[3];
      for (int q = 0; q < 3; ++q)
      {
        rgbh[q] = hn::PromoteTo(dd, half ? hn::UpperHalf(dh, rgb[q]) : hn::LowerHalf(dh, rgb[q]));
      }
      if constexpr (firstHit)
      {
        const auto m = hn::Gt(ah[half], zero);
        for (int q = 0; q < 3; ++q)
        {
          c[half][q] = hn::IfThenElse(m, rgbh[q], c[half][q]);
        }
        alpha[half] = hn::IfThenElse(m, one, alpha[half]);
      }
      else if constexpr (rev)
      {
        BlendBackToFront(c[half], alpha[half], rgbh, ah[half], one);
      }
      else
      {
        BlendFrontToBack(c[half], alpha[half], rgbh, ah[half], one);
      }
    }
    if (!rev)
    {
      // Early termination (first hit: the hit itself) per lane.
      const auto stopLo = firstHit ? hn::Ge(alpha[0], one) : hn::Ge(alpha[0], stopAt);
      const auto stopHi = firstHit ? hn::Ge(alpha[1], one) : hn::Ge(alpha[1], stopAt);
      const VF flags = hn::Combine(df, hn::DemoteTo(dh, hn::IfThenElseZero(stopHi, one)),
        hn::DemoteTo(dh, hn::IfThenElseZero(stopLo, one)));
      liveMask = hn::AndNot(hn::RebindMask(di, hn::Gt(flags, hn::Zero(df))), liveMask);
      hn::Store(hn::IfThenElseZero(liveMask, hn::Set(di, 1)), di, live);
    }
  };

  // Latency hiding: the voxel rows that the packet's corner lanes (their cells span the
  // packet's footprint) read kAhead samples on are requested now, so the misses of a volume
  // beyond the caches overlap the samples between (gathers are not followed by the hardware
  // prefetchers). Reads nothing, changes no value.
  constexpr int kAhead = 4;
  const auto* voxelBytes = reinterpret_cast<const char*>(vox.Base());
  auto prefetch = [&](std::int32_t k) OV_INLINE_LAMBDA
  {
    const VF t = hn::MulAdd(
      hn::Add(vBase, hn::ConvertTo(df, hn::Set(di, rev ? k - kAhead : k + kAhead))), vH, vAnchor);
    VI ci[3];
    for (int q = 0; q < 3; ++q)
    {
      ci[q] = hn::Min(hn::Max(hn::ConvertTo(di, hn::MulAdd(t, vD[q], vO[q])), hn::Zero(di)),
        hn::Set(di, std::int32_t(cells[q] - 1)));
    }
    const VI off =
      hn::Add(hn::Add(ci[0], hn::Mul(ci[1], hn::Set(di, sy))), hn::Mul(ci[2], hn::Set(di, sz)));
    alignas(64) std::int32_t at[kLanes];
    hn::Store(off, di, at);
    for (const int l : { 0, kLanes - 1 })
    {
      const char* p = voxelBytes + std::ptrdiff_t(at[l]) * std::ptrdiff_t(sizeof(T));
      hwy::Prefetch(p);
      hwy::Prefetch(p + std::ptrdiff_t(sy) * std::ptrdiff_t(sizeof(T)));
      hwy::Prefetch(p + std::ptrdiff_t(sz) * std::ptrdiff_t(sizeof(T)));
      hwy::Prefetch(p + std::ptrdiff_t(sy + sz) * std::ptrdiff_t(sizeof(T)));
    }
  };

  // The shared sample index: the lowest (highest, reversed) next sample of any live lane.
  auto start = [&]()
  {
    std::int32_t k = rev ? -1 : std::numeric_limits<std::int32_t>::max();
    for (int l = 0; l < kLanes; ++l)
    {
      if (live[l])
      {
        k = rev ? std::max(k, hi[l] - 1) : std::min(k, lo[l]);
      }
    }
    return k;
  };
  // Lengthened steps (Frame::FineSteps -2, -4): the steps of a ray are grouped by their index
  // on the ray's grid (first..last here; the whole volume's ray has the same indices), in quads
  // [4q, 4q + 4) and their pairs; a group whose whole steps' samples all lie in blocks that allow
  // it merges into one sample at its centre, of the group's length (opacities from the tables of
  // 2 h and 4 h). The choice depends on the ray and the blocks only (not on the octree's runs,
  // the thread or the piece): in a piece, a group's steps beyond it find their blocks on the
  // whole's grid, and only the whole's first and last steps are partial there. One lane takes
  // a merged sample: the one whose stretch holds the group's owner step (a quad's second, a
  // pair's first: the centre is where that step ends, inside the owner's stretch), at the first
  // of the group's samples it meets in its runs; the others take none (in a piece whose
  // neighbour owns the group, none of its samples). The packet's lanes step together on these
  // indices, so the merged samples of the packet fall on the same k and the samples in between
  // cost nothing.
  std::int32_t group = std::numeric_limits<std::int32_t>::min(); // quad of `member`, `merge`
  VI member[4];                                                  // FineSteps of each sample
  auto merge4 = hn::FirstN(di, 0);                               // none
  decltype(merge4) merge2[2] = { merge4, merge4 }, done4 = merge4, done2[2] = { merge4, merge4 };
  decltype(merge4) own4 = merge4, own2[2] = { merge4, merge4 };
  // Lanes whose stretch holds index kk.
  auto holds = [&](const VI& kk)
  { return hn::AndNot(hn::Lt(kk, vFirst), hn::Not(hn::Gt(kk, vLast))); };
  auto groupSteps = [&](std::int32_t q)
  {
    for (int j = 0; j < 4; ++j)
    {
      const VI kj = hn::Set(di, q + j);
      const VF tj = hn::MulAdd(hn::Add(vBase, hn::ConvertTo(df, kj)), vH, vAnchor);
      // The sample's block as the shortened steps find it (exact at block faces, on the whole's
      // grid in a piece).
      const VI b = stepBlocks(tj, kj, liveMask);
      // Whole steps only: inside the whole's ray, and not this stretch's partial first or last
      // step (a piece's first and last steps at a face shared with another piece are whole).
      const auto partial = hn::Or(hn::And(hn::Eq(kj, vFirst), hn::Ne(vCutLo, hn::Zero(di))),
        hn::And(hn::Eq(kj, vLast), hn::Ne(vCutHi, hn::Zero(di))));
      const auto whole = hn::AndNot(partial, hn::And(hn::Gt(kj, vWFirst), hn::Lt(kj, vWLast)));
      member[j] = hn::IfThenElse(whole, hn::GatherIndex(di, fine, b), hn::Set(di, 1));
    }
    auto allows = [&](int j, int n) { return hn::Lt(member[j], hn::Set(di, 1 - n)); };
    merge4 = hn::And(hn::And(allows(0, 4), allows(1, 4)), hn::And(allows(2, 4), allows(3, 4)));
    merge2[0] = hn::AndNot(merge4, hn::And(allows(0, 2), allows(1, 2)));
    merge2[1] = hn::AndNot(merge4, hn::And(allows(2, 2), allows(3, 2)));
    own4 = holds(hn::Set(di, q + 1));
    own2[0] = holds(hn::Set(di, q));
    own2[1] = holds(hn::Set(di, q + 2));
    done4 = done2[0] = done2[1] = hn::FirstN(di, 0);
  };
  std::int32_t k = start();
  while (true)
  {
    const VI vk = hn::Set(di, k);
    auto active = hn::And(liveMask, hn::AndNot(hn::Gt(vLo, vk), hn::Lt(vk, vHi)));
    if (!hn::AllFalse(di, active))
    {
      // Positions A + (J0 + k -+ 1/2) H, cells, weights, corners, trilinear value.
      const VF t = hn::MulAdd(hn::Add(vBase, hn::ConvertTo(df, vk)), vH, vAnchor);
      prefetch(k);
      VF rgb[3] = { hn::Zero(df), hn::Zero(df), hn::Zero(df) }, a = hn::Zero(df);
      VI nSub = hn::Set(di, 1);
      // Lanes of a merged group: `merged` take no sample of their own at k, `lead` the group's.
      auto merged = hn::Lt(vk, hn::Zero(di)), lead = merged; // none
      VF tAt = t, len = vH;
      VI aOff = hn::Zero(di), vkAt = vk;
      if (fine)
      {
        const std::int32_t q = k & ~3;
        if (q != group)
        {
          groupSteps(q);
          group = q;
        }
        const int j = k - q;
        nSub = hn::Max(member[j], hn::Set(di, 1));
        const auto& m2 = merge2[j >> 1];
        auto& d2 = done2[j >> 1];
        const auto in4 = hn::And(active, merge4), in2 = hn::And(active, m2);
        merged = hn::Or(in4, in2);
        const auto lead4 = hn::And(own4, hn::AndNot(done4, in4));
        const auto lead2 = hn::And(own2[j >> 1], hn::AndNot(d2, in2));
        lead = hn::Or(lead4, lead2);
        done4 = hn::Or(done4, lead4);
        d2 = hn::Or(d2, lead2);
        if (!hn::AllFalse(di, lead))
        {
          // Centres q + 3/2 (quad) and q + 2 (j / 2) + 1/2 (pair) of the group's steps, their
          // lengths 4 h and 2 h; the group's first step (in this stretch) is its depth.
          const std::int32_t p = q + 2 * (j >> 1);
          const VF c4 = hn::Add(vBase, hn::Set(df, float(q) + 1.5f));
          const VF c2 = hn::Add(vBase, hn::Set(df, float(p) + 0.5f));
          const auto f4 = hn::RebindMask(df, lead4), f2 = hn::RebindMask(df, lead2);
          tAt = hn::IfThenElse(
            f4, hn::MulAdd(c4, vH, vAnchor), hn::IfThenElse(f2, hn::MulAdd(c2, vH, vAnchor), t));
          len = hn::IfThenElse(
            f4, hn::Mul(vH, hn::Set(df, 4.f)), hn::IfThenElse(f2, hn::Add(vH, vH), vH));
          aOff = hn::IfThenElse(
            lead4, hn::Set(di, 4 * pairs), hn::IfThenElse(lead2, hn::Set(di, 3 * pairs), aOff));
          vkAt = hn::IfThenElse(
            lead4, hn::Max(hn::Set(di, q), vFirst), hn::IfThenElse(lead2, hn::Set(di, p), vk));
        }
      }
      // Lanes that sample at k (their own sample, or a merged group's).
      const auto sampled = hn::Or(hn::AndNot(merged, active), lead);
      if (!hn::AllFalse(di, sampled))
      {
        classify(tAt, aOff, len, rgb, a);
        if (!firstHit)
        {
          // A stretch's first and last steps from the reference classifier, unless a merged
          // group takes them (a piece's whole step at a shared face may lead one).
          for (const bool end : { false, true })
          {
            const auto atI =
              hn::AndNot(merged, hn::And(active, end ? hn::Eq(vk, vLast) : hn::Eq(vk, vFirst)));
            const auto at = hn::RebindMask(df, atI);
            if (!hn::AllFalse(df, at))
            {
              alignas(64) float pr[4][kLanes] = {};
              alignas(64) std::int32_t atLane[kLanes];
              hn::Store(hn::IfThenElseZero(atI, hn::Set(di, 1)), di, atLane);
              for (int l = 0; l < kLanes; ++l)
              {
                if (atLane[l])
                {
                  float rgba[4] = { 0, 0, 0, 0 };
                  lane[l].Partial(f, vox, k - first[l], rgba);
                  for (int q = 0; q < 4; ++q)
                  {
                    pr[q][l] = rgba[q];
                  }
                }
              }
              for (int q = 0; q < 3; ++q)
              {
                rgb[q] = hn::IfThenElse(at, hn::Load(df, pr[q]), rgb[q]);
              }
              a = hn::IfThenElse(at, hn::Load(df, pr[3]), a);
            }
          }
        }
      }
      // Lanes whose sample lies in a block of shortened steps take n samples of h / n centred
      // in their nominal step instead (whole steps only: partial steps stay single).
      auto sub = hn::And(active, hn::Lt(vk, hn::Zero(di))); // none
      if (fine)
      {
        const auto partial = hn::Or(hn::And(hn::Eq(vk, vFirst), hn::Ne(vCutLo, hn::Zero(di))),
          hn::And(hn::Eq(vk, vLast), hn::Ne(vCutHi, hn::Zero(di))));
        sub =
          hn::AndNot(partial, hn::AndNot(merged, hn::And(active, hn::Gt(nSub, hn::Set(di, 1)))));
      }
      const auto single = hn::AndNot(sub, sampled);
      st.samples += hn::CountTrue(di, single);
      blend(rgb, a, single, vkAt);
      if (!hn::AllFalse(di, sub))
      {
        const VF invN = hn::Div(hn::Set(df, 1.f), hn::ConvertTo(df, nSub));
        const VI aSub =
          hn::IfThenElse(hn::Eq(nSub, hn::Set(di, 2)), hn::Set(di, pairs), hn::Set(di, 2 * pairs));
        for (int jj = 0; jj < 4; ++jj)
        {
          const int j = rev ? 3 - jj : jj;
          const auto m = hn::And(hn::And(sub, liveMask), hn::Gt(nSub, hn::Set(di, j)));
          if (hn::AllFalse(di, m))
          {
            continue;
          }
          st.samples += hn::CountTrue(di, m);
          // The centre of part j of the nominal step [t - h/2, t + h/2].
          const VF frac = hn::MulSub(hn::Set(df, float(j) + 0.5f), invN, hn::Set(df, 0.5f));
          classify(hn::MulAdd(frac, vH, t), aSub, hn::Mul(vH, invN), rgb, a);
          blend(rgb, a, m, vk);
        }
      }
    }
    if (fine && group == (k & ~3) &&
      hn::AllFalse(di, hn::AndNot(hn::And(merge4, hn::Or(done4, hn::Not(own4))), liveMask)))
    {
      // Every live lane's quad is merged and taken (or another piece's): the rest of the quad
      // takes no sample of any lane. Go on from its last index (lanes whose run ends inside it
      // fetch their next run below, whose samples in the quad are merged too).
      k = rev ? group : group + 3;
    }
    // Next sample index; lanes that left their run fetch the next one.
    k += rev ? -1 : 1;
    const VI vNext = hn::Set(di, k);
    const auto refill = hn::And(liveMask, rev ? hn::Lt(vNext, vLo) : hn::Not(hn::Gt(vHi, vNext)));
    if (!hn::AllFalse(di, refill))
    {
      hn::Store(vLo, di, lo);
      hn::Store(vHi, di, hi);
      for (int l = 0; l < kLanes; ++l)
      {
        if (!live[l] || (rev ? k >= lo[l] : k < hi[l]))
        {
          continue;
        }
        lane[l].NextRun();
        lo[l] = std::int32_t(lane[l].Lo + first[l]);
        hi[l] = std::int32_t(lane[l].Hi + first[l]);
        if (lane[l].Exhausted)
        {
          live[l] = 0;
        }
      }
      vLo = hn::Load(di, lo);
      vHi = hn::Load(di, hi);
      liveMask = hn::Ne(hn::Load(di, live), hn::Zero(di));
      if (hn::AllFalse(di, liveMask))
      {
        break;
      }
      // Jump over indices no live lane needs.
      const std::int32_t next = start();
      k = rev ? std::min(k, next) : std::max(k, next);
    }
    else if (hn::AllFalse(di, liveMask))
    {
      break;
    }
  }

  // Pixels: premultiplied colour, opacity and depth of each lane.
  alignas(64) double out[4][kLanes];
  for (int half = 0; half < 2; ++half)
  {
    const int h0 = half * kLanes / 2;
    for (int q = 0; q < 3; ++q)
    {
      hn::Store(c[half][q], dd, out[q] + h0);
    }
    hn::Store(alpha[half], dd, out[3] + h0);
  }
  alignas(64) std::int32_t dk[kLanes];
  hn::Store(depthK, di, dk);
  for (int l = 0; l < kLanes; ++l)
  {
    const LaneRay<T>& L = lane[l];
    if (!L.Runs)
    {
      continue;
    }
    st.segments += L.Runs->Segments;
    st.steps += L.Runs->Steps();
    const std::size_t p = std::size_t(py[l]) * f.Width + px[l];
    float* rgba = &image.rgba[4 * p];
    rgba[3] = float(out[3][l]);
    for (int q = 0; q < 3; ++q)
    {
      // Rounding to float is monotone; the packet's blend (no fused multiply-add ordering
      // guarantee) is clamped so that colour <= alpha holds as in the reference path.
      rgba[q] = std::min(float(out[q][l]), rgba[3]);
    }
    if (dk[l] >= 0 && rgba[3] > 0)
    {
      image.depth[p] = WindowDepth(f, L.NearP, L.Dir, L.Ray.tEntry + L.Grid->At(dk[l] - first[l]));
    }
  }
}

// One tile in packets of PacketW x PacketH pixels.
template <class Compositor, typename T>
void FastTile(const Frame& f, const Voxels<T>& voxels, const TileGrid& g, Image& image,
  FrameStats& st, std::int64_t tile)
{
  CoverTile(f, g, image, tile);
  const TilePixels tp(f, g, tile);
  if (!tp.any)
  {
    return;
  }
  for (int y = tp.y0; y < tp.y1; y += PacketH)
  {
    for (int x = tp.x0; x < tp.x1; x += PacketW)
    {
      int px[kLanes], py[kLanes];
      bool cast[kLanes];
      for (int l = 0; l < kLanes; ++l)
      {
        px[l] = x + l % PacketW;
        py[l] = y + l / PacketW;
        cast[l] = px[l] < tp.x1 && py[l] < tp.y1 && tp.Casts(px[l], py[l]);
      }
      CastPacket<Compositor>(f, voxels, px, py, cast, image, st);
    }
  }
}

template <typename T>
void FastTiles(const Frame& f, const TileGrid& g, Image& image, std::vector<FrameStats>& tileStats)
{
  const Voxels<T> voxels(*f.Vol);
  DispatchMode(f.Settings.mode,
    [&](auto tag)
    {
      using C = typename decltype(tag)::Type;
      if constexpr (!IsIntensity<C>::value) // FastPathApplies() declines the projections
      {
        ParallelFor(g.count, f.Settings.numberOfThreads,
          [&](std::int64_t tile)
          { FastTile<C>(f, voxels, g, image, tileStats[std::size_t(tile)], tile); });
      }
    });
}

bool CastTilesFastImpl(
  const Frame& f, const TileGrid& g, Image& image, std::vector<FrameStats>& tileStats)
{
  switch (f.Vol->type)
  {
    case VoxelType::UInt8:
      FastTiles<std::uint8_t>(f, g, image, tileStats);
      return true;
    case VoxelType::Int8:
      FastTiles<std::int8_t>(f, g, image, tileStats);
      return true;
    case VoxelType::UInt16:
      FastTiles<std::uint16_t>(f, g, image, tileStats);
      return true;
    case VoxelType::Int16:
      FastTiles<std::int16_t>(f, g, image, tileStats);
      return true;
    case VoxelType::Int32:
      FastTiles<std::int32_t>(f, g, image, tileStats);
      return true;
    case VoxelType::Float32:
      FastTiles<float>(f, g, image, tileStats);
      return true;
    default:
      return false;
  }
}

#else // HWY_SCALAR: no SIMD path

bool CastTilesFastImpl(const Frame&, const TileGrid&, Image&, std::vector<FrameStats>&)
{
  return false;
}

#endif

const char* TargetNameImpl()
{
  return HWY_TARGET == HWY_SCALAR ? "none" : hwy::TargetName(HWY_TARGET);
}

} // namespace HWY_NAMESPACE
} // namespace ov
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace ov
{

HWY_EXPORT(CastTilesFastImpl);
HWY_EXPORT(TargetNameImpl);

namespace
{

// Largest |value| the float path may meet: the volume's finite value range (from the octree)
// or, without one, the range of an 8- or 16-bit type; 0 when unknown.
double ValueBound(const Volume& vol, const Octree& tree)
{
  double lo, hi;
  if (tree.ValueRange(lo, hi))
  {
    return std::max(std::fabs(lo), std::fabs(hi));
  }
  switch (vol.type)
  {
    case VoxelType::UInt8:
    case VoxelType::Int8:
      return 255;
    case VoxelType::UInt16:
    case VoxelType::Int16:
      return 65535;
    default:
      return 0;
  }
}

} // namespace

//------------------------------------------------------------------------------
bool FastPathApplies(Frame& f, const Octree& tree)
{
  const Volume& vol = *f.Vol;
  // Ray packets take one stretch per ray: clip planes and a piece box (MPI pieces, whole steps
  // at shared faces) narrow it, cropping would cut it into several.
  if (f.Settings.precision != Precision::Auto || vol.centering != Centering::Point ||
    IsIntensityMode(f.Settings.mode) || vol.components != 1 || vol.color != DependentColor::None ||
    (f.Settings.preIntegration && f.Settings.mode != CompositingMode::FirstHit) || !f.TF ||
    f.Settings.cropping.enabled)
  {
    return false;
  }
  switch (vol.type)
  {
    case VoxelType::UInt8:
    case VoxelType::Int8:
    case VoxelType::UInt16:
    case VoxelType::Int16:
    case VoxelType::Int32:
    case VoxelType::Float32:
      break;
    default:
      return false;
  }
  // 32-bit gather offsets (in bytes for the 8- and 16-bit pair gathers); at least one word.
  const double bytes = double(vol.NumberOfValues()) * double(VoxelSize(vol.type));
  if (bytes > 2147483647.0 || bytes < 4)
  {
    return false;
  }
  // Positions in float: a grid coordinate below 2^13 is off by at most 2^-11 of a cell.
  for (int a = 0; a < 3; ++a)
  {
    if (f.CellDims[a] > 8192)
    {
      return false;
    }
  }
  // Values in float: trilinear interpolation of values up to V and the table position
  // (s - min) * scale are off by about 8 * 2^-24 * V scalar units; keep that under 1/64 of a
  // table entry. int32 beyond 2^24 with a narrow transfer function, or a transfer function far
  // narrower than the values, stay in double (the stress suite's failures of float).
  const StepTable& st = f.Steps;
  const double v = std::max({ ValueBound(vol, tree), std::fabs(st.Min),
    std::fabs(st.Scale > 0 ? st.Min + st.Last / st.Scale : st.Min) });
  if (!(v > 0) || !(v < 0x1p60) || 8 * 0x1p-24 * v * st.Scale > 1.0 / 64)
  {
    return false;
  }
  FastTables& t = f.Fast;
  const std::size_t m = st.Opacity.size();
  for (auto* v : { &t.R, &t.G, &t.B, &t.A, &t.O })
  {
    v->resize(2 * m);
  }
  for (std::size_t i = 0; i < m; ++i)
  {
    const std::size_t j = std::min(i + 1, m - 1);
    for (int h = 0; h < 2; ++h)
    {
      const std::size_t e = h == 0 ? i : j;
      t.R[2 * i + h] = st.RGBA[4 * e];
      t.G[2 * i + h] = st.RGBA[4 * e + 1];
      t.B[2 * i + h] = st.RGBA[4 * e + 2];
      t.A[2 * i + h] = st.RGBA[4 * e + 3];
      t.O[2 * i + h] = st.Opacity[e];
    }
  }
  t.PairsPerStep = std::int32_t(2 * m);
  if (!f.FineSteps.empty())
  {
    // Opacities of steps of h / 2, h / 4, 2 h and 4 h (the colours are the same), after those
    // of h.
    for (const double scale : { 0.5, 0.25, 2.0, 4.0 })
    {
      const StepTable sub = f.TF->Steps(f.Settings.sampleDistance * scale);
      for (std::size_t i = 0; i < m; ++i)
      {
        const std::size_t j = std::min(i + 1, m - 1);
        t.A.push_back(sub.RGBA[4 * i + 3]);
        t.A.push_back(sub.RGBA[4 * j + 3]);
      }
    }
  }
  t.Min = float(st.Min);
  t.Scale = float(st.Scale);
  t.Last = float(st.Last);
  t.LastPair = int(st.LastPair);
  return true;
}

//------------------------------------------------------------------------------
bool CastTilesFast(
  const Frame& f, const TileGrid& g, Image& image, std::vector<FrameStats>& tileStats)
{
  return HWY_DYNAMIC_DISPATCH(CastTilesFastImpl)(f, g, image, tileStats);
}

//------------------------------------------------------------------------------
const char* FastPathTarget()
{
  return HWY_DYNAMIC_DISPATCH(TargetNameImpl)();
}

} // namespace ov
#endif
