# Shared by the CLI tests: $1 = demcrete binary, $2 = source folder.
set -euo pipefail
DEMCRETE=$1
SRC=$2
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# Sends SIGNAL to the run PID writing DIR once it has checkpointed and its series.csv
# has reached a row drawn between a quarter and three quarters of REF_SERIES's rows:
# a moment set by the run's progress, not by the clock, so that it falls within the
# run on a fast machine and on a slow one alike. Fails if the run ended first.
signal_mid_run() {  # signal pid dir ref_series
  local rows target written
  rows=$(grep -vc '^#' "$4")
  target=$((rows / 4 + RANDOM % (rows / 2 + 1)))
  for _ in $(seq 30000); do
    written=$(grep -vc '^#' "$3/series.csv" 2> /dev/null || true)
    [ -e "$3/checkpoint-0.h5" ] && [ "${written:-0}" -ge "$target" ] && break
    kill -0 "$2" 2> /dev/null || break
    sleep 0.01
  done
  [ -e "$3/checkpoint-0.h5" ] || fail "SIG$1: no checkpoint written"
  kill "-$1" "$2" || fail "SIG$1: the run ended before the signal (series row $target of $rows)"
}

# A box of six frictional walls around a cloud of DEs.
write_box_scenario() {  # file particles_csv steps
  cat > "$1" <<TOML
[simulation]
type = "free"
steps = $3
damping = 0.0
gravity = [0.0, 0.0, -9.81]
vtk_every = 50
[particles]
file = "$2"
[concrete]
young_pa = 1e8
friction_deg = 30.0
[[walls]]
point_m = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
friction_deg = 20.0
[[walls]]
point_m = [0.0, 0.0, 0.1]
normal = [0.0, 0.0, -1.0]
velocity_m_s = [0.0, 0.0, -0.5]
[[walls]]
point_m = [0.0, 0.0, 0.0]
normal = [1.0, 0.0, 0.0]
[[walls]]
point_m = [0.1, 0.0, 0.0]
normal = [-1.0, 0.0, 0.0]
[[walls]]
point_m = [0.0, 0.0, 0.0]
normal = [0.0, 1.0, 0.0]
[[walls]]
point_m = [0.0, 0.1, 0.0]
normal = [0.0, -1.0, 0.0]
TOML
}
