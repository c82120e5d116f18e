"""fleet.label_surfaces against VTK's vtkDiscreteFlyingEdges3D: the same triangles per label,
facing out of each region in the world whatever the array order and placement; selections,
sub-meshes, errors."""
import numpy as np
import pytest
from conftest import area_and_volume, ray_hits, same_mesh

import fleet


def voronoi(shape=(23, 27, 31), cells=12, seed=3, dtype=np.uint16):
    """Labels 1..cells: the nearest of `cells` random sites, with a background shell of 0."""
    rng = np.random.default_rng(seed)
    sites = rng.uniform(0, 1, (cells, 3)) * np.asarray(shape)
    idx = np.stack(np.meshgrid(*[np.arange(n) for n in shape], indexing="ij"), axis=-1)
    d = ((idx[..., None, :] - sites[None, None, None]) ** 2).sum(-1)
    out = (np.argmin(d, axis=-1) + 1).astype(dtype)
    out[0], out[-1], out[:, 0], out[:, -1], out[:, :, 0], out[:, :, -1] = 0, 0, 0, 0, 0, 0
    return out


def vtk_discrete(labels, values, spacing=(1.0, 1.0, 1.0)):
    """vtkDiscreteFlyingEdges3D, one value per label, on a C-order array (x = its last axis);
    each label's points and triangles in array-axis order."""
    numpy_support = pytest.importorskip("vtkmodules.util.numpy_support")
    from vtkmodules.vtkCommonDataModel import vtkImageData
    from vtkmodules.vtkFiltersGeneral import vtkDiscreteFlyingEdges3D

    labels = np.ascontiguousarray(labels)
    img = vtkImageData()
    img.SetDimensions(*labels.shape[::-1])
    img.SetSpacing(*spacing[::-1])
    img.GetPointData().SetScalars(numpy_support.numpy_to_vtk(labels.ravel(), deep=False))
    out = {}
    for value in values:  # one filter per label: its output is that label's surface alone
        f = vtkDiscreteFlyingEdges3D()
        f.SetInputData(img)
        f.SetValue(0, value)
        f.ComputeNormalsOff()
        f.Update()
        pd = f.GetOutput()
        if pd.GetNumberOfPoints() == 0:
            out[value] = (np.zeros((0, 3), np.float32), np.zeros((0, 3), np.int64))
            continue
        # Reversing the coordinates to array order mirrors, so the winding is reversed too.
        pts = numpy_support.vtk_to_numpy(pd.GetPoints().GetData())[:, ::-1]
        conn = numpy_support.vtk_to_numpy(pd.GetPolys().GetConnectivityArray()).reshape(-1, 3)
        out[value] = (pts, conn[:, ::-1])
    return out


def test_same_triangles_as_vtk_per_label():
    pytest.importorskip("vtkmodules")
    pytest.importorskip("scipy.spatial")
    labels = voronoi()
    spacing = (0.5, 1.0, 2.0)
    mesh = fleet.label_surfaces(labels, spacing=spacing)
    present = sorted(set(np.unique(labels)) - {0})
    assert mesh.labels == tuple(float(v) for v in present)
    ref = vtk_discrete(labels, present, spacing)
    for value in present:
        sub = mesh.label(value)
        pts, conn = ref[value]
        assert len(sub.triangles) == len(conn) > 0
        same_mesh(sub.points, sub.triangles, pts, conn, 1e-5)
        assert np.all(sub.scalars == value) and sub.scalars.dtype == labels.dtype


@pytest.mark.parametrize("order", ["C", "F"])
@pytest.mark.parametrize("mirror", [False, True])
def test_every_surface_faces_out_of_its_region(order, mirror):
    labels = np.asarray(voronoi(dtype=np.int32), order=order)
    affine = np.diag([0.7, -1.1 if mirror else 1.1, 1.3, 1.0])
    mesh = fleet.label_surfaces(labels, affine=affine)
    voxel = abs(np.linalg.det(affine[:3, :3]))
    for value in mesh.labels:
        sub = mesh.label(value)
        _, volume = area_and_volume(sub.points, sub.triangles)
        # Outward normals give a positive enclosed volume, about the label's voxel count.
        count = np.count_nonzero(labels == value)
        assert volume > 0
        assert abs(volume - count * voxel) < 0.5 * count * voxel


def test_selections():
    labels = voronoi()
    assert fleet.label_surfaces(labels, [7, 3, 99]).labels == (7.0, 3.0, 99.0)
    m = fleet.label_surfaces(labels, [7, 3, 99])
    assert m.cell_offsets[3] == m.cell_offsets[2]  # 99 is absent: an empty surface
    assert fleet.label_surfaces(labels, range(4, 8)).labels == (4.0, 5.0, 6.0, 7.0)
    with_bg = fleet.label_surfaces(labels, background=5).labels
    assert 0.0 in with_bg and 5.0 not in with_bg
    with pytest.raises(KeyError):
        m.label(8)


def test_bad_input():
    labels = voronoi()
    with pytest.raises(ValueError):
        fleet.label_surfaces(labels, [])
    with pytest.raises(ValueError):
        fleet.label_surfaces(labels, [float("nan")])
    with pytest.raises(ValueError):
        fleet.label_surfaces(labels, range(5, 5))
    with pytest.raises(ValueError):
        fleet.label_surfaces(labels, "some")
    with pytest.raises(TypeError):
        fleet.label_surfaces(labels.astype(np.complex64))
    with pytest.raises(MemoryError):
        fleet.label_surfaces(labels, memory_limit=1000)


def test_shared_boundaries_pairs_and_closed_volumes():
    labels = voronoi(cells=9)
    mesh = fleet.label_surfaces(labels, shared_boundaries=True)
    pairs = mesh.cell_labels
    assert pairs.shape == (len(mesh.triangles), 2) and pairs.dtype == labels.dtype
    assert np.all(pairs[:, 0] > pairs[:, 1]) and mesh.scalars is None
    # The pairs are exactly those of neighbouring samples (along a grid edge) that differ.
    neighbours = set()
    for axis in range(3):
        a = np.moveaxis(labels, axis, 0)
        lo, hi = a[:-1].ravel(), a[1:].ravel()
        differ = lo != hi
        neighbours |= set(zip(np.maximum(lo, hi)[differ].tolist(), np.minimum(lo, hi)[differ].tolist()))
    assert set(map(tuple, pairs.tolist())) == neighbours
    # Each boundary once: no triangle twice (by its corners, either winding).
    corners = np.round(mesh.points[mesh.triangles].astype(np.float64), 5)
    keys = {tuple(sorted(map(tuple, c))) for c in corners}
    assert len(keys) == len(corners)
    # A label's faces (reversed where it is the smaller) enclose about its voxels.
    for value in range(1, 10):
        mine = (pairs[:, 0] == value) | (pairs[:, 1] == value)
        tris = mesh.triangles[mine].copy()
        flip = pairs[mine, 1] == value
        tris[flip] = tris[flip][:, ::-1]
        _, volume = area_and_volume(mesh.points, tris)
        count = np.count_nonzero(labels == value)
        assert volume > 0 and abs(volume - count) < 0.1 * count
    with pytest.raises(ValueError):
        mesh.label(3)


def brute_force_label_hits(mesh, origin, direction):
    """Every triangle of every label's surface the ray meets (conftest.ray_hits, edges included
    within 1e-9): (distances, labels, whether each faces the ray), nearest first."""
    t, hit, facing = ray_hits(mesh.points, mesh.triangles, origin, direction, 1e-9)
    label_of = np.repeat(np.asarray(mesh.labels), np.diff(mesh.cell_offsets))
    order = np.argsort(np.where(hit, t, np.inf))[: np.count_nonzero(hit)]
    return t[order], label_of[order], facing[order]


@pytest.mark.parametrize("affine", [np.diag([1.0, 1.0, 1.0, 1.0]), np.diag([0.6, 1.4, 1.0, 1.0]),
                                    np.diag([0.9, -1.1, 1.2, 1.0])])
def test_pick_label_equals_brute_force_on_the_drawn_surfaces(affine):
    labels = voronoi(dtype=np.uint8)
    mesh = fleet.label_surfaces(labels, affine=affine)
    rng = np.random.default_rng(11)
    centre = affine[:3, :3] @ (np.asarray(labels.shape) / 2.0)
    hits = entering = 0
    for n in range(120):
        # From outside, and from inside (where the first crossing may leave a label for the next).
        origin = centre + rng.normal(0, 40 if n % 2 else 4, 3)
        direction = rng.normal(0, 1, 3) if n % 2 == 0 else centre + rng.normal(0, 10, 3) - origin
        t, lab, facing = brute_force_label_hits(mesh, origin, direction)
        got = fleet.pick_label(labels, origin, direction, affine=affine)
        if len(t) == 0:
            assert got is None
            continue
        hits += 1
        assert got is not None
        assert abs(got.distance - t[0]) <= 1e-4 * max(1.0, t[0])
        # The label is one whose drawn triangle lies there, facing the ray exactly when the ray
        # enters the label (label_surfaces winds every surface out of its region).
        there = np.abs(t - got.distance) <= 1e-4 * max(1.0, t[0])
        assert got.label in set(lab[there])
        assert got.front_face == got.entering
        assert any(f == got.entering for f, l in zip(facing[there], lab[there]) if l == got.label)
        # Of two labels meeting there, the one entered is named.
        if np.any(facing[there]):
            assert got.entering
        entering += got.entering
        assert np.all(np.isfinite(got.point)) and np.all(np.isfinite(got.face_normal))
    assert hits > 60 and entering > 30


def test_pick_label_selection_and_misses():
    labels = voronoi(dtype=np.int16)
    centre = np.asarray(labels.shape) / 2.0
    inside = fleet.pick_label(labels, centre, (1.0, 0.2, 0.1))
    assert inside is not None and inside.entering  # from one label into the next
    only = int(labels[tuple(centre.astype(int))])
    hit = fleet.pick_label(labels, centre, (1.0, 0.2, 0.1), [only])
    assert hit is not None and hit.label == only and not hit.entering  # it leaves that label
    assert fleet.pick_label(labels, (-10.0, 5.0, 5.0), (-1.0, 0.0, 0.0)) is None
    assert fleet.pick_label(labels, (-10.0, 5.0, 5.0), (1.0, 0.0, 0.0), max_distance=5) is None
    assert fleet.pick_label(labels, (-10.0, 5.0, 5.0), (1.0, 0.0, 0.0), [250]) is None
    with pytest.raises(ValueError):
        fleet.pick_label(labels, centre, (0.0, 0.0, 0.0))
    with pytest.raises(ValueError):
        fleet.pick_label(labels, centre, (1.0, 0.0, 0.0), [])


def test_a_label_image_gets_every_labels_contour_lines_as_vtk_makes_them():
    """A 2D label map: vtkDiscreteFlyingEdges2D's segments per label (as unordered pairs: VTK
    9.1 orients some corner segments the other way, docs/labels.md), each with its label on the
    left in the array's (axis 0, axis 1) plane (brute force: the pixel just left of its middle)."""
    numpy_support = pytest.importorskip("vtkmodules.util.numpy_support")
    pytest.importorskip("scipy.spatial")
    from vtkmodules.vtkCommonDataModel import vtkImageData
    from vtkmodules.vtkFiltersGeneral import vtkDiscreteFlyingEdges2D

    labels = voronoi(shape=(41, 37, 1), cells=9)[:, :, 0].copy()
    labels[0], labels[-1], labels[:, 0], labels[:, -1] = 0, 0, 0, 0
    mesh = fleet.label_surfaces(labels)
    present = sorted(set(np.unique(labels)) - {0})
    assert mesh.labels == tuple(float(v) for v in present)
    assert mesh.triangles is None and mesh.lines.shape[1] == 2
    img = vtkImageData()
    img.SetDimensions(labels.shape[1], labels.shape[0], 1)
    img.GetPointData().SetScalars(numpy_support.numpy_to_vtk(labels.ravel(), deep=False))
    for value in present:
        sub = mesh.label(value)
        f = vtkDiscreteFlyingEdges2D()
        f.SetInputData(img)
        f.SetValue(0, value)
        f.Update()
        pd = f.GetOutput()
        pts = numpy_support.vtk_to_numpy(pd.GetPoints().GetData())[:, [1, 0, 2]]  # array order
        conn = numpy_support.vtk_to_numpy(pd.GetLines().GetConnectivityArray()).reshape(-1, 2)
        assert len(sub.lines) == len(conn) > 0
        same_mesh(sub.points, sub.lines, pts, conn, 1e-5, winding=False)
        assert np.all(sub.scalars == value)
        # The label lies on the left of each segment (counter-clockwise from axis 0 to axis 1).
        p, q = sub.points[sub.lines[:, 0]], sub.points[sub.lines[:, 1]]
        mid, d = 0.5 * (p + q), q - p
        left = mid + 0.25 * np.stack([-d[:, 1], d[:, 0]], axis=1) / np.linalg.norm(d[:, :2], axis=1)[:, None]
        i, j = np.rint(left[:, 0]).astype(int), np.rint(left[:, 1]).astype(int)
        assert np.all(labels[i, j] == value)
    with pytest.raises(ValueError):
        fleet.label_surfaces(labels, shared_boundaries=True)
    assert "lines" in repr(mesh)
