// SPDX-License-Identifier: BSD-3-Clause
// ParaView's rank visibility sort (vtkOrderedCompositingHelper, used by vtkPVRenderView for
// ordered compositing) on the boxes replication groups report: the members of a group report
// identical boxes. With the boxes snapped by vtkOctreeVolumeReplicationLayout::
// SnapBoundsToDyadicGrid every order must be a valid back-to-front order of the groups, for
// perspective and parallel cameras from many directions. Raw float bounds are counted too.
#include "vtkBoundingBox.h"
#include "vtkCamera.h"
#include "vtkNew.h"
#include "vtkOctreeVolumeReplicationLayout.h"
#include "vtkOrderedCompositingHelper.h"

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace
{
// Ranks 0..7: four groups (a 2 x 2 split in x and y of an awkwardly placed box) of two ranks.
std::vector<vtkBoundingBox> GroupBoxes(bool snap)
{
  const double origin[3] = { 0.1, -0.3, 0.7 }, spacing[3] = { 0.1, 0.3, 0.7 };
  const int whole[6] = { 0, 40, 0, 33, 0, 21 };
  double reference[6];
  for (int q = 0; q < 6; ++q)
  {
    reference[q] = origin[q / 2] + spacing[q / 2] * whole[q];
  }
  std::vector<vtkBoundingBox> boxes;
  for (int g = 0; g < 4; ++g)
  {
    const int ext[6] = { g % 2 == 0 ? 0 : 17, g % 2 == 0 ? 17 : 40, g / 2 == 0 ? 0 : 13,
      g / 2 == 0 ? 13 : 33, 0, 21 };
    double b[6];
    for (int q = 0; q < 6; ++q)
    {
      b[q] = origin[q / 2] + spacing[q / 2] * ext[q];
    }
    if (snap)
    {
      vtkOctreeVolumeReplicationLayout::SnapBoundsToDyadicGrid(b, reference);
    }
    boxes.emplace_back(b);
    boxes.emplace_back(b); // the group's second member
  }
  return boxes;
}

// True when `order` (front to back) never puts a box behind one it occludes: for two groups
// split along an axis, the one on the eye's side (or, for parallel projection, the side the
// view comes from) must come first.
bool ValidOrder(const std::vector<int>& order, const std::vector<vtkBoundingBox>& boxes,
  const double eye[3], const double dir[3], bool parallel)
{
  std::vector<int> position(order.size());
  for (std::size_t i = 0; i < order.size(); ++i)
  {
    position[order[i]] = int(i);
  }
  for (std::size_t a = 0; a < boxes.size(); ++a)
  {
    for (std::size_t b = 0; b < boxes.size(); ++b)
    {
      double ba[6], bb[6];
      boxes[a].GetBounds(ba);
      boxes[b].GetBounds(bb);
      for (int axis = 0; axis < 2; ++axis)
      {
        // a lies below b along this axis and they overlap in the other one.
        const int o = 1 - axis;
        if (ba[2 * axis + 1] <= bb[2 * axis] && ba[2 * o] < bb[2 * o + 1] &&
          bb[2 * o] < ba[2 * o + 1])
        {
          const double plane = ba[2 * axis + 1];
          const bool aInFront = parallel ? dir[axis] > 0 : eye[axis] < plane;
          const bool bInFront = parallel ? dir[axis] < 0 : eye[axis] > plane;
          if ((aInFront && position[a] > position[b]) || (bInFront && position[b] > position[a]))
          {
            return false;
          }
        }
      }
    }
  }
  return true;
}

int CountFailures(bool snap, int trials)
{
  const std::vector<vtkBoundingBox> boxes = GroupBoxes(snap);
  vtkNew<vtkOrderedCompositingHelper> helper;
  helper->SetBoundingBoxes(boxes);
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  int failures = 0;
  for (int t = 0; t < trials; ++t)
  {
    double d[3] = { normal(rng), normal(rng), normal(rng) };
    if (t < 6)
    {
      d[0] = d[1] = d[2] = 0;
      d[t / 2] = t % 2 ? -1 : 1; // axis-parallel views first
    }
    const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (double& v : d)
    {
      v /= n;
    }
    const double centre[3] = { 2.1, 4.65, 8.05 };
    for (bool parallel : { false, true })
    {
      vtkNew<vtkCamera> camera;
      camera->SetFocalPoint(centre);
      const double eye[3] = { centre[0] - 30 * d[0], centre[1] - 30 * d[1], centre[2] - 30 * d[2] };
      camera->SetPosition(eye);
      camera->SetParallelProjection(parallel);
      const std::vector<int> order = helper->ComputeSortOrder(camera);
      if (order.size() != boxes.size() || !ValidOrder(order, boxes, eye, d, parallel))
      {
        ++failures;
      }
    }
  }
  return failures;
}
} // namespace

int main()
{
  const int trials = 500;
  const int raw = CountFailures(false, trials);
  const int snapped = CountFailures(true, trials);
  std::printf("invalid visibility orders out of %d: raw float bounds %d, dyadic bounds %d\n",
    2 * trials, raw, snapped);
  return snapped == 0 ? 0 : 1;
}
