# MPI layer: pvbatch under mpirun and pvserver with a pvpython client. The scripts start their
# own X servers (mpi-common.sh) and copy every rank's OpenGL errors into their output.

# pvbatch under mpirun on 1-4 ranks: 26 scenes composited exactly, within 1/255 of the 1-rank
# image (and the compositor's cost per frame, written to parallel-cost.md); then the frames the
# exact compositing leaves to IceT, on 1 and 3 ranks. About 2 minutes on an idle machine.
add_test(NAME TestParallelPvbatch
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/test-parallel.sh" "${OCTREEVOLUME_PLUGIN}"
          "${PROJECT_SOURCE_DIR}" "${OCTREEVOLUME_TEST_OUTPUT}/parallel")
set_tests_properties(TestParallelPvbatch PROPERTIES LABELS "paraview;mpi" TIMEOUT 1800 RUN_SERIAL TRUE)

# pvserver (1 and 2 ranks, replication groups, a 2-rank tile display) with a pvpython client
# rendering remotely.
add_test(NAME TestClientServer
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/test-client-server.sh" "${OCTREEVOLUME_PLUGIN}"
          "${PROJECT_SOURCE_DIR}" "${OCTREEVOLUME_TEST_OUTPUT}/client-server")
set_tests_properties(TestClientServer PROPERTIES LABELS "paraview;mpi" TIMEOUT 1200 RUN_SERIAL TRUE)

# The per-pixel arithmetic of exact parallel compositing (no MPI).
add_executable(TestExactCompositing TestExactCompositing.cxx)
target_link_libraries(TestExactCompositing PRIVATE OctreeVolume::RenderingParaView GTest::gtest
  GTest::gtest_main)
gtest_discover_tests(TestExactCompositing PROPERTIES LABELS "paraview;mpi")

# Replication groups: pvbatch --symmetric on 1, 3 and 4 ranks in every G x K layout (images and
# work counters).
add_test(NAME TestReplicationGroups
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/test-replication.sh" "${OCTREEVOLUME_PLUGIN}"
          "${PROJECT_SOURCE_DIR}" "${OCTREEVOLUME_TEST_OUTPUT}/replication")
set_tests_properties(TestReplicationGroups PROPERTIES LABELS "paraview;mpi" TIMEOUT 1500 RUN_SERIAL TRUE)

# A .vtm with more image blocks than ranks (6 blocks on 1, 2 and 4 ranks): the same image on
# every rank count, in each compositing mode.
add_test(NAME TestMultiblockParallel
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/test-multiblock.sh" "${OCTREEVOLUME_PLUGIN}"
          "${PROJECT_SOURCE_DIR}" "${OCTREEVOLUME_TEST_OUTPUT}/multiblock-parallel")
set_tests_properties(TestMultiblockParallel PROPERTIES LABELS "paraview;mpi" TIMEOUT 600 RUN_SERIAL TRUE)

# Maximum and minimum intensity projection on 1, 2 and 4 ranks (a wavelet's points and cells, an
# opaque sphere, replication groups): the same image on every rank count.
add_test(NAME TestIntensityParallel
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/test-intensity.sh" "${OCTREEVOLUME_PLUGIN}"
          "${PROJECT_SOURCE_DIR}" "${OCTREEVOLUME_TEST_OUTPUT}/intensity-parallel")
set_tests_properties(TestIntensityParallel PROPERTIES LABELS "paraview;mpi" TIMEOUT 600 RUN_SERIAL TRUE)

octreevolume_rendering_test(TestParallelPvbatch TestClientServer TestReplicationGroups
  TestMultiblockParallel TestIntensityParallel)
