# GUI layer: the paraview executable itself, under Xvfb.

# A script inside the GUI switches a dataset to "Octree Volume" and checks the screenshot.
add_test(NAME TestGUI
  COMMAND "${OCTREEVOLUME_PARAVIEW}" --dr "--script=${CMAKE_CURRENT_SOURCE_DIR}/TestGUI.py" --exit)
set_tests_properties(TestGUI PROPERTIES LABELS "paraview;gui" TIMEOUT 300
  ENVIRONMENT "OCTREEVOLUME_TEST_DIR=${PROJECT_SOURCE_DIR}/Testing/Python;OCTREEVOLUME_PLUGIN=${OCTREEVOLUME_PLUGIN};OCTREEVOLUME_GUI_OUT=${OCTREEVOLUME_TEST_OUTPUT}/gui.png")

# Loading without LoadPlugin(): --plugins= with --plugin-search-paths=.
add_test(NAME TestGUIPluginsOption
  COMMAND "${OCTREEVOLUME_PARAVIEW}" "--plugin-search-paths=${OCTREEVOLUME_PLUGIN_DIR}"
          --plugins=OctreeVolume --dr
          "--script=${PROJECT_SOURCE_DIR}/Testing/Representation/TestPluginLoaded.py")
set_tests_properties(TestGUIPluginsOption PROPERTIES LABELS "paraview;gui" TIMEOUT 120)

# The Plugin Manager's Auto Load box, across two GUI sessions sharing fresh settings.
add_test(NAME TestPluginManagerAutoLoad
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/test-autoload.sh" "${OCTREEVOLUME_PLUGIN}"
          "${PROJECT_SOURCE_DIR}" "${OCTREEVOLUME_TEST_OUTPUT}/autoload")
set_tests_properties(TestPluginManagerAutoLoad PROPERTIES LABELS "paraview;gui" TIMEOUT 300)

# The Properties panel (Plugin/pqOctreeVolumePanelHints): the set-up script shows a Wavelet, the
# recorded-events file switches the Representation combo box between "Octree Volume" and "Volume"
# and checks which property widgets are visible; paraview exits 1 on the first wrong one.
# DASHBOARD_TEST_FROM_CTEST: no "Are you sure?" box when switching to "Volume" (as ParaView's tests).
add_test(NAME TestGUIPanel
  COMMAND "${OCTREEVOLUME_PARAVIEW}" --dr "--script=${CMAKE_CURRENT_SOURCE_DIR}/TestGUIPanel.py"
          "--test-script=${CMAKE_CURRENT_SOURCE_DIR}/TestGUIPanel.xml" --exit)
set_tests_properties(TestGUIPanel PROPERTIES LABELS "paraview;gui" TIMEOUT 120
  ENVIRONMENT "OCTREEVOLUME_PLUGIN=${OCTREEVOLUME_PLUGIN};DASHBOARD_TEST_FROM_CTEST=1")

# Data parity in the GUI: TestParity.py's cases and TestMultiblock.py ("Octree Volume" against
# "Volume", same data and view) run by the paraview executable itself, in its Qt render views
# (TestGUIParity.py). They pass on the script's last line (an error in a --script leaves
# paraview's exit status 0).
set(_representation "${PROJECT_SOURCE_DIR}/Testing/Representation")
set(_gui_runs)
foreach (_case IN ITEMS vector_magnitude vector_component rgba_points separate_opacity
    two_components max_intensity transfer2d_gradient transfer2d_array)
  list(APPEND _gui_runs "${_case}@TestParity.py@${OCTREEVOLUME_PLUGIN}|${_case}|${OCTREEVOLUME_TEST_OUTPUT}/gui-parity")
endforeach ()
list(APPEND _gui_runs "multiblock@TestMultiblock.py@${OCTREEVOLUME_PLUGIN}|${OCTREEVOLUME_TEST_OUTPUT}/gui-multiblock")
foreach (_run IN LISTS _gui_runs)
  string(REPLACE "@" ";" _parts "${_run}")
  list(GET _parts 0 _name)
  list(GET _parts 1 _script)
  list(GET _parts 2 _args)
  add_test(NAME TestGUIParity.${_name}
    COMMAND "${OCTREEVOLUME_PARAVIEW}" --dr "--script=${CMAKE_CURRENT_SOURCE_DIR}/TestGUIParity.py"
            --exit)
  set_tests_properties(TestGUIParity.${_name} PROPERTIES LABELS "paraview;gui" TIMEOUT 300
    PASS_REGULAR_EXPRESSION "GUI test: ok"
    ENVIRONMENT "OCTREEVOLUME_GUI_SCRIPT=${_representation}/${_script};OCTREEVOLUME_GUI_ARGS=${_args};DASHBOARD_TEST_FROM_CTEST=1")
  octreevolume_rendering_test(TestGUIParity.${_name})
endforeach ()

octreevolume_rendering_test(TestGUI TestGUIPluginsOption TestPluginManagerAutoLoad TestGUIPanel)
