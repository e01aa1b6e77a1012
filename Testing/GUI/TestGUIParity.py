"""Run inside the ParaView GUI: paraview --dr --script=TestGUIParity.py --exit (under Xvfb).

Runs one of the pvpython image tests of Testing/Representation (TestParity.py's data-parity
cases, TestMultiblock.py: "Octree Volume" against "Volume" on the same data, view, colour map
and opacity) inside the GUI process itself: its Qt render views' OpenGL contexts, the GUI's
behaviours (the plugin's colouring on switching representation) and its layout. --script passes
no arguments and defines no __file__, so the script and its arguments come from the
environment: OCTREEVOLUME_GUI_SCRIPT (its path) and OCTREEVOLUME_GUI_ARGS (its arguments,
separated by '|'). The script's output goes to stderr (print() output is lost with os._exit),
ending in "GUI test: ok" only when every check holds: the test passes on that line (an error in
a --script does not change paraview's exit status).
"""
import io
import os
import sys
import traceback


def main():
    """Runs the script; returns the exit status. A function, so that the names a
    ProgrammableFilter's script defines in the GUI's __main__ (math's log, ...) do not replace
    these."""
    log = io.StringIO()
    status = 1
    try:
        script = os.environ["OCTREEVOLUME_GUI_SCRIPT"]
        sys.argv = [script] + os.environ["OCTREEVOLUME_GUI_ARGS"].split("|")
        os.environ["OCTREEVOLUME_IN_GUI"] = "1"  # ovtest.new_view() places views in the layout
        sys.stdout = log
        code = compile(open(script).read(), script, "exec")
        try:
            exec(code, {"__name__": "__main__", "__file__": script})
            status = 0
        except SystemExit as e:
            status = e.code if isinstance(e.code, int) else 1
    except Exception:
        log.write(traceback.format_exc())
        status = 1
    sys.stdout = sys.__stdout__
    os.write(2, ("GUI test %s %s:\n%s%s\n" % (
        os.path.basename(os.environ.get("OCTREEVOLUME_GUI_SCRIPT", "?")),
        os.environ.get("OCTREEVOLUME_GUI_ARGS"), log.getvalue(),
        "GUI test: ok" if status == 0 else "GUI test: FAILED")).encode())
    return status


os._exit(main())
