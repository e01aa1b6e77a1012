# The mapper's module (OctreeVolume::Rendering) must be usable from any VTK application: its
# vtk.module names no ParaView module, and its library needs no ParaView library (the VTK of the
# ParaView SDK is named libvtk*-pv5.11; ParaView's own libraries are libvtkRemoting*, libvtkPV*,
# libvtkpq*, libvtkClientServer*).
# Usage: cmake -DMODULE_FILE=... -DLIBRARY=... [-DREADELF=...] -P TestMapperModuleWithoutParaView.cmake
file(READ "${MODULE_FILE}" _module)
if (_module MATCHES "ParaView::")
  message(FATAL_ERROR "${MODULE_FILE} depends on a ParaView module")
endif ()
if (READELF)
  execute_process(COMMAND "${READELF}" -d "${LIBRARY}" OUTPUT_VARIABLE _dynamic RESULT_VARIABLE _rc)
  if (NOT _rc EQUAL 0)
    message(FATAL_ERROR "readelf failed on ${LIBRARY}")
  endif ()
  string(REGEX MATCHALL "NEEDED[^\n]*" _needed "${_dynamic}")
  message("${LIBRARY} needs:")
  foreach (_line IN LISTS _needed)
    message("  ${_line}")
    if (_line MATCHES "Remoting|libvtkPV|libvtkpq|ClientServer|libpq")
      message(FATAL_ERROR "${LIBRARY} links a ParaView library: ${_line}")
    endif ()
  endforeach ()
endif ()
