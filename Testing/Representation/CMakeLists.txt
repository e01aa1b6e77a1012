# Representation layer: "Octree Volume" in pvpython (builtin session), its replication-group
# policy, plugin loading and installation.

# The representation in pvpython: each case its own test.
foreach (_case IN ITEMS modes switching packed bad_state empty unsupported)
  add_test(NAME TestRepresentation.${_case}
    COMMAND "${OCTREEVOLUME_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/TestRepresentation.py"
            "${OCTREEVOLUME_PLUGIN}" ${_case} "${OCTREEVOLUME_BASELINES}"
            "${OCTREEVOLUME_TEST_OUTPUT}/representation")
  set_tests_properties(TestRepresentation.${_case} PROPERTIES LABELS paraview TIMEOUT 300)
  octreevolume_rendering_test(TestRepresentation.${_case})
endforeach ()
# Empty inputs must not even warn.
set_property(TEST TestRepresentation.empty TestRepresentation.modes APPEND PROPERTY
  FAIL_REGULAR_EXPRESSION "ERR\\|" "WARN\\|")

# Data parity with "Volume": each kind of data as "Volume" and as "Octree Volume", image against
# image (TestParity.py).
foreach (_case IN ITEMS vector_magnitude vector_component rgba_points separate_opacity
    two_components max_intensity transfer2d_gradient transfer2d_array)
  add_test(NAME TestParity.${_case}
    COMMAND "${OCTREEVOLUME_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/TestParity.py"
            "${OCTREEVOLUME_PLUGIN}" ${_case} "${OCTREEVOLUME_TEST_OUTPUT}/parity")
  set_tests_properties(TestParity.${_case} PROPERTIES LABELS paraview TIMEOUT 300)
  octreevolume_rendering_test(TestParity.${_case})
endforeach ()

# Shortened steps in ParaView (one rank): AdaptiveSteps takes more samples than fixed steps on a
# sharp opacity peak and draws the plain mapper's shortened-step image (unlit and shaded).
add_test(NAME TestShortenedStepsRepresentation
  COMMAND "${OCTREEVOLUME_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/TestShortenedStepsRepresentation.py"
          "${OCTREEVOLUME_PLUGIN}" "${OCTREEVOLUME_TEST_OUTPUT}/shortened-steps")
set_tests_properties(TestShortenedStepsRepresentation PROPERTIES LABELS paraview TIMEOUT 300)
octreevolume_rendering_test(TestShortenedStepsRepresentation)

# Multiblock input (a .vtm of image blocks) as "Octree Volume" against "Volume" and against the
# uncut volume (TestMultiblock.py).
add_test(NAME TestMultiblockRepresentation
  COMMAND "${OCTREEVOLUME_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/TestMultiblock.py"
          "${OCTREEVOLUME_PLUGIN}" "${OCTREEVOLUME_TEST_OUTPUT}/multiblock")
set_tests_properties(TestMultiblockRepresentation PROPERTIES LABELS paraview TIMEOUT 300)
octreevolume_rendering_test(TestMultiblockRepresentation)

# A plain vtkRenderWindow with vtkOctreeVolumeMapper beside a ParaView view, .vti files shown and
# deleted in turn as "Volume" and "Octree Volume": no OpenGL error, no blank frame.
add_test(NAME TestMixedWindows
  COMMAND "${OCTREEVOLUME_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/TestMixedWindows.py"
          "${OCTREEVOLUME_PLUGIN}" "${OCTREEVOLUME_PYTHON_DIR}"
          "${OCTREEVOLUME_TEST_OUTPUT}/mixed-windows")
set_tests_properties(TestMixedWindows PROPERTIES LABELS "paraview;mapper" TIMEOUT 300)
octreevolume_rendering_test(TestMixedWindows)

# Bad input through the representation: one ParaView error each, the sphere beside it keeps
# rendering, good input brings the volume back.
foreach (_case IN ITEMS string_array components5 zero_extent spacing_zero opacity_no_points
    color_no_points)
  add_test(NAME TestBadInputRepresentation.${_case}
    COMMAND "${OCTREEVOLUME_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/TestBadInputRepresentation.py"
            "${OCTREEVOLUME_PLUGIN}" ${_case} "${OCTREEVOLUME_TEST_OUTPUT}/bad-input")
  set_tests_properties(TestBadInputRepresentation.${_case} PROPERTIES
    LABELS "stress;paraview" TIMEOUT 120)
  octreevolume_rendering_test(TestBadInputRepresentation.${_case})
endforeach ()

# The replication-group policy (vtkOctreeVolumeReplicationLayout), unit by unit.
add_executable(TestReplicationLayout TestReplicationLayout.cxx)
target_link_libraries(TestReplicationLayout PRIVATE
  OctreeVolume::RenderingParaView GTest::gtest GTest::gtest_main)
gtest_discover_tests(TestReplicationLayout
  PROPERTIES LABELS paraview
  DISCOVERY_TIMEOUT 60)
# ParaView's rank visibility sort with identical (snapped) boxes.
add_executable(TestVisibilitySort TestVisibilitySort.cxx)
target_link_libraries(TestVisibilitySort PRIVATE
  OctreeVolume::RenderingParaView ParaView::RemotingViews)
add_test(NAME TestVisibilitySort COMMAND TestVisibilitySort)
set_tests_properties(TestVisibilitySort PROPERTIES LABELS paraview TIMEOUT 60)

# Loading: LoadPlugin(); PV_PLUGIN_PATH (auto-loads in pvpython/pvbatch/pvserver); the installed
# tree (cmake --install into a scratch prefix: the plugin loads, the Python modules import).
add_test(NAME TestLoadPlugin
  COMMAND "${OCTREEVOLUME_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/TestLoadPlugin.py"
          "${OCTREEVOLUME_PLUGIN}")
set_tests_properties(TestLoadPlugin PROPERTIES LABELS paraview TIMEOUT 120)
add_test(NAME TestPluginPath
  COMMAND "${OCTREEVOLUME_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/TestPluginLoaded.py")
set_tests_properties(TestPluginPath PROPERTIES LABELS paraview TIMEOUT 120
  ENVIRONMENT "PV_PLUGIN_PATH=${OCTREEVOLUME_PLUGIN_DIR}")
add_test(NAME TestInstall
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/test-install.sh" "${CMAKE_BINARY_DIR}"
          "${PROJECT_SOURCE_DIR}")
set_tests_properties(TestInstall PROPERTIES LABELS paraview TIMEOUT 300)

# The README's first command (Testing/Scripts/demo.sh) minus install and build: the T1 MRI in
# pvbatch as "Octree Volume" and as "Volume"; --check fails on a blank image, a missing figure,
# or images that disagree.
find_program(OCTREEVOLUME_PVBATCH pvbatch REQUIRED)
add_test(NAME TestDemo
  COMMAND "${OCTREEVOLUME_PVBATCH}" "${PROJECT_SOURCE_DIR}/Testing/Scripts/demo.py"
          --plugin "${OCTREEVOLUME_PLUGIN}" --size 300 240 --frames 2 --check
          --out "${OCTREEVOLUME_TEST_OUTPUT}/demo")
set_tests_properties(TestDemo PROPERTIES LABELS paraview TIMEOUT 300)
octreevolume_rendering_test(TestDemo)

# Leaks of the representation, good and bad input (see Testing/Mapper/CMakeLists.txt).
add_test(NAME TestLeaks.representation_modes
  COMMAND ${OCTREEVOLUME_CHECK_LEAKS} --log-dir "${OCTREEVOLUME_TEST_OUTPUT}/leaks/representation_modes" --
          "${OCTREEVOLUME_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/TestRepresentation.py"
          "${OCTREEVOLUME_PLUGIN}" modes "${OCTREEVOLUME_BASELINES}"
          "${OCTREEVOLUME_TEST_OUTPUT}/leaks/representation_modes")
add_test(NAME TestLeaks.representation_bad_input
  COMMAND ${OCTREEVOLUME_CHECK_LEAKS} --log-dir "${OCTREEVOLUME_TEST_OUTPUT}/leaks/representation_bad_input" --
          "${OCTREEVOLUME_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/TestBadInputRepresentation.py"
          "${OCTREEVOLUME_PLUGIN}" components5
          "${OCTREEVOLUME_TEST_OUTPUT}/leaks/representation_bad_input")
set_tests_properties(TestLeaks.representation_modes TestLeaks.representation_bad_input
  PROPERTIES LABELS "stress;leaks" TIMEOUT 600)
octreevolume_rendering_test(TestLeaks.representation_modes TestLeaks.representation_bad_input)
