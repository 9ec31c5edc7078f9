#!/usr/bin/env bash
# Calibration study (docs/calibration.md): where do the paper's W* = 5 N and F_base^max = 60 N come from?
# Every row is a bed (a fill, or a fill followed by a prepare protocol) and the reference impact on it
# (M_w = 3.4914 kg, v0 = 10 m/s) at three points near the centre. Resumable: finished beds and impacts are skipped.
# Sections (default: all, in this order):
#   literal   the literal scene, five fill seeds (seed 1 = data/fill.restart)
#   protocol  steps after the fill that make the grains slide down the walls: base lowering, taps, and the walls'
#             friction raised (on the seed-1 bed; the combination that comes closest also on seeds 2-5)
#   model     the paper's unstated contact details, each a full fill (seed 1): reduced-mass damping, radii uniform
#             in r^2, k_t = k_n, settling at e = 0.5, grain-wall friction 0.5 during the fill, rolling friction
#             mu_r = mu/10 (the paper's group's habit) kept through the impact
#   model-seeds  the same variants on seeds 2-5 (five beds per peak; 24 fills, 6-8 hours of one core); two processes
#             can share them: VARIANTS='rolling radii wall-fill' and VARIANTS='damping kt settle'
# Usage: scripts/calibration.sh OUT [section ...]; then python3 scripts/calibration.py OUT (table, docs/calibration.png).
# BIN (default build) names the directory of the programs. Cost: a fill is about 15 min on one core, a prepare 2-5
# min, an impact 15 s (all impacts stop 3 ms after the peak, which does not change it; docs/speed-accuracy.md).
set -eu
cd "$(dirname "$0")/.."
out=${1:?usage: scripts/calibration.sh OUT [literal|protocol|model|model-seeds ...]}; shift
sections=${*:-literal protocol model}
case " $sections " in *" model "*) sections="$sections rolling" ;; esac
bin=${BIN:-build}
mkdir -p "$out/beds" "$out/impacts"
points=("0 0" "0.005 0" "0 0.005") # impact points (x, y offsets from the centre) [m]

fill_bed() { # NAME fill-args...: a bed from a fill
  local name=$1; shift
  local d=$out/beds/$name
  [ -f "$d/fill.json" ] && return 0
  if [ "$name" = literal-s1 ] && [ "$*" = "--seed 1" ]; then # the shipped bed is this fill
    mkdir -p "$d"; cp data/fill.restart data/fill.json data/fill.ini "$d/"; return 0
  fi
  echo "fill $name: $*"
  "$bin/fill" --out "$d" "$@" > "$d.log" 2>&1 || { [ -f "$d/fill.restart" ] && "$bin/fill" --out "$d" --resume >> "$d.log" 2>&1; }
}
prep_bed() { # NAME FROM-BED prepare-args...: a prepared bed
  local name=$1 from=$2; shift 2
  local d=$out/beds/$name
  [ -f "$d/prepare.json" ] && return 0
  echo "prepare $name from $from: $*"
  if [ -f "$d/prepare.restart" ]; then "$bin/prepare" --out "$d" --resume > "$d.log" 2>&1
  else "$bin/prepare" --from "$out/beds/$from/fill.restart" --out "$d" "$@" > "$d.log" 2>&1; fi
}
bed_restart() { [ -f "$out/beds/$1/prepare.restart" ] && echo "$out/beds/$1/prepare.restart" || echo "$out/beds/$1/fill.restart"; }
hit() { # BED: the reference impact at every point (the wall is released with M_w at the start of the impact: for
        # 3.4914 kg it never moves, and skipping the separate release changes the peak by 0.01 %)
  local bed=$1 k=0
  for pt in "${points[@]}"; do
    set -- $pt
    local d=$out/impacts/$bed-p$k
    k=$((k + 1))
    [ -f "$d/summary.json" ] && continue
    "$bin/impact" --from "$(bed_restart "$bed")" --out "$d" --after-peak 0.003 --offset-x "$1" --offset-y "$2" \
      > "$d.log" 2>&1 || echo "impact $bed at ($1, $2) failed: $(tail -1 "$d.log")"
  done
}

for section in $sections; do
  case $section in
  literal)
    for s in 1 2 3 4 5; do fill_bed "literal-s$s" --seed "$s"; hit "literal-s$s"; done ;;
  protocol)
    prep_bed drop0.2mm literal-s1 --base-drop 2e-4; hit drop0.2mm
    prep_bed drop1mm literal-s1 --base-drop 1e-3; hit drop1mm
    prep_bed taps5 literal-s1 --taps 5; hit taps5
    prep_bed wall0.5 literal-s1 --wall-friction 0.5; hit wall0.5
    prep_bed wall0.5-drop1mm literal-s1 --wall-friction 0.5 --base-drop 1e-3; hit wall0.5-drop1mm
    prep_bed wall1-drop1mm literal-s1 --wall-friction 1 --base-drop 1e-3; hit wall1-drop1mm
    for s in 2 3 4 5; do
      [ -f "$out/beds/literal-s$s/fill.restart" ] || continue
      prep_bed "drop1mm-s$s" "literal-s$s" --base-drop 1e-3; hit "drop1mm-s$s"
      prep_bed "wall1-drop1mm-s$s" "literal-s$s" --wall-friction 1 --base-drop 1e-3; hit "wall1-drop1mm-s$s"
    done ;;
  model)
    fill_bed damping-reduced-mass --seed 1 --damping reduced-mass; hit damping-reduced-mass
    fill_bed radii-r2 --seed 1 --radius-distribution r2; hit radii-r2
    fill_bed kt-equal-kn --seed 1 --tangential-ratio 1; hit kt-equal-kn
    fill_bed settle-e0.5-fill --seed 1 --restitution 0.5
    prep_bed settle-e0.5 settle-e0.5-fill; hit settle-e0.5 # the literal law (e = 0.9) back, settled again
    fill_bed wall0.5-fill --seed 1 --wall-friction 0.5; hit wall0.5-fill ;;
  rolling)
    fill_bed rolling-mu0.025 --seed 1 --rolling-friction 0.025; hit rolling-mu0.025 ;;
  model-seeds) # variant by variant, so that a variant is finished before the next starts; VARIANTS (default all
                # six: rolling radii wall-fill damping kt settle) picks some, so two processes can split the list
    for v in ${VARIANTS:-rolling radii wall-fill damping kt settle}; do
      for s in 2 3 4 5; do
        case $v in
        rolling) fill_bed "rolling-mu0.025-s$s" --seed "$s" --rolling-friction 0.025; hit "rolling-mu0.025-s$s" ;;
        radii) fill_bed "radii-r2-s$s" --seed "$s" --radius-distribution r2; hit "radii-r2-s$s" ;;
        wall-fill) fill_bed "wall0.5-fill-s$s" --seed "$s" --wall-friction 0.5; hit "wall0.5-fill-s$s" ;;
        damping) fill_bed "damping-reduced-mass-s$s" --seed "$s" --damping reduced-mass; hit "damping-reduced-mass-s$s" ;;
        kt) fill_bed "kt-equal-kn-s$s" --seed "$s" --tangential-ratio 1; hit "kt-equal-kn-s$s" ;;
        settle) fill_bed "settle-e0.5-fill-s$s" --seed "$s" --restitution 0.5
          prep_bed "settle-e0.5-s$s" "settle-e0.5-fill-s$s"; hit "settle-e0.5-s$s" ;;
        *) echo "unknown model variant '$v' (rolling radii wall-fill damping kt settle)"; exit 2 ;;
        esac
      done
    done ;;
  *) echo "unknown section '$section' (literal, protocol, model, rolling, model-seeds)"; exit 2 ;;
  esac
done
echo "calibration: sections '$sections' done in $out"
