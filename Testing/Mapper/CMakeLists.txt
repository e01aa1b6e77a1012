# Mapper layer: vtkOctreeVolumeMapper in plain VTK render windows (pvpython only for its Python).

# vtkOctreeVolumeMapper in VTK render windows: one CTest test per case of the script.
set(_mapper_cases modes input_kinds sphere_inside cropping_clipping views shading anisotropic
  octree_off_identical peers caching depth depth_peeling pack_voxel_colors contexts
  nonempty_cells voxel_edits multicomponent blend_modes independent_components transfer2d)
foreach (_case IN LISTS _mapper_cases)
  add_test(NAME TestOctreeVolumeMapper.${_case}
    COMMAND "${OCTREEVOLUME_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/TestOctreeVolumeMapper.py"
            --case ${_case}
            --python-dir "${OCTREEVOLUME_PYTHON_DIR}"
            --baselines "${OCTREEVOLUME_BASELINES}"
            --out "${OCTREEVOLUME_TEST_OUTPUT}")
  set_tests_properties(TestOctreeVolumeMapper.${_case} PROPERTIES LABELS "mapper" TIMEOUT 300)
  octreevolume_rendering_test(TestOctreeVolumeMapper.${_case})
endforeach ()

# Composite input whose leaves are image data (TestMultiblock.py): a volume split into blocks
# renders like the unsplit one (also its intensity projections), gaps, empty and non-image
# leaves, per-leaf caching, the whole's adaptive steps on the leaves.
foreach (_case IN ITEMS split split_intensity gap_empty_nonimage caching adaptive_steps)
  add_test(NAME TestMultiblock.${_case}
    COMMAND "${OCTREEVOLUME_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/TestMultiblock.py"
            --case ${_case}
            --python-dir "${OCTREEVOLUME_PYTHON_DIR}"
            --out "${OCTREEVOLUME_TEST_OUTPUT}")
  set_tests_properties(TestMultiblock.${_case} PROPERTIES LABELS "mapper" TIMEOUT 120)
  octreevolume_rendering_test(TestMultiblock.${_case})
endforeach ()

# Bad input through the mapper (TestBadInput.py): one clear error each, the volume draws nothing,
# the rest of the renderer keeps rendering, good input brings it back.
set(_bad_input_cases non_image no_scalars string_array components5 zero_extent spacing_negative
  spacing_zero overflow32 alloc_failure opacity_no_points color_no_points nan_camera
  nan_volume_matrix zero_viewport)
foreach (_case IN LISTS _bad_input_cases)
  add_test(NAME TestBadInput.${_case}
    COMMAND "${OCTREEVOLUME_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/TestBadInput.py"
            --case ${_case}
            --python-dir "${OCTREEVOLUME_PYTHON_DIR}")
  set_tests_properties(TestBadInput.${_case} PROPERTIES LABELS "stress;mapper" TIMEOUT 120)
  octreevolume_rendering_test(TestBadInput.${_case})
endforeach ()

# The OpenGL error check itself: a script that provokes one GL error must produce output that
# OCTREEVOLUME_GL_ERROR_REGEX matches, or every rendering test's check would be blind.
# (The patterns reach it in a file: on its command line they would appear in CTest's log.)
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/gl-error-patterns.cmake"
  "set(REGEX \"${OCTREEVOLUME_GL_ERROR_REGEX}\")\n")
add_test(NAME TestOpenGLErrorCheck
  COMMAND "${CMAKE_COMMAND}"
          "-DPVPYTHON=${OCTREEVOLUME_PVPYTHON}"
          "-DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/TestOpenGLErrorCheck.py"
          "-DPATTERNS=${CMAKE_CURRENT_BINARY_DIR}/gl-error-patterns.cmake"
          -P "${CMAKE_CURRENT_SOURCE_DIR}/TestOpenGLErrorCheck.cmake")
set_tests_properties(TestOpenGLErrorCheck PROPERTIES LABELS "mapper" TIMEOUT 120
  ENVIRONMENT "MESA_DEBUG=1")

# A plain VTK application: links the mapper's module and VTK, nothing of ParaView, and renders.
add_executable(TestPlainVTKApplication TestPlainVTKApplication.cxx)
target_link_libraries(TestPlainVTKApplication PRIVATE
  OctreeVolume::Rendering VTK::CommonCore VTK::CommonDataModel VTK::ImagingCore
  VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingVolume)
vtk_module_autoinit(TARGETS TestPlainVTKApplication MODULES VTK::RenderingOpenGL2)
add_test(NAME TestPlainVTKApplication COMMAND TestPlainVTKApplication)
set_tests_properties(TestPlainVTKApplication PROPERTIES LABELS "mapper" TIMEOUT 120)
octreevolume_rendering_test(TestPlainVTKApplication)
# ... and the module itself asks for nothing of ParaView, neither in its vtk.module nor in the
# libraries it links.
find_program(OCTREEVOLUME_READELF readelf)
add_test(NAME TestMapperModuleWithoutParaView
  COMMAND "${CMAKE_COMMAND}"
          "-DMODULE_FILE=${PROJECT_SOURCE_DIR}/Rendering/Mapper/vtk.module"
          "-DLIBRARY=$<TARGET_FILE:OctreeVolume::Rendering>"
          "-DREADELF=${OCTREEVOLUME_READELF}"
          -P "${CMAKE_CURRENT_SOURCE_DIR}/TestMapperModuleWithoutParaView.cmake")
set_tests_properties(TestMapperModuleWithoutParaView PROPERTIES LABELS "mapper;core")

# Leaks under LeakSanitizer (Testing/Scripts/check-leaks.py preloads liblsan into pvpython and
# fails on leaks allocated by our libraries): every bad-input case in one process (all but
# alloc_failure, whose RLIMIT_AS LSan's allocator does not survive) and two mapper cases. Slow
# (full unwinding): labels stress and leaks.
add_test(NAME TestLeaks.bad_input
  COMMAND ${OCTREEVOLUME_CHECK_LEAKS} --log-dir "${OCTREEVOLUME_TEST_OUTPUT}/leaks/bad_input" --
          "${OCTREEVOLUME_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/TestBadInput.py"
          --case all --no-alloc --python-dir "${OCTREEVOLUME_PYTHON_DIR}")
set(_leak_tests TestLeaks.bad_input)
foreach (_case IN ITEMS modes caching)
  add_test(NAME TestLeaks.mapper_${_case}
    COMMAND ${OCTREEVOLUME_CHECK_LEAKS} --log-dir "${OCTREEVOLUME_TEST_OUTPUT}/leaks/mapper_${_case}" --
            "${OCTREEVOLUME_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/TestOctreeVolumeMapper.py"
            --case ${_case} --python-dir "${OCTREEVOLUME_PYTHON_DIR}"
            --baselines "${OCTREEVOLUME_BASELINES}"
            --out "${OCTREEVOLUME_TEST_OUTPUT}/leaks/mapper_${_case}")
  list(APPEND _leak_tests TestLeaks.mapper_${_case})
endforeach ()
set_tests_properties(${_leak_tests} PROPERTIES LABELS "stress;leaks" TIMEOUT 600)
octreevolume_rendering_test(${_leak_tests})
