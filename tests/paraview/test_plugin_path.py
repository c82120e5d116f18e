"""PV_PLUGIN_PATH, as the README tells ParaView users: ParaView loads Fleet's plugin at start-up.

usage: PV_PLUGIN_PATH=<plugin folder> pvpython test_plugin_path.py PARAVIEW_PYTHONPATH
"""
import sys

sys.path.insert(0, sys.argv[1])  # python3-paraview's package first, before Debian's VTK 9.1

from paraview import simple as pv  # noqa: E402

offered = [name for name in ("FleetIsosurface", "FleetContourLines", "FleetLabelSurfaces",
                             "FleetLabelContours", "FleetSlice") if hasattr(pv, name)]
print("offered at start-up:", offered)
sys.exit(0 if len(offered) == 5 else 1)
