// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkOctreeVolumeRepresentation
 * @brief   ParaView's image volume representation, drawn by vtkOctreeVolumeMapper.
 *
 * The "Octree Volume" entry of the Representation menu for image data. It is ParaView's
 * vtkImageVolumeRepresentation (so colour map, opacity map, unit distance, shading, cropping and
 * interpolation behave as for "Volume") with the mapper replaced, plus:
 * - when no colour array is chosen it falls back to the active point scalars (else the first
 *   one-component point array, else cell array) with a default colour and opacity ramp over its
 *   range, so the volume shows as soon as the representation is picked;
 * - on more than one rank (ExactParallelCompositing, default on) its pieces are composited in
 *   floating point by vtkOctreeVolumeCompositor after IceT has composited the rest of the scene
 *   by depth, so the image does not depend on the number of ranks; otherwise, in FirstHit mode
 *   it asks the view for depth compositing, in the translucent modes for ordered compositing;
 * - each rank's piece keeps one layer of ghost points (requested from the pipeline, generated
 *   across the ranks where a source delivers none; the superclass would crop them) and renders
 *   its own box only (vtkOctreeVolumeMapper::PieceBounds), so gradients at the pieces' faces are
 *   those of the whole dataset.
 * Ranks without data and the client render nothing (ParaView draws the outline there).
 *
 * Replication groups (ReplicationGroupSize, MPI only): the ranks form groups; each group holds
 * one sub-volume (piece g of G, requested from the input), every rank of a group holds a copy of
 * it and casts an interleaved share of the image, leaving the other pixels empty, so ParaView's
 * ordered blend of the group's images adds up to the group's image. Group members report the
 * same bounds, snapped to a dyadic grid so that ParaView's visibility sort handles the identical
 * boxes. With ReplicationGroupSize 0 the groups follow the content: the ranks first load the
 * usual one piece each, measure its cost (the octree's non-empty cells under the current
 * transfer function), and then choose the number of sub-volumes and the ranks given to each from
 * those costs. The rules are vtkOctreeVolumeReplicationLayout's; this class only gathers the
 * measurements and asks the pipeline for the pieces.
 */

#ifndef vtkOctreeVolumeRepresentation_h
#define vtkOctreeVolumeRepresentation_h

#include "OctreeVolumeRenderingParaViewModule.h" // for export macro
#include "vtkImageVolumeRepresentation.h"
#include "vtkNew.h"          // for vtkNew
#include "vtkSmartPointer.h" // for vtkSmartPointer

#include <set>    // for std::set
#include <string> // for std::string
#include <vector> // for std::vector

class vtkImageData;

class vtkColorTransferFunction;
class vtkOctreeVolumeCompositor;
class vtkOctreeVolumeMapper;
class vtkPiecewiseFunction;

class OCTREEVOLUMERENDERINGPARAVIEW_EXPORT vtkOctreeVolumeRepresentation
  : public vtkImageVolumeRepresentation
{
public:
  static vtkOctreeVolumeRepresentation* New();
  vtkTypeMacro(vtkOctreeVolumeRepresentation, vtkImageVolumeRepresentation);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * Forwarded to vtkOctreeVolumeMapper (see there for ranges and defaults).
   */
  void SetSampleDistance(double);
  void SetCompositingMode(int);
  void SetEarlyTerminationOpacity(double);
  void SetPreIntegration(int);
  void SetAdaptiveSteps(int);
  /// The superclass's (forwarded to the property); the pieces then ask for the ghost levels
  /// shading needs (two instead of one).
  void SetShade(bool);
  void SetFirstHitOpacityThreshold(double);
  void SetNumberOfThreads(int);
  void SetInteractiveImageSampleDistance(double);
  ///@}

  ///@{
  /**
   * Ranks per replication group. 1 (default): one piece per rank, ParaView's usual data
   * parallelism. K > 1: groups of K ranks (N / K groups of N ranks; the remainder is spread
   * over the groups), each holding one sub-volume and splitting its image. 0: automatic, group
   * sizes proportional to each sub-volume's cost. Range [0, 65536]. No effect on one rank.
   */
  void SetReplicationGroupSize(int);
  vtkGetMacro(ReplicationGroupSize, int);
  ///@}

  ///@{
  /**
   * This rank's place in the replication layout chosen by the last update: the number of groups
   * (sub-volumes), this rank's group, the group's number of ranks, and this rank's index in it.
   */
  vtkGetMacro(NumberOfGroups, int);
  vtkGetMacro(Group, int);
  vtkGetMacro(GroupMembers, int);
  vtkGetMacro(GroupMember, int);
  ///@}

  ///@{
  /**
   * Composite the ranks' pieces in floating point (vtkOctreeVolumeCompositor) instead of IceT's
   * 8-bit blend, so that the image does not depend on the number of ranks (within 1/255 of the
   * one-rank image). The rest of the scene is then composited by depth. Default on. No effect on
   * one rank, on tile displays and in CAVE mode.
   */
  void SetExactParallelCompositing(bool);
  vtkGetMacro(ExactParallelCompositing, bool);
  ///@}

  ///@{
  /**
   * Settings of "Volume" that only ParaView's GPU and smart mappers have. They are passed on
   * (the properties stay shared with "Volume") and warned about once when set to anything but
   * their default, since "Octree Volume" does not draw them. (Blend modes and scattering are
   * warned about by vtkOctreeVolumeMapper; the 2-D transfer function is drawn, its y-axis array
   * passed on as vtkOctreeVolumeMapper::Transfer2DYAxisArray.)
   */
  void SetRequestedRenderMode(int mode);
  void SetGlobalIlluminationReach(float reach);
  void SetVolumetricScatteringBlending(float blending);
  ///@}

  int ProcessViewRequest(vtkInformationRequestKey* request_type, vtkInformation* inInfo,
    vtkInformation* outInfo) override;

  /// The mapper, for tests.
  vtkOctreeVolumeMapper* GetOctreeMapper() { return this->OctreeMapper; }

  /// The compositor, for tests (its last frame's decision and cost).
  vtkOctreeVolumeCompositor* GetCompositor();

protected:
  vtkOctreeVolumeRepresentation();
  ~vtkOctreeVolumeRepresentation() override;

  void UpdateMapperParameters() override;
  bool AddToView(vtkView* view) override;
  bool RemoveFromView(vtkView* view) override;
  /// Whether this view's frames are composited by the compositor (decided at each update, the
  /// same on every rank), and if not why (told to the compositor).
  bool UseExactCompositing();
  /// Hands the mapper the piece with its ghost layers (one, two when the property shades;
  /// generated across the ranks where the source delivered none) and the piece's own box to
  /// render. Collective over the ranks.
  void KeepGhostLayers(vtkImageData* input);
  /// Adaptive steps (AdaptiveSteps, point sampling: shortened and lengthened ones): the mapper's
  /// step figures of this rank's piece on the whole dataset's block grid, joined over the ranks
  /// by an all-reduce with MAX (one rank: as they are) and handed back, so that every piece takes
  /// the whole's steps.
  /// Ranks without a piece contribute the identity. Image input only (composite leaves keep
  /// fixed steps). Collective over the ranks.
  void GatherPieceSteps(vtkDataObject* input);
  /// Ghost levels the pieces need: 1, 2 when the property shades.
  int GhostLevelsWanted();
  int RequestUpdateExtent(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;
  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;

  /// The whole dataset's box (from the whole extent; composite input: every rank's image
  /// leaves), false if unknown.
  bool GetWholeBounds(double bounds[6]);
  /// Composite input: the box (data coordinates) of every rank's image leaves together, into
  /// LeafBounds, so that all ranks sample on one grid. Collective over the ranks.
  void GatherLeafBounds(vtkDataObject* input);
  double LeafBounds[6] = { 0, -1, 0, -1, 0, -1 };
  /// With the 2-D transfer function: the ranges of its scalar and second array over every
  /// rank's data (image or image leaves), into Transfer2DRanges (x min, max, y min, max; a
  /// minimum above its maximum where unknown), so that every piece reads the table as one rank
  /// would. Collective over the ranks.
  void GatherTransfer2DRanges(vtkDataObject* input);
  double Transfer2DRanges[4] = { 0, -1, 0, -1 };
  /// This rank's group from each group's number of (consecutive) ranks.
  void SetLayout(int rank, const std::vector<int>& members);
  /// Automatic mode, after the probe pass: gathers every rank's cost and extent, picks a layout.
  bool ComputeContentLayout(vtkInformation* inInfo, vtkDataObject* input);
  /// This rank's cost: the octree's non-empty cells under the current transfer function.
  double EstimateCost(vtkDataObject* input);
  /// Tells the mapper which array of `image` to render: the chosen colour array, else (no
  /// colour array chosen, as for every type but "Volume") the fallback's. True if there is one.
  bool SelectMapperArray(vtkImageData* image);

  int ReplicationGroupSize = 1;
  int NumberOfGroups = 1;
  int Group = 0;
  int GroupMembers = 1;
  int GroupMember = 0;
  // Automatic mode: 0 = the next update measures, 1 = this pass loads the usual piece to
  // measure its cost, 2 = the layout is chosen and this pass loads the group's sub-volume.
  int AutoPhase = 0;

  vtkOctreeVolumeMapper* OctreeMapper; // the same object as VolumeMapper
  vtkSmartPointer<vtkOctreeVolumeCompositor> Compositor;
  bool ExactParallelCompositing = true;
  vtkNew<vtkColorTransferFunction> FallbackColor;
  vtkNew<vtkPiecewiseFunction> FallbackOpacity;
  std::string LastInputError;   // bad input the mapper is not called for, reported once
  std::set<std::string> Warned; // settings that do not apply, each warned about once
  void WarnUnsupported(const std::string& message);

private:
  vtkOctreeVolumeRepresentation(const vtkOctreeVolumeRepresentation&) = delete;
  void operator=(const vtkOctreeVolumeRepresentation&) = delete;
};

#endif
