// SPDX-License-Identifier: BSD-3-Clause
// vtkOctreeVolumeReplicationLayout, rule by rule: fixed groups, rank assignment, a rank's place,
// the automatic (content) layout and the dyadic snapping of the bounds group members report.
#include "vtkExtentTranslator.h"
#include "vtkNew.h"
#include "vtkOctreeVolumeReplicationLayout.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>
#include <vector>

namespace
{
using Layout = vtkOctreeVolumeReplicationLayout;

int Sum(const std::vector<int>& v)
{
  return std::accumulate(v.begin(), v.end(), 0);
}

// The usual one piece per rank (block mode, as ParaView splits image data), each with a cost.
std::vector<Layout::RankCost> Pieces(const int whole[6], const std::vector<double>& costs)
{
  vtkNew<vtkExtentTranslator> translator;
  int w[6];
  std::copy(whole, whole + 6, w);
  std::vector<Layout::RankCost> pieces(costs.size());
  for (std::size_t r = 0; r < costs.size(); ++r)
  {
    pieces[r].Cost = costs[r];
    translator->PieceToExtentThreadSafe(
      int(r), int(costs.size()), 0, w, pieces[r].Extent.data(), vtkExtentTranslator::BLOCK_MODE, 0);
  }
  return pieces;
}
} // namespace

TEST(ReplicationLayout, FixedGroupsSpreadTheRemainder)
{
  EXPECT_EQ(Layout::FixedGroups(4, 2), (std::vector<int>{ 2, 2 }));
  EXPECT_EQ(Layout::FixedGroups(5, 2), (std::vector<int>{ 3, 2 }));
  EXPECT_EQ(Layout::FixedGroups(7, 3), (std::vector<int>{ 4, 3 }));
  EXPECT_EQ(Layout::FixedGroups(4, 1), (std::vector<int>{ 1, 1, 1, 1 }));
  EXPECT_EQ(Layout::FixedGroups(3, 4), (std::vector<int>{ 3 })); // larger than the ranks: one group
  EXPECT_EQ(Layout::FixedGroups(1, 1), (std::vector<int>{ 1 }));
  for (int ranks = 1; ranks <= 17; ++ranks)
  {
    for (int k = 1; k <= 6; ++k)
    {
      const std::vector<int> m = Layout::FixedGroups(ranks, k);
      EXPECT_EQ(Sum(m), ranks);
      const auto [lo, hi] = std::minmax_element(m.begin(), m.end());
      EXPECT_LE(*hi - *lo, 1) << ranks << " ranks, groups of " << k;
    }
  }
}

TEST(ReplicationLayout, LocateEveryRank)
{
  const std::vector<int> members{ 3, 1, 2 };
  const int group[] = { 0, 0, 0, 1, 2, 2 };
  const int member[] = { 0, 1, 2, 0, 0, 1 };
  for (int rank = 0; rank < 6; ++rank)
  {
    const Layout::Place p = Layout::Locate(rank, members);
    EXPECT_EQ(p.NumberOfGroups, 3);
    EXPECT_EQ(p.Group, group[rank]) << "rank " << rank;
    EXPECT_EQ(p.GroupMember, member[rank]) << "rank " << rank;
    EXPECT_EQ(p.GroupMembers, members[group[rank]]) << "rank " << rank;
  }
}

TEST(ReplicationLayout, AssignRanksInProportionToCost)
{
  std::vector<int> members;
  // All the work in one sub-volume: it gets every rank beyond the one each other must keep.
  // Worst 10 / 5 per rank against a mean of 10 / 8.
  EXPECT_DOUBLE_EQ(Layout::AssignRanksToGroups(8, { 10, 0, 0, 0 }, members), 1.6);
  EXPECT_EQ(members, (std::vector<int>{ 5, 1, 1, 1 }));
  // Proportional costs balance exactly.
  EXPECT_DOUBLE_EQ(Layout::AssignRanksToGroups(4, { 3, 1 }, members), 1.0);
  EXPECT_EQ(members, (std::vector<int>{ 3, 1 }));
  // No cost at all counts as equal costs; negative costs as none.
  EXPECT_DOUBLE_EQ(Layout::AssignRanksToGroups(4, { 0, 0 }, members), 1.0);
  EXPECT_EQ(members, (std::vector<int>{ 2, 2 }));
  Layout::AssignRanksToGroups(3, { -5, 2 }, members);
  EXPECT_EQ(members, (std::vector<int>{ 1, 2 }));
  // Fewer ranks than sub-volumes: no layout.
  EXPECT_EQ(Layout::AssignRanksToGroups(1, { 1, 1 }, members), 0.0);
  EXPECT_EQ(members, (std::vector<int>{ 0, 0 }));
  // Random costs: every rank is used, and no single move of a rank lowers the worst load.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> cost(0, 100);
  for (int trial = 0; trial < 200; ++trial)
  {
    const int groups = 1 + trial % 5, ranks = groups + trial % 9;
    std::vector<double> costs(groups);
    for (double& c : costs)
    {
      c = cost(rng);
    }
    const double imbalance = Layout::AssignRanksToGroups(ranks, costs, members);
    ASSERT_EQ(Sum(members), ranks);
    EXPECT_GE(imbalance, 1.0 - 1e-12);
    double worst = 0;
    for (int g = 0; g < groups; ++g)
    {
      worst = std::max(worst, costs[g] / members[g]);
    }
    for (int from = 0; from < groups; ++from)
    {
      for (int to = 0; to < groups; ++to)
      {
        if (from == to || members[from] < 2)
        {
          continue;
        }
        std::vector<int> moved = members;
        --moved[from];
        ++moved[to];
        double w = 0;
        for (int g = 0; g < groups; ++g)
        {
          w = std::max(w, costs[g] / moved[g]);
        }
        EXPECT_GE(w, worst * (1 - 1e-12)) << "trial " << trial;
      }
    }
  }
}

TEST(ReplicationLayout, ContentLayoutFollowsTheCost)
{
  const int whole[6] = { 0, 48, 0, 40, 0, 32 };
  // Everything visible in one rank's piece: one sub-volume, every rank casting a share of it.
  EXPECT_EQ(
    Layout::ContentGroups(4, Pieces(whole, { 0, 0, 0, 1000 }), whole), (std::vector<int>{ 4 }));
  // Even content: one piece per rank (the least memory).
  EXPECT_EQ(Layout::ContentGroups(4, Pieces(whole, { 500, 500, 500, 500 }), whole),
    (std::vector<int>{ 1, 1, 1, 1 }));
  // Half of the pieces: fewer, larger sub-volumes, every rank used.
  const std::vector<int> half = Layout::ContentGroups(4, Pieces(whole, { 700, 0, 700, 0 }), whole);
  EXPECT_EQ(Sum(half), 4);
  EXPECT_LT(half.size(), 4u);
  // Nothing visible anywhere: as even.
  EXPECT_EQ(
    Layout::ContentGroups(3, Pieces(whole, { 0, 0, 0 }), whole), (std::vector<int>{ 1, 1, 1 }));
  // A stricter imbalance bound never gives more sub-volumes.
  const auto pieces = Pieces(whole, { 100, 300, 50, 900 });
  EXPECT_LE(Layout::ContentGroups(4, pieces, whole, 1.01).size(),
    Layout::ContentGroups(4, pieces, whole, 2.0).size());
}

TEST(ReplicationLayout, DyadicSnapping)
{
  const double reference[6] = { -0.3, 4.1, -0.3, 9.6, 0.7, 15.4 };
  int e;
  std::frexp(15.4, &e);
  const double step = std::ldexp(1.0, e - 20);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> value(-0.3, 15.4);
  for (int trial = 0; trial < 1000; ++trial)
  {
    double b[6], c[6], original[6];
    for (int q = 0; q < 6; ++q)
    {
      b[q] = c[q] = original[q] = value(rng);
    }
    Layout::SnapBoundsToDyadicGrid(b, reference);
    Layout::SnapBoundsToDyadicGrid(c, reference);
    for (int q = 0; q < 6; ++q)
    {
      EXPECT_EQ(b[q], c[q]);                              // identical in, identical out
      EXPECT_EQ(std::fmod(b[q], step), 0.0);              // on the grid
      EXPECT_LE(std::fabs(b[q] - original[q]), step / 2); // the nearest grid value
      const double again = b[q];
      Layout::SnapBoundsToDyadicGrid(b, reference);
      EXPECT_EQ(b[q], again); // idempotent
    }
    // Sums of snapped values are exact (few significant bits): a + b - b == a.
    EXPECT_EQ((b[0] + b[1]) - b[1], b[0]);
  }
  double special[6] = { NAN, INFINITY, -INFINITY, 1.0, 2.0, 3.0 };
  Layout::SnapBoundsToDyadicGrid(special, reference);
  EXPECT_TRUE(std::isnan(special[0]));
  EXPECT_TRUE(std::isinf(special[1]) && std::isinf(special[2]));
  EXPECT_EQ(special[3], 1.0);
  // A reference without size leaves the bounds alone.
  const double zero[6] = { 0, 0, 0, 0, 0, 0 };
  double b[6] = { 0.1, 0.2, 0.3, 0.4, 0.5, 0.6 };
  Layout::SnapBoundsToDyadicGrid(b, zero);
  EXPECT_EQ(b[0], 0.1);
}
