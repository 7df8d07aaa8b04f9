# `demcrete run --check`: the run's checks of its input and nothing else. Every
# shipped example (and the embedded default) passes: exit 0, one "ok:" line, no
# output folder, no packing cache. Bad input gets the run's own one-line error
# and exit status 2, the checks made before packing included.
source "$(dirname "$0")/common.sh"
export DEMCRETE_CACHE="$WORK/cache"
cd "$WORK"
passed=0
no_trace() {  # name: nothing was claimed, packed or written
  [ ! -e "$WORK/out" ] || fail "$1: --check created out/"
  [ ! -e "$WORK/cache" ] || fail "$1: --check packed (cache/ created)"
  [ ! -e "$WORK/never" ] || fail "$1: --check created its --out folder"
}
expect_ok() {  # name, command...
  local name=$1
  shift
  "$@" > "$WORK/stdout" 2> "$WORK/stderr" || fail "$name: exit status $?: $(cat "$WORK/stderr")"
  [ ! -s "$WORK/stderr" ] || fail "$name: wrote to stderr: $(cat "$WORK/stderr")"
  [ "$(wc -l < "$WORK/stdout")" -eq 1 ] && grep -Eq '^ok: .+ \(type [a-z]+, name .+\)$' "$WORK/stdout" \
    || fail "$name: expected one line 'ok: SCENARIO (type T, name N)', got: $(cat "$WORK/stdout")"
  no_trace "$name"
  passed=$((passed + 1))
}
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
  [ ! -s "$WORK/stdout" ] || fail "$name: printed '$(cat "$WORK/stdout")' besides the error"
  no_trace "$name"
  passed=$((passed + 1))
}

# Every example, whatever its name: a new one is covered as soon as it is added.
examples=("$SRC"/examples/*.toml)
[ "${#examples[@]}" -ge 1 ] && [ -f "${examples[0]}" ] || fail "no examples/*.toml found"
for example in "${examples[@]}"; do
  expect_ok "$(basename "$example")" "$DEMCRETE" run --check "$example"
  grep -q "^ok: $example (" "$WORK/stdout" || fail "$(basename "$example"): the ok line does not name the file"
done
expect_ok "the embedded default" "$DEMCRETE" run --check
grep -qx 'ok: <embedded:impact-reference> (type impact, name impact-reference)' "$WORK/stdout" \
  || fail "the embedded default: $(cat "$WORK/stdout")"
# With overrides, and with the rest of a run's command line (--out is not claimed).
expect_ok "--set" "$DEMCRETE" run --check "$SRC/examples/impact-reference.toml" --set missile.velocity_m_s=300 \
  --set simulation.name=faster --out "$WORK/never" --threads 2 --quiet
grep -q '(type impact, name faster)' "$WORK/stdout" || fail "--set: the override is not applied: $(cat "$WORK/stdout")"
expect_ok "the bonded block" "$DEMCRETE" run --check "$SRC/tests/data/bonded-block.toml"

# Bad input: the run's error line, exit status 2.
sed 's/^damping = 0.1$/damping = 0.1\ndampnig = 0.2/' "$SRC/examples/impact-reference.toml" > "$WORK/unknown.toml"
line=$(grep -n '^dampnig' "$WORK/unknown.toml" | cut -d: -f1)
[ -n "$line" ] || fail "could not write the unknown-key scenario"
expect_error "unknown key" ".*unknown.toml:$line" "$DEMCRETE" run --check "$WORK/unknown.toml"
grep -q "unknown key" "$WORK/stderr" || fail "unknown key: $(cat "$WORK/stderr")"
sed 's/^damping = 0.1$/damping = 1.5/' "$SRC/examples/impact-reference.toml" > "$WORK/range.toml"
line=$(grep -n '^damping = 1.5' "$WORK/range.toml" | cut -d: -f1)
[ -n "$line" ] || fail "could not write the out-of-range scenario"
expect_error "out of range" ".*range.toml:$line" "$DEMCRETE" run --check "$WORK/range.toml"
expect_error "out of range (--set)" "--set" "$DEMCRETE" run --check --set simulation.damping=-1
# A rule the impact checks before it packs the slab.
expect_error "missile wider than the slab" "--set" "$DEMCRETE" run --check --set missile.diameter_m=2
# A free scenario's particle file is read and its rows checked.
printf 'x,y,z,radius,vx,vy,vz,material,fixed\n0,0,0,0.01,0,0,0,concrete,0\n0,0,1,0,0,0,0,concrete,0\n' > "$WORK/radius.csv"
printf '[simulation]\ntype = "free"\nsteps = 10\n[particles]\nfile = "radius.csv"\n' > "$WORK/radius.toml"
expect_error "radius 0 in the particle file" ".*radius.csv:3" "$DEMCRETE" run --check "$WORK/radius.toml"
expect_error "an empty FCC block" "--set" "$DEMCRETE" run --check "$SRC/tests/data/bonded-block.toml" \
  --set particles.fcc_radius_m=0.05
echo "$passed passed, 0 failed"
