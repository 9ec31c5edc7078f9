# Sourced by the resume tests. kill_after_checkpoint RESTART T_MIN LOG PROGRAM [ARGS...]: runs the program in the
# background (output to LOG), kills it with SIGKILL once its checkpoint RESTART records a time >= T_MIN [s] (or after
# 5 min), and prints the time of the checkpoint it left.
kill_after_checkpoint() {
  local restart=$1 tmin=$2 log=$3; shift 3
  "$@" > "$log" 2>&1 &
  local pid=$! i
  for i in $(seq 1 6000); do
    if [ -f "$restart" ] && awk -v t="$tmin" '/^timeStep/ {exit !($4 >= t)}' "$restart" 2>/dev/null; then break; fi
    sleep 0.05
  done
  kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
  awk '/^timeStep/ {print $4}' "$restart"
}
