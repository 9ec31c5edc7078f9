#!/usr/bin/env bash
# Speed against accuracy of the reference impact (M_w = 3.4914 kg, v0 = 10 m/s, from data/released-3.4914.restart):
# time steps t_c/10 ... t_c/200 (t_c = 55 us, the paper's), velocity Verlet against symplectic and explicit Euler, grains 10x and
# 100x softer (time step scaled with them), F_base sampled every n steps, and (when given) beds from other fills.
# Reference: velocity Verlet at t_c/200. Writes OUT/speed-accuracy.csv, docs/speed-accuracy.png and
# docs/convergence.png. About 10 minutes on one core. Usage: scripts/speed-accuracy.sh [OUT] [FILL_RESTART...]
#   extra fills: each is released for 3.4914 kg and hit; name them by their directory.
set -eu
cd "$(dirname "$0")/.."
out=${1:-speed-accuracy}; shift || true
mkdir -p "$out"
imp=build/impact
run() { # name args...
  local name=$1; shift
  [ -f "$out/$name/summary.json" ] || [ -f "$out/$name.failed" ] && return 0 # done before (resumable)
  if ! "$imp" --out "$out/$name" --after-peak 0.003 "$@" > "$out/$name.log" 2>&1; then
    echo "$name: $(tail -1 "$out/$name.log")" > "$out/$name.failed"
  fi
}
for n in 10 20 35 50 100 200; do
  f=$(awk -v n=$n 'BEGIN{printf "%.10g", 1/n}')
  run "verlet-tc$n" --time-step-factor "$f"
  run "euler-tc$n" --time-step-factor "$f" --integrator euler
  run "explicit-tc$n" --time-step-factor "$f" --integrator explicit-euler
done
for v in 0.5 1 2 3.5 5 7 10 14 20; do run "v0-$v" --v0 "$v"; done
run soft10 --stiffness 1.2e4 --overlap-limit 5
run soft100 --stiffness 1.2e3 --overlap-limit 5
for restart in "$@"; do
  name=fill-$(basename "$(dirname "$restart")")
  [ -f "$out/$name-released/release.restart" ] ||
    build/release --from "$restart" --wall-mass 3.4914 --out "$out/$name-released" > "$out/$name-release.log" 2>&1
  run "$name" --from "$out/$name-released/release.restart"
done
cat "$out"/*.failed > "$out/failed.txt" 2>/dev/null || true
python3 scripts/speed-accuracy.py "$out"
