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
 * - in FirstHit mode it asks the view for depth compositing instead of ordered compositing, so
 *   pieces on different ranks, and any other opaque geometry, merge by per-pixel depth.
 * Ranks without data and the client render nothing (ParaView draws the outline there).
 */

#ifndef vtkOctreeVolumeRepresentation_h
#define vtkOctreeVolumeRepresentation_h

#include "OctreeVolumeRenderingModule.h" // for export macro
#include "vtkImageVolumeRepresentation.h"
#include "vtkNew.h" // for vtkNew

#include <string> // for std::string

class vtkColorTransferFunction;
class vtkOctreeVolumeMapper;
class vtkPiecewiseFunction;

class OCTREEVOLUMERENDERING_EXPORT vtkOctreeVolumeRepresentation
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
  void SetFirstHitOpacityThreshold(double);
  void SetNumberOfThreads(int);
  void SetInteractiveImageSampleDistance(double);
  ///@}

  int ProcessViewRequest(vtkInformationRequestKey* request_type, vtkInformation* inInfo,
    vtkInformation* outInfo) override;

  /// The mapper, for tests.
  vtkOctreeVolumeMapper* GetOctreeMapper() { return this->OctreeMapper; }

protected:
  vtkOctreeVolumeRepresentation();
  ~vtkOctreeVolumeRepresentation() override;

  void UpdateMapperParameters() override;

  vtkOctreeVolumeMapper* OctreeMapper; // the same object as VolumeMapper
  vtkNew<vtkColorTransferFunction> FallbackColor;
  vtkNew<vtkPiecewiseFunction> FallbackOpacity;
  std::string LastInputError; // bad input the mapper is not called for, reported once

private:
  vtkOctreeVolumeRepresentation(const vtkOctreeVolumeRepresentation&) = delete;
  void operator=(const vtkOctreeVolumeRepresentation&) = delete;
};

#endif
