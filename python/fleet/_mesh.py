"""fleet.Mesh: what fleet.contour returns, numpy arrays over Fleet's own buffers."""
from typing import NamedTuple, Tuple

import numpy as np


class PickHit(NamedTuple):
    """What fleet.pick returns: the first hit of a ray on the iso-surface.

    point : (x, y, z) in the world, on the drawn triangle.
    distance : from the ray's origin, in world units.
    normal : the mesh's normals at the triangle's points, interpolated (unit; towards
        decreasing values).
    face_normal : the triangle's own unit normal, as the mesh winds it.
    cell : the array index (i, j, k) of the cell's lower corner sample.
    barycentric : the hit's weights on the triangle's three points.
    front_face : True when the ray meets the triangle's front.
    """

    point: Tuple[float, float, float]
    distance: float
    normal: Tuple[float, float, float]
    face_normal: Tuple[float, float, float]
    cell: Tuple[int, int, int]
    barycentric: Tuple[float, float, float]
    front_face: bool


class LabelHit(NamedTuple):
    """What fleet.pick_label returns: the first hit of a ray on a label map's surfaces.

    point : (x, y, z) in the world, on the drawn triangle.
    distance : from the ray's origin, in world units.
    label : the label whose surface holds the triangle.
    entering : True when the ray enters the label's region there, False when it leaves it.
    face_normal : the triangle's own unit normal, as the mesh winds it (out of the label).
    cell : the array index (i, j, k) of the cell's lower corner sample.
    barycentric : the hit's weights on the triangle's three points.
    front_face : True when the ray meets the triangle's front.
    """

    point: Tuple[float, float, float]
    distance: float
    label: float
    entering: bool
    face_normal: Tuple[float, float, float]
    cell: Tuple[int, int, int]
    barycentric: Tuple[float, float, float]
    front_face: bool


class Mesh:
    """A contouring result: numpy arrays that own Fleet's buffers (no copy was made).

    Attributes
    ----------
    points : (n, 3) float32, world coordinates.
    triangles : (m, 3) int32 (int64 past 2^31 - 1 points), or None for an image's lines.
    lines : (m, 2) int32 line segments for a one-sample-thick image, else None.
    normals, gradients : (n, 3) float32 or None.
    scalars : (n,) of the input's dtype or None: the contour value of each point.
    values : the contour values, in the order their surfaces follow each other.
    stats : the core's timings (seconds per pass, seconds_total) and counts.
    """

    __slots__ = ("points", "triangles", "lines", "normals", "gradients", "scalars", "values",
                 "stats")

    @classmethod
    def _from_core(cls, out, values):
        m = cls.__new__(cls)
        m.points = out["points"]
        cells = out["cells"]
        m.triangles = cells if out["vertices_per_cell"] == 3 else None
        m.lines = cells if out["vertices_per_cell"] == 2 else None
        m.normals = out["normals"]
        m.gradients = out["gradients"]
        m.scalars = out["scalars"]
        m.values = tuple(values)
        m.stats = out["stats"]
        return m

    @property
    def cells(self):
        """triangles, or lines for an image."""
        return self.triangles if self.triangles is not None else self.lines

    def __len__(self):
        return len(self.cells)

    def __repr__(self):
        kind = "triangles" if self.triangles is not None else "lines"
        return f"<fleet.Mesh: {len(self.points)} points, {len(self.cells)} {kind}>"

    def to_vtk(self):
        """A vtkPolyData whose points, cells and arrays share this mesh's buffers.

        Needs VTK (vtkmodules); the returned object keeps the arrays alive.
        """
        from vtkmodules.util import numpy_support
        from vtkmodules.vtkCommonCore import vtkPoints, vtkTypeInt32Array, vtkTypeInt64Array
        from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData

        def shared(array, name=None):
            a = numpy_support.numpy_to_vtk(array, deep=False)
            if name:
                a.SetName(name)
            return a

        pd = vtkPolyData()
        pts = vtkPoints()
        pts.SetData(shared(self.points))
        pd.SetPoints(pts)
        cells = self.cells
        n, k = cells.shape
        conn = cells.reshape(-1)
        id_array = vtkTypeInt64Array if conn.dtype == np.int64 else vtkTypeInt32Array
        offsets = np.arange(0, n * k + 1, k, dtype=conn.dtype)
        vtk_conn, vtk_offsets = id_array(), id_array()
        for vtk_a, a in ((vtk_conn, conn), (vtk_offsets, offsets)):
            vtk_a.SetNumberOfComponents(1)
            vtk_a.SetVoidArray(a, a.size, 1)
            vtk_a._numpy_reference = a  # the VTK array does not own the memory
        ca = vtkCellArray()
        ca.SetData(vtk_offsets, vtk_conn)
        if k == 3:
            pd.SetPolys(ca)
        else:
            pd.SetLines(ca)
        pointdata = pd.GetPointData()
        if self.normals is not None:
            pointdata.SetNormals(shared(self.normals, "Normals"))
        if self.gradients is not None:
            pointdata.AddArray(shared(self.gradients, "Gradients"))
        if self.scalars is not None:
            pointdata.SetScalars(shared(self.scalars, "Scalars"))
        pd._fleet_mesh = self  # keeps every buffer alive as long as the polydata
        return pd

    def to_trimesh(self, **kwargs):
        """A trimesh.Trimesh on these arrays (process=False: trimesh merges nothing)."""
        import trimesh

        if self.triangles is None:
            raise ValueError("fleet: an image's lines are not a triangle mesh")
        kwargs.setdefault("process", False)
        return trimesh.Trimesh(vertices=self.points, faces=self.triangles,
                               vertex_normals=self.normals, **kwargs)

    def to_pyvista(self):
        """A pyvista.PolyData over to_vtk()'s buffers."""
        import pyvista

        return pyvista.wrap(self.to_vtk())


class LabelMesh(Mesh):
    """What fleet.label_surfaces returns: a Mesh of every label's surface, label after label.

    Attributes (besides Mesh's; ``values`` holds the labels too)
    ----------
    labels : tuple of the labels given a surface, in output order.
    point_offsets, cell_offsets : (len(labels) + 1,) int64: label n's points are
        points[point_offsets[n]:point_offsets[n + 1]], its triangles likewise (empty in the
        shared-boundary form).
    cell_labels : (m, 2) of the input's dtype, the values on either side of each triangle,
        larger first, in the shared-boundary form; else None.
    """

    __slots__ = ("labels", "point_offsets", "cell_offsets", "cell_labels")

    @classmethod
    def _from_labels(cls, out):
        m = super()._from_core(out, out["labels"])
        m.labels = tuple(out["labels"])
        m.point_offsets = np.asarray(out["point_offsets"], dtype=np.int64)
        m.cell_offsets = np.asarray(out["cell_offsets"], dtype=np.int64)
        m.cell_labels = out["cell_labels"]
        return m

    def label(self, value):
        """The surface of one label as a Mesh: views of the points and arrays, and the label's
        triangles (a label image's lines) renumbered from 0 (a copy of its cells only).

        Raises KeyError when ``value`` was not given a surface.
        """
        if self.cell_labels is not None:
            raise ValueError("fleet: a shared-boundary mesh has no per-label surfaces; select "
                             "its triangles by cell_labels")
        try:
            n = self.labels.index(value)
        except ValueError:
            raise KeyError(f"fleet: label {value} has no surface in this mesh") from None
        p0, p1 = int(self.point_offsets[n]), int(self.point_offsets[n + 1])
        c0, c1 = int(self.cell_offsets[n]), int(self.cell_offsets[n + 1])
        sub = Mesh.__new__(Mesh)
        sub.points = self.points[p0:p1]
        cells = self.cells[c0:c1] - self.cells.dtype.type(p0)
        sub.triangles, sub.lines = (cells, None) if self.triangles is not None else (None, cells)
        for name in ("normals", "gradients", "scalars"):
            a = getattr(self, name)
            setattr(sub, name, None if a is None else a[p0:p1])
        sub.values = (value,)
        sub.stats = self.stats
        return sub

    def __repr__(self):
        kind = "triangles" if self.triangles is not None else "lines"
        return (f"<fleet.LabelMesh: {len(self.labels)} labels, {len(self.points)} points, "
                f"{len(self.cells)} {kind}>")
