// SPDX-License-Identifier: BSD-3-Clause
#include "vtkOctreeVolumeReplicationLayout.h"

#include "vtkExtentTranslator.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"

#include <algorithm>
#include <cmath>

vtkStandardNewMacro(vtkOctreeVolumeReplicationLayout);

namespace
{
// Cells of point extent a inside point extent b (axes that are one point thick count as one).
double OverlapCells(const int* a, const int* b)
{
  double n = 1;
  for (int i = 0; i < 3; ++i)
  {
    const int lo = std::max(a[2 * i], b[2 * i]), hi = std::min(a[2 * i + 1], b[2 * i + 1]);
    if (hi < lo)
    {
      return 0;
    }
    n *= a[2 * i] == a[2 * i + 1] ? 1 : hi - lo;
  }
  return n;
}
} // namespace

//------------------------------------------------------------------------------
void vtkOctreeVolumeReplicationLayout::SnapBoundsToDyadicGrid(
  double bounds[6], const double reference[6])
{
  double m = 0;
  for (int q = 0; q < 6; ++q)
  {
    m = std::max(m, std::fabs(reference[q]));
  }
  if (!(m > 0) || !std::isfinite(m))
  {
    return;
  }
  int e;
  std::frexp(m, &e);
  const double step = std::ldexp(1.0, e - 20);
  for (int q = 0; q < 6; ++q)
  {
    if (std::isfinite(bounds[q]))
    {
      bounds[q] = std::round(bounds[q] / step) * step;
    }
  }
}

//------------------------------------------------------------------------------
vtkOctreeVolumeReplicationLayout::Place vtkOctreeVolumeReplicationLayout::Locate(
  int rank, const std::vector<int>& members)
{
  Place p;
  p.NumberOfGroups = static_cast<int>(members.size());
  for (int g = 0, first = 0; g < p.NumberOfGroups; first += members[g++])
  {
    if (rank < first + members[g])
    {
      p.Group = g;
      p.GroupMembers = members[g];
      p.GroupMember = rank - first;
      return p;
    }
  }
  return p;
}

//------------------------------------------------------------------------------
std::vector<int> vtkOctreeVolumeReplicationLayout::FixedGroups(int ranks, int groupSize)
{
  ranks = std::max(ranks, 1);
  const int groups = std::max(1, ranks / std::max(groupSize, 1));
  std::vector<int> members(groups, ranks / groups);
  for (int g = 0; g < ranks % groups; ++g)
  {
    ++members[g];
  }
  return members;
}

//------------------------------------------------------------------------------
double vtkOctreeVolumeReplicationLayout::AssignRanksToGroups(
  int ranks, const std::vector<double>& costs, std::vector<int>& members)
{
  const int groups = static_cast<int>(costs.size());
  members.assign(costs.size(), 1);
  if (groups == 0 || ranks < groups)
  {
    members.assign(costs.size(), 0);
    return 0;
  }
  double total = 0;
  for (double c : costs)
  {
    total += std::max(c, 0.0);
  }
  const bool uniform = !(total > 0);
  auto cost = [&](int g) { return uniform ? 1.0 : std::max(costs[g], 0.0); };
  for (int extra = ranks - groups; extra > 0; --extra)
  {
    int best = 0;
    for (int g = 1; g < groups; ++g)
    {
      if (cost(g) * members[best] > cost(best) * members[g])
      {
        best = g;
      }
    }
    ++members[best];
  }
  double worst = 0;
  for (int g = 0; g < groups; ++g)
  {
    worst = std::max(worst, cost(g) / members[g]);
  }
  return worst / ((uniform ? groups : total) / ranks);
}

//------------------------------------------------------------------------------
std::vector<int> vtkOctreeVolumeReplicationLayout::ContentGroups(int ranks,
  const std::vector<RankCost>& measured, const int wholeExtent[6], double acceptedImbalance)
{
  vtkNew<vtkExtentTranslator> translator;
  int whole[6];
  std::copy(wholeExtent, wholeExtent + 6, whole);
  std::vector<int> chosen{ std::max(ranks, 1) };
  for (int groups = ranks; groups >= 1; --groups)
  {
    std::vector<double> costs(groups, 0.0);
    for (int g = 0; g < groups; ++g)
    {
      int sub[6];
      translator->PieceToExtentThreadSafe(
        g, groups, 0, whole, sub, vtkExtentTranslator::BLOCK_MODE, 0);
      for (const RankCost& r : measured)
      {
        const double cells = OverlapCells(r.Extent.data(), r.Extent.data());
        if (cells > 0)
        {
          costs[g] += r.Cost * OverlapCells(r.Extent.data(), sub) / cells;
        }
      }
    }
    std::vector<int> members;
    if (AssignRanksToGroups(ranks, costs, members) <= acceptedImbalance || groups == 1)
    {
      chosen = members;
      break;
    }
  }
  return chosen;
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeReplicationLayout::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "DefaultAcceptedImbalance: " << DefaultAcceptedImbalance << "\n";
}
