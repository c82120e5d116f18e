"""Shared fields and mesh comparisons for the tests of fleet.marching_cubes and fleet.contour."""
import glob
import os

import numpy as np
import pytest

MRI_CANDIDATES = [
    os.environ.get("FLEET_MRI_VOLUME", ""),
    "/usr/share/doc/insighttoolkit5-examples/examples/Data/KmeansTest_T1UCharRaw.nii.gz",
] + glob.glob("/usr/share/doc/insighttoolkit5-examples/examples/Data/*.nii.gz")


def grid(shape):
    axes = [np.linspace(-1.0, 1.0, n) for n in shape]
    return np.meshgrid(*axes, indexing="ij")


def sphere(shape=(40, 44, 48)):
    """High inside: 1 - r^2."""
    z, y, x = grid(shape)
    return 1.0 - (x * x + y * y + z * z)


def gyroid(shape=(36, 40, 44)):
    z, y, x = grid(shape)
    s = 2.5 * np.pi
    return (np.sin(s * x) * np.cos(s * y) + np.sin(s * y) * np.cos(s * z)
            + np.sin(s * z) * np.cos(s * x))


@pytest.fixture(scope="session")
def mri():
    nib = pytest.importorskip("nibabel")
    for path in MRI_CANDIDATES:
        if path and os.path.isfile(path):
            img = nib.load(path)
            return np.asanyarray(img.dataobj), img.affine
    pytest.skip("no MRI volume installed (insighttoolkit5-examples)")


def match_points(a, b, tol):
    """Index in b of each point of a (nearest), asserting every pair is within tol both ways."""
    from scipy.spatial import cKDTree

    assert a.shape == b.shape, f"{a.shape} points vs {b.shape}"
    da, ia = cKDTree(b).query(a)
    db, _ = cKDTree(a).query(b)
    assert da.max() <= tol and db.max() <= tol, f"points differ by {max(da.max(), db.max())}"
    return ia


def canonical(tris):
    """Triangles as a set of index triples, each rotated to start at its smallest index (the
    winding is kept)."""
    tris = np.asarray(tris)
    r = np.argmin(tris, axis=1)
    idx = (r[:, None] + np.arange(3)[None, :]) % 3
    return set(map(tuple, np.take_along_axis(tris, idx, axis=1)))


def same_mesh(pa, ta, pb, tb, tol, winding=True):
    """Same points (within tol) and the same triangles (as sets), with the same winding."""
    to_b = match_points(pa, pb, tol)
    mapped = to_b[np.asarray(ta)]
    if winding:
        assert canonical(mapped) == canonical(tb)
    else:
        assert set(map(tuple, np.sort(mapped, axis=1))) == set(map(tuple, np.sort(tb, axis=1)))


def area_and_volume(points, tris):
    """Surface area and signed enclosed volume (divergence theorem; positive when the right-hand
    normals point out of the region they enclose)."""
    p = np.asarray(points, np.float64)
    a, b, c = (p[np.asarray(tris)[:, i]] for i in range(3))
    cross = np.cross(b - a, c - a)
    return 0.5 * np.linalg.norm(cross, axis=1).sum(), np.einsum("ij,ij->i", a, cross).sum() / 6


def same_surface(pa, ta, pb, tb, tol):
    """Same points (within tol), the same triangle count, the same area and signed volume (the
    same winding); the triangles themselves may split a cell's polygon along other diagonals."""
    match_points(pa, pb, tol)
    assert len(ta) == len(tb)
    (aa, va), (ab, vb) = area_and_volume(pa, ta), area_and_volume(pb, tb)
    assert abs(aa - ab) <= 2e-2 * ab
    assert abs(va - vb) <= 1e-2 * abs(vb) + 1e-9 * ab


def ray_hits(points, tris, origin, direction, slack=0.0):
    """Moller-Trumbore in double over every triangle: (t, hit, facing) per triangle, hit where
    the ray meets it at t >= 0 with barycentric weights all >= -slack, facing where its
    right-hand normal points back at the ray (direction: any length)."""
    p = points.astype(np.float64)[tris]
    d = np.asarray(direction, np.float64) / np.linalg.norm(direction)
    e1, e2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    h = np.cross(d, e2)
    a = np.einsum("ij,ij->i", e1, h)
    ok = np.abs(a) > 1e-14
    f = np.where(ok, 1.0 / np.where(ok, a, 1.0), 0.0)
    s = np.asarray(origin, np.float64) - p[:, 0]
    u = f * np.einsum("ij,ij->i", s, h)
    q = np.cross(s, e1)
    w = f * (q @ d)
    t = f * np.einsum("ij,ij->i", e2, q)
    hit = ok & (u >= -slack) & (w >= -slack) & (u + w <= 1 + slack) & (t >= 0)
    return t, hit, np.cross(e1, e2) @ d < 0
