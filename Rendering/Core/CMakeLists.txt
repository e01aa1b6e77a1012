# The ray-casting kernel: plain C++17, no VTK. Everything above it (the VTK mapper, the ParaView
# representation, the tests and benchmarks) links this one static library.
set(_ov_core_sources
  ovCamera.cxx
  ovFastPath.cxx
  ovLayers.cxx
  ovOctree.cxx
  ovPreIntegration.cxx
  ovRay.cxx
  ovRenderer.cxx
  ovStepField.cxx
  ovTransfer2D.cxx
  ovTransferFunction.cxx
  ovTraversal.cxx
  ovVolume.cxx)
set(_ov_core_headers
  ovBlend.inl
  ovCamera.h
  ovClassify.h
  ovCompositors.h
  ovFastPath.h
  ovLayers.h
  ovOctree.h
  ovParallel.h
  ovPreIntegration.h
  ovRay.h
  ovRenderFrame.h
  ovRenderer.h
  ovSampling.h
  ovSegmentWalk.h
  ovStepField.h
  ovTiles.h
  ovTransfer2D.h
  ovTransferFunction.h
  ovTraversal.h
  ovVolume.h
  ovVoxels.h
  ovWalker.h)

add_library(OctreeVolumeCore STATIC ${_ov_core_sources} ${_ov_core_headers})
add_library(OctreeVolume::Core ALIAS OctreeVolumeCore)
target_compile_features(OctreeVolumeCore PUBLIC cxx_std_17)
set_target_properties(OctreeVolumeCore PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(OctreeVolumeCore PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>")
if (NOT TARGET OpenMP::OpenMP_CXX)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
endif ()
target_link_libraries(OctreeVolumeCore PUBLIC OpenMP::OpenMP_CXX)
# Highway (Debian: libhwy-dev): the SIMD sampling path, compiled per target and dispatched at run
# time (ovFastPath.cxx), so the library runs on any x86-64 and uses AVX-512 where it exists.
find_package(hwy REQUIRED)
target_link_libraries(OctreeVolumeCore PRIVATE hwy::hwy)
if (CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(OctreeVolumeCore PRIVATE -Wall -Wextra)
endif ()

# Code for the build machine's own processor (AVX2/FMA on current x86): about 20 % faster on
# dense scenes, but the plugin then crashes with "illegal instruction" on older processors, so it
# is off by default (clusters often build on a login node unlike the compute nodes).
option(OCTREEVOLUME_NATIVE "Compile the kernel for the build machine's processor (-march=native)" OFF)
if (OCTREEVOLUME_NATIVE AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(OctreeVolumeCore PRIVATE -march=native)
endif ()
