"""Fleet's surface rendered by ParaView (pvpython, under Xvfb): the plugin's Fleet Isosurface of
a Wavelet shown in a render view, saved as a screenshot, and the picture checked for a drawn
surface (a share of the pixels away from the background that neither is nothing nor everything).

usage: pvpython test_paraview_screenshot.py PARAVIEW_PYTHONPATH PLUGIN OUTPUT_DIR
"""
import os
import sys

sys.path.insert(0, sys.argv[1])  # python3-paraview's package first, before Debian's VTK 9.1

import numpy as np  # noqa: E402
from paraview import simple as pv  # noqa: E402
from vtkmodules.numpy_interface import dataset_adapter as dsa  # noqa: E402
from vtkmodules.vtkIOImage import vtkPNGReader  # noqa: E402

plugin, output_dir = sys.argv[2:4]
pv.LoadPlugin(plugin, remote=False, ns=vars(pv))
wavelet = pv.Wavelet(WholeExtent=[-31, 32, -31, 32, -31, 32])
surface = pv.FleetIsosurface(Input=wavelet, ContourBy=["POINTS", "RTData"], Isosurfaces=[157.0])
view = pv.CreateRenderView(ViewSize=[400, 300], OrientationAxesVisibility=0)
display = pv.Show(surface, view)
display.DiffuseColor = [1.0, 0.6, 0.2]
pv.ColorBy(display, None)
view.ResetCamera()
png = os.path.join(output_dir, "fleet_isosurface.png")
pv.SaveScreenshot(png, view, ImageResolution=[400, 300])
reader = vtkPNGReader()
reader.SetFileName(png)
reader.Update()
pixels = np.asarray(dsa.WrapDataObject(reader.GetOutput()).PointData[0])[:, :3].astype(int)
background = pixels[0]  # a corner: the view's background, whatever the palette
drawn = int(np.count_nonzero(np.abs(pixels - background).max(axis=1) > 40))
ok = 0.05 * len(pixels) < drawn < 0.95 * len(pixels)
print(("ok   " if ok else "FAIL ") + f"screenshot {png}: the surface covers {drawn} of {len(pixels)} pixels")
sys.exit(0 if ok else 1)
