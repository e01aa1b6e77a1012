# OctreeVolume: a ParaView plugin that ray casts volumes on the CPU, skipping empty space with an
# octree. The kernel (Rendering/Core) is plain C++17 and builds without VTK.
#
# This file is read in three situations:
#
#   1. Standalone top level: `cmake -S . -B build` against an installed ParaView SDK (or with
#      OCTREEVOLUME_CORE_ONLY=ON, against nothing but OpenMP and GTest).
#   2. Standalone plugin pass: (1) re-enters this file through paraview_plugin_build(), see below.
#   3. In-tree: this folder dropped into a ParaView source tree's Plugins/, where ParaView's own
#      paraview_plugin_build() adds it.
#
# In (2) and (3) this folder is not the top of the build; all that is left to do is the plugin.

cmake_minimum_required(VERSION 3.16...3.25)

# Reported by the plugin; kept here because the plugin pass runs without our project() in (3).
set(OCTREEVOLUME_VERSION "0.1.0")

# ---------------------------------------------------------------------------------------------
# Plugin pass, (2) and (3).
#
# How it is told apart from (1): in (3) the top-level source directory is ParaView's, not this
# one. In (2) it is this one again (CMake resets CMAKE_SOURCE_DIR in every directory), so the
# standalone branch below marks the re-entry with _octreevolume_plugin_pass, a variable local to
# the function that re-enters.
if (_octreevolume_plugin_pass OR NOT CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  if (NOT COMMAND paraview_add_plugin)
    message(FATAL_ERROR
      "OctreeVolume is a ParaView plugin: build it on its own, or place it in a ParaView source "
      "tree's Plugins/ folder. Plain add_subdirectory() from another project is not supported.")
  endif ()

  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)

  # In (2) the top level already added the kernel (its tests need it even without ParaView).
  # In (3) nobody did: add it here, before vtk_module_build() links OctreeVolume::Rendering to it.
  if (NOT TARGET OctreeVolumeCore)
    find_package(OpenMP REQUIRED)
    add_subdirectory(Rendering/Core)
  endif ()

  # GUI only: colour on switching to "Octree Volume", as ParaView does for "Volume".
  set(_octreevolume_ui_interfaces)
  set(_octreevolume_ui_sources)
  if (PARAVIEW_USE_QT)
    find_package(Qt5 REQUIRED COMPONENTS Core Widgets)
    set(CMAKE_AUTOMOC ON)
    paraview_plugin_add_auto_start(
      CLASS_NAME pqOctreeVolumeAutoColor
      INTERFACES _octreevolume_ui_interfaces
      SOURCES _octreevolume_ui_sources)
    # Properties panel: shows for "Octree Volume" the volume properties it draws, hides the rest.
    paraview_plugin_add_auto_start(
      CLASS_NAME pqOctreeVolumePanelHints
      INTERFACES _octreevolume_ui_panel_interfaces
      SOURCES _octreevolume_ui_panel_sources)
    list(APPEND _octreevolume_ui_interfaces ${_octreevolume_ui_panel_interfaces})
    list(APPEND _octreevolume_ui_sources
      ${_octreevolume_ui_panel_sources}
      Plugin/pqOctreeVolumeAutoColor.h
      Plugin/pqOctreeVolumeAutoColor.cxx
      Plugin/pqOctreeVolumePanelHints.h
      Plugin/pqOctreeVolumePanelHints.cxx)
  endif ()

  paraview_add_plugin(OctreeVolume
    VERSION "${OCTREEVOLUME_VERSION}"
    UI_INTERFACES ${_octreevolume_ui_interfaces}
    SOURCES ${_octreevolume_ui_sources}
    # Rendering/Mapper: the VTK mapper, plain VTK (no ParaView); Rendering/ParaView: the
    # representation and its replication-group policy; Filters: data preparation.
    MODULES
      OctreeVolume::Rendering
      OctreeVolume::RenderingParaView
      OctreeVolume::Filters
    MODULE_FILES
      "${CMAKE_CURRENT_SOURCE_DIR}/Rendering/Mapper/vtk.module"
      "${CMAKE_CURRENT_SOURCE_DIR}/Rendering/ParaView/vtk.module"
      "${CMAKE_CURRENT_SOURCE_DIR}/Filters/vtk.module"
    SERVER_MANAGER_XML
      Plugin/OctreeVolume.xml
    # The help generator fails on an XML without documented proxies ("No matching files given
    # without a table of contents"). Switch this on with the first proxy that has <Documentation>.
    XML_DOCUMENTATION OFF)
  if (PARAVIEW_USE_QT)
    target_link_libraries(OctreeVolume PRIVATE ParaView::pqCore ParaView::RemotingViews Qt5::Core)
    target_include_directories(OctreeVolume PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/Plugin")
  endif ()
  return ()
endif ()

# ---------------------------------------------------------------------------------------------
# Standalone top level, (1).

project(OctreeVolume
  VERSION "${OCTREEVOLUME_VERSION}"
  LANGUAGES C CXX) # C: VTK's HDF5 lookup inside find_package(ParaView) compiles a C test.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

# A ray caster is only as useful as it is fast: optimise unless told otherwise.
if (NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif ()

option(OCTREEVOLUME_CORE_ONLY
  "Build only the VTK-free kernel and its tests; ParaView is not searched for." OFF)

include(CTest) # defines BUILD_TESTING (ON by default) and calls enable_testing()
if (BUILD_TESTING)
  find_package(GTest REQUIRED) # Debian: libgtest-dev; provides GTest::gtest, GTest::gtest_main
  include(GoogleTest)          # gtest_discover_tests(), used by Testing/
endif ()

find_package(OpenMP REQUIRED)

# Added here, once, for both modes: the kernel tests must build without ParaView, and the plugin
# pass below finds the target already defined and links it.
add_subdirectory(Rendering/Core)

if (OCTREEVOLUME_CORE_ONLY)
  set(OCTREEVOLUME_WITH_PARAVIEW OFF)
else ()
  set(OCTREEVOLUME_WITH_PARAVIEW ON)

  # The plugin and its modules are shared or static after BUILD_SHARED_LIBS, and CMake's default
  # is static: that gives OctreeVolume.a, which an installed (shared) ParaView cannot load. Shared
  # modules also keep the kernel, a static archive linked PRIVATE, out of their link interface.
  # Set here, after the kernel was added, and as a normal variable, so it overrides any cache entry
  # and never reaches the kernel (which names its library type itself anyway).
  set(BUILD_SHARED_LIBS ON)

  find_package(ParaView REQUIRED)
  include(GNUInstallDirs)

  paraview_plugin_scan(
    PLUGIN_FILES            "${CMAKE_CURRENT_SOURCE_DIR}/paraview.plugin"
    PROVIDES_PLUGINS        octreevolume_plugins
    ENABLE_BY_DEFAULT       ON
    HIDE_PLUGINS_FROM_CACHE ON)

  # paraview_plugin_build() add_subdirectory()s the folder holding paraview.plugin, with source
  # and binary paths relative to CMAKE_SOURCE_DIR. Here that folder is this one, which would reuse
  # <build> itself as binary dir, and CMake refuses. Inside this function only, the relative base
  # moves one folder up, so the plugin pass gets <build>/<name of this folder>/ as binary dir, and
  # the guard sends that pass to the plugin branch at the top of this file. CMake gives the new
  # directory the real CMAKE_SOURCE_DIR again, so vtk_module_build() there is unaffected.
  function (octreevolume_build_plugin)
    set(_octreevolume_plugin_pass TRUE)
    get_filename_component(CMAKE_SOURCE_DIR "${CMAKE_SOURCE_DIR}" DIRECTORY)

    # Installed layout as Debian's own plugins:
    # <prefix>/<libdir>/paraview-5.11/plugins/OctreeVolume/OctreeVolume.so, which ParaView's
    # executables search relative to themselves. GNUInstallDirs picks lib/x86_64-linux-gnu only
    # for CMAKE_INSTALL_PREFIX=/usr; with other prefixes, point PV_PLUGIN_PATH at the folder.
    paraview_plugin_build(
      RUNTIME_DESTINATION  "${CMAKE_INSTALL_BINDIR}"
      LIBRARY_DESTINATION  "${CMAKE_INSTALL_LIBDIR}"
      LIBRARY_SUBDIRECTORY "${PARAVIEW_PLUGIN_SUBDIR}"
      PLUGINS_FILE_NAME    "OctreeVolume.plugins.xml"
      # Nothing builds against the plugin's modules; keep their headers out of <prefix>/include
      # (Debian's own plugins install none either).
      INSTALL_HEADERS      OFF
      PLUGINS              ${octreevolume_plugins})

    # paraview_add_plugin() wraps the modules for the server manager only. Python wrapping makes
    # `from octreevolume.OctreeVolumeRendering import vtkOctreeVolumeMapper` (and
    # octreevolume.OctreeVolumeRenderingParaView for the representation) work in pvpython
    # (and python3) with <libdir>/paraview-5.11/plugins/OctreeVolume/python on PYTHONPATH, the
    # same folder in the build tree and in the installed tree, beside the plugin.
    if (PARAVIEW_USE_PYTHON)
      vtk_module_wrap_python(
        MODULES             OctreeVolume::Rendering OctreeVolume::RenderingParaView
                            OctreeVolume::Filters
        PYTHON_PACKAGE      "octreevolume"
        MODULE_DESTINATION  "${CMAKE_INSTALL_LIBDIR}/${PARAVIEW_PLUGIN_SUBDIR}/OctreeVolume/python"
        LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
        INSTALL_HEADERS     OFF
        BUILD_STATIC        OFF
        TARGET              OctreeVolume::pythonmodules)
      # The module sits two folders below the plugin's own libraries (python/octreevolume/).
      set_property(TARGET OctreeVolumeRenderingPython OctreeVolumeRenderingParaViewPython
                          OctreeVolumeFiltersPython
        PROPERTY INSTALL_RPATH "\$ORIGIN/../..")
    endif ()
  endfunction ()
  octreevolume_build_plugin()
endif ()

# Unit tests of the kernel; with OCTREEVOLUME_WITH_PARAVIEW also the place for tests that need the
# plugin. (Tests of a VTK module with vtk_add_test_* go in <module>/Testing/ instead, which
# vtk_module_build() adds with the testing context those macros need.)
if (BUILD_TESTING)
  add_subdirectory(Testing)
endif ()
