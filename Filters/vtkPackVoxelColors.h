// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkPackVoxelColors
 * @brief   Bakes a scalar volume's colour map and opacity into packed RGBA voxels.
 *
 * vtkPackVoxelColors maps the input scalars (the array set with SetInputArrayToProcess, point or
 * cell data, first component) through a colour map and an opacity function and adds one
 * `unsigned int` array holding packed RGBA per voxel: red in the least significant byte, alpha in
 * the most significant (VTK's RGBA byte order), and 0 wherever the opacity is 0. That is the
 * voxel format vtkOctreeVolumeMapper renders directly (IndependentComponents off), so a
 * classification can be baked once and rendered without a transfer function.
 *
 * Alpha is round(255 * opacity) with the opacity clamped to [0, 1]; colour channels are
 * round(255 * c). NaN scalars become 0 (empty). The output is the input plus the new array, which
 * becomes the active scalars of the same attribute data.
 */

#ifndef vtkPackVoxelColors_h
#define vtkPackVoxelColors_h

#include "OctreeVolumeFiltersModule.h" // for export macro
#include "vtkImageAlgorithm.h"

class vtkPiecewiseFunction;
class vtkScalarsToColors;

class OCTREEVOLUMEFILTERS_EXPORT vtkPackVoxelColors : public vtkImageAlgorithm
{
public:
  static vtkPackVoxelColors* New();
  vtkTypeMacro(vtkPackVoxelColors, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * Colour map (for example a vtkColorTransferFunction or ParaView's lookup table). Required.
   */
  virtual void SetColorMap(vtkScalarsToColors*);
  vtkGetObjectMacro(ColorMap, vtkScalarsToColors);
  ///@}

  ///@{
  /**
   * Opacity as a function of the scalar. Optional: without one every voxel is opaque.
   */
  virtual void SetOpacityFunction(vtkPiecewiseFunction*);
  vtkGetObjectMacro(OpacityFunction, vtkPiecewiseFunction);
  ///@}

  ///@{
  /**
   * Name of the packed array. Default "PackedRGBA".
   */
  vtkSetStringMacro(OutputArrayName);
  vtkGetStringMacro(OutputArrayName);
  ///@}

  vtkMTimeType GetMTime() override;

protected:
  vtkPackVoxelColors();
  ~vtkPackVoxelColors() override;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  vtkScalarsToColors* ColorMap = nullptr;
  vtkPiecewiseFunction* OpacityFunction = nullptr;
  char* OutputArrayName = nullptr;

private:
  vtkPackVoxelColors(const vtkPackVoxelColors&) = delete;
  void operator=(const vtkPackVoxelColors&) = delete;
};

#endif
