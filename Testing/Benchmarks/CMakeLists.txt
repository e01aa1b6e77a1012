# Benchmarks and the default scene: executables, never tests (timings are not asserted).
add_executable(ovCoreBenchmark ovCoreBenchmark.cxx)
target_include_directories(ovCoreBenchmark PRIVATE ../Core)
target_link_libraries(ovCoreBenchmark PRIVATE OctreeVolumeCore)

find_package(PNG REQUIRED) # Debian: libpng-dev
add_executable(ovRenderScene ovRenderScene.cxx)
target_include_directories(ovRenderScene PRIVATE ../Core)
target_link_libraries(ovRenderScene PRIVATE OctreeVolumeCore PNG::PNG)

# The float64 reference renderer benchmark.py compares every mapper with (ovReference.h).
add_executable(ovReferenceRender ovReferenceRender.cxx)
target_include_directories(ovReferenceRender PRIVATE ../Reference)
target_link_libraries(ovReferenceRender PRIVATE OctreeVolumeCore)

# The mapper's octree stage (build, lazy step figures, opacity edits) on mapper_latency.py's scene.
add_executable(ovLatencyBenchmark ovLatencyBenchmark.cxx)
target_include_directories(ovLatencyBenchmark PRIVATE ../Core)
target_link_libraries(ovLatencyBenchmark PRIVATE OctreeVolumeCore)
