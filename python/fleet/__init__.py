"""Fleet: parallel Flying Edges isosurfaces, for numpy arrays and for VTK pipelines.

``fleet.marching_cubes`` takes scikit-image's arguments and returns what it returns;
``fleet.contour`` is Fleet's own call (several values, world placement, low resolution). Both read
the array in place and return arrays that own Fleet's buffers. The VTK classes
(``fleet.vtkFleetFlyingEdges3D``) are there where the VTK wrapping was built; importing fleet does
not import VTK.
"""
import importlib.util as _util

from ._version import __version__

if _util.find_spec(__name__ + "._fleet") is not None:
    from ._api import (Cancelled, backends, contour, cut_plane, label_surfaces,  # noqa: F401
                       marching_cubes, pick, pick_label, release_memory)
    from ._mesh import LabelHit, LabelMesh, Mesh, PickHit  # noqa: F401


def __getattr__(name):
    # The VTK classes load VTK: only when asked for (from fleet import vtkFleetFlyingEdges3D).
    if (name.startswith("vtk") and name != "vtkFleetFilters"
            and _util.find_spec(__name__ + ".vtkFleetFilters") is not None):
        import importlib

        importlib.import_module("vtkmodules.vtkFiltersCore")  # the base classes first
        filters = importlib.import_module(__name__ + ".vtkFleetFilters")
        if hasattr(filters, name):
            return getattr(filters, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
