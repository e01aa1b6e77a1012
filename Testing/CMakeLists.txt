# Tests and benchmarks, by layer:
#   kernel          Core/ (GoogleTest), Reference/ (accuracy), Stress/, Fuzz/ inputs, Benchmarks/:
#                   only GoogleTest and the core library, so they also build with
#                   OCTREEVOLUME_CORE_ONLY (no ParaView). Labels core, accuracy, stress, benchmark.
#   mapper          Mapper/: vtkOctreeVolumeMapper in plain VTK render windows. Label mapper.
#   representation  Representation/: "Octree Volume" in pvpython, the replication layout, plugin
#                   loading and installation. Label paraview.
#   MPI             MPI/: pvbatch under mpirun, pvserver with a pvpython client. Label mpi.
#   GUI             GUI/: the paraview executable itself. Label gui (and paraview).
# Python/ovtest.py is the one helper every Python test imports (scenes, windows, comparisons).
#
# ---------------------------------------------------------------------------------------------
# Kernel layer.
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(ovCoreTests
  Core/TestCellIterator.cxx
  Core/TestIndependentComponents.cxx
  Core/TestLayers.cxx
  Core/TestMultiComponent.cxx
  Core/TestOctree.cxx
  Core/TestRenderer.cxx
  Core/TestRendererGolden.cxx
  Core/TestRendererOptions.cxx
  Core/TestTransfer2D.cxx)
target_include_directories(ovCoreTests PRIVATE Core)
target_link_libraries(ovCoreTests PRIVATE OctreeVolumeCore GTest::gtest GTest::gtest_main)
gtest_discover_tests(ovCoreTests
  PROPERTIES LABELS core
  DISCOVERY_TIMEOUT 60)

# The kernel against an independent float64 reference of the emission-absorption integral.
add_executable(ovAccuracyTests Reference/TestAccuracy.cxx Reference/TestPreIntegration.cxx
  Reference/TestPreIntegratedRendering.cxx Reference/TestShortenedSteps.cxx)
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

# Sources follow .clang-format (ParaView's style).
find_program(OCTREEVOLUME_CLANG_FORMAT NAMES clang-format clang-format-14)
if (NOT OCTREEVOLUME_CLANG_FORMAT AND OCTREEVOLUME_WITH_PARAVIEW)
  # The full test build (Testing/Scripts/test.sh) must not lose the style check silently.
  message(FATAL_ERROR "clang-format not found: install clang-format")
endif ()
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


if (NOT OCTREEVOLUME_WITH_PARAVIEW)
  return ()
endif ()

# ---------------------------------------------------------------------------------------------
# With ParaView: what every layer above the kernel shares.
find_program(OCTREEVOLUME_PVPYTHON pvpython REQUIRED)
find_program(OCTREEVOLUME_PARAVIEW paraview REQUIRED)
set(OCTREEVOLUME_PLUGIN "$<TARGET_FILE:OctreeVolume>")
set(OCTREEVOLUME_PLUGIN_DIR
  "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/${PARAVIEW_PLUGIN_SUBDIR}/OctreeVolume")
set(OCTREEVOLUME_PYTHON_DIR "${OCTREEVOLUME_PLUGIN_DIR}/python") # the wrapped modules
set(OCTREEVOLUME_BASELINES "${CMAKE_CURRENT_SOURCE_DIR}/Data/Baselines")
set(OCTREEVOLUME_TEST_OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/Output")

# What VTK's OpenGL error checks log (Debian's VTK is built without NDEBUG, so vtkOpenGLState
# checks after every call and vtkOpenGLCheckErrorMacro is live), and what Mesa prints for every
# GL error with MESA_DEBUG=1, ours included (this plugin is built with NDEBUG).
# Testing/Mapper/TestOpenGLErrorCheck.cmake proves that a deliberate error matches.
set(OCTREEVOLUME_GL_ERROR_REGEX "OpenGL errors detected" "Mesa: User error")

# The leak check (Testing/Scripts/check-leaks.py preloads LeakSanitizer into pvpython and fails
# on leaks allocated by our libraries): ${OCTREEVOLUME_CHECK_LEAKS} --log-dir DIR -- COMMAND...
# Required, not optional: a machine without it would silently drop the leak tests.
find_program(OCTREEVOLUME_PYTHON3 python3 REQUIRED)
set(_lsan "/usr/lib/x86_64-linux-gnu/liblsan.so.0")
if (NOT EXISTS "${_lsan}")
  message(FATAL_ERROR "${_lsan} not found: install liblsan0 (Testing/Scripts/install-dependencies.sh)")
endif ()
set(OCTREEVOLUME_CHECK_LEAKS "${OCTREEVOLUME_PYTHON3}"
  "${CMAKE_CURRENT_SOURCE_DIR}/Scripts/check-leaks.py" --lsan "${_lsan}" --timeout 500)

# octreevolume_rendering_test(<test>...): the tests fail on any OpenGL error logged.
function (octreevolume_rendering_test)
  foreach (_test IN LISTS ARGN)
    set_property(TEST "${_test}" APPEND PROPERTY FAIL_REGULAR_EXPRESSION ${OCTREEVOLUME_GL_ERROR_REGEX})
    set_property(TEST "${_test}" APPEND PROPERTY ENVIRONMENT "MESA_DEBUG=1")
  endforeach ()
endfunction ()

# The benchmark against VTK's mappers and the float64 reference, quick mode (small sizes):
# timings unchecked, but it fails on a blank image, an error beyond sanity (RMSE > 20/255) or an
# unconverged reference. Full run: Testing/Scripts/benchmark.sh.
add_test(NAME BenchmarkQuick
  COMMAND "${OCTREEVOLUME_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/Benchmarks/benchmark.py" --quick
          --python-dir "${OCTREEVOLUME_PYTHON_DIR}"
          --bin-dir "$<TARGET_FILE_DIR:ovReferenceRender>"
          --out "${OCTREEVOLUME_TEST_OUTPUT}/benchmark-quick")
set_tests_properties(BenchmarkQuick PROPERTIES LABELS benchmark TIMEOUT 300)
octreevolume_rendering_test(BenchmarkQuick)

# The mapper's latency examples, quick modes (timings unchecked): the stages of a first frame, an
# ordinary frame and transfer-function edits; edit-to-frame latency with VoxelsModified(); the
# cost of multiblock input.
foreach (_example IN ITEMS mapper_latency edit_latency multiblock_cost)
  add_test(NAME ${_example}_quick
    COMMAND "${OCTREEVOLUME_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/Benchmarks/${_example}.py"
            --quick --python-dir "${OCTREEVOLUME_PYTHON_DIR}")
  set_tests_properties(${_example}_quick PROPERTIES LABELS benchmark TIMEOUT 120)
  octreevolume_rendering_test(${_example}_quick)
endforeach ()

# Adaptive steps of "Octree Volume" in ParaView on a dense field, quick mode (pvpython, one rank;
# timings unchecked): fails unless AdaptiveSteps takes the piece steps, fewer samples than fixed
# steps and the plain mapper's image. Full run: pvbatch --symmetric Benchmarks/piece_steps.py.
add_test(NAME piece_steps_quick
  COMMAND "${OCTREEVOLUME_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/Benchmarks/piece_steps.py"
          "${OCTREEVOLUME_PLUGIN}" --quick --out "${OCTREEVOLUME_TEST_OUTPUT}/piece-steps-quick")
set_tests_properties(piece_steps_quick PROPERTIES LABELS benchmark TIMEOUT 120)
octreevolume_rendering_test(piece_steps_quick)

add_subdirectory(Mapper)
add_subdirectory(Representation)
add_subdirectory(MPI)
add_subdirectory(GUI)
