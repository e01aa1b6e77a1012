# Processed by vtk_module_build() (through paraview_add_plugin()), not by the root directly.
#
# The kernel (Rendering/Core, target OctreeVolumeCore) is NOT added from here: this file only runs
# when the plugin is built, but the kernel and its tests must also build with
# OCTREEVOLUME_CORE_ONLY=ON, where no VTK module exists. The root CMakeLists.txt adds it, exactly
# once, before the plugin; this file only links it.

# The shader lives in a .glsl file (readable, diffable) and is compiled into the library as a C
# string: vtkOctreeVolumeImageFS.h declares `const char* vtkOctreeVolumeImageFS`.
vtk_encode_string(
  INPUT         "${CMAKE_CURRENT_SOURCE_DIR}/glsl/vtkOctreeVolumeImageFS.glsl"
  HEADER_OUTPUT _octreevolume_shader_header
  SOURCE_OUTPUT _octreevolume_shader_source)

vtk_module_add_module(OctreeVolume::Rendering
  CLASSES
    vtkOctreeVolumeMapper
  PRIVATE_CLASSES
    vtkOctreeVolumeInput
  SOURCES
    "${_octreevolume_shader_source}"
  PRIVATE_HEADERS
    "${_octreevolume_shader_header}")

# PRIVATE keeps the kernel out of the module's link interface: the kernel is a static,
# position-independent archive that is folded into this shared library and is never installed or
# exported, so nothing downstream may ask for it. (A static module, as in a static ParaView build,
# would carry the kernel in its interface, and an install(EXPORT) of it fails: "requires target
# OctreeVolumeCore that is not in any export set".)
vtk_module_link(OctreeVolume::Rendering
  PRIVATE
    OctreeVolumeCore)
