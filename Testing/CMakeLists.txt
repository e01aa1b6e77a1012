# Tests and benchmarks. The kernel's tests need only GoogleTest and the core library, so they
# also build with OCTREEVOLUME_CORE_ONLY (no ParaView).
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(ovCoreTests
  Core/TestCellIterator.cxx
  Core/TestOctree.cxx
  Core/TestRenderer.cxx
  Core/TestRendererGolden.cxx
  Core/TestRendererOptions.cxx)
target_include_directories(ovCoreTests PRIVATE Core)
target_link_libraries(ovCoreTests PRIVATE OctreeVolumeCore GTest::gtest GTest::gtest_main)
gtest_discover_tests(ovCoreTests
  PROPERTIES LABELS core
  DISCOVERY_TIMEOUT 60)

# The kernel against an independent float64 reference of the emission-absorption integral.
add_executable(ovAccuracyTests Reference/TestAccuracy.cxx Reference/TestPreIntegration.cxx
  Reference/TestPreIntegratedRendering.cxx)
target_include_directories(ovAccuracyTests PRIVATE Core Reference)
target_link_libraries(ovAccuracyTests PRIVATE OctreeVolumeCore GTest::gtest GTest::gtest_main)
gtest_discover_tests(ovAccuracyTests
  PROPERTIES LABELS accuracy
  DISCOVERY_TIMEOUT 60)

add_test(NAME TestCoreHasNoVTK
  COMMAND "${CMAKE_COMMAND}" "-DCORE_DIR=${PROJECT_SOURCE_DIR}/Rendering/Core"
          -P "${CMAKE_CURRENT_SOURCE_DIR}/Scripts/check-core-has-no-vtk.cmake")
set_tests_properties(TestCoreHasNoVTK PROPERTIES LABELS core)

add_subdirectory(Benchmarks)
add_subdirectory(Stress)

# The kernel benchmark's quick mode runs in CI so it never rots (its timings are not checked).
add_test(NAME BenchmarkCoreQuick
  COMMAND ovCoreBenchmark --size 48 --image 64 --frames 1)
set_tests_properties(BenchmarkCoreQuick PROPERTIES LABELS benchmark)

if (OCTREEVOLUME_WITH_PARAVIEW)
  find_program(OCTREEVOLUME_PVPYTHON pvpython REQUIRED)
  # The benchmark against VTK's mappers and the float64 reference, quick mode (small sizes):
  # timings unchecked, but it fails on a blank image, an error beyond sanity (RMSE > 20/255) or
  # an unconverged reference. Full run: Testing/Scripts/benchmark.sh.
  add_test(NAME BenchmarkQuick
    COMMAND "${OCTREEVOLUME_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/Benchmarks/benchmark.py" --quick
            --python-dir "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/${PARAVIEW_PLUGIN_SUBDIR}/OctreeVolume/python"
            --bin-dir "$<TARGET_FILE_DIR:ovReferenceRender>"
            --out "${CMAKE_CURRENT_BINARY_DIR}/Output/benchmark-quick")
  set_tests_properties(BenchmarkQuick PROPERTIES LABELS benchmark TIMEOUT 300)
endif ()

if (OCTREEVOLUME_WITH_PARAVIEW)
  find_program(OCTREEVOLUME_PVPYTHON pvpython REQUIRED)
  set(_plugin "$<TARGET_FILE:OctreeVolume>")
  add_test(NAME TestLoadPlugin
    COMMAND "${OCTREEVOLUME_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestLoadPlugin.py"
            "${_plugin}")
  set_tests_properties(TestLoadPlugin PROPERTIES LABELS paraview TIMEOUT 120)
endif ()

if (OCTREEVOLUME_WITH_PARAVIEW)
  # vtkOctreeVolumeMapper in VTK render windows: one CTest test per case of the script.
  set(_mapper_cases modes input_kinds sphere_inside cropping_clipping views shading anisotropic
    octree_off_identical peers caching depth depth_peeling pack_voxel_colors)
  foreach (_case IN LISTS _mapper_cases)
    add_test(NAME TestOctreeVolumeMapper.${_case}
      COMMAND "${OCTREEVOLUME_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestOctreeVolumeMapper.py"
              --case ${_case}
              --python-dir "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/${PARAVIEW_PLUGIN_SUBDIR}/OctreeVolume/python"
              --baselines "${CMAKE_CURRENT_SOURCE_DIR}/Data/Baselines"
              --out "${CMAKE_CURRENT_BINARY_DIR}/Output")
    set_tests_properties(TestOctreeVolumeMapper.${_case} PROPERTIES LABELS "mapper" TIMEOUT 300)
  endforeach ()
endif ()

if (OCTREEVOLUME_WITH_PARAVIEW)
  # Bad input through the mapper (Testing/Python/TestBadInput.py): one clear error each, the
  # volume draws nothing, the rest of the renderer keeps rendering, good input brings it back.
  set(_bad_input_cases non_image no_scalars string_array components5 zero_extent spacing_negative
    spacing_zero overflow32 alloc_failure opacity_no_points color_no_points nan_camera
    nan_volume_matrix zero_viewport)
  foreach (_case IN LISTS _bad_input_cases)
    add_test(NAME TestBadInput.${_case}
      COMMAND "${OCTREEVOLUME_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestBadInput.py"
              --case ${_case}
              --python-dir "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/${PARAVIEW_PLUGIN_SUBDIR}/OctreeVolume/python")
    set_tests_properties(TestBadInput.${_case} PROPERTIES LABELS "stress;mapper" TIMEOUT 120)
  endforeach ()
endif ()

if (OCTREEVOLUME_WITH_PARAVIEW)
  add_test(NAME TestInstall
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/Scripts/test-install.sh" "${CMAKE_BINARY_DIR}"
            "${PROJECT_SOURCE_DIR}")
  set_tests_properties(TestInstall PROPERTIES LABELS paraview TIMEOUT 300)
endif ()

if (OCTREEVOLUME_WITH_PARAVIEW)
  # pvbatch under mpirun on 1-4 ranks: composited images against the 1-rank image.
  add_test(NAME TestParallelPvbatch
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/Scripts/test-parallel.sh" "$<TARGET_FILE:OctreeVolume>"
            "${PROJECT_SOURCE_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/Output/parallel")
  set_tests_properties(TestParallelPvbatch PROPERTIES LABELS "paraview;mpi" TIMEOUT 900)
endif ()

if (OCTREEVOLUME_WITH_PARAVIEW)
  # pvserver (1 and 2 ranks) with a pvpython client rendering remotely.
  add_test(NAME TestClientServer
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/Scripts/test-client-server.sh"
            "$<TARGET_FILE:OctreeVolume>" "${PROJECT_SOURCE_DIR}"
            "${CMAKE_CURRENT_BINARY_DIR}/Output/client-server")
  set_tests_properties(TestClientServer PROPERTIES LABELS "paraview;mpi" TIMEOUT 600)
endif ()

if (OCTREEVOLUME_WITH_PARAVIEW)
  # The "Octree Volume" representation in pvpython: each case its own test.
  foreach (_case IN ITEMS modes switching packed bad_state empty)
    add_test(NAME TestRepresentation.${_case}
      COMMAND "${OCTREEVOLUME_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestRepresentation.py"
              "$<TARGET_FILE:OctreeVolume>" ${_case} "${CMAKE_CURRENT_SOURCE_DIR}/Data/Baselines"
              "${CMAKE_CURRENT_BINARY_DIR}/Output/representation")
    set_tests_properties(TestRepresentation.${_case} PROPERTIES LABELS paraview TIMEOUT 300)
  endforeach ()
  # Empty inputs must not even warn.
  set_tests_properties(TestRepresentation.empty TestRepresentation.modes PROPERTIES
    FAIL_REGULAR_EXPRESSION "ERR\\||WARN\\|")
endif ()

if (OCTREEVOLUME_WITH_PARAVIEW)
  # Bad input through the "Octree Volume" representation: one ParaView error each, the sphere
  # beside it keeps rendering, good input brings the volume back.
  foreach (_case IN ITEMS string_array components5 zero_extent spacing_zero opacity_no_points
      color_no_points)
    add_test(NAME TestBadInputRepresentation.${_case}
      COMMAND "${OCTREEVOLUME_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestBadInputRepresentation.py"
              "$<TARGET_FILE:OctreeVolume>" ${_case} "${CMAKE_CURRENT_BINARY_DIR}/Output/bad-input")
    set_tests_properties(TestBadInputRepresentation.${_case} PROPERTIES
      LABELS "stress;paraview" TIMEOUT 120)
  endforeach ()
endif ()

if (OCTREEVOLUME_WITH_PARAVIEW)
  # Leaks under LeakSanitizer (Testing/Scripts/check-leaks.py preloads liblsan into pvpython and
  # fails on leaks allocated by our libraries): every bad-input case in one process (all but
  # alloc_failure, whose RLIMIT_AS LSan's allocator does not survive), a normal mapper run and
  # the representation, good and bad. Slow (softpipe, full unwinding): labels stress and leaks.
  find_program(OCTREEVOLUME_PYTHON3 python3)
  set(_lsan "/usr/lib/x86_64-linux-gnu/liblsan.so.0")
  if (OCTREEVOLUME_PYTHON3 AND EXISTS "${_lsan}")
    set(_check_leaks "${OCTREEVOLUME_PYTHON3}" "${CMAKE_CURRENT_SOURCE_DIR}/Scripts/check-leaks.py"
      --lsan "${_lsan}" --timeout 500)
    set(_py_dir "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/${PARAVIEW_PLUGIN_SUBDIR}/OctreeVolume/python")
    add_test(NAME TestLeaks.bad_input
      COMMAND ${_check_leaks} --log-dir "${CMAKE_CURRENT_BINARY_DIR}/Output/leaks/bad_input" --
              "${OCTREEVOLUME_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestBadInput.py"
              --case all --no-alloc --python-dir "${_py_dir}")
    foreach (_case IN ITEMS modes caching)
      add_test(NAME TestLeaks.mapper_${_case}
        COMMAND ${_check_leaks} --log-dir "${CMAKE_CURRENT_BINARY_DIR}/Output/leaks/mapper_${_case}" --
                "${OCTREEVOLUME_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestOctreeVolumeMapper.py"
                --case ${_case} --python-dir "${_py_dir}"
                --baselines "${CMAKE_CURRENT_SOURCE_DIR}/Data/Baselines"
                --out "${CMAKE_CURRENT_BINARY_DIR}/Output/leaks/mapper_${_case}")
      list(APPEND _leak_tests TestLeaks.mapper_${_case})
    endforeach ()
    add_test(NAME TestLeaks.representation_modes
      COMMAND ${_check_leaks} --log-dir "${CMAKE_CURRENT_BINARY_DIR}/Output/leaks/representation_modes" --
              "${OCTREEVOLUME_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestRepresentation.py"
              "$<TARGET_FILE:OctreeVolume>" modes "${CMAKE_CURRENT_SOURCE_DIR}/Data/Baselines"
              "${CMAKE_CURRENT_BINARY_DIR}/Output/leaks/representation_modes")
    add_test(NAME TestLeaks.representation_bad_input
      COMMAND ${_check_leaks} --log-dir "${CMAKE_CURRENT_BINARY_DIR}/Output/leaks/representation_bad_input" --
              "${OCTREEVOLUME_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestBadInputRepresentation.py"
              "$<TARGET_FILE:OctreeVolume>" components5
              "${CMAKE_CURRENT_BINARY_DIR}/Output/leaks/representation_bad_input")
    set_tests_properties(TestLeaks.bad_input ${_leak_tests} TestLeaks.representation_modes
      TestLeaks.representation_bad_input PROPERTIES LABELS "stress;leaks" TIMEOUT 600)
  endif ()
endif ()

if (OCTREEVOLUME_WITH_PARAVIEW)
  # The paraview GUI itself (under Xvfb) runs a script that switches a dataset to "Octree
  # Volume" and checks the saved screenshot.
  find_program(OCTREEVOLUME_PARAVIEW paraview REQUIRED)
  add_test(NAME TestGUI
    COMMAND "${OCTREEVOLUME_PARAVIEW}" --dr
            "--script=${CMAKE_CURRENT_SOURCE_DIR}/Python/TestGUI.py" --exit)
  set_tests_properties(TestGUI PROPERTIES LABELS paraview TIMEOUT 300
    ENVIRONMENT "OCTREEVOLUME_TEST_DIR=${CMAKE_CURRENT_SOURCE_DIR}/Python;OCTREEVOLUME_PLUGIN=$<TARGET_FILE:OctreeVolume>;OCTREEVOLUME_GUI_OUT=${CMAKE_CURRENT_BINARY_DIR}/Output/gui.png")
endif ()

if (OCTREEVOLUME_WITH_PARAVIEW)
  # Loading without LoadPlugin(): PV_PLUGIN_PATH (auto-loads in pvpython/pvbatch/pvserver) and
  # the GUI's --plugins= with --plugin-search-paths=.
  set(_plugin_dir "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/${PARAVIEW_PLUGIN_SUBDIR}/OctreeVolume")
  add_test(NAME TestPluginPath
    COMMAND "${OCTREEVOLUME_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestPluginLoaded.py")
  set_tests_properties(TestPluginPath PROPERTIES LABELS paraview TIMEOUT 120
    ENVIRONMENT "PV_PLUGIN_PATH=${_plugin_dir}")
  add_test(NAME TestGUIPluginsOption
    COMMAND "${OCTREEVOLUME_PARAVIEW}" "--plugin-search-paths=${_plugin_dir}" --plugins=OctreeVolume
            --dr "--script=${CMAKE_CURRENT_SOURCE_DIR}/Python/TestPluginLoaded.py")
  set_tests_properties(TestGUIPluginsOption PROPERTIES LABELS paraview TIMEOUT 120)
  # The Plugin Manager's Auto Load box, across two GUI sessions sharing fresh settings.
  add_test(NAME TestPluginManagerAutoLoad
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/Scripts/test-autoload.sh" "$<TARGET_FILE:OctreeVolume>"
            "${PROJECT_SOURCE_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/Output/autoload")
  set_tests_properties(TestPluginManagerAutoLoad PROPERTIES LABELS paraview TIMEOUT 300)
endif ()

# Sources follow .clang-format (ParaView's style).
find_program(OCTREEVOLUME_CLANG_FORMAT NAMES clang-format clang-format-14)
if (OCTREEVOLUME_CLANG_FORMAT)
  file(GLOB_RECURSE _ov_sources
    "${PROJECT_SOURCE_DIR}/Rendering/*.h" "${PROJECT_SOURCE_DIR}/Rendering/*.cxx"
    "${PROJECT_SOURCE_DIR}/Filters/*.h" "${PROJECT_SOURCE_DIR}/Filters/*.cxx"
    "${PROJECT_SOURCE_DIR}/Plugin/*.h" "${PROJECT_SOURCE_DIR}/Plugin/*.cxx"
    "${PROJECT_SOURCE_DIR}/Testing/*.h" "${PROJECT_SOURCE_DIR}/Testing/*.cxx")
  add_test(NAME TestClangFormat
    COMMAND "${OCTREEVOLUME_CLANG_FORMAT}" --dry-run --Werror ${_ov_sources})
  set_tests_properties(TestClangFormat PROPERTIES LABELS style)
endif ()

if (OCTREEVOLUME_WITH_PARAVIEW)
  # Replication groups: ParaView's rank visibility sort with identical (snapped) boxes, and
  # pvbatch --symmetric on 1, 3 and 4 ranks in every G x K layout (images and work counters).
  add_executable(TestVisibilitySort Rendering/TestVisibilitySort.cxx)
  target_link_libraries(TestVisibilitySort PRIVATE OctreeVolume::Rendering ParaView::RemotingViews)
  add_test(NAME TestVisibilitySort COMMAND TestVisibilitySort)
  set_tests_properties(TestVisibilitySort PROPERTIES LABELS paraview TIMEOUT 60)
  add_test(NAME TestReplicationGroups
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/Scripts/test-replication.sh"
            "$<TARGET_FILE:OctreeVolume>" "${PROJECT_SOURCE_DIR}"
            "${CMAKE_CURRENT_BINARY_DIR}/Output/replication")
  set_tests_properties(TestReplicationGroups PROPERTIES LABELS "paraview;mpi" TIMEOUT 1500)
endif ()
