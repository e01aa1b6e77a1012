/**
 * @class   vtkOctreeVolumeInfo
 * @brief   Reports which OctreeVolume build is loaded.
 *
 * vtkOctreeVolumeInfo carries no state. It exists so that the OctreeVolume::Rendering module
 * compiles into a real library (which the kernel can be linked into) before the first mapper
 * lands, and it gives scripts a cheap way to check that the plugin is loaded:
 * `vtkOctreeVolumeInfo.GetVersionString()`.
 */

#ifndef vtkOctreeVolumeInfo_h
#define vtkOctreeVolumeInfo_h

#include "OctreeVolumeRenderingModule.h" // for export macro
#include "vtkObject.h"

class OCTREEVOLUMERENDERING_EXPORT vtkOctreeVolumeInfo : public vtkObject
{
public:
  static vtkOctreeVolumeInfo* New();
  vtkTypeMacro(vtkOctreeVolumeInfo, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * Name and version of the plugin, for example "OctreeVolume 0.1".
   */
  static const char* GetVersionString();

protected:
  vtkOctreeVolumeInfo();
  ~vtkOctreeVolumeInfo() override;

private:
  vtkOctreeVolumeInfo(const vtkOctreeVolumeInfo&) = delete;
  void operator=(const vtkOctreeVolumeInfo&) = delete;
};

#endif
