# Sourced by the shell tests. make_work_folder NAME: makes a fresh folder of the test's own (mktemp -d under $TMPDIR,
# else /tmp) and puts its path in $work (and in $work_folder, which the script leaves alone); when the script exits,
# the folder is removed with its files if the status is 0, and kept, its path printed, otherwise.
make_work_folder() {
  work_folder=$(mktemp -d "${TMPDIR:-/tmp}/dpm-$1-XXXXXX") || { echo "FAIL: cannot make a temporary folder"; exit 1; }
  work=$work_folder
  trap end_work_folder EXIT
}
end_work_folder() {
  local rc=$?
  if [ $rc -eq 0 ]; then rm -rf "$work_folder"; else echo "kept the files of the failed test in $work_folder"; fi
  exit $rc
}
