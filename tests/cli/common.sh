# Shared by the CLI tests: $1 = demcrete binary, $2 = source folder.
set -euo pipefail
DEMCRETE=$1
SRC=$2
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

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
