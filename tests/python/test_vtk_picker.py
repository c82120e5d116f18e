"""vtkFleetSurfacePicker from Python: a vtkPicker that picks a vtkFleetFlyingEdges3D's surface
by a plain ray, checked against a brute-force ray-triangle intersection over the filter's output
(numpy-free, VTK's own vtkTriangle.IntersectWithLine), and its cell id against that triangle."""
import math
import sys

from vtkmodules.vtkCommonCore import reference
from vtkmodules.vtkCommonDataModel import vtkTriangle
from vtkmodules.vtkImagingCore import vtkRTAnalyticSource
from vtkmodules.vtkRenderingCore import vtkPicker

from fleet import vtkFleetFlyingEdges3D, vtkFleetSurfacePicker

src = vtkRTAnalyticSource()
src.SetWholeExtent(-12, 12, -10, 10, -8, 9)
src.Update()
f = vtkFleetFlyingEdges3D()
f.SetInputConnection(src.GetOutputPort())
f.SetValue(0, 157.09)
f.Update()
out = f.GetOutput()

p = vtkFleetSurfacePicker()
assert isinstance(p, vtkPicker)
p.SetSurfaceFilter(f)


def brute(origin, direction):
    """The nearest t along origin + t * direction over every output triangle, or None."""
    far = [origin[a] + 100.0 * direction[a] for a in range(3)]
    best = None
    tri = vtkTriangle()
    for c in range(out.GetNumberOfCells()):
        ids = out.GetCell(c).GetPointIds()
        pts = [out.GetPoint(ids.GetId(q)) for q in range(3)]
        t, x, pc, sub = reference(0.0), [0.0] * 3, [0.0] * 3, reference(0)
        # vtkTriangle.IntersectWithLine takes the triangle's own points.
        tri.GetPoints().SetNumberOfPoints(3)
        for q in range(3):
            tri.GetPoints().SetPoint(q, pts[q])
        if tri.IntersectWithLine(origin, far, 0.0, t, x, pc, sub):
            if best is None or t * 100.0 < best[0]:
                best = (float(t) * 100.0, c)
    return best


failures = 0
hits = 0
rays = [((-30.0, 0.3, 0.2), (1.0, 0.0, 0.0)), ((0.1, -25.0, 0.4), (0.0, 1.0, 0.1)),
        ((5.0, 5.0, -20.0), (-0.2, -0.1, 1.0)), ((0.0, 0.0, 0.0), (0.3, 0.4, 0.5)),
        ((-30.0, 30.0, 0.0), (-1.0, 0.0, 0.0))]  # the last misses
for origin, direction in rays:
    n = math.sqrt(sum(d * d for d in direction))
    unit = [d / n for d in direction]
    ref = brute(origin, unit)
    hit = p.Pick3DRay(origin, direction)
    if (ref is None) != (hit == 0):
        print("mismatch", origin, direction, ref, hit)
        failures += 1
        continue
    if ref is None:
        continue
    hits += 1
    pos = p.GetPickPosition()
    expect = [origin[a] + ref[0] * unit[a] for a in range(3)]
    if max(abs(pos[a] - expect[a]) for a in range(3)) > 1e-4:
        print("position", pos, expect)
        failures += 1
    if abs(p.GetPickDistance() - ref[0]) > 1e-4 or p.GetPickedValue() != 157.09:
        print("distance or value", p.GetPickDistance(), ref[0], p.GetPickedValue())
        failures += 1
    if p.GetCellId() != ref[1]:
        print("cell id", p.GetCellId(), ref[1])
        failures += 1
    nrm = p.GetPickNormal()
    if abs(sum(c * c for c in nrm) - 1.0) > 1e-9:
        print("normal", nrm)
        failures += 1

if hits != 4:
    print("expected 4 hits, got", hits)
    failures += 1
if failures:
    sys.exit(1)
print("vtkFleetSurfacePicker - ok")
