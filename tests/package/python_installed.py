"""Imports the installed package fleet, as a user's Python would, and checks that it is the
installed one: the package, its VTK module and the libraries they load all come from the
prefix given as the first argument, and the build tree's package folder (under the build
folder, the second argument) is not on sys.path."""
import os
import sys

prefix = os.path.realpath(sys.argv[1])
build = os.path.realpath(sys.argv[2])
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


build_package = os.path.join(build, "python")
check(not any(os.path.realpath(p or ".") == build_package for p in sys.path),
      f"the build tree's package is on sys.path: {sys.path}")

import fleet  # noqa: E402
from fleet import vtkFleetFlyingEdges2D, vtkFleetFlyingEdges3D, vtkFleetLowResInteraction  # noqa: E402
from vtkmodules.vtkImagingCore import vtkRTAnalyticSource  # noqa: E402

check(os.path.realpath(fleet.__file__).startswith(prefix), f"fleet from {fleet.__file__}")
src = vtkRTAnalyticSource()
src.SetWholeExtent(-10, 10, -10, 10, -10, 10)
filters = {}
for cls in (vtkFleetFlyingEdges3D, vtkFleetFlyingEdges2D):
    f = filters[cls] = cls()
    if cls is vtkFleetFlyingEdges2D:
        src2 = vtkRTAnalyticSource()
        src2.SetWholeExtent(-10, 10, -10, 10, 0, 0)
        f.SetInputConnection(src2.GetOutputPort())
    else:
        f.SetInputConnection(src.GetOutputPort())
    f.SetValue(0, 150.0)
    f.Update()
    check(f.GetOutput().GetNumberOfCells() > 0, f"{cls.__name__} gives cells")
helper = vtkFleetLowResInteraction()
helper.SetFilter(filters[vtkFleetFlyingEdges3D])
helper.StartInteraction()
check(filters[vtkFleetFlyingEdges3D].GetSampleRate() == (4, 4, 4), "vtkFleetLowResInteraction")
if hasattr(fleet, "marching_cubes"):
    import numpy as np

    z, y, x = np.mgrid[-8:8:24j, -8:8:24j, -8:8:24j]
    verts, faces, normals, values = fleet.marching_cubes(np.sqrt(x * x + y * y + z * z), 5.0)
    check(len(faces) > 100, f"fleet.marching_cubes gives {len(faces)} faces")

with open("/proc/self/maps") as maps:
    libs = {line.split()[-1] for line in maps if "libfleet" in line or "vtkFleetFilters" in line}
check(libs, "no Fleet library loaded")
for lib in sorted(libs):
    check(os.path.realpath(lib).startswith(prefix), f"{lib} is not the installed one")
print("fleet", fleet.__version__, "from", fleet.__file__, "libraries:", len(libs), "-",
      "ok" if not failures else f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0)
