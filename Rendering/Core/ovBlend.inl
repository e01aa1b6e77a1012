// SPDX-License-Identifier: BSD-3-Clause
// The blending rules of the compositors (ovCompositors.h), on any arithmetic R: double for one ray,
// vectors of lanes for the SIMD path's ray packets, which includes this file again inside each
// SIMD target's namespace (so no include guard). rgb is not premultiplied; `one` is 1 in R.

template <class R, class C>
OV_HOT void BlendFrontToBack(R c[3], R& alpha, const C rgb[3], R a, R one)
{
  const R w = (one - alpha) * a;
  for (int q = 0; q < 3; ++q)
  {
    c[q] = c[q] + w * rgb[q];
  }
  alpha = alpha + w;
}

template <class R, class C>
OV_HOT void BlendBackToFront(R c[3], R& alpha, const C rgb[3], R a, R one)
{
  for (int q = 0; q < 3; ++q)
  {
    c[q] = a * rgb[q] + (one - a) * c[q];
  }
  alpha = a + (one - a) * alpha;
}
