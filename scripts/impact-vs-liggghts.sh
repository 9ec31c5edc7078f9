#!/usr/bin/env bash
# The 5 mm and 40 mm impacts of the benchmark (build/bench --projectile R) against the peer LIGGGHTS on the same bed
# with the same projectile (scripts/liggghts/in.impact), alternately, ROUNDS times (default 3): prints each run, the
# 40 mm run's throughput over the 5 mm one's per round for both codes, and the medians. Both time from the
# projectile's contact on. Run it on an otherwise idle machine. The bed:
# data/bed-12568.txt; LIGGGHTS's contact model: scripts/liggghts/in.model.
# Usage: scripts/impact-vs-liggghts.sh [ROUNDS] [STEPS (3000)] [THREADS (1)]
set -eu
cd "$(dirname "$0")/.."
rounds=${1:-3} steps=${2:-3000} threads=${3:-1}
here=$(pwd)
command -v liggghts >/dev/null || { apt-get update -qq && apt-get install -y -qq --no-install-recommends liggghts >/dev/null; }
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
cp scripts/liggghts/in.model scripts/liggghts/in.impact "$work/"
bed=$here/data/bed-12568.txt
# the bed as LIGGGHTS data (as the LIGGGHTS benchmark runner writes it)
awk 'BEGIN{n=0} !/^#/ && NF==4 {n++; x[n]=$1; y[n]=$2; z[n]=$3; r[n]=$4}
     END{print "LIGGGHTS data: the benchmark bed\n"; print n " atoms"; print "2 atom types\n";
         print "-0.005 0.105 xlo xhi"; print "-0.005 0.165 ylo yhi"; print "-0.005 0.30 zlo zhi\n"; print "Atoms\n";
         for(i=1;i<=n;i++) printf "%d 1 %.17g 1130 %.17g %.17g %.17g\n", i, 2*r[i], x[i], y[i], z[i]}' "$bed" > "$work/bed.data"
# the projectile's centre at contact above the bed centre (0.05, 0.08), as the benchmark places it
contact() { awk -v R="$1" '!/^#/ && NF==4 {s=R+$4; q=($1-0.05)^2+($2-0.08)^2; if (q<s*s) {z=$3+sqrt(s*s-q); if (z>m) m=z}} END{printf "%.9g", m}' "$bed"; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
lig() { # radius -> particle-timesteps/s and LIGGGHTS's neighbour share
  (cd "$work" && mpirun -np "$threads" liggghts -in in.impact -var py "$threads" -var nsteps "$steps" -var rp "$1" \
     -var zc "$(contact "$1")" -log log -screen none >/dev/null)
  awk -v s="$steps" '/Loop time/ {l=$4; n=$NF} /^Neigh +time/ {nb=$NF} END{gsub(/[()]/,"",nb); printf "%.3e %s", 12569*s/l, nb}' "$work/log"
}
ours() { "$here/build/bench" --from "$bed" --steps "$steps" --threads "$threads" --projectile "$1" | awk '/time share/ {for (i=1;i<=NF;i++) if ($i=="search") nb=$(i+1)} /^bench:/ {x=$(NF-1)} END{printf "%s %s", x, nb}'; }
o5=() o40=() l5=() l40=()
for i in $(seq 1 "$rounds"); do
  a=$(ours 0.005) b=$(ours 0.04) c=$(lig 0.005) d=$(lig 0.04)
  echo "round $i, $threads thread(s)/process(es): this code 5 mm ${a% *} (search ${a#* } %), 40 mm ${b% *} (search ${b#* } %); LIGGGHTS 5 mm ${c% *} (neighbour ${c#* } %), 40 mm ${d% *} (neighbour ${d#* } %)"
  o5+=("${a% *}") o40+=("${b% *}") l5+=("${c% *}") l40+=("${d% *}")
done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END{print (NR%2)?a[(NR+1)/2]:(a[NR/2]+a[NR/2+1])/2}'; }
awk -v a="$(median "${o5[@]}")" -v b="$(median "${o40[@]}")" -v c="$(median "${l5[@]}")" -v d="$(median "${l40[@]}")" -v r="$rounds" \
  'BEGIN{printf "medians of %d rounds: this code 5 mm %.3e, 40 mm %.3e (40/5 = %.2f); LIGGGHTS 5 mm %.3e, 40 mm %.3e (40/5 = %.2f); this code / LIGGGHTS: 5 mm %.2f, 40 mm %.2f\n", r, a, b, b/a, c, d, d/c, a/c, b/d}'
