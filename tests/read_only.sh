#!/usr/bin/env bash
# Folders that take no new files: an impact whose --out is to be made in one, an impact whose --out is one, and
# analyse writing its JSON into one (--out, and beside its input by default) each exit 2 at once with one line naming
# the folder, and leave the folder as it was. The folder holds a finished impact's files and is made immutable
# (chattr +i), which binds root too (a mode without write bits binds every user but root); for another user a mode
# without write bits is used. Skipped (77) where neither makes the folder refuse a new file.
# Usage: read_only.sh IMPACT_PROGRAM ANALYSE_PROGRAM TINY_BED   (works in a temporary folder of its own, removed when
# the test passes)
set -u
here=$(dirname "$0")
. "$here/work_folder.sh"
impact=$(realpath "$1") analyse=$(realpath "$2") bed=$(realpath "$3") # the cases run in folders of their own
make_work_folder read-only
locked=$work/locked
"$impact" --from "$bed" --rest-window 1e-5 --v0 1 --h0 0.01 --threads 1 --out "$locked" > "$work/impact.log" 2>&1 ||
  { echo "FAIL: the impact that fills the folder failed"; tail -2 "$work/impact.log"; exit 1; }
unlock() { if [ "$(id -u)" = 0 ]; then chattr -i "$locked"; else chmod u+w "$locked"; fi; }
if [ "$(id -u)" = 0 ]; then chattr +i "$locked" 2> "$work/chattr.err"; else chmod a-w "$locked"; fi
trap 'rc=$?; unlock 2> /dev/null; (exit $rc); end_work_folder' EXIT
if touch "$locked/probe" 2> /dev/null; then
  reason=$(head -1 "$work/chattr.err" 2> /dev/null)
  trap - EXIT
  unlock 2> /dev/null
  rm -rf "$work_folder"
  echo "skipped: the folder still takes new files${reason:+ ($reason)}"
  exit 77
fi
contents() { (cd "$locked" && ls -A && md5sum -- *); }
before=$(contents)
status=0
# refused: NAME REGEX -- COMMAND...: exit 2, one line on stderr matching REGEX (expect_error.sh), the folder unchanged
refused() {
  local name=$1 result
  result=$("$here/expect_error.sh" "$@")
  case $result in
  "ok: status 2: "*) echo "$name: $result" ;;
  ok:*) echo "FAIL: $name: not exit 2: $result"; status=1 ;;
  *) echo "FAIL: $name: $result"; status=1 ;;
  esac
  [ "$(contents)" = "$before" ] || { echo "FAIL: $name changed the folder"; status=1; }
}
run=(--from "$bed" --rest-window 1e-5 --threads 1)
refused impact_in_locked "^error: cannot create output directory '$locked/out': " -- "$impact" "${run[@]}" --out "$locked/out"
refused impact_locked "^error: cannot write into output directory '$locked': " -- "$impact" "${run[@]}" --out "$locked"
refused analyse_out "^error: cannot write output file $locked/reduce.json: cannot create files in folder '$locked': " \
  -- "$analyse" reduce "$locked" --out "$locked/reduce.json"
refused analyse_beside "^error: cannot write output file $locked/impact-reduce.json: cannot create files in folder '$locked': " \
  -- "$analyse" reduce "$locked"
exit $status
