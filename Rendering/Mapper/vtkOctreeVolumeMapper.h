// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkOctreeVolumeMapper
 * @brief   CPU ray-cast volume mapper that leaps over empty space with a dense octree.
 *
 * vtkOctreeVolumeMapper renders vtkImageData with the OctreeVolume kernel (Rendering/Core):
 * one ray per pixel, cast on the CPU by OpenMP threads, composited front to back, back to front
 * or to the first hit, and drawn into the render window as one textured quad.
 *
 * Input (scalars chosen with SetScalarMode / SelectScalarArray, point or cell data), read in
 * place (only unusual one-component types, such as unsigned int or 64-bit integers, are copied
 * to double once per data change):
 * - one component of any numeric type, mapped by the volume property's colour and scalar
 *   opacity functions (ScalarOpacityUnitDistance, gradient opacity and shading apply);
 * - 2 or more components with IndependentComponents on: their magnitude or one component
 *   (SetVectorMode), mapped like one component; with VectorMode DISABLED (the default) 2 to 4
 *   components each through its own functions and weight (VTK's independent components);
 * - 2 components with IndependentComponents off: colour from the first through the colour
 *   function, opacity from the second through the opacity function (VTK's dependent
 *   components; ParaView's separate opacity array is such an array);
 * - 4 unsigned char components with IndependentComponents off: point data is interpolated,
 *   colour from components 0-2, opacity from component 3 through the scalar opacity function
 *   (VTK's semantics); cell data are RGBA voxels, colour and alpha as they are;
 * - one 32-bit integer component with IndependentComponents off: packed RGBA, red in the least
 *   significant byte (VTK's RGBA byte order); 0 (alpha 0) is empty;
 * - one 64-bit integer component with IndependentComponents off: packed RGBA in the low half,
 *   the high half left to the application.
 * Cell data renders as constant voxels, integrated exactly. Point data is interpolated as the
 * property's InterpolationType says (linear: trilinear, nearest). Packed colours given per point
 * render as voxels centred on the points.
 *
 * Blend modes (vtkVolumeMapper::SetBlendMode): COMPOSITE_BLEND (after CompositingMode), and for
 * one-component scalars MAXIMUM_INTENSITY_BLEND and MINIMUM_INTENSITY_BLEND: the extreme value
 * along the ray (every sample or cell; the octree is not used), mapped once by the colour and
 * scalar opacity functions (no unit distance, shading or gradient opacity), as VTK's mappers do.
 * The other blend modes are warned about once and composited.
 *
 * The opaque geometry already drawn stops the rays (its depth buffer is read back). In FirstHit
 * mode the quad writes the per-pixel depth of the first hit (gl_FragDepth), so later geometry and
 * depth compositing see the voxels where they are; the translucent modes write no depth.
 *
 * Work is skipped where a frame does not need it: only pixels inside the projected box are cast;
 * the octree is rebuilt only when the data changes, re-derived (not rebuilt) when the transfer
 * function changes where its opacity is zero, and left alone when only colours or non-zero
 * opacities change; when camera, data, property, lights, viewport and the depth buffer are all
 * unchanged, the last image is drawn again without casting a ray.
 *
 * Render() runs these stages in order, each its own method (see Stages): the kernel's view of
 * the input (UpdateVolumeView), the colour and opacity tables (UpdateTransferFunction), the
 * octree (UpdateOctree), camera, settings and the cache signature (UpdateSettings), the depth of
 * the opaque geometry (ReadOpaqueDepth), the rays (Cast) and the textured quad (Draw). The time
 * each took in the last frame is GetLastStageTime().
 *
 * OpenGL: the quad, its shader program and the textures belong to the render window they were
 * made in and are released with it (ReleaseGraphicsResources, or the window's own release);
 * rendered into another window, the mapper releases them in the first and makes new ones. The
 * mapper changes OpenGL state only through the window's vtkOpenGLState and restores what it
 * changed.
 *
 * Composite input (vtkMultiBlockDataSet, vtkPartitionedDataSet, vtkPartitionedDataSetCollection,
 * as ParaView's "Volume" takes them): every vtkImageData leaf is rendered as above by a mapper of
 * its own (its own volume view and octree, built when that leaf changes; the same property, so the
 * same transfer functions, for all), each into a float image, and the images are composited per
 * pixel in the order of their first contribution's depth (ov::CompositeLayers). For leaves that do
 * not overlap (blocks of one grid, also sharing a face) that is exact: along a ray their stretches
 * are disjoint. All leaves sample point data on one grid of steps laid from the ray's entry into
 * their common box. With Shade on, a leaf sharing a face with another gets a copy of its selected
 * point array grown by one ghost layer from its neighbours (made again when a leaf changes; a copy
 * equal to the kept one keeps it) and renders only its own box, so gradients across shared faces
 * are central differences as in the uncut volume. With AdaptiveSteps (point data, composited
 * modes, a 1-D transfer function, leaves of one spacing, all of the whole here: not a rank's
 * leaves under MPI; LeafAdaptiveSteps, off in ParaView's representation) every leaf
 * renders such a copy (one layer unlit, two shaded) and takes the whole's shortened and
 * lengthened steps: each leaf's step figures on the whole's block grid (ComputePieceSteps),
 * joined by a maximum over the leaves and handed to all (SetCombinedPieceSteps), made again only
 * when a leaf's data, the leaf set, the grid or the array selection changes. Leaves that are not
 * image data are skipped with one warning; empty leaves are skipped silently. In FirstHit mode the
 * nearest leaf's hit (and depth) wins.
 *
 * Cropping and clipping planes of vtkVolumeMapper are honoured, in the volume's data coordinates
 * and world coordinates respectively. The vtkVolume's matrix and the image's direction matrix
 * may be any affine transforms; shading assumes they preserve angles (rigid plus uniform scale).
 */

#ifndef vtkOctreeVolumeMapper_h
#define vtkOctreeVolumeMapper_h

#include "OctreeVolumeRenderingModule.h" // for export macro
#include "vtkVolumeMapper.h"

#include <memory>  // for std::unique_ptr
#include <string>  // for std::string
#include <utility> // for std::pair
#include <vector>  // for std::vector

class vtkDataObjectTree;
class vtkImageData;
class vtkRenderer;
class vtkVolume;
class vtkVolumeProperty;
class vtkWindow;

class OCTREEVOLUMERENDERING_EXPORT vtkOctreeVolumeMapper : public vtkVolumeMapper
{
public:
  static vtkOctreeVolumeMapper* New();
  vtkTypeMacro(vtkOctreeVolumeMapper, vtkVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum CompositingModes
  {
    FrontToBack = 0,
    BackToFront = 1,
    FirstHit = 2
  };

  ///@{
  /**
   * Distance between samples of point data along a ray, in units of the smallest voxel spacing.
   * Range [0.01, 100], default 1. Cell data is integrated exactly and ignores it.
   */
  vtkSetClampMacro(SampleDistance, double, 0.01, 100.0);
  vtkGetMacro(SampleDistance, double);
  ///@}

  ///@{
  /**
   * How samples combine: FrontToBack (default; stops at EarlyTerminationOpacity), BackToFront
   * (from the far intersection towards the eye, no early termination) or FirstHit (the colour of
   * the first voxel or sample whose opacity reaches FirstHitOpacityThreshold, drawn opaque with
   * its true depth).
   */
  vtkSetClampMacro(CompositingMode, int, FrontToBack, FirstHit);
  vtkGetMacro(CompositingMode, int);
  void SetCompositingModeToFrontToBack() { this->SetCompositingMode(FrontToBack); }
  void SetCompositingModeToBackToFront() { this->SetCompositingMode(BackToFront); }
  void SetCompositingModeToFirstHit() { this->SetCompositingMode(FirstHit); }
  ///@}

  ///@{
  /**
   * Front-to-back rays stop once their opacity reaches this. Range [0.01, 1], default
   * 1 - 0.5/255 = 0.998039: the light a stopped ray leaves out is then below half an 8-bit
   * level. What it costs (256^3 benchmark scenes, README): at 0.99 a uniform darkening of up to
   * 2.55/255 (0.1-0.3/255 RMSE on dense data); at the default at most 0.5/255 (1 disables early
   * termination).
   */
  vtkSetClampMacro(EarlyTerminationOpacity, double, 0.01, 1.0);
  vtkGetMacro(EarlyTerminationOpacity, double);
  ///@}

  ///@{
  /**
   * FirstHit mode: the first voxel or sample whose opacity (before correction for the path
   * length) is at least this, and above 0, is the hit. Range [0, 1], default 0 (the first
   * non-transparent one).
   */
  vtkSetClampMacro(FirstHitOpacityThreshold, double, 0.0, 1.0);
  vtkGetMacro(FirstHitOpacityThreshold, double);
  ///@}

  ///@{
  /**
   * Threads casting rays. Range [0, 1024], default 0 (all that OpenMP offers). The image is
   * the same for any count.
   */
  vtkSetClampMacro(NumberOfThreads, int, 0, 1024);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  ///@{
  /**
   * Pixels per ray along each axis for still frames: 1 casts one ray per pixel, 2 one per 2x2
   * pixels (the image is magnified with linear filtering). Range [1, 16], default 1.
   */
  vtkSetClampMacro(ImageSampleDistance, double, 1.0, 16.0);
  vtkGetMacro(ImageSampleDistance, double);
  ///@}

  ///@{
  /**
   * Pixels per ray along each axis while the user interacts (the render window asks for a
   * desired update rate above its still rate, or the volume's allocated render time is short).
   * Range [1, 16], default 2.
   */
  vtkSetClampMacro(InteractiveImageSampleDistance, double, 1.0, 16.0);
  vtkGetMacro(InteractiveImageSampleDistance, double);
  ///@}

  ///@{
  /**
   * Use InteractiveImageSampleDistance for interactive frames. Default on.
   */
  vtkSetMacro(AutoAdjustImageSampleDistance, bool);
  vtkGetMacro(AutoAdjustImageSampleDistance, bool);
  vtkBooleanMacro(AutoAdjustImageSampleDistance, bool);
  ///@}

  ///@{
  /**
   * Point data: pre-integrated classification. Between two samples the scalar is taken as a
   * curve through its neighbouring samples and the transfer function is integrated exactly along
   * it, so steps, peaks and steep ramps of the transfer function cost no extra samples; off
   * samples the transfer function at the middle of each step (VTK's mappers do that) on the
   * SIMD single-precision path. Default off: on the benchmark's smooth transfer functions (256^3
   * dense, blobs, shell, T1 MRI) point sampling reaches the same error 2-10x faster (README,
   * Benchmark); turn it on for sharp ones (label maps, narrow peaks, opacity steps), where it is
   * 5-40x more accurate at the same step. Cell data is integrated exactly either way; First Hit
   * looks for samples and ignores it.
   */
  vtkSetMacro(PreIntegration, bool);
  vtkGetMacro(PreIntegration, bool);
  vtkBooleanMacro(PreIntegration, bool);
  ///@}

  ///@{
  /**
   * With PreIntegration: the step per block of 8^3 voxels between a quarter and four times
   * SampleDistance, from how much the data curves there and how fast the transfer function
   * changes over the block's values (shorter on thin features, longer on smooth fields).
   * Without it (point sampling on the SIMD path, the default): the step of a block shortened
   * to a half or a quarter of SampleDistance where the transfer function is steep over the
   * block's values and the data crosses them fast, lengthened to 2 or 4 times SampleDistance
   * where the classification hardly changes along a step there, SampleDistance elsewhere.
   * SampleDistance keeps scaling every step. Default on. Off, or with a sample grid shared
   * between pieces of a dataset (SetSampleGridBounds), every step is SampleDistance, except for
   * point sampling with the whole dataset's figures given (ComputePieceSteps /
   * SetCombinedPieceSteps: the whole's shortened and lengthened steps; composite input's leaves
   * get them from this mapper when it holds all of them).
   */
  vtkSetMacro(AdaptiveSteps, bool);
  vtkGetMacro(AdaptiveSteps, bool);
  vtkBooleanMacro(AdaptiveSteps, bool);
  ///@}

  ///@{
  /**
   * Composite input held whole by this mapper (every leaf, the leaves' union its sample grid):
   * whether its leaves take the whole's adaptive steps (AdaptiveSteps on, point data of one
   * spacing, composited modes), so that N leaves draw the image of the one volume they were cut
   * from. Default on. Off, the leaves keep fixed steps on their common grid. The ParaView
   * representation turns it off: ranks that hold some of the leaves have no ghost layers from
   * the others' and keep fixed steps, and its images must not depend on the number of ranks.
   */
  vtkSetMacro(LeafAdaptiveSteps, bool);
  vtkGetMacro(LeafAdaptiveSteps, bool);
  vtkBooleanMacro(LeafAdaptiveSteps, bool);
  ///@}

  ///@{
  /**
   * Leap over empty space with the octree. Default on; off walks every cell and exists to show
   * that skipping changes nothing (the images are bit-identical).
   */
  vtkSetMacro(UseOctree, bool);
  vtkGetMacro(UseOctree, bool);
  vtkBooleanMacro(UseOctree, bool);
  ///@}

  ///@{
  /**
   * Entries of the colour and opacity tables sampled from the volume property's functions over
   * the scalar range. Range [2, 65536], default 4096.
   */
  vtkSetClampMacro(TransferFunctionResolution, int, 2, 65536);
  vtkGetMacro(TransferFunctionResolution, int);
  ///@}

  /// What a multi-component array is rendered by, with IndependentComponents on (as
  /// vtkSmartVolumeMapper's vector modes, and ParaView's colour map's vector mode).
  enum VectorModeType
  {
    DISABLED = -1,
    MAGNITUDE = 0,
    COMPONENT = 1
  };

  ///@{
  /**
   * Arrays of 2 or more components with IndependentComponents on: MAGNITUDE renders the
   * Euclidean norm of each tuple, COMPONENT the component VectorComponent, both computed per
   * voxel read, in place (no copy of the array), and the octree classifies on the same quantity.
   * DISABLED (default, as vtkSmartVolumeMapper's) renders 2 to 4 components each through
   * the property's functions of its own index (GetRGBTransferFunction(c), GetScalarOpacity(c),
   * GetScalarOpacityUnitDistance(c)) weighted by GetComponentWeight(c), combined per sample as
   * vtkOpenGLGPUVolumeRayCastMapper does, read in place; the octree calls a cell empty where
   * every weighted component is transparent. One-component arrays ignore it. VectorComponent: range
   * [0, 255], default 0 (clamped to the array's last component).
   */
  vtkSetClampMacro(VectorMode, int, DISABLED, COMPONENT);
  vtkGetMacro(VectorMode, int);
  void SetVectorModeToMagnitude() { this->SetVectorMode(MAGNITUDE); }
  void SetVectorModeToComponent() { this->SetVectorMode(COMPONENT); }
  void SetVectorModeToDisabled() { this->SetVectorMode(DISABLED); }
  vtkSetClampMacro(VectorComponent, int, 0, 255);
  vtkGetMacro(VectorComponent, int);
  ///@}

  ///@{
  /**
   * The y axis of the property's 2-D transfer function (vtkVolumeProperty's TF_2D mode, as
   * vtkGPUVolumeRayCastMapper's Transfer2DYAxisArray): the point array of this name, its
   * component Transfer2DYAxisComponent (range [0, 255], default 0, clamped to the array's last
   * component), read in place and interpolated at each sample, its table axis spanning the
   * array's finite range. Unset (nullptr, the default) or not found: the gradient magnitude of
   * the scalar, the table axis spanning [0, 0.25 x scalar range] per average spacing as in
   * VTK's GPU mapper. The table's x axis spans the scalar's finite range; its opacities apply per
   * sample at the step vtkSmartVolumeMapper gives VTK's GPU mapper in a still render
   * (SpacingAdjustedSampleDistance: half the average spacing, less below 100^3 voxels), corrected
   * for the actual step.
   */
  vtkSetStringMacro(Transfer2DYAxisArray);
  vtkGetStringMacro(Transfer2DYAxisArray);
  vtkSetClampMacro(Transfer2DYAxisComponent, int, 0, 255);
  vtkGetMacro(Transfer2DYAxisComponent, int);
  ///@}

  ///@{
  /**
   * The data ranges the 2-D transfer function's axes span: x over Transfer2DXRange (the
   * scalar), y over Transfer2DYRange (the Transfer2DYAxisArray's component; the gradient axis
   * spans [0, 0.25 x the x range's width] per average spacing). Unset (minimum above maximum,
   * the default (0, -1)): the input's own finite range, as vtkGPUVolumeRayCastMapper lays its
   * table. A piece of a larger dataset (MPI, or a composite input's leaves) sets the whole
   * dataset's ranges, so that every piece reads the table alike (vtkOctreeVolumeRepresentation
   * gathers them across ranks; for composite input this mapper takes the union of its leaves'
   * ranges when unset).
   */
  vtkSetVector2Macro(Transfer2DXRange, double);
  vtkGetVector2Macro(Transfer2DXRange, double);
  vtkSetVector2Macro(Transfer2DYRange, double);
  vtkGetVector2Macro(Transfer2DYRange, double);
  ///@}

  ///@{
  /**
   * Box (xmin, xmax, ymin, ymax, zmin, zmax, in the image's data coordinates) from whose ray
   * entry the samples of point data are laid. Default (0, -1, 0, -1, 0, -1): the input's own box.
   * When the input is one piece of a larger dataset (an MPI rank's share), set the whole
   * dataset's box so that the pieces sample where the whole would, and their ordered composite
   * equals the single-process image (vtkOctreeVolumeRepresentation does this).
   */
  vtkSetVector6Macro(SampleGridBounds, double);
  vtkGetVector6Macro(SampleGridBounds, double);
  ///@}

  ///@{
  /**
   * The image split between the ranks of a replication group. The mapper casts only part
   * ImagePart of NumberOfImageParts interleaved parts (diagonal stripes of 16-pixel tiles of the
   * cast image) and leaves the other pixels empty, so that the ranks' images blend to the whole
   * image. NumberOfImageParts: range [1, 65536], default 1 (the whole image). ImagePart: range
   * [0, 65535], default 0; values from NumberOfImageParts up are clamped to the last part.
   */
  vtkSetClampMacro(NumberOfImageParts, int, 1, 65536);
  vtkGetMacro(NumberOfImageParts, int);
  vtkSetClampMacro(ImagePart, int, 0, 65535);
  vtkGetMacro(ImagePart, int);
  ///@}

  ///@{
  /**
   * With more than one image part: also clear the viewport's colour to transparent black outside
   * this mapper's part, erasing whatever other geometry was drawn there, so that geometry every
   * rank of a group holds is counted once when their images are blended (ordered compositing).
   * Default off. Leave it off in FirstHit mode: depth compositing needs no clearing.
   */
  vtkSetMacro(ClearOtherImageParts, bool);
  vtkGetMacro(ClearOtherImageParts, bool);
  vtkBooleanMacro(ClearOtherImageParts, bool);
  ///@}

  ///@{
  /**
   * Tells the mapper that the application changed the input array's values inside `extent`
   * (imin, imax, jmin, jmax, kmin, kmax in the input's structured coordinates, as
   * vtkImageData::GetExtent: points for point data; for cell data the cells, each named by its
   * lowest point), writing into the array's memory in place. The next frame updates the octree
   * for those voxels (each re-classifies the octree cells that read it, O(octree levels)) instead
   * of rebuilding it, and casts again; the image equals a rebuild's. Calling Modified() on the
   * array as well is allowed (other consumers of the data need it). Edits that add up to more
   * than 1/64 of the voxels before a frame rebuild instead (cheaper then). The array (pointer,
   * type, length) and the image's geometry must stay as they were; if they changed, the mapper
   * rebuilds. Parts of the extent outside the image are ignored.
   */
  void VoxelsModified(const int extent[6]);
  void VoxelsModified(int imin, int imax, int jmin, int jmax, int kmin, int kmax);
  ///@}

  ///@{
  /**
   * The part of the input's box that this mapper renders (xmin, xmax, ..., in the image's data
   * coordinates, as SampleGridBounds). The input beyond it only supplies neighbour values for
   * interpolation and gradients: the ghost layers of an MPI rank's piece, which its neighbour
   * renders. A step of point data across a face shared with a neighbour (a face inside
   * SampleGridBounds) is taken whole by the piece holding its midpoint, so the pieces take
   * exactly the whole dataset's samples. Default (0, -1, 0, -1, 0, -1): the whole input.
   */
  vtkSetVector6Macro(PieceBounds, double);
  vtkGetVector6Macro(PieceBounds, double);
  ///@}

  ///@{
  /**
   * Deferred casting, for compositing the pieces of a volume across MPI ranks in floating point
   * (vtkOctreeVolumeCompositor drives it). While on, Render() prepares the frame (input, tables,
   * octree, settings) and records the camera and viewport it was called with, but neither casts
   * nor draws; CastDeferredFrame() casts that frame afterwards. Default off.
   */
  vtkSetMacro(DeferCasting, bool);
  vtkGetMacro(DeferCasting, bool);
  ///@}

  /// Forgets the frame Render() prepared in deferred mode.
  void ClearDeferredFrame();

  /**
   * Whether Render() prepared a frame in deferred mode since ClearDeferredFrame(); if so, the
   * world -> clip matrix (row-major) and viewport size (pixels) it was called with.
   */
  bool GetDeferredFrame(double worldToClip[16], int viewportSize[2]);

#ifndef __VTK_WRAP__
  /// A cast image: premultiplied RGBA and window depth per pixel, rows from the bottom; in the
  /// maximum and minimum intensity projections also the extreme scalar per pixel (NaN where the
  /// ray met none; empty in the other blend modes), by which pieces combine.
  struct CastImage
  {
    int width = 0;
    int height = 0;
    std::vector<float> rgba;
    std::vector<float> depth;
    std::vector<double> value;
  };

  /**
   * Casts the prepared frame with the camera `worldToClip` (row-major) into the lower left
   * tileWidth x tileHeight pixels of a viewportWidth x viewportHeight viewport (the part IceT
   * composites; all of it at full resolution), divided by the frame's image sample distance;
   * rays stop at `opaqueDepth` (tileWidth x tileHeight window depths, or nullptr). False if no
   * frame was prepared or the kernel failed.
   */
  bool CastDeferredFrame(const double worldToClip[16], int viewportWidth, int viewportHeight,
    int tileWidth, int tileHeight, const float* opaqueDepth, CastImage& image);

  /**
   * Adaptive (shortened and lengthened) steps for the pieces of a larger dataset
   * (SampleGridBounds set), in two halves
   * that the holders of the pieces join with an element-wise maximum (an MPI all-reduce with
   * MAX; one holder: nothing in between):
   * - ComputePieceSteps(): the step figures of the piece `image` (this mapper's array selection
   *   and `property`'s component mode; with its ghost layers: one, two when shaded) on the
   *   8^3-block grid of the whole dataset of `wholeCells` cells whose box starts at
   *   `wholeOrigin` (data coordinates), as 4 floats per block of the whole
   *   (ov::StepField::PackForMax). A piece that cannot contribute (no points, cell data, packed
   *   colours, an array it lacks, a piece off the whole's grid) gives the maximum's identity of
   *   the same size, so every holder passes arrays of equal length; returns whether it computed.
   * - SetCombinedPieceSteps(): the joined arrays; the mapper keeps them (with the piece they
   *   were computed for) and, while the input's array, its values and geometry are those of
   *   the last ComputePieceSteps() and SampleGridBounds is set, takes its point-sampled steps
   *   from them (AdaptiveSteps; PreIntegration keeps fixed steps). False (and the figures
   *   dropped) if the array does not fit the last computed piece.
   */
  bool ComputePieceSteps(vtkImageData* image, vtkVolumeProperty* property,
    const double wholeOrigin[3], const int wholeCells[3], std::vector<float>& packed);
  bool SetCombinedPieceSteps(const std::vector<float>& packed);
  /// Drops the figures of the two calls above (the mapper then keeps fixed steps for pieces).
  void ClearPieceSteps();
#endif

  /**
   * Whether the last Render() took its steps from figures given by SetCombinedPieceSteps()
   * (for tests).
   */
  vtkGetMacro(LastUsedPieceSteps, bool);

  /**
   * Draws a premultiplied RGBA float image (rows from the bottom) over the renderer's viewport,
   * magnified with linear filtering when it is smaller, blended as the mapper's own translucent
   * image (no depth). The mapper's cached image is dropped.
   */
  void DrawImage(vtkRenderer* ren, int width, int height, const float* rgba);

  void Render(vtkRenderer* ren, vtkVolume* vol) override;
  void ReleaseGraphicsResources(vtkWindow* window) override;

  ///@{
  /**
   * The input's bounds; for composite input the union of its image leaves' bounds (the
   * superclass knows only vtkDataSet input).
   */
  double* GetBounds() override;
  using vtkAbstractVolumeMapper::GetBounds;
  ///@}

  /**
   * The input data set; for composite input its first image leaf (nullptr when it has none).
   * ParaView's vtkPVLODVolume draws a vtkVolumeMapper only when GetInput() has the selected
   * scalars, and knows of no composite input but vtkMultiBlockVolumeMapper's.
   */
  vtkDataSet* GetInput() override;
  using vtkVolumeMapper::GetInput;

  /**
   * Composite input: the image leaves the last Render() rendered (0 for a vtkImageData input).
   */
  vtkGetMacro(LastNumberOfLeaves, int);

  /**
   * Composite input: how many times the leaves' combined adaptive-step figures were computed
   * (each leaf's part on the whole's block grid, joined by an element-wise maximum, handed to
   * every leaf), for tests. They are computed again only when a leaf's data, the leaf set, the
   * whole's grid or the array selection changes, not per frame.
   */
  vtkGetMacro(NumberOfLeafStepComputations, int);

  ///@{
  /**
   * What the last Render() did, for tests and benchmarks: rays cast and samples taken (both 0
   * when the cached image was drawn again), whether the cached image was used, the image size
   * cast, and the time spent casting.
   */
  vtkGetMacro(LastRaysCast, vtkIdType);
  vtkGetMacro(LastSamples, vtkIdType);
  vtkGetMacro(LastFrameWasCached, bool);
  vtkGetVector2Macro(LastImageSize, int);
  vtkGetMacro(LastCastTime, double);
  ///@}

  ///@{
  /**
   * How often the octree was built from scratch and re-derived after a transfer-function change
   * since this mapper was created.
   */
  vtkGetMacro(NumberOfOctreeBuilds, int);
  vtkGetMacro(NumberOfOctreeReclassifications, int);
  ///@}

  ///@{
  /**
   * Frames that updated the octree from VoxelsModified() edits instead of rebuilding it, and the
   * voxels those frames updated, since this mapper was created.
   */
  vtkGetMacro(NumberOfOctreeUpdates, int);
  vtkGetMacro(NumberOfUpdatedVoxels, vtkIdType);
  ///@}

  /**
   * The stages of Render(), in order (see the class documentation).
   */
  enum Stages
  {
    VolumeViewStage = 0,   ///< the kernel's view of the input array (no copy for most types)
    TransferFunctionStage, ///< colour and opacity tables from the volume property
    OctreeStage,           ///< octree built, re-derived or kept
    SettingsStage,         ///< camera matrices, kernel settings, cache signature
    DepthStage,            ///< read-back of the opaque geometry's depth
    CastStage,             ///< the rays (nothing when the cached image is drawn again)
    DrawStage,             ///< texture upload and the quad
    NumberOfStages
  };

  ///@{
  /**
   * Seconds each stage took in the last Render() (0 for stages it did not reach), and its name.
   */
  double GetLastStageTime(int stage);
  static const char* GetStageName(int stage);
  static int GetNumberOfStages()
  {
    return NumberOfStages;
  }
  ///@}

  /**
   * The number of non-empty octree cells (cells whose voxels the transfer function makes
   * visible: the octree's own definition of empty) of `image`, with this mapper's array
   * selection (scalar mode, array) and `property`'s transfer functions. Builds a temporary
   * octree and leaves this mapper's state alone. -1 when the image cannot be rendered. For
   * load balancing (vtkOctreeVolumeRepresentation's automatic replication groups).
   */
  vtkIdType CountNonEmptyCells(vtkImageData* image, vtkVolumeProperty* property);

  /**
   * The finite ranges the 2-D transfer function's axes span over `input` (an image, or the union
   * over a composite dataset's image leaves): x of the point array `scalars` (nullptr: the
   * active point scalars; arrays of one component only, as the 2-D function reads), y of
   * component `yComponent` of the point array `yArray` (nullptr: none). A range stays (0, -1)
   * where no leaf has the array. For Transfer2DXRange / Transfer2DYRange of the pieces of a
   * larger dataset, combined across the pieces' holders.
   */
  static void GetTransfer2DRanges(vtkDataObject* input, const char* scalars, const char* yArray,
    int yComponent, double x[2], double y[2]);

#ifndef __VTK_WRAP__
  /**
   * The message Render() would report for `image` with the array `arrayName` of the given
   * association (vtkDataObject::FIELD_ASSOCIATION_POINTS or _CELLS): an extent empty along some
   * axis, or an array that is not numeric; "" when neither applies (an absent array or a name
   * that is empty are not reported). For callers that must report the problem themselves because
   * the mapper is never called for such input (ParaView skips the volume).
   */
  static std::string DescribeInputProblem(
    vtkImageData* image, const char* arrayName, int association);
#endif

protected:
  vtkOctreeVolumeMapper();
  ~vtkOctreeVolumeMapper() override;

  double SampleDistance = 1.0;
  int CompositingMode = FrontToBack;
  double EarlyTerminationOpacity = 1.0 - 0.5 / 255.0;
  double FirstHitOpacityThreshold = 0.0;
  int NumberOfThreads = 0;
  double ImageSampleDistance = 1.0;
  double InteractiveImageSampleDistance = 2.0;
  bool AutoAdjustImageSampleDistance = true;
  bool UseOctree = true;
  bool PreIntegration = false;
  bool AdaptiveSteps = true;
  bool LeafAdaptiveSteps = true;
  int TransferFunctionResolution = 4096;
  int VectorMode = DISABLED;
  int VectorComponent = 0;
  char* Transfer2DYAxisArray = nullptr;
  int Transfer2DYAxisComponent = 0;
  double Transfer2DXRange[2] = { 0, -1 };
  double Transfer2DYRange[2] = { 0, -1 };
  double SampleGridBounds[6] = { 0, -1, 0, -1, 0, -1 };
  int NumberOfImageParts = 1;
  int ImagePart = 0;
  bool ClearOtherImageParts = false;
  double PieceBounds[6] = { 0, -1, 0, -1, 0, -1 };
  bool DeferCasting = false;

  vtkIdType LastRaysCast = 0;
  vtkIdType LastSamples = 0;
  bool LastFrameWasCached = false;
  int LastImageSize[2] = { 0, 0 };
  double LastCastTime = 0.0;
  int NumberOfOctreeBuilds = 0;
  int NumberOfOctreeReclassifications = 0;
  int NumberOfOctreeUpdates = 0;
  vtkIdType NumberOfUpdatedVoxels = 0;
  int LastNumberOfLeaves = 0;
  int NumberOfLeafStepComputations = 0;
  bool LastUsedPieceSteps = false;

  /// vtkImageData as the superclass takes it, and composite data whose leaves are image data.
  int FillInputPortInformation(int port, vtkInformation* info) override;

  /// Render() for composite input: one deferred frame per image leaf, each leaf's mapper kept
  /// between frames, then CastLeaves() and Draw().
  void RenderLeaves(vtkRenderer* ren, vtkVolume* vol, vtkDataObjectTree* tree);

#ifndef __VTK_WRAP__
  /// Composite input's adaptive steps: when `use`, each leaf's step figures (its mapper and the
  /// input it renders: its ghosted copy, one layer unlit, two shaded) on the block grid of the
  /// whole `grid`, joined by an element-wise maximum and handed to every leaf, again only when
  /// what they depend on changed; else every leaf's dropped.
  void CombineLeafSteps(bool use, const double grid[6],
    const std::vector<std::pair<vtkOctreeVolumeMapper*, vtkImageData*>>& leaves);
  /// Casts the leaves' prepared frames (as CastDeferredFrame) and composites them per pixel in
  /// visibility order into `image`.
  bool CastLeaves(const double worldToClip[16], int viewportWidth, int viewportHeight,
    int tileWidth, int tileHeight, const float* opaqueDepth, CastImage& image);
#endif

  /// Depth peeling calls the volume pass several times per frame: true when this call is one
  /// more of them (turns peeling of volumes off, warning once).
  bool RepeatedPeelingPass(vtkRenderer* ren, vtkVolume* vol);

  ///@{
  /**
   * The stages of Render(), called in this order. Each returns false when the frame draws
   * nothing (after reporting why, when that is a mistake); the frame's state is in Internals.
   */
  bool BeginFrame(vtkRenderer* ren, vtkVolume* vol);
  bool UpdateVolumeView();
  bool UpdateTransferFunction();
  // TF_2D with a usable table and input: makes the kernel's 2-D table (when it changed) and
  // returns true; false leaves the 1-D tables to UpdateTransferFunction.
  bool UpdateTransfer2D();
  bool UpdateOctree();
  bool UpdateSettings();
  bool ReadOpaqueDepth();
  bool Cast();
  bool Draw();
  ///@}

  /// UpdateOctree()'s part for VoxelsModified() edits: updates the octree voxel by voxel, or
  /// (false) marks it for a rebuild when the edits are too many.
  bool ApplyVoxelEdits();

  /// Warns (vtkWarningMacro) once per mapper that a setting it does not honour is in use.
  void ReportUnsupported(const std::string& message);

  /// Reports `message` with vtkErrorMacro once per distinct problem (again only after a good
  /// frame or a change of the input).
  void ReportError(const std::string& message);

  /// Deferred casting: keeps what the frame's later stages need (after UpdateSettings()).
  void RecordDeferredFrame();

  /// Whether the figures of SetCombinedPieceSteps() fit this frame's data and SampleGridBounds.
  bool UsePieceSteps();

private:
  vtkOctreeVolumeMapper(const vtkOctreeVolumeMapper&) = delete;
  void operator=(const vtkOctreeVolumeMapper&) = delete;

  class vtkInternals;
  std::unique_ptr<vtkInternals> Internals;
};

#endif
