// SPDX-License-Identifier: BSD-3-Clause
#include "ovLayers.h"

#include "ovParallel.h"

#include <algorithm>
#include <limits>

namespace ov
{

//------------------------------------------------------------------------------
void CompositeLayers(const std::vector<ImageLayer>& layers, int width, int height,
  double terminationOpacity, bool firstOnly, int threads, std::vector<float>& rgba,
  std::vector<float>* depth)
{
  const std::size_t n = std::size_t(std::max(width, 0)) * std::size_t(std::max(height, 0));
  rgba.assign(4 * n, 0.f);
  if (depth)
  {
    depth->assign(n, 1.f);
  }
  struct Hit
  {
    float depth;
    int order;
    const float* pixel;
  };
  ParallelFor(std::max(height, 0), threads,
    [&](std::int64_t row)
    {
      const int y = int(row);
      std::vector<Hit> hits;
      hits.reserve(layers.size());
      for (int x = 0; x < width; ++x)
      {
        hits.clear();
        for (const ImageLayer& l : layers)
        {
          const int lx = x - l.x0, ly = y - l.y0;
          if (lx < 0 || ly < 0 || lx >= l.width || ly >= l.height)
          {
            continue;
          }
          const std::size_t i = std::size_t(ly) * std::size_t(l.width) + std::size_t(lx);
          const float* p = l.rgba + i * l.rgbaStride;
          if (p[3] > 0)
          {
            hits.push_back({ l.depth ? l.depth[i * l.depthStride] : 1.f, l.order, p });
          }
        }
        if (hits.empty())
        {
          continue;
        }
        std::sort(hits.begin(), hits.end(),
          [](const Hit& a, const Hit& b)
          { return a.depth < b.depth || (a.depth == b.depth && a.order < b.order); });
        // Front to back in double: the pieces' own sums are float, this adds no error of note.
        double acc[4] = { 0, 0, 0, 0 };
        for (const Hit& h : hits)
        {
          if (acc[3] >= terminationOpacity)
          {
            break;
          }
          const double t = 1.0 - acc[3];
          for (int k = 0; k < 4; ++k)
          {
            acc[k] += t * h.pixel[k];
          }
          if (firstOnly)
          {
            break;
          }
        }
        const std::size_t o = std::size_t(y) * std::size_t(width) + std::size_t(x);
        for (int k = 0; k < 4; ++k)
        {
          rgba[4 * o + k] = float(acc[k]);
        }
        if (depth)
        {
          (*depth)[o] = hits.front().depth;
        }
      }
    });
}

//------------------------------------------------------------------------------
void SelectExtremeLayers(const std::vector<ImageLayer>& layers, int width, int height, bool maximum,
  int threads, std::vector<float>& rgba, std::vector<float>* depth, std::vector<double>* value)
{
  const std::size_t n = std::size_t(std::max(width, 0)) * std::size_t(std::max(height, 0));
  rgba.assign(4 * n, 0.f);
  if (depth)
  {
    depth->assign(n, 1.f);
  }
  if (value)
  {
    value->assign(n, std::numeric_limits<double>::quiet_NaN());
  }
  ParallelFor(std::max(height, 0), threads,
    [&](std::int64_t row)
    {
      const int y = int(row);
      for (int x = 0; x < width; ++x)
      {
        const float* best = nullptr;
        double bestValue = 0;
        float bestDepth = 1.f;
        int bestOrder = 0;
        for (const ImageLayer& l : layers)
        {
          const int lx = x - l.x0, ly = y - l.y0;
          if (!l.value || lx < 0 || ly < 0 || lx >= l.width || ly >= l.height)
          {
            continue;
          }
          const std::size_t i = std::size_t(ly) * std::size_t(l.width) + std::size_t(lx);
          const double v = l.value[i * l.valueStride];
          if (v != v)
          {
            continue;
          }
          const float d = l.depth ? l.depth[i * l.depthStride] : 1.f;
          const bool better = !best || (maximum ? v > bestValue : v < bestValue) ||
            (v == bestValue && (d < bestDepth || (d == bestDepth && l.order < bestOrder)));
          if (better)
          {
            best = l.rgba + i * l.rgbaStride;
            bestValue = v;
            bestDepth = d;
            bestOrder = l.order;
          }
        }
        if (!best)
        {
          continue;
        }
        const std::size_t o = std::size_t(y) * std::size_t(width) + std::size_t(x);
        std::copy(best, best + 4, &rgba[4 * o]);
        if (depth)
        {
          (*depth)[o] = bestDepth;
        }
        if (value)
        {
          (*value)[o] = bestValue;
        }
      }
    });
}

} // namespace ov
