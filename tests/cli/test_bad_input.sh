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
expect_error "NaN in --set" "--set" run "$WORK/ok.toml" --set simulation.damping=nan
expect_error "unknown --set key" "--set" run "$WORK/ok.toml" --set simulation.dampin=0.1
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

# --- No shell, no escape ---------------------------------------------------------
# A scenario name is a plain file name: a quote, a '/', a leading '.' are refused,
# from --set and from the file (with its line); nothing runs, nothing is created.
expect_error "shell in --set name" "--set" run "$WORK/ok.toml" --set "simulation.name=x'; touch $WORK/PWNED; echo '"
expect_error "escaping --set name" "--set" run "$WORK/ok.toml" --set simulation.name=../../escape
expect_error "hidden name" "--set" run "$WORK/ok.toml" --set simulation.name=.hidden
expect_error "long name" "--set" run "$WORK/ok.toml" --set "simulation.name=$(printf 'a%.0s' $(seq 101))"
printf '[simulation]\ntype = "free"\nsteps = 10\nname = "../../escape"\n[particles]\nfile = "good.csv"\n' > "$WORK/escape.toml"
expect_error "escaping name in the file" ".*escape.toml:4" run "$WORK/escape.toml"
[ ! -e "$WORK/PWNED" ] && [ ! -e "$WORK/../escape" ] || fail "a name ran a command or escaped out/"
(cd "$WORK" && "$DEMCRETE" run ok.toml --quiet --set simulation.name=a.b_c-1) && [ -f "$WORK/out/a.b_c-1/summary.json" ] \
  || fail "a plain name with '.', '_', '-' is accepted"
# A file stem that is not a plain name gives a plain default name.
cp "$WORK/ok.toml" "$WORK/my run.toml"
(cd "$WORK" && "$DEMCRETE" run "my run.toml" --quiet) && [ -f "$WORK/out/my_run/summary.json" ] || fail "default name from 'my run.toml'"
# A quote in --out is a folder name like any other: no shell sees it (plots included).
"$DEMCRETE" run "$WORK/ok.toml" --quiet --out "$WORK/q'uote; touch $WORK/PWNED" \
  && [ -f "$WORK/q'uote; touch $WORK/PWNED/summary.json" ] && [ ! -e "$WORK/PWNED" ] || fail "a quote in --out"
# The output folder is checked before any work: one line, exit 2, nothing packed.
expect_error "unwritable --out" "/proc/x:0" "$DEMCRETE" run "$WORK/ok.toml" --quiet --out /proc/x
printf '[simulation]\ntype = "impact"\n' > "$WORK/impact.toml"
set +e
timeout 60 "$DEMCRETE" run "$WORK/impact.toml" --out /proc/x > "$WORK/stdout" 2> "$WORK/stderr"
status=$?
set -e
[ "$status" -eq 2 ] && [ "$(wc -l < "$WORK/stderr")" -eq 1 ] && [ ! -s "$WORK/stdout" ] \
  || fail "impact with --out /proc/x: status $status, $(cat "$WORK/stdout" "$WORK/stderr")"
passed=$((passed + 1))
echo "a file" > "$WORK/plainfile"
expect_error "--out is a file" ".*plainfile:0" "$DEMCRETE" run "$WORK/ok.toml" --quiet --out "$WORK/plainfile"
# A folder another run holds (its lock) is not taken, even when otherwise empty.
mkdir "$WORK/held" && echo 12345 > "$WORK/held/.demcrete-run.lock"
expect_error "folder held by another run" ".*held:0" "$DEMCRETE" run "$WORK/ok.toml" --quiet --out "$WORK/held"
# An empty folder is taken, and the lock is gone after the run.
mkdir "$WORK/empty"
"$DEMCRETE" run "$WORK/ok.toml" --quiet --out "$WORK/empty" && [ -f "$WORK/empty/summary.json" ] \
  && [ ! -e "$WORK/empty/.demcrete-run.lock" ] || fail "an empty --out is taken and released"
# Two runs started together never share a folder.
(cd "$WORK" && { "$DEMCRETE" run ok.toml --quiet --set simulation.name=race & "$DEMCRETE" run ok.toml --quiet --set simulation.name=race; wait; })
[ -f "$WORK/out/race/summary.json" ] && [ -f "$WORK/out/race-2/summary.json" ] || fail "two runs at once: $(ls "$WORK/out")"
passed=$((passed + 6))

# --- Input bounds: refused before any work, at their line ------------------------
csv_case() {  # name, row (line 3 of the CSV)
  printf 'x,y,z,radius,vx,vy,vz,material,fixed\n0.5,0.5,0.5,0.01,0,0,0,concrete,0\n%s\n' "$2" > "$WORK/$1.csv"
  printf '[simulation]\ntype = "free"\nsteps = 10\n[particles]\nfile = "%s.csv"\n' "$1" > "$WORK/$1.toml"
  expect_error "CSV $1" ".*$1.csv:3" run "$WORK/$1.toml"
}
csv_case same_position "0.5,0.5,0.5,0.02,1,0,0,steel,0"
csv_case huge_radius "0,0,0,1e300,0,0,0,concrete,0"
csv_case tiny_radius "0,0,0,1e-300,0,0,0,concrete,0"
csv_case fast "0,0,0,0.01,1e300,0,0,concrete,0"
csv_case far "1e308,-1e308,0,0.01,0,0,0,concrete,0"
expect_error "gravity -1e300 (--set)" "--set" run "$WORK/ok.toml" --set "simulation.gravity=[0,0,-1e300]"
scenario "$WORK/gravity.toml" '[concrete]
density_kg_m3 = 1e-300'
expect_error "density 1e-300" ".*gravity.toml:7" run "$WORK/gravity.toml"
expect_error "steps 1e18" "--set" run "$WORK/ok.toml" --set simulation.steps=1e18
expect_error "duration 1e20" "--set" run "$WORK/ok.toml" --set simulation.duration_s=1e20
expect_error "duration rounds to 0 steps" "simulation.duration_s" run "$WORK/ok.toml" --set simulation.duration_s=1e-30
printf '[simulation]\ntype = "free"\n\nsteps = 0\n[particles]\nfile = "good.csv"\n' > "$WORK/zero.toml"
expect_error "steps = 0 at its line" ".*zero.toml:4" run "$WORK/zero.toml"
printf '[simulation]\ntype = "impact"\n\nduration_s = 0\n' > "$WORK/zero_d.toml"
expect_error "duration_s = 0 at its line" ".*zero_d.toml:4" run "$WORK/zero_d.toml"
expect_error "a huge FCC block" "--set" run "$WORK/ok.toml" --set particles.file= --set particles.fcc_radius_m=1e-6 \
  --set "particles.fcc_block_m=[1000,1000,1000]"
[ ! -e "$WORK/never" ] || fail "a refused run created its output folder"
# formula and law never print NaN or inf: refused, one line.
expect_error "formula overflow" "formula" "$DEMCRETE" formula li-chen --mass_kg 1e6 --velocity_m_s 1e4 --diameter_m 1e-300
expect_error "formula nan" "--mass_kg" "$DEMCRETE" formula fullard --mass_kg nan --diameter_m 0.3 --thickness_m 0.2
expect_error "formula 1e300" "--velocity_m_s" "$DEMCRETE" formula li-chen --mass_kg 30 --velocity_m_s 1e300 --diameter_m 0.3
printf 'u_m,s_m,theta_rad\n0,0,0\n-1e300,0,0\n' > "$WORK/far.csv"
expect_error "law u = -1e300" ".*far.csv:3" "$DEMCRETE" law --history "$WORK/far.csv"
[ ! -s "$WORK/stdout" ] || fail "law printed rows before refusing"

# A rule over several keys is reported at the line of the last of them.
printf '[simulation]\ntype = "impact"\n[slab]\nsize_m = [1.0, 1.0, 0.2]\n\nfixed_border_m = 0.6\n' > "$WORK/border.toml"
expect_error "fixed border wider than the slab" ".*border.toml:6" run "$WORK/border.toml"

# --- Readers: regular files under a size limit, messages short, one line ---------
mkfifo "$WORK/fifo"
expect_error "scenario FIFO" ".*fifo:0" timeout 10 "$DEMCRETE" run "$WORK/fifo" --quiet --out "$WORK/never"
expect_error "scenario /dev/zero" "/dev/zero:0" timeout 10 "$DEMCRETE" run /dev/zero --quiet --out "$WORK/never"
expect_error "history FIFO" ".*fifo:0" timeout 10 "$DEMCRETE" law --history "$WORK/fifo"
expect_error "history /dev/zero" "/dev/zero:0" timeout 10 "$DEMCRETE" law --history /dev/zero
printf '[simulation]\ntype = "free"\nsteps = 10\n[particles]\nfile = "fifo"\n' > "$WORK/fifo_csv.toml"
expect_error "particle CSV FIFO" ".*fifo_csv.toml:5" timeout 10 "$DEMCRETE" run "$WORK/fifo_csv.toml" --quiet --out "$WORK/never"
head -c 2000000 /dev/zero | tr '\0' '#' > "$WORK/big.toml"
expect_error "scenario over 1 MiB" ".*big.toml:0" run "$WORK/big.toml"
grep -q "at most 1 MiB" "$WORK/stderr" || fail "the size limit is not said: $(cat "$WORK/stderr")"
# A long name or key is cut in the message, not echoed whole.
long=$(head -c 100000 /dev/zero | tr '\0' 'k')
expect_error "long --set key" "--set" run "$WORK/ok.toml" --set "concrete.$long=1"
expect_error "long name" "--set" run "$WORK/ok.toml" --set "simulation.name=$long"
printf '[concrete]\n%s = 1\n' "$long" > "$WORK/longkey.toml"
expect_error "long key in a file" ".*longkey.toml:2" run "$WORK/longkey.toml"
[ "$(wc -c < "$WORK/stderr")" -lt 1200 ] || fail "a long key is echoed whole ($(wc -c < "$WORK/stderr") bytes)"
# Control bytes: a newline or a NUL never cuts or splits a message.
expect_error "newline in --set" "--set" run "$WORK/ok.toml" --set "simulation.name=a
b"
grep -q 'control byte' "$WORK/stderr" || fail "newline in --set: $(cat "$WORK/stderr")"
printf '[simulation]\ntype = "free"\nname = "a\001b"\n' > "$WORK/ctrl.toml"
expect_error "control byte in the file" ".*ctrl.toml:3" run "$WORK/ctrl.toml"
printf '[simulation]\ntype = "free"\nst\000eps = 1\n' > "$WORK/nul.toml"
expect_error "NUL in the file" ".*nul.toml:3" run "$WORK/nul.toml"
# One CSV rule: the history takes comments and blank lines, refuses a header alone.
printf '# a comment\n\nu_m,s_m,theta_rad\n# another\n0,0,0\n\n-1e-6,0,0\n' > "$WORK/commented.csv"
"$DEMCRETE" law --history "$WORK/commented.csv" > "$WORK/law.csv" && [ "$(wc -l < "$WORK/law.csv")" -eq 3 ] \
  || fail "law refuses the comment lines the particle CSV takes"
passed=$((passed + 1))
printf 'u_m,s_m,theta_rad\n' > "$WORK/header_only.csv"
expect_error "history header only" ".*header_only.csv:1" "$DEMCRETE" law --history "$WORK/header_only.csv"
# --keys lists what is accepted, --threads says its range in a few digits.
"$DEMCRETE" run --keys > "$WORK/keys.txt"
! grep -q 'sweep\|ogive' "$WORK/keys.txt" || fail "--keys lists values that are refused"
grep -q '^simulation.steps .*\[1, 10000000000\]' "$WORK/keys.txt" || fail "--keys steps range"
expect_error "--threads -1" "command line:0" "$DEMCRETE" run "$WORK/ok.toml" --threads -1
! grep -Eq '[0-9]{20}' "$WORK/stderr" || fail "--threads range: $(cat "$WORK/stderr")"
echo "$passed passed, 0 failed"
