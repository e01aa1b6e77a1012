// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkOctreeVolumeInput
 * @brief   What vtkOctreeVolumeMapper makes of its input: the kernel's view of a vtkImageData
 *          array, and the one message for each kind of input it cannot render.
 *
 * Private to the OctreeVolume::Rendering module (not wrapped, not installed). Everything here is
 * static and has no state: vtkOctreeVolumeMapper's volume-view stage calls it, and so does
 * vtkOctreeVolumeMapper::DescribeInputProblem for the representation, so each rule and each
 * message exists once.
 */

#ifndef vtkOctreeVolumeInput_h
#define vtkOctreeVolumeInput_h

#include "ovVolume.h" // for ov::Volume

#include <string> // for std::string
#include <vector> // for std::vector

class vtkCamera;
class vtkDataArray;
class vtkImageData;
class vtkMatrix4x4;
class vtkVolumeProperty;

class vtkOctreeVolumeInput
{
public:
  /// What an array is to the kernel.
  enum class Kind
  {
    Invalid,      ///< nothing the kernel reads
    Scalars,      ///< one component, mapped by the transfer functions
    PackedRGBA32, ///< one 32-bit integer component: packed RGBA (IndependentComponents off)
    PackedRGBA64, ///< one 64-bit integer component: packed RGBA in the low half
    RGBA8         ///< four unsigned char components: RGBA (IndependentComponents off)
  };

  /// How the kernel reads an array: its kind and, for scalars, which quantity of the tuple is
  /// the voxel's scalar and where the colour comes from (ov::Volume's fields of the same names).
  struct Reading
  {
    Kind kind = Kind::Invalid;
    int components = 1;
    int scalarComponent = 0; // a component, or ov::Volume::Magnitude
    ov::DependentColor color = ov::DependentColor::None;
    /// Independent components, each classified by the property's functions of its index
    /// (ov::TransferFunction::SetComponents); scalarComponent is then unused.
    bool independent = false;

    bool operator==(const Reading& o) const
    {
      return this->kind == o.kind && this->components == o.components &&
        this->scalarComponent == o.scalarComponent && this->color == o.color &&
        this->independent == o.independent;
    }
    bool operator!=(const Reading& o) const { return !(*this == o); }
  };

  /**
   * How `array` (null: Invalid) is read, after VTK's rules for vtkVolumeProperty's
   * IndependentComponents and vtkSmartVolumeMapper's vector modes:
   * - one component: scalars; with IndependentComponents off a 32- or 64-bit integer is packed
   *   RGBA (voxels);
   * - IndependentComponents on, 2 or more components: the magnitude (vectorMode 0) or component
   *   `vectorComponent` (vectorMode 1) is the scalar; vectorMode -1 with 2 to 4 components:
   *   each component through the property's colour and opacity functions of its own index,
   *   with its weight (`independent`), as VTK's mappers draw them; more components: Invalid;
   * - IndependentComponents off, 2 components: colour from the first through the colour
   *   function, opacity from the second;
   * - IndependentComponents off, 4 unsigned char components: point data interpolates them,
   *   colour from the first three, opacity from the fourth through the opacity function (VTK's
   *   semantics); cell data are RGBA voxels (the voxel model, alpha as is).
   * Multi-component arrays must be of a type the kernel reads (not unsigned int, 64-bit, ...).
   */
  static Reading Classify(vtkDataArray* array, bool independentComponents, bool cells,
    int vectorMode = -1, int vectorComponent = 0);

  /// True when the extent is empty along every axis: VTK's "no data here" (a fresh
  /// vtkImageData, ParaView's client, a rank without a piece), drawn as nothing, silently.
  static bool HasNoExtentAtAll(vtkImageData* image);

  /// The grid of the image as the kernel sees it, without data: dims (points, or cells for
  /// cell data), spacing, origin of index (0,0,0) (the first point of the extent), centring.
  /// Packed colours given per point become voxels centred on the points.
  static ov::Volume Grid(vtkImageData* image, bool cells, const Reading& reading);

  /**
   * Points `volume` at the array's memory (no copy) when the kernel reads its type; otherwise
   * (unsigned int, 64-bit integers, ...) fills `converted` with a double copy and points there.
   * Returns "" or the message (out of memory for the copy).
   */
  static std::string View(vtkDataArray* array, const Reading& reading, ov::Volume& volume,
    std::vector<double>& converted);

  ///@{
  /**
   * The message for each problem, "" when the thing checked is usable.
   */
  /// Extent, spacing, origin, direction matrix.
  static std::string CheckGeometry(vtkImageData* image);
  /// Why vtkAbstractMapper::GetScalars found nothing: no array, or one that is not numeric.
  static std::string DescribeMissingScalars(
    vtkImageData* image, int scalarMode, int accessMode, int arrayId, const char* arrayName);
  /// An array of a shape the kernel does not read.
  static std::string DescribeUnsupportedArray(
    vtkDataArray* array, bool independentComponents, int vectorMode);
  /// One tuple per value of the grid (counted in 64 bits).
  static std::string CheckTupleCount(vtkDataArray* array, const ov::Volume& volume, bool cells);
  /// Colour and opacity functions without nodes, of indices 0 .. functions - 1.
  static std::string CheckTransferFunctions(vtkVolumeProperty* property, int functions = 1);
  /// NaN or infinite camera (view-projection) or vtkVolume matrices.
  static std::string CheckMatrices(
    const vtkMatrix4x4* viewProjection, const vtkMatrix4x4* dataToWorld, vtkCamera* camera);
  ///@}
};

#endif
