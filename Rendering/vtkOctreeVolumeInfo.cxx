#include "vtkOctreeVolumeInfo.h"

#include "vtkObjectFactory.h"

vtkStandardNewMacro(vtkOctreeVolumeInfo);

//------------------------------------------------------------------------------
vtkOctreeVolumeInfo::vtkOctreeVolumeInfo() = default;

//------------------------------------------------------------------------------
vtkOctreeVolumeInfo::~vtkOctreeVolumeInfo() = default;

//------------------------------------------------------------------------------
const char* vtkOctreeVolumeInfo::GetVersionString()
{
  // TODO: return the version reported by OctreeVolumeCore once the kernel exposes one.
  return "OctreeVolume 0.1";
}

//------------------------------------------------------------------------------
void vtkOctreeVolumeInfo::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "VersionString: " << vtkOctreeVolumeInfo::GetVersionString() << "\n";
}
