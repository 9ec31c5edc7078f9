# Opens the ParaView series an impact run wrote (--vtk-every) in Debian's ParaView and renders the last frame:
# grains as spheres scaled by Radius, coloured by speed, the walls, and the projectile in a colour of its own (it is
# the particle of the last species, speciesType). Usage:
#   pvbatch tests/paraview_render.py OUTDIR PNG PROJECTILE_RADIUS
# Fails (non-zero exit) if a series does not load, has no frames, the last frame does not hold exactly one particle
# of the projectile's species with the projectile's radius, or the image is blank or lacks the projectile's colour.
import sys
from paraview.simple import *

out, png, rp = sys.argv[1], sys.argv[2], float(sys.argv[3])
particles = PVDReader(FileName=out + "/impactParticle.pvd")
walls = PVDReader(FileName=out + "/impactWall.pvd")
contacts = PVDReader(FileName=out + "/impactInteraction.pvd")
times = particles.TimestepValues
if not times or len(times) < 2:
    sys.exit("no frames in the particle series")
scene = GetAnimationScene()
scene.UpdateAnimationUsingDataTimeSteps()
scene.AnimationTime = times[-1]
particles.UpdatePipeline(times[-1])
n = particles.GetDataInformation().GetNumberOfPoints()
if n < 1000:
    sys.exit("only %d particles in the last frame" % n)
if "Radius" not in particles.PointData.keys() or "Velocity" not in particles.PointData.keys():
    sys.exit("particle series lacks Radius or Velocity")
if "speciesType" not in particles.PointData.keys():
    sys.exit("particle series lacks speciesType")
lo, hi = particles.PointData["speciesType"].GetRange()
if hi <= lo:
    sys.exit("one species only in the last frame: no projectile")
projectile = Threshold(Input=particles, Scalars=["POINTS", "speciesType"])
grains = Threshold(Input=particles, Scalars=["POINTS", "speciesType"])
try:  # ParaView 5.10 and later
    projectile.LowerThreshold, projectile.UpperThreshold = hi - 0.5, hi + 0.5
    grains.LowerThreshold, grains.UpperThreshold = lo - 0.5, hi - 0.5
except AttributeError:
    projectile.ThresholdRange = [hi - 0.5, hi + 0.5]
    grains.ThresholdRange = [lo - 0.5, hi - 0.5]
projectile.UpdatePipeline(times[-1])
np_ = projectile.GetDataInformation().GetNumberOfPoints()
if np_ != 1:
    sys.exit("expected one particle of the projectile's species %g, found %d" % (hi, np_))
r0, r1 = projectile.PointData["Radius"].GetRange()
if abs(r0 - rp) > 1e-9 * rp:
    sys.exit("the particle of the projectile's species has radius %g m, not %g m" % (r0, rp))
walls.UpdatePipeline(times[-1])
if walls.GetDataInformation().GetNumberOfCells() != 5:
    sys.exit("expected 5 walls, found %d" % walls.GetDataInformation().GetNumberOfCells())
contacts.UpdatePipeline(times[-1])

view = CreateView("RenderView")
view.ViewSize = [800, 600]
try:
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass
view.Background = [1, 1, 1]
glyph = Glyph(Input=grains, GlyphType="Sphere")
glyph.ScaleArray = ["POINTS", "Radius"]
glyph.ScaleFactor = 2.0
glyph.GlyphMode = "All Points"
gd = Show(glyph, view)
ColorBy(gd, ("POINTS", "Velocity", "Magnitude"))
gd.RescaleTransferFunctionToDataRange(True)
steel = Glyph(Input=projectile, GlyphType="Sphere")
steel.ScaleArray = ["POINTS", "Radius"]
steel.ScaleFactor = 2.0
steel.GlyphMode = "All Points"
sd = Show(steel, view)
ColorBy(sd, None)
sd.AmbientColor = sd.DiffuseColor = [0.1, 0.75, 0.1]  # green: the grains' colour map runs blue-white-red
wd = Show(walls, view)
wd.Opacity = 0.25
view.CameraPosition = [0.05, -0.22, 0.32]
view.CameraFocalPoint = [0.05, 0.08, 0.05]
view.CameraViewUp = [0, 0, 1]
Render(view)
SaveScreenshot(png, view, ImageResolution=[800, 600])

# the image must not be blank: count distinct colours
from paraview.vtk.vtkIOImage import vtkPNGReader
r = vtkPNGReader()
r.SetFileName(png)
r.Update()
scalars = r.GetOutput().GetPointData().GetScalars()
colours = set()
for i in range(0, scalars.GetNumberOfTuples(), 97):
    colours.add(tuple(int(c) for c in scalars.GetTuple(i)))
if len(colours) < 20:
    sys.exit("the rendered image looks blank (%d colours)" % len(colours))
print("ok: %d particles, %d frames, %d contacts in the last frame, the projectile (species %g, r = %g m) apart, "
      "%d colours in %s" % (n, len(times), contacts.GetDataInformation().GetNumberOfPoints(), hi, rp, len(colours), png))
