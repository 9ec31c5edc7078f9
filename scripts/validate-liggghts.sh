#!/usr/bin/env bash
# This code against the peer LIGGGHTS on the same settled bed (data/bed-12568.txt) with the same scene: the fixed
# five-wall box, the scene's contact law (linear spring-dashpot, tangential spring with Coulomb friction mu = 0.25,
# k_t = 2/7 k_n, gamma_t = 2/7 gamma_n), gravity, dt = 1.1 us, the 5 mm steel projectile placed 0.1 mm above the
# highest grain beneath the bed centre with the speed of its free fall from h0 = 0.2 m, after 5 ms at rest.
# F_base is read every step in both codes: impact.log's F_base column here, the base's stored per-atom force summed
# (scripts/liggghts/in.validate) there. For each damping mode and speed: W* (mean F_base over the 5 ms at rest), the
# peak F_base^max after the projectile's first contact, its time after that contact, and the movable wall's
# displacement in this code; the table goes to OUT/validation.csv and is printed (scripts/validate-liggghts.py).
# Damping modes: constant (this code's --damping constant, one gamma = 0.1417 kg/s for every contact; LIGGGHTS
# absolute_damping on with gamman_abs) and reduced-mass (Eq. 4, gamma = beta m_eff, beta = -2 ln(e)/t_c; LIGGGHTS
# absolute_damping off with gamman = beta). docs/validation.md gives the mapping, the tolerances and the results.
# Usage: scripts/validate-liggghts.sh OUT [--damping "constant reduced-mass"] [--speeds "3.5355... 5 7.0710... 10"]
#        [--check] [--free-wall]
#   --check: exit 1 when the codes differ beyond the tolerances of scripts/validate-liggghts.py
#   --free-wall: this code's movable wall as impact has it for a plain bed file (M_w = 3.4914 kg, eta = 0.21 1/kg:
#     it breaks loose above mu* M_w g = 25.1 N of push); by default eta = 1e4 1/kg puts that threshold at 1.2e6 N,
#     so that the wall stays where it is, as LIGGGHTS's fixed wall (the wall's mass then plays no part)
# This code's programs are taken from DPM_BUILD (default: build/). One thread, one LIGGGHTS process, one run at a time.
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
build=${DPM_BUILD:-$here/build}
[ $# -ge 1 ] || { echo "usage: $0 OUT [--damping MODES] [--speeds V0S] [--check]" >&2; exit 2; }
out=$1; shift
modes="constant reduced-mass"
speeds="3.5355339059327378 5 7.0710678118654755 10" # 10/sqrt(8), 10/sqrt(4), 10/sqrt(2), 10 m/s (Table I)
check= wall=(--eta 1e4)
while [ $# -gt 0 ]; do
  case $1 in
    --damping) modes=$2; shift 2 ;;
    --speeds) speeds=$2; shift 2 ;;
    --check) check=--check; shift ;;
    --free-wall) wall=(); shift ;;
    *) echo "error: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
command -v liggghts >/dev/null || { echo "error: liggghts is not installed (Debian package liggghts)" >&2; exit 2; }
[ -x "$build/impact" ] || { echo "error: $build/impact not built (DPM_BUILD)" >&2; exit 2; }
bed=$here/data/bed-12568.txt
mkdir -p "$out"
out=$(cd "$out" && pwd)
# the bed as LIGGGHTS data: type 1, diameter, density 1130 kg/m^3, zero velocities
awk 'BEGIN{n=0} !/^#/ && NF==4 {n++; x[n]=$1; y[n]=$2; z[n]=$3; r[n]=$4}
     END{print "LIGGGHTS data: data/bed-12568.txt\n"; print n " atoms"; print "2 atom types\n";
         print "-0.005 0.105 xlo xhi"; print "-0.005 0.165 ylo yhi"; print "-0.005 0.30 zlo zhi\n"; print "Atoms\n";
         for(i=1;i<=n;i++) printf "%d 1 %.17g 1130 %.17g %.17g %.17g\n", i, 2*r[i], x[i], y[i], z[i]}' \
  "$bed" > "$out/bed.data"
# the damping constants of the scene (drivers/scene/ImpactScene.cc): e = 0.9, t_c = 55 us, a 2.5 mm grain of 1130 kg/m^3
gamma_const=$(awk 'BEGIN{m=1130*4/3*atan2(0,-1)*0.0025^3; printf "%.17g", -m*log(0.9)/0.55e-4}')
beta=$(awk 'BEGIN{printf "%.17g", -2*log(0.9)/0.55e-4}')
t2=$(awk 'BEGIN{printf "%.17g", 2/7}')
times() { awk -v a="$1" -v b="$2" 'BEGIN{printf "%.17g", a*b}'; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
for mode in $modes; do
  case $mode in
    constant) lig=(-var absd on -var gname gamman_abs -var gtname gammat_abs
                   -var gn "$gamma_const" -var gt "$(times "$gamma_const" "$t2")") ;;
    reduced-mass) lig=(-var absd off -var gname gamman -var gtname gammat
                       -var gn "$beta" -var gt "$(times "$beta" "$t2")") ;;
    *) echo "error: unknown damping mode '$mode' (constant, reduced-mass)" >&2; exit 2 ;;
  esac
  for v0 in $speeds; do
    case_dir=$out/$mode-v$v0
    rm -rf "$case_dir"; mkdir -p "$case_dir/liggghts"
    s=$(date +%s.%N)
    "$build/impact" --from "$bed" --damping "$mode" --v0 "$v0" --after-peak 0.003 --threads 1 --no-restart \
      ${wall[@]+"${wall[@]}"} --out "$case_dir/ours" > "$case_dir/ours.stdout"
    e=$(date +%s.%N)
    # LIGGGHTS: the same rest steps (the rows before the placement) and as many steps after it as this code ran
    read -r nrest nimpact < <(awk '!/^#/ && NF>=7 && $1!="time" {n++; if ($6=="nan") r=n} END{print r-1, n-r}' \
      "$case_dir/ours/impact.log")
    (cd "$case_dir/liggghts" && cp "$here/scripts/liggghts/in.validate" . && ln -s "$out/bed.data" bed.data &&
     liggghts -in in.validate -var v0 "$v0" -var h0 0.2 -var rp 0.005 -var nrest "$nrest" -var nimpact "$nimpact" \
       "${lig[@]}" -var out fbase.txt -log log -screen none)
    f=$(date +%s.%N)
    awk -v a="$s" -v b="$e" -v c="$f" 'BEGIN{printf "wall_clock_ours_s %.1f\nwall_clock_liggghts_s %.1f\n", b-a, c-b}' \
      > "$case_dir/wall-clock.txt"
    echo "$mode v0 = $v0 m/s: $(tr '\n' ' ' < "$case_dir/wall-clock.txt")"
  done
done
python3 "$here/scripts/validate-liggghts.py" "$out" $check
