"""The README's ParaView recipe, run by ParaView itself (pvbatch) to make docs/paraview.png.

Usage: xvfb-run -a -s "-screen 0 1280x1024x24" pvbatch scripts/paraview_screenshot.py RUN OUT.png

RUN_DIR is a run with substrate and lattice VTIs (output.substrate_vti_every and vti_every);
the last time step of its substrate.pvd is coloured by hydrostatic_stress_pa, the cells of
lattice.pvd (Threshold cell_id >= 1) are laid over it half transparent, with ParaView's own
colour bar. Needs Debian's paraview, python3-paraview and xvfb (not part of the build or the tests; a
24-bit Xvfb screen, as above, gives ParaView its OpenGL context).
"""
import sys

from paraview.simple import (  # noqa: E402 (ParaView's own module, from pvbatch)
    ColorBy, GetActiveViewOrCreate, GetAnimationScene, GetColorTransferFunction, GetScalarBar,
    PVDReader, ResetCamera, SaveScreenshot, Show, Threshold)

run, out = sys.argv[1], sys.argv[2]
view = GetActiveViewOrCreate("RenderView")
view.ViewSize = [1160, 1000]
view.OrientationAxesVisibility = 0
view.Background = [1, 1, 1]
try:  # ParaView 5.10+: the background colour is only used when the palette is off
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass

substrate = PVDReader(FileName=f"{run}/substrate.pvd")
lattice = PVDReader(FileName=f"{run}/lattice.pvd")
scene = GetAnimationScene()
scene.UpdateAnimationUsingDataTimeSteps()
last = substrate.TimestepValues[-1]
scene.AnimationTime = last
view.ViewTime = last

shown = Show(substrate, view)
shown.SetRepresentationType("Surface")  # not ParaView's default Slice for image data
ColorBy(shown, ("CELLS", "hydrostatic_stress_pa"))
stress = GetColorTransferFunction("hydrostatic_stress_pa")
stress.ApplyPreset("Cool to Warm", True)
shown.RescaleTransferFunctionToDataRange(False, True)
shown.SetScalarBarVisibility(view, True)
bar = GetScalarBar(stress, view)
bar.Title = "hydrostatic stress (Pa)"
bar.ComponentTitle = ""
bar.TitleColor = bar.LabelColor = [0, 0, 0]
bar.WindowLocation = "Any Location"  # beside the substrate, not over it
bar.Position = [0.89, 0.1]

cells = Threshold(Input=lattice, Scalars=["CELLS", "cell_id"])
try:  # ParaView 5.10+ names the bounds LowerThreshold/UpperThreshold
    cells.LowerThreshold, cells.UpperThreshold = 1, 1e9
except AttributeError:
    cells.ThresholdRange = [1, 1e9]
over = Show(cells, view)
over.Position = [0, 0, 0.5]  # just above the substrate, so the two do not z-fight
over.ColorArrayName = ["POINTS", ""]  # a solid colour, not a colour map
over.DiffuseColor = over.AmbientColor = [0.8, 0.33, 0.33]
over.Opacity = 0.55

ResetCamera(view)
# Looking down the z axis from above, so the lifted cells are in front of the substrate.
bounds = substrate.GetDataInformation().GetBounds()
centre = [(bounds[0] + bounds[1]) / 2 + 0.04 * (bounds[1] - bounds[0]), (bounds[2] + bounds[3]) / 2, 0]
view.CameraFocalPoint = centre
view.CameraPosition = [centre[0], centre[1], 1000]
view.CameraViewUp = [0, 1, 0]
view.CameraParallelProjection = 1
view.CameraParallelScale = 0.52 * (bounds[3] - bounds[2])
SaveScreenshot(out, view, ImageResolution=[1160, 1000])
print(out)
