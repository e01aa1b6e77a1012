// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file ovParallel.h
 * @brief The one place where the kernel spells out OpenMP.
 *
 * Every parallel loop of the kernel goes through ParallelFor so that the scheduling policy, the
 * thread-count convention (0 = all) and the serial fallback live in one spot.
 */
#pragma once

#include <algorithm>
#include <cstdint>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace ov
{

/// Number of threads a request of `requested` resolves to (0 or negative = all available).
inline int ResolveThreadCount(int requested)
{
#ifdef _OPENMP
  return requested > 0 ? requested : omp_get_max_threads();
#else
  (void)requested;
  return 1;
#endif
}

/**
 * Calls fn(i) for every i in [0, n), spread over `threads` threads with dynamic scheduling
 * (chunks of one item: callers pass coarse items such as image tiles or volume slabs).
 * fn must not throw and must only write state owned by item i.
 */
template <typename Fn>
void ParallelFor(std::int64_t n, int threads, Fn&& fn)
{
#ifdef _OPENMP
  // More threads than items would only wait; one item (a tiny frame) needs no team at all,
  // whose start-up costs milliseconds on a busy machine.
  const std::int64_t t = std::min<std::int64_t>(ResolveThreadCount(threads), n);
  if (t > 1)
  {
#pragma omp parallel for schedule(dynamic, 1) num_threads(int(t))
    for (std::int64_t i = 0; i < n; ++i)
    {
      fn(i);
    }
    return;
  }
#else
  (void)threads;
#endif
  for (std::int64_t i = 0; i < n; ++i)
  {
    fn(i);
  }
}

} // namespace ov
