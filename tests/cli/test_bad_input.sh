# Bad input stops before any work: exit status 2, exactly one line on stderr,
# "error: <file>:<line>: ...", and nothing already in the output folder is touched.
source "$(dirname "$0")/common.sh"
python3 "$SRC/tests/data/make_cloud.py" 20 "$WORK/good.csv" 1
passed=0
expect_error() {  # name, expected "file:line" prefix (regex), command...
  local name=$1 where=$2
  shift 2
  set +e
  "$@" > "$WORK/stdout" 2> "$WORK/stderr"
  local status=$?
  set -e
  [ "$status" -eq 2 ] || fail "$name: exit status $status, expected 2 ($(cat "$WORK/stderr"))"
  [ "$(wc -l < "$WORK/stderr")" -eq 1 ] || fail "$name: expected one line on stderr, got: $(cat "$WORK/stderr")"
  grep -Eq "^error: $where: .+" "$WORK/stderr" || fail "$name: '$(cat "$WORK/stderr")' does not match 'error: $where: ...'"
  passed=$((passed + 1))
}
scenario() {  # file, extra TOML lines for [simulation] / sections
  printf '[simulation]\ntype = "free"\nsteps = 10\n[particles]\nfile = "good.csv"\n%s\n' "$2" > "$1"
}
run() { "$DEMCRETE" run "$@" --quiet --out "$WORK/never"; }

scenario "$WORK/unknown.toml" '[concrete]
zeta3 = 1.0'
expect_error "unknown key" ".*unknown.toml:7" run "$WORK/unknown.toml"

scenario "$WORK/type.toml" '[concrete]
young_pa = "big"'
expect_error "wrong type" ".*type.toml:7" run "$WORK/type.toml"

scenario "$WORK/range.toml" '[concrete]
zeta1 = -2.0'
expect_error "out of range" ".*range.toml:7" run "$WORK/range.toml"

expect_error "missing scenario" ".*nothere.toml:0" run "$WORK/nothere.toml"

printf '[simulation]\ntype = "free"\nsteps = 10\n[particles]\nfile = "absent.csv"\n' > "$WORK/nofile.toml"
expect_error "missing particle file" ".*nofile.toml:5" run "$WORK/nofile.toml"

printf '[simulation]\ntype = "free"\nsteps = = 10\n' > "$WORK/malformed.toml"
expect_error "malformed TOML" ".*malformed.toml:3" run "$WORK/malformed.toml"

printf 'x,y,z,radius,vx,vy,vz,material,fixed\n0,0,0,0.01,0,0,0,concrete,0\n0,0,1,0.01,0,0\n' > "$WORK/short.csv"
printf '[simulation]\ntype = "free"\nsteps = 10\n[particles]\nfile = "short.csv"\n' > "$WORK/short.toml"
expect_error "malformed CSV" ".*short.csv:3" run "$WORK/short.toml"

printf 'x,y,z,radius,vx,vy,vz,material,fixed\n0,0,0,0.01,0,0,0,concrete,0\n0,0,1,0,0,0,0,concrete,0\n' > "$WORK/radius.csv"
printf '[simulation]\ntype = "free"\nsteps = 10\n[particles]\nfile = "radius.csv"\n' > "$WORK/radius.toml"
expect_error "radius <= 0" ".*radius.csv:3" run "$WORK/radius.toml"

printf 'x,y,z,radius,vx,vy,vz,material,fixed\n0,0,0,0.01,0,nan,0,concrete,0\n' > "$WORK/nan.csv"
printf '[simulation]\ntype = "free"\nsteps = 10\n[particles]\nfile = "nan.csv"\n' > "$WORK/nan.toml"
expect_error "NaN in CSV" ".*nan.csv:2" run "$WORK/nan.toml"

scenario "$WORK/ok.toml" ""
expect_error "NaN in --set" "--set:0" run "$WORK/ok.toml" --set simulation.damping=nan
expect_error "unknown --set key" "--set:0" run "$WORK/ok.toml" --set simulation.dampin=0.1
expect_error "bad command line" "command line:0" "$DEMCRETE" run "$WORK/ok.toml" --threads
[ ! -e "$WORK/never" ] || fail "a refused run created its output folder"

# An existing, non-empty output folder is never destroyed.
mkdir -p "$WORK/previous" && echo "precious" > "$WORK/previous/summary.json"
expect_error "existing --out" ".*previous:0" "$DEMCRETE" run "$WORK/ok.toml" --quiet --out "$WORK/previous"
[ "$(cat "$WORK/previous/summary.json")" = "precious" ] || fail "earlier results were overwritten"
# The default folder moves on to a fresh one and says so.
(cd "$WORK" && "$DEMCRETE" run ok.toml > first.txt && "$DEMCRETE" run ok.toml > second.txt)
[ -f "$WORK/out/ok/summary.json" ] && [ -f "$WORK/out/ok-2/summary.json" ] || fail "default output folders"
grep -q "out/ok-2" "$WORK/second.txt" || fail "the second run does not say where it wrote"
passed=$((passed + 1))
echo "$passed passed, 0 failed"
