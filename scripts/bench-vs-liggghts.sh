#!/usr/bin/env bash
# Runs this project's bench and the peer LIGGGHTS alternately on the same settled bed, ROUNDS times each (default 3),
# and prints both medians and their ratio. Run it on an otherwise idle machine. The bed:
# data/bed-12568.txt; LIGGGHTS: scripts/liggghts/run.
# Usage: scripts/bench-vs-liggghts.sh [ROUNDS] [STEPS] [THREADS]
set -eu
cd "$(dirname "$0")/.."
rounds=${1:-3} steps=${2:-5000} threads=${3:-1}
ours=() peer=()
for i in $(seq 1 "$rounds"); do
  o=$(build/bench --from data/bed-12568.txt --steps "$steps" --threads "$threads" | tail -1)
  p=$(scripts/liggghts/run "$threads" "$steps" | tail -1)
  echo "round $i: $o"
  echo "round $i: $p"
  ours+=("$(echo "$o" | awk '{print $(NF-1)}')")
  peer+=("$(echo "$p" | awk '{print $(NF-1)}')")
done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END{print (NR%2)?a[(NR+1)/2]:(a[NR/2]+a[NR/2+1])/2}'; }
mo=$(median "${ours[@]}") mp=$(median "${peer[@]}")
awk -v o="$mo" -v p="$mp" -v t="$threads" -v r="$rounds" \
  'BEGIN{printf "medians of %d rounds, %d thread(s): this code %.3e, LIGGGHTS %.3e particle-timesteps/s, ratio %.2f\n", r, t, o, p, o/p}'
