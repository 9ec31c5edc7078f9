#!/usr/bin/env bash
# Opt-in (ctest -L paraview): an impact from the shipped bed writes ParaView series; Debian's ParaView (pvbatch under
# xvfb-run, packages paraview python3-paraview xvfb) opens them and renders the bed and the projectile (r_p = 5 mm,
# its own species and colour; the render fails unless the last frame holds it) to a PNG.
# Usage: paraview_test.sh IMPACT_PROGRAM   (works in a temporary folder of its own, removed when the test passes)
set -eu
. "$(dirname "$0")/work_folder.sh"
impact=$1
here=$(cd "$(dirname "$0")" && pwd)
for p in pvbatch xvfb-run; do command -v $p >/dev/null || { echo "FAIL: $p missing (apt-get install paraview python3-paraview xvfb)"; exit 1; }; done
make_work_folder paraview
out=$work/impact
"$impact" --out "$out" --after-peak 0.0005 --vtk-every 2000 > "$out.log" 2>&1
xvfb-run -a -s "-screen 0 1024x768x24" pvbatch "$here/paraview_render.py" "$out" "$out/render.png" 0.005 2>&1 | grep -E "^ok|rror|expected|blank|no frames|lacks" 
test -s "$out/render.png"
