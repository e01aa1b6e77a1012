# MPI layer: pvbatch under mpirun and pvserver with a pvpython client. The scripts start their
# own X servers (mpi-common.sh) and copy every rank's OpenGL errors into their output.

# pvbatch under mpirun on 1-4 ranks: composited images against the 1-rank image.
add_test(NAME TestParallelPvbatch
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/test-parallel.sh" "${OCTREEVOLUME_PLUGIN}"
          "${PROJECT_SOURCE_DIR}" "${OCTREEVOLUME_TEST_OUTPUT}/parallel")
set_tests_properties(TestParallelPvbatch PROPERTIES LABELS "paraview;mpi" TIMEOUT 900)

# pvserver (1 and 2 ranks) with a pvpython client rendering remotely.
add_test(NAME TestClientServer
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/test-client-server.sh" "${OCTREEVOLUME_PLUGIN}"
          "${PROJECT_SOURCE_DIR}" "${OCTREEVOLUME_TEST_OUTPUT}/client-server")
set_tests_properties(TestClientServer PROPERTIES LABELS "paraview;mpi" TIMEOUT 600)

# Replication groups: pvbatch --symmetric on 1, 3 and 4 ranks in every G x K layout (images and
# work counters).
add_test(NAME TestReplicationGroups
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/test-replication.sh" "${OCTREEVOLUME_PLUGIN}"
          "${PROJECT_SOURCE_DIR}" "${OCTREEVOLUME_TEST_OUTPUT}/replication")
set_tests_properties(TestReplicationGroups PROPERTIES LABELS "paraview;mpi" TIMEOUT 1500)

octreevolume_rendering_test(TestParallelPvbatch TestClientServer TestReplicationGroups)
