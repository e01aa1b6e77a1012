// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file ovRenderer.h
 * @brief Casts one ray per pixel through a volume and composites what it crosses.
 *
 * Optical model: emission-absorption. For scalar voxels the transfer function gives colour c(s)
 * and an opacity a(s) per unitDistance, i.e. an extinction -ln(1 - a)/unitDistance.
 * - Cell-centred voxels (scalars or packed RGBA) are constant over each cell, so each stretch of
 *   length L through a cell is integrated exactly: alpha = 1 - (1 - a)^(L / unitDistance).
 * - Point-centred scalars are interpolated (trilinear or nearest) and sampled at the midpoints of
 *   steps of sampleDistance laid from the ray's entry into the box; the last, partial step gets a
 *   midpoint sample and an opacity corrected for its own length, so the error is second order in
 *   the step. Full-step opacities come from a table corrected once per frame.
 * Sample positions depend only on the ray, never on the octree, so skipping empty space changes
 * no bit of the image.
 *
 * Modes: FrontToBack (early termination at earlyTerminationOpacity), BackToFront (walks from the
 * far intersection towards the eye, no early termination; equal to FrontToBack up to rounding),
 * FirstHit (colour of the first cell or sample whose uncorrected opacity is > 0 and >=
 * firstHitOpacityThreshold, written opaque, with its depth), MaximumIntensity and
 * MinimumIntensity (the extreme scalar along the ray, classified once; see CompositingMode).
 *
 * Output: premultiplied RGBA floats and a window-space depth in [0,1] (the GL default depth
 * range, computed through the given view-projection) per pixel, row 0 at the bottom. Depth is
 * that of the first hit in FirstHit mode and of the first point with non-zero opacity in the
 * translucent modes; 1 where the ray contributes nothing. Pixels outside the projected box are
 * not cast at all.
 *
 * Rays start at the near plane (a camera inside the volume sees from its near plane on) and end
 * at the far plane, the box, or the optional opaque-geometry depth, whichever comes first.
 */
#pragma once

#include "ovOctree.h"
#include "ovRay.h"
#include "ovStepField.h"
#include "ovTransfer2D.h"
#include "ovTransferFunction.h"
#include "ovVolume.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace ov
{

enum class CompositingMode : int
{
  FrontToBack,
  BackToFront,
  FirstHit,
  /// VTK's MAXIMUM_INTENSITY_BLEND / MINIMUM_INTENSITY_BLEND (one-component scalars): the
  /// largest / smallest value along the ray, mapped by the colour and opacity tables (opacity
  /// as the function gives it, no unit distance). Every cell or sample is visited: the octree's
  /// "empty" (zero opacity) says nothing about which value is extreme.
  MaximumIntensity,
  MinimumIntensity
};

/// Whether `mode` is one of the intensity projections (MaximumIntensity, MinimumIntensity).
inline bool IsIntensityMode(CompositingMode mode)
{
  return mode == CompositingMode::MaximumIntensity || mode == CompositingMode::MinimumIntensity;
}

enum class Interpolation : int
{
  Linear,
  Nearest
};

/**
 * Arithmetic of the sampling. Auto takes the SIMD single-precision path (ovFastPath.cxx) where
 * it is provably enough for the volume's type, value range and transfer function (one-component
 * point data without cropping or pre-integration; shading, gradient opacity, clip planes, pieces
 * and nearest interpolation included; see FastPathApplies), and the reference path elsewhere.
 * Reference always takes the scalar double-precision path, whose images are pinned bit for bit by
 * the golden test. Both are bit-identical for any thread count and with the octree on or off; the
 * fast path's bits can differ between processors (AVX-512, AVX2, SSE4 and their fused
 * multiply-add).
 */
enum class Precision : int
{
  Auto,
  Reference
};

/// Keeps the half-space normal . x + offset >= 0 (volume data coordinates). For a vtkPlane
/// with origin o and normal n, which keeps n . (x - o) >= 0: normal = n, offset = -n . o.
struct ClipPlane
{
  Vec3 normal{ 0, 0, 1 };
  double offset = 0.0;
};

/// vtkVolumeMapper's 27-region cropping. planes = xmin, xmax, ymin, ymax, zmin, zmax (data
/// coordinates); region (i, j, k), each 0 (below min), 1 (between) or 2 (above max), is kept if
/// bit i + 3j + 9k of flags is set (VTK_CROP_SUBVOLUME = 0x2000 keeps the middle box).
struct Cropping
{
  bool enabled = false;
  std::array<double, 6> planes{ 0, 0, 0, 0, 0, 0 };
  int flags = 0x2000;
};

/// A directional light; `direction` points from the scene towards the light (data coordinates).
struct Light
{
  Vec3 direction{ 0, 0, 1 };
  std::array<float, 3> color{ 1.f, 1.f, 1.f };
  float intensity = 1.f;
};

/**
 * Phong shading of samples with the normal -grad(s)/|grad(s)|, the gradient taken by central
 * differences one voxel apart (one-sided at the box faces). Colour becomes
 * c * (ambient + diffuse * sum(max(n.l, 0) * light)) + specular * sum(max(n.h, 0)^power * light),
 * clamped to [0,1], with the view direction from the sample towards the eye. Where the gradient
 * vanishes (|grad| below 1e-12 of the value range per voxel) the sample is lit as if it faced each
 * light. Packed RGBA voxels are shaded with the gradient of their alpha.
 */
struct Shading
{
  bool enabled = false;
  float ambient = 0.1f;
  float diffuse = 0.7f;
  float specular = 0.2f;
  float specularPower = 10.f;
  std::vector<Light> lights;
};

/// Opacity scaled by a function of the gradient magnitude (scalar units per world unit), as
/// vtkVolumeProperty's gradient opacity: a table over [rangeMin, rangeMax], clamped outside.
struct GradientOpacity
{
  bool enabled = false;
  double rangeMin = 0.0;
  double rangeMax = 1.0;
  std::vector<float> table{ 1.f, 1.f };
};

/// Lays the sample grid of point data from the ray's entry into this box (data coordinates)
/// instead of into the volume's own box: pieces of one dataset rendered separately (MPI ranks)
/// then sample exactly where the whole dataset would.
struct SampleAnchor
{
  bool enabled = false;
  std::array<double, 6> bounds{ 0, 0, 0, 0, 0, 0 }; ///< xmin, xmax, ymin, ymax, zmin, zmax
};

/// The part of the volume this renderer owns when the volume is one piece of a larger one (an
/// MPI rank's piece with ghost layers), in data coordinates like SampleAnchor's box. The volume
/// beyond it only supplies neighbour values (interpolation, gradients); rays are clipped to it.
/// On a face that lies inside the sampleAnchor box (a neighbouring piece continues the ray there)
/// a step of point data belongs, whole, to the piece that holds its midpoint, as when the whole
/// volume is rendered, instead of being split into two partial steps: the pieces then take
/// exactly the samples the whole volume takes. Needs sampleAnchor, and ghost layers of half a
/// step (a step may end beyond the face) or more.
struct PieceBox
{
  bool enabled = false;
  std::array<double, 6> bounds{ 0, 0, 0, 0, 0, 0 }; ///< xmin, xmax, ymin, ymax, zmin, zmax
};

struct RenderSettings
{
  CompositingMode mode = CompositingMode::FrontToBack;
  /// Step between samples of point data, world units, > 0.
  double sampleDistance = 1.0;
  /// Front-to-back stops once accumulated opacity reaches this, in (0, 1].
  double earlyTerminationOpacity = 0.99;
  /// FirstHit: minimum (uncorrected) opacity of the first cell/sample, in [0, 1].
  double firstHitOpacityThreshold = 0.0;
  /// Packed RGBA voxels: path length (world units) over which a voxel's alpha applies, > 0.
  double voxelUnitDistance = 1.0;
  Interpolation interpolation = Interpolation::Linear;
  Precision precision = Precision::Auto;
  /// Threads; 0 = all available.
  int numberOfThreads = 0;
  /// Square image tile edge in pixels; the unit of parallel work.
  int tileSize = 16;
  /// The image split between this many renderers (replication groups), >= 1; this one casts
  /// part imagePart in [0, imageParts) only: the tiles that TileInImagePart() assigns to it.
  /// Pixels of other parts stay empty, so the parts' images add up to the whole image.
  int imageParts = 1;
  int imagePart = 0;
  /// Pixels of other parts within this distance of this part's tiles are cast too (so that a
  /// magnified part interpolates like the whole image), in [0, tileSize]; default 0.
  int imagePartMargin = 0;
  /// False walks every cell (the reference for the octree's correctness).
  bool useOctree = true;
  /// Point data: pre-integrated classification (ovPreIntegration.h, ovSegmentWalk.h): the
  /// transfer function integrated exactly between consecutive samples, with the scalar linear
  /// between them, instead of sampled at step midpoints. First hit is unaffected.
  bool preIntegration = false;
  /// With preIntegration: the step per block of 8^3 cells from these figures (built for this
  /// volume; ovStepField.h), between sampleDistance / 4 and 4 sampleDistance. Point sampling
  /// on the SIMD path (Frame::UseFast, front to back and back to front): steps shortened per
  /// block to sampleDistance / 2 or / 4 (StepField::FineShiftFor). nullptr, or a field not
  /// built for the volume: fixed steps. With sampleAnchor (a piece of a larger volume) only a
  /// field of the whole's blocks with the whole's figures applies (StepField::BuildPart of every
  /// piece, combined): point sampling then takes exactly the whole's shortened steps (needs ghost
  /// layers of half a step, 1 + 3/8 of a step when shaded: the gradient around a substep); with
  /// another field (pieces of a dataset would choose their steps from different blocks) and for
  /// pre-integration pieces keep fixed steps.
  const StepField* adaptiveSteps = nullptr;
  /// Octree level whose cells bound the sampled stretches of point data (0 = single cells;
  /// samples in empty cells of a non-empty block cost time but add nothing); -1 = automatic.
  int leafLevel = -1;
  /// Half-spaces the rendering is restricted to (all must hold).
  std::vector<ClipPlane> clipPlanes;
  Cropping cropping;
  /// Two dependent components (Volume::color == DependentColor::OneComponent): the colour comes
  /// from this function's colour table at component 0 (over its own range, as VTK's mappers
  /// take the colour function's), the opacity from the opacity table of `tf` at component 1;
  /// nullptr: both from `tf`. Not owned.
  const TransferFunction* dependentColors = nullptr;
  /// A 2-D transfer function (ovTransfer2D.h) for one-component point data, or nullptr. When set
  /// it gives every sample's colour and opacity in the composited modes (FrontToBack,
  /// BackToFront, FirstHit); `tf` passed to Render and the octree's classification must then be
  /// transfer2D->MaxOverY(). Gradient opacity is not applied (VTK's TF_2D mode), shading is;
  /// the reference (double) path samples it, without pre-integration or adaptive steps. Not
  /// owned.
  const Transfer2D* transfer2D = nullptr;
  Shading shading;
  GradientOpacity gradientOpacity;
  SampleAnchor sampleAnchor;
  PieceBox piece;
};

struct Camera
{
  /// World -> clip (row-major), e.g. vtkCamera::GetCompositeProjectionTransformMatrix.
  Mat4 viewProjection{ 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
  int width = 0;
  int height = 0;
  /// Optional window depth [0,1] of opaque geometry per pixel (row 0 at the bottom); rays stop
  /// there. width*height values, or nullptr.
  const float* depthLimit = nullptr;
};

struct Image
{
  int width = 0;
  int height = 0;
  std::vector<float> rgba;  ///< premultiplied, 4 per pixel
  std::vector<float> depth; ///< window depth, 1 = nothing
  /// The intensity projections only (empty otherwise): per pixel the extreme scalar the ray met,
  /// NaN where it met none. Pieces of one volume combine by it (ov::SelectExtremeLayers).
  std::vector<double> value;

  void Resize(int w, int h);
};

struct FrameStats
{
  std::uint64_t raysCast = 0; ///< rays that entered the box
  std::uint64_t samples = 0;  ///< interpolated samples (point data) or cells composited
  std::uint64_t segments = 0; ///< non-empty cells handed out by the traversal
  std::uint64_t steps = 0;    ///< traversal steps (cells visited plus empty blocks leapt)
  std::int64_t tilesCast = 0;
  bool fastPath = false; ///< sampled by the SIMD single-precision path (Precision::Auto)
  std::string error;     ///< empty on success
};

/**
 * Renders `volume` into `image` (resized to the camera's size). `octree` must have been built for
 * this volume (and, for scalars, this transfer function); `tf` may be null for packed RGBA.
 */
/// Which part of the image the tile at (tx, ty) = (px / tileSize, py / tileSize) belongs to
/// when the image is split into `parts` interleaved parts (diagonal stripes of tiles, so that a
/// compact object is shared out evenly).
inline int ImagePartOfTile(int tx, int ty, int parts)
{
  return parts > 1 ? int((std::int64_t(tx) + ty) % parts) : 0;
}

FrameStats Render(const Volume& volume, const Octree& octree, const TransferFunction* tf,
  const Camera& camera, const RenderSettings& settings, Image& image);

} // namespace ov
