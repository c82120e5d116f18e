"""fleet.cut_plane against VTK's vtkFlyingEdgesPlaneCutter, and fleet.pick against a brute-force
ray-triangle intersection over the mesh fleet.contour draws, under plain, anisotropic and mirrored
placements."""
import numpy as np
import pytest
from collections import Counter

from conftest import gyroid, ray_hits, sphere

import fleet


def vtk_plane_cut(volume, origin, normal, spacing):
    """vtkFlyingEdgesPlaneCutter on a C-order array (x = its last axis), back in array order."""
    numpy_support = pytest.importorskip("vtkmodules.util.numpy_support")
    from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPlane
    from vtkmodules.vtkFiltersCore import vtkFlyingEdgesPlaneCutter

    volume = np.ascontiguousarray(volume)
    img = vtkImageData()
    img.SetDimensions(*volume.shape[::-1])
    img.SetSpacing(*spacing[::-1])
    img.GetPointData().SetScalars(numpy_support.numpy_to_vtk(volume.ravel(), deep=False))
    plane = vtkPlane()
    plane.SetOrigin(*origin[::-1])
    plane.SetNormal(*normal[::-1])
    f = vtkFlyingEdgesPlaneCutter()
    f.SetInputData(img)
    f.SetPlane(plane)
    f.Update()
    pd = f.GetOutput()
    pts = numpy_support.vtk_to_numpy(pd.GetPoints().GetData())[:, ::-1]
    conn = numpy_support.vtk_to_numpy(pd.GetPolys().GetConnectivityArray()).reshape(-1, 3)[:, ::-1]
    scalars = numpy_support.vtk_to_numpy(pd.GetPointData().GetScalars())
    return pts, conn, scalars


def triangle_set(points, tris):
    """Each triangle as its three rounded corners, in its smallest rotation (a multiset)."""
    corners = np.round(np.asarray(points, np.float64)[np.asarray(tris)], 4)
    out = Counter()
    for t in map(lambda c: [tuple(p) for p in c], corners):
        out[min(tuple(t[r:] + t[:r]) for r in range(3))] += 1
    return out


@pytest.mark.parametrize("normal", [(0.0, 0.0, 1.0), (0.3, -0.5, 0.8), (1.0, 1.0, 1.0)])
def test_cut_same_as_vtk(normal):
    pytest.importorskip("vtkmodules")
    pytest.importorskip("scipy.spatial")
    v = sphere().astype(np.float32)
    spacing = (0.5, 1.0, 2.0)
    origin = (9.3, 21.1, 47.7)
    mesh = fleet.cut_plane(v, origin, normal, spacing=spacing)
    pts, conn, scalars = vtk_plane_cut(v, origin, normal, spacing)
    if mesh.stats["row_axis"] == 2:
        # Rows along VTK's x (the array's last axis): the same triangles, by their corners'
        # coordinates with the winding kept (VTK's row rule puts some points on top of each
        # other, so points cannot be matched one to one).
        assert len(mesh.triangles) == len(conn) > 100
        assert triangle_set(mesh.points, mesh.triangles) == triangle_set(pts, conn)
        order, ref = np.lexsort(mesh.points.T), np.lexsort(pts.T)
        np.testing.assert_allclose(mesh.scalars[order], scalars[ref], atol=1e-6)
    else:
        # Rows along another axis (a plane facing VTK's x): this plane passes exactly through
        # samples, which the two row rules may put on different sides (fleet/plane_cut.h), so
        # the same welded surface: the same points, the same area, facing the same way.
        assert len(mesh.triangles) > 100
        rounded = lambda p: set(map(tuple, np.round(np.asarray(p, np.float64), 4)))
        assert rounded(mesh.points) == rounded(pts)
        def area_vector(p, t):
            p = np.asarray(p, np.float64)[np.asarray(t)]
            return 0.5 * np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]).sum(axis=0)
        np.testing.assert_allclose(area_vector(mesh.points, mesh.triangles), area_vector(pts, conn),
                                   rtol=1e-9, atol=1e-9)
    # The same value at every position (coincident points hold the same sample's value).
    def by_position(p, s):
        return {tuple(q): float(x) for q, x in zip(np.round(np.asarray(p, np.float64), 4), s)}
    ours, theirs = by_position(mesh.points, mesh.scalars), by_position(pts, scalars)
    assert ours.keys() == theirs.keys()
    np.testing.assert_allclose([ours[k] for k in theirs], list(theirs.values()), atol=1e-6)
    assert mesh.scalars.dtype == v.dtype


def test_cut_winding_faces_minus_normal_and_misses():
    v = gyroid()
    normal = np.array([0.2, 0.7, -0.4])
    for affine in (np.diag([1.0, 1.0, 1.0, 1.0]), np.diag([0.8, -1.2, 1.1, 1.0])):
        mesh = fleet.cut_plane(v, affine[:3, :3] @ np.array([18.0, 20.0, 22.0]), normal,
                               affine=affine, normals=True)
        p = mesh.points[mesh.triangles].astype(np.float64)
        faces = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
        # Every triangle faces -normal; VTK's row rule leaves some of zero area (coincident points).
        side = faces @ normal
        assert np.all(side <= 1e-9) and np.count_nonzero(side < 0) > 0.5 * len(side)
        np.testing.assert_allclose(mesh.normals, np.broadcast_to(-normal / np.linalg.norm(normal),
                                                                 mesh.normals.shape), atol=1e-6)
    assert len(fleet.cut_plane(v, (-50, 0, 0), (1, 0, 0)).triangles) == 0
    with pytest.raises(ValueError):
        fleet.cut_plane(v, (0, 0, 0), (0, 0, 0))


def brute_force_pick(points, tris, origin, direction):
    """The nearest hit over every triangle (conftest.ray_hits): (distance, triangle) or None."""
    t, hit, _ = ray_hits(points, tris, origin, direction)
    if not hit.any():
        return None
    n = np.argmin(np.where(hit, t, np.inf))
    return t[n], n


@pytest.mark.parametrize("affine", [np.diag([1.0, 1.0, 1.0, 1.0]), np.diag([0.5, 1.5, 1.0, 1.0]),
                                    np.diag([0.9, -1.1, 1.2, 1.0])])
def test_pick_equals_brute_force_on_the_drawn_mesh(affine):
    v = sphere().astype(np.float32)
    value = 0.25
    mesh = fleet.contour(v, value, affine=affine)
    rng = np.random.default_rng(5)
    centre = affine[:3, :3] @ (np.asarray(v.shape) / 2.0)
    hits = misses = 0
    for _ in range(150):
        origin = centre + rng.normal(0, 40, 3)
        direction = centre + rng.normal(0, 15, 3) - origin
        ref = brute_force_pick(mesh.points, mesh.triangles, origin, direction)
        got = fleet.pick(v, value, origin, direction, affine=affine)
        if ref is None:
            assert got is None
            misses += 1
            continue
        hits += 1
        assert got is not None
        assert abs(got.distance - ref[0]) <= 1e-4 * max(1.0, ref[0])
        assert np.all(np.isfinite(got.point)) and np.all(np.isfinite(got.normal))
        # The face normal is the drawn triangle's, as fleet.contour winds it.
        p = mesh.points[mesh.triangles[ref[1]]].astype(np.float64)
        face = np.cross(p[1] - p[0], p[2] - p[0])
        assert np.dot(face, got.face_normal) > 0
    assert hits > 20 and misses > 5


def test_pick_misses_and_bad_input():
    v = sphere()
    assert fleet.pick(v, 0.25, (-100.0, 0, 0), (-1.0, 0, 0)) is None  # pointing away
    assert fleet.pick(v, 5.0, (-10.0, 20, 20), (1.0, 0, 0)) is None  # no surface at all
    hit = fleet.pick(v, 0.25, (-10.0, 20, 22), (1.0, 0, 0))
    assert hit is not None and hit.cell[1] in (19, 20) and hit.front_face
    with pytest.raises(ValueError):
        fleet.pick(v, 0.25, (0, 0, 0), (0, 0, 0))
    with pytest.raises(ValueError):
        fleet.pick(v, float("nan"), (0, 0, 0), (1, 0, 0))
