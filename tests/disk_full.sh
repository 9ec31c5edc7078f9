#!/usr/bin/env bash
# Disk-full sweep (opt-in, label root: it mounts a tmpfs). A run whose disk fills up at any point of its writing must
# either end complete (exit 0, every output present and the same as an unconstrained run's) or fail cleanly (exit 2,
# one line on stderr naming the full disk, and no output left: a folder the run made is removed again, one that was
# there is left empty). A 3 MB tmpfs is filled with a filler file so that its free space steps down 2 KB at a time
# from where the whole output set fits to nearly zero, and the run is repeated at each level, into a folder made
# beforehand at every other level (the tmpfs counts whole 4 KB pages: each free space is run both ways); a table of the
# outcomes is printed. Kinds: impact (300 KB of outputs), impact_large (2 MB, so that the streams are written while
# it runs, in 1 MB blocks; 16 KB steps), release, and resume: a release killed after a checkpoint is resumed at each
# level; failing, it must leave the folder as the kill did (the checkpoint and its .part streams), and a resume with
# room must then end as one that had room from the start.
# Usage: disk_full.sh KIND PROGRAM BED   (PROGRAM: impact or release; BED: tests/data's tiny bed). Exits 77 (ctest's
# skip) when not root or when the tmpfs cannot be mounted. Works in a temporary folder of its own, unmounted and
# removed when the test passes (kept, with the failing levels' folders, when it fails).
set -u
. "$(dirname "$0")/work_folder.sh"
. "$(dirname "$0")/kill_after_checkpoint.sh"
kind=$1 program=$2 bed=$3
step=2048
skip() { echo "skipped: needs root to mount a tmpfs${1:+ ($1)}"; exit 77; }
[ "$(id -u)" = 0 ] || skip
case $kind in
impact | impact_large)
  # about 300 KB in seven files, --fstat-every 1: the projectile (1 mm, slow enough that no overlap warning joins the
  # error line) falls onto the base where the tiny bed has no grain; the run ends just after the peak (impact_large:
  # after 0.4 ms at rest, 2 MB)
  rest=1e-5
  [ "$kind" = impact_large ] && rest=4e-4 step=16384
  args=(--from "$bed" --threads 1 --fstat-every 1 --data-every 10 --projectile-radius 0.001 --v0 2 --h0 0.002
        --placement-gap 2e-5 --rest-window "$rest" --after-peak 1e-5)
  outputs="impact.data impact.ene impact.fstat impact.ini impact.log impact.restart summary.json" record=summary.json
  rewritten= ;;
release | resume)
  # release: about 150 KB; the checkpoint release.restart is rewritten (a second copy while it is replaced). resume:
  # killed after its first checkpoints, some 0.8 s before its end; resumed with what the checkpoint says
  outputs="release-wall.log release.ene release.ini release.json release.restart" record=release.json
  rewritten=release.restart
  if [ "$kind" = release ]; then
    args=(--from "$bed" --threads 1 --log-every 10 --checkpoint-every 0.005)
  else
    interrupted=(--from "$bed" --threads 1 --min-time 0.05 --checkpoint-every 0.002)
    args=(--resume --threads 1)
  fi ;;
*) echo "FAIL: unknown kind '$kind' (impact, impact_large, release or resume)"; exit 1 ;;
esac
make_work_folder "disk-full-$kind"
mnt=$work/tmpfs out=$work/tmpfs/out
mkdir "$mnt"
if ! mount -t tmpfs -o size=3m tmpfs "$mnt" 2> "$work/mount.err"; then
  reason=$(head -1 "$work/mount.err")
  trap - EXIT
  rm -rf "$work_folder"
  skip "$reason"
fi
trap 'rc=$?; mountpoint -q "$mnt" && { umount "$mnt" || umount -l "$mnt"; }; (exit $rc); end_work_folder' EXIT
trap 'exit 130' INT HUP
trap 'exit 143' TERM
# the names in a folder, or in a list, sorted alike on one line
names_in() { (cd "$1" 2> /dev/null && ls -A) | LC_ALL=C sort | tr '\n' ' '; }
names_of() { printf '%s\n' $1 | LC_ALL=C sort | tr '\n' ' '; }
free_bytes() { echo $(($(stat -f -c '%a * %S' "$mnt"))); }
clear_tmpfs() { find "$mnt" -mindepth 1 -delete; }
run() { timeout 120 "$program" "${args[@]}" --out "$out" > "$work/stdout" 2> "$work/stderr"; }
# the record (.json) minus its wall-clock figures
record_of() {
  python3 -c 'import json, sys
r = json.load(open(sys.argv[1]))
for k in ("wall_s", "particle_steps_per_s"): r.pop(k, None)
print(json.dumps(r, sort_keys=True))' "$1"
}

used_before=0
if [ -n "${interrupted[*]:-}" ]; then
  # the interrupted run, in the folder every run uses (the records name it), kept aside
  t=$(kill_after_checkpoint "$out/release.restart" 0.004 "$work/interrupted.log" "$program" "${interrupted[@]}" --out "$out")
  [ -f "$out/release.restart" ] && [ ! -e "$out/release.json" ] ||
    { echo "FAIL: the release to interrupt was not killed after a checkpoint"; tail -2 "$work/interrupted.log"; exit 1; }
  echo "$kind: killed after the checkpoint at t = $t s, leaving $(names_in "$out")"
  cp -a "$out" "$work/interrupted"
  used_before=$(($(stat -f -c '(%b - %f) * %S' "$mnt")))
fi
# the reference: the same run with room to spare, in the same folder (the .ini records the path)
run
rc=$?
[ $rc = 0 ] || { echo "FAIL: the unconstrained $kind exited $rc"; cat "$work/stderr"; exit 1; }
[ "$(names_in "$out")" = "$(names_of "$outputs")" ] ||
  { echo "FAIL: the unconstrained $kind wrote $(names_in "$out"), expected $outputs"; exit 1; }
used=$(($(stat -f -c '(%b - %f) * %S' "$mnt") - used_before))
extra=0
[ -n "$rewritten" ] && extra=$(($(stat -c '%b * %B' "$out/$rewritten")))
mv "$out" "$work/reference"
record_of "$work/reference/$record" > "$work/reference.record" ||
  { echo "FAIL: the unconstrained run's $record is not JSON"; exit 1; }
clear_tmpfs
# from the room the outputs take, plus a second copy of a rewritten file and two pages, down to one step
top=$(((used + extra + 8192 + step - 1) / step * step))
[ "$top" -lt "$(free_bytes)" ] || { echo "FAIL: the outputs ($used bytes) do not fit the tmpfs"; exit 1; }

# nothing if the run ended complete (every output there and the reference's), else what is wrong
incomplete() {
  local f
  [ "$(names_in "$out")" = "$(names_of "$outputs")" ] || { echo "files: $(names_in "$out")"; return; }
  for f in $outputs; do
    [ -s "$out/$f" ] || { echo "$f empty"; return; }
    if [ "$f" = "$record" ]; then
      [ "$(record_of "$out/$f" 2> /dev/null)" = "$(cat "$work/reference.record")" ] ||
        { echo "$f not the reference's (not JSON, or other values)"; return; }
    else
      cmp -s "$out/$f" "$work/reference/$f" ||
        { echo "$f not the reference's ($(wc -c < "$out/$f") of $(wc -c < "$work/reference/$f") bytes)"; return; }
    fi
  done
}
# the outcome of one level: "a", "b", or "FAIL: why"
outcome() {
  local rc=$1 lines wrong
  case $rc in
  0)
    wrong=$(incomplete)
    [ -z "$wrong" ] || { echo "FAIL: exit 0 with $wrong"; return; }
    echo a ;;
  2)
    lines=$(wc -l < "$work/stderr")
    [ "$lines" = 1 ] || { echo "FAIL: exit 2 with $lines lines on stderr: $(head -c 300 "$work/stderr" | tr '\n' '|')"; return; }
    grep -q '^error: .*No space left on device' "$work/stderr" ||
      { echo "FAIL: exit 2 with an error that does not name the full disk: $(cat "$work/stderr")"; return; }
    if [ -n "${interrupted[*]:-}" ]; then
      [ "$(names_in "$out")" = "$(names_in "$work/interrupted")" ] ||
        { echo "FAIL: exit 2 and the folder not as the kill left it: $(names_in "$out")"; return; }
      rm "$mnt/filler"
      run
      rc=$?
      wrong=$([ $rc = 0 ] && incomplete)
      [ $rc = 0 ] && [ -z "$wrong" ] ||
        { echo "FAIL: exit 2, then a resume with room exited $rc${wrong:+ with $wrong}: $(tail -1 "$work/stderr")"; return; }
    elif [ "$premade" = 1 ]; then
      [ -d "$out" ] || { echo "FAIL: exit 2 and the folder made beforehand removed"; return; }
      [ -z "$(names_in "$out")" ] || { echo "FAIL: exit 2 and files left in the folder: $(names_in "$out")"; return; }
    else
      [ ! -e "$out" ] || { echo "FAIL: exit 2 and the output folder left, with: $(names_in "$out")"; return; }
    fi
    echo b ;;
  124) echo "FAIL: timed out" ;;
  *) echo "FAIL: exit $rc$([ $rc -gt 128 ] && echo " (signal $((rc - 128)))"): $(tail -1 "$work/stderr")" ;;
  esac
}

levels=0 a=0 b=0 failures=0
echo "$kind: free space from $((top / 1024)) KB down to $((step / 1024)) KB in $((step / 1024)) KB steps (outputs: $((used / 1024)) KB)"
for ((level = top; level >= step; level -= step)); do
  [ -n "${interrupted[*]:-}" ] && cp -a "$work/interrupted" "$out"
  fallocate -l $(($(free_bytes) - level)) "$mnt/filler" || { echo "FAIL: cannot make the filler for $level bytes"; exit 1; }
  free=$(free_bytes)
  if [ -e "$out" ]; then
    premade=1 # the interrupted run's folder
  else
    premade=$((level / step % 2))
    [ "$premade" = 0 ] || mkdir "$out"
  fi
  run
  result=$(outcome $?)
  stray=$(cd "$mnt" && ls -A | grep -vx -e filler -e out)
  [ -n "$stray" ] && [ "${result:0:4}" != FAIL ] && result="FAIL: files beside the output folder: $stray"
  levels=$((levels + 1))
  case $result in
  a) a=$((a + 1)) ;;
  b) b=$((b + 1)) ;;
  *)
    failures=$((failures + 1))
    echo "level $((level / 1024)) KB (free $free bytes$([ "$premade" = 1 ] && echo ", folder made beforehand")): $result"
    [ -e "$out" ] && cp -r "$out" "$work/failed-$level"
    cp "$work/stderr" "$work/failed-$level.stderr" ;;
  esac
  clear_tmpfs
done
printf '%-8s %8s %8s %8s %8s\n' "$kind" levels "(a) ok" "(b) err" failures
printf '%-8s %8d %8d %8d %8d\n' "" "$levels" "$a" "$b" "$failures"
[ $a -gt 0 ] || { echo "FAIL: no level had room for the run"; exit 1; }
[ $b -gt 0 ] || { echo "FAIL: no level ran out of room"; exit 1; }
[ $failures = 0 ]
