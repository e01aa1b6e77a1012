# Runs TestOpenGLErrorCheck.py (one deliberate GL error) and fails unless its output matches one
# of the patterns in REGEX (OCTREEVOLUME_GL_ERROR_REGEX, the list every rendering test fails on).
# Usage: cmake -DPVPYTHON=... -DSCRIPT=... -DPATTERNS=<file setting REGEX> -P TestOpenGLErrorCheck.cmake
include("${PATTERNS}")
execute_process(
  COMMAND "${PVPYTHON}" "${SCRIPT}"
  OUTPUT_VARIABLE _out
  ERROR_VARIABLE _out
  RESULT_VARIABLE _rc)
# Shown with the patterns defused, so that a search of CTest's log for OpenGL errors (as the
# checklist before a stop does) finds only real ones.
string(REPLACE "OpenGL errors detected" "OpenGL errors (deliberate) detected" _shown "${_out}")
string(REPLACE "Mesa: User error" "Mesa: (deliberate) User error" _shown "${_shown}")
message("${_shown}")
if (NOT _rc EQUAL 0)
  message(FATAL_ERROR "the script failed (${_rc})")
endif ()
set(_seen 0)
foreach (_pattern IN LISTS REGEX)
  if (_out MATCHES "${_pattern}")
    math(EXPR _index "${_seen} + 1")
    message("pattern ${_index} of the list matched")
    math(EXPR _seen "${_seen} + 1")
  endif ()
endforeach ()
list(LENGTH REGEX _patterns)
# Both sources must see it: VTK's own check and Mesa's.
if (NOT _seen EQUAL _patterns)
  message(FATAL_ERROR
    "a deliberate OpenGL error matched ${_seen} of the ${_patterns} patterns: the "
    "rendering tests' OpenGL error check would miss errors")
endif ()
