// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkOctreeVolumeReplicationLayout
 * @brief   The replication-group policy of vtkOctreeVolumeRepresentation, in one place.
 *
 * With replication groups the MPI ranks form groups of consecutive ranks; group g holds
 * sub-volume g of G (piece g of G of the input) and each of its members casts an interleaved
 * share of the image. This class holds every rule of that policy, as pure functions without
 * communication or pipeline (unit-tested in Testing/Representation/TestReplicationLayout.cxx):
 * - FixedGroups: N / K groups of K ranks for ReplicationGroupSize K (the remainder spread);
 * - ContentGroups: the automatic layout from each rank's measured cost;
 * - AssignRanksToGroups: ranks given to sub-volumes in proportion to their cost;
 * - Locate: a rank's group and place in it;
 * - SnapBoundsToDyadicGrid: the bounds the members of a group report.
 * Costs come from the octree itself (vtkOctreeVolumeMapper::CountNonEmptyCells), so "empty" has
 * one definition.
 */

#ifndef vtkOctreeVolumeReplicationLayout_h
#define vtkOctreeVolumeReplicationLayout_h

#include "OctreeVolumeRenderingParaViewModule.h" // for export macro
#include "vtkObject.h"

#include <array>  // for std::array
#include <vector> // for std::vector

class OCTREEVOLUMERENDERINGPARAVIEW_EXPORT vtkOctreeVolumeReplicationLayout : public vtkObject
{
public:
  static vtkOctreeVolumeReplicationLayout* New();
  vtkTypeMacro(vtkOctreeVolumeReplicationLayout, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * Rounds bounds (xmin, xmax, ...) to the nearest multiple of a power of two about 2^-20 of the
   * largest magnitude among `reference` (a box enclosing all pieces), so the values are exactly
   * representable with few significant bits and sums of them are exact: ParaView's visibility
   * sort then orders identical boxes correctly (vtkBlockSortHelper's sums leave a one-ulp
   * residue on ordinary float bounds). Identical inputs give identical outputs, so pieces that
   * touched still touch. Non-finite values are left alone.
   */
  static void SnapBoundsToDyadicGrid(double bounds[6], const double reference[6]);

#ifndef __VTK_WRAP__
  /// Where one rank sits in a layout.
  struct Place
  {
    int NumberOfGroups = 1;
    int Group = 0;
    int GroupMembers = 1;
    int GroupMember = 0;
  };

  /// The place of `rank` when group g holds members[g] consecutive ranks (groups in order).
  static Place Locate(int rank, const std::vector<int>& members);

  /**
   * ReplicationGroupSize K (>= 1) on `ranks` ranks: max(1, ranks / K) groups, sizes differing by
   * at most one (the remainder goes to the first groups).
   */
  static std::vector<int> FixedGroups(int ranks, int groupSize);

  /**
   * Every sub-volume gets at least one rank, the remaining ranks go one by one to the group with
   * the largest cost per rank (negative costs count as 0; all zero: as equal). Writes each
   * group's number of ranks to `members` and returns the largest cost per rank divided by the
   * mean cost per rank (1 = perfect balance); 0 (and all members 0) when there are fewer ranks
   * than sub-volumes.
   */
  static double AssignRanksToGroups(
    int ranks, const std::vector<double>& costs, std::vector<int>& members);

  /// A rank's measurement for the automatic layout: its cost and the point extent of its piece
  /// (empty, e.g. {0,-1,0,-1,0,-1}, when it has none).
  struct RankCost
  {
    double Cost = 0;
    std::array<int, 6> Extent{ { 0, -1, 0, -1, 0, -1 } };
  };

  /**
   * The automatic layout (ReplicationGroupSize 0): for G = ranks down to 1, split the whole
   * extent into G sub-volumes as ParaView splits pieces (vtkExtentTranslator, block mode), give
   * each the cost of the ranks' pieces it overlaps (a piece's cost spread evenly over its cells),
   * and take the first G whose predicted imbalance (AssignRanksToGroups) is at most
   * `acceptedImbalance`. Returns the members per group.
   */
  static std::vector<int> ContentGroups(int ranks, const std::vector<RankCost>& measured,
    const int wholeExtent[6], double acceptedImbalance = DefaultAcceptedImbalance);

  /// The imbalance ContentGroups accepts by default: the largest number of sub-volumes (least
  /// memory per rank) whose predicted max/mean work stays within 15 %.
  static constexpr double DefaultAcceptedImbalance = 1.15;
#endif

protected:
  vtkOctreeVolumeReplicationLayout() = default;
  ~vtkOctreeVolumeReplicationLayout() override = default;

private:
  vtkOctreeVolumeReplicationLayout(const vtkOctreeVolumeReplicationLayout&) = delete;
  void operator=(const vtkOctreeVolumeReplicationLayout&) = delete;
};

#endif
