# The numerical stress suite (label `stress`): thousands of degenerate rays and cameras, awkward
# shapes and data, invariants and the float64 reference. `ovStressTests --long` (or
# OV_STRESS_LONG=1) is the long mode, run by hand (>= 10^6 degenerate rays).
add_executable(ovStressTests
  TestStressData.cxx
  TestStressFuzzCases.cxx
  TestStressInvariants.cxx
  TestStressRays.cxx)
target_include_directories(ovStressTests PRIVATE
  "${CMAKE_CURRENT_SOURCE_DIR}" "${CMAKE_CURRENT_SOURCE_DIR}/../Core"
  "${CMAKE_CURRENT_SOURCE_DIR}/../Reference" "${CMAKE_CURRENT_SOURCE_DIR}/../Fuzz")
# The fuzzer's corpus and regression inputs, replayed by TestStressFuzzCases.cxx.
target_compile_definitions(ovStressTests PRIVATE
  "OV_FUZZ_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}/../Fuzz\"")
target_link_libraries(ovStressTests PRIVATE OctreeVolumeCore GTest::gtest)
gtest_discover_tests(ovStressTests
  PROPERTIES LABELS stress
  DISCOVERY_TIMEOUT 60)
