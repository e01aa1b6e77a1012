# Tests and benchmarks. The kernel's tests need only GoogleTest and the core library, so they
# also build with OCTREEVOLUME_CORE_ONLY (no ParaView).
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(ovCoreTests
  Core/TestCellIterator.cxx
  Core/TestOctree.cxx
  Core/TestRenderer.cxx)
target_include_directories(ovCoreTests PRIVATE Core)
target_link_libraries(ovCoreTests PRIVATE OctreeVolumeCore GTest::gtest GTest::gtest_main)
gtest_discover_tests(ovCoreTests
  PROPERTIES LABELS core
  DISCOVERY_TIMEOUT 60)

add_subdirectory(Benchmarks)
