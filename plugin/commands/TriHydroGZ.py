#! python 3
# r: numpy
# r: tomli
# r: shapely
"""TriHydroGZ: The GZ curve with GZmax, the downflooding angle and the IS 2008 criteria.

A Rhino 8 Script Editor command of the TriHydro project (TriHydro.rhproj). The work is
in the plugin's library, trihydro_rhino (trihydro_rhino.script is the bootstrap). The
requirement lines name the engine's own dependencies, which PyPI has; the engine itself
is installed from its wheel (plugin/README.md).
"""
import os
import sys

# Run from the editor, the library is the folder next to commands/; published, it ships
# inside the plugin and is found first.
_library = os.path.dirname(os.path.dirname(os.path.abspath(globals().get("__file__", ""))))
if _library not in sys.path:
    sys.path.append(_library)
from trihydro_rhino.script import run  # noqa: E402


def RunCommand(is_interactive=True):
    """Run the command; returns Rhino.Commands.Result."""
    return run("TriHydroGZ")


__rhino_command_result__ = RunCommand(globals().get("__is_interactive__", True))
