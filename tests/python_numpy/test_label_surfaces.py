"""fleet.label_surfaces against VTK's vtkDiscreteFlyingEdges3D: the same triangles per label,
facing out of each region in the world whatever the array order and placement; selections,
sub-meshes, errors."""
import numpy as np
import pytest
from conftest import area_and_volume, same_mesh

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
