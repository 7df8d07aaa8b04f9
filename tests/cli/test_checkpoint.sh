# Checkpoint and restart on a bonded block: a run stopped by SIGINT or SIGTERM
# writes a checkpoint, summary.json with "completed": false, one line on stderr,
# and exits 130 or 143; `run --restart` then ends with final.csv and series.csv
# identical to the bit with the run never stopped, at 1 and 2 threads. A damaged
# checkpoint, one from another version, or none: one error line, exit 2.
source "$(dirname "$0")/common.sh"
write_block_scenario() {  # file steps
  sed "s/^steps = .*/steps = $2/" "$SRC/tests/data/bonded-block.toml" > "$1"
}
write_block_scenario "$WORK/block.toml" 4000
export DEMCRETE_TOOLS="$WORK/no-tools"  # no plots: not what is tested here, and slow
"$DEMCRETE" run "$WORK/block.toml" --out "$WORK/ref" --threads 1 --quiet > /dev/null || fail "reference run"
grep -q '"completed": true' "$WORK/ref/summary.json" || fail "a whole run has completed: true"

# Stopped by a signal at some moment, continued on the other thread count.
stop_and_restart() {  # signal expected_status threads_before threads_after
  local dir="$WORK/$1-$3-$4"
  "$DEMCRETE" run "$WORK/block.toml" --out "$dir" --threads "$3" > "$dir.out" 2> "$dir.err" &
  local pid=$!
  # After the first checkpoint, at a moment that varies from run to run.
  signal_mid_run "$1" "$pid" "$dir" "$WORK/ref/series.csv"
  local status=0
  wait "$pid" || status=$?
  [ "$status" -eq "$2" ] || fail "SIG$1: exit status $status, expected $2 ($(cat "$dir.err"))"
  grep -q '"completed": false' "$dir/summary.json" || fail "SIG$1: summary.json lacks completed: false"
  [ "$(grep -c "stopped by SIG$1" "$dir.err")" -eq 1 ] || fail "SIG$1: no line on stderr: $(cat "$dir.err")"
  /usr/bin/python3 "$SRC/tests/data/check_run_files.py" "$dir" 256 || fail "SIG$1: a file is not whole"
  "$DEMCRETE" run --restart "$dir" --threads "$4" --quiet > /dev/null || fail "SIG$1: restart failed"
  grep -q '"completed": true' "$dir/summary.json" || fail "SIG$1: the restarted run has completed: true"
  cmp "$WORK/ref/final.csv" "$dir/final.csv" || fail "SIG$1 at $3 threads, restart at $4: final.csv differs"
  cmp "$WORK/ref/series.csv" "$dir/series.csv" || fail "SIG$1 at $3 threads, restart at $4: series.csv differs"
  cmp "$WORK/ref/vtk/particles.pvd" "$dir/vtk/particles.pvd" || fail "SIG$1: particles.pvd differs"
}
stop_and_restart INT 130 1 2
stop_and_restart TERM 143 2 1

# A specimen (hydrostatic, and oedometric with its lateral faces held: its loading
# phase, its curve and maximum are the scenario's own state): stopped by SIGTERM,
# restarted, the same bits and summary; its state keeps the names of format 1 (a
# rename needs kCheckpointFormat raised).
export DEMCRETE_CACHE="$WORK/cache"
cube=(--set specimen.edge_m=0.04 --set specimen.max_mean_stress_pa=50e6 --set packing.r_min_m=0.0035
      --set packing.r_max_m=0.007 --set simulation.checkpoint_every_steps=100)
specimen_restart() {  # example name "state names" [--set ...]
  local example=$1 name=$2 names=$3 status=0 pid
  shift 3
  "$DEMCRETE" run "$SRC/examples/$example" --out "$WORK/$name-ref" --threads 2 --quiet "${cube[@]}" "$@" > /dev/null ||
    fail "$name reference run"
  "$DEMCRETE" run "$SRC/examples/$example" --out "$WORK/$name" --threads 1 --quiet "${cube[@]}" "$@" > /dev/null 2>&1 &
  pid=$!
  signal_mid_run TERM "$pid" "$WORK/$name" "$WORK/$name-ref/series.csv"
  wait "$pid" || status=$?
  [ "$status" -eq 143 ] || fail "$name: exit status $status after SIGTERM"
  if /usr/bin/python3 -c "import h5py" 2> /dev/null; then
    /usr/bin/python3 - "$WORK/$name/checkpoint-0.h5" "$names" <<'PY' || fail "$name: the scenario state's names"
import sys, h5py
with h5py.File(sys.argv[1], "r") as f:
    names = sorted(f["scenario_state/names"][()].decode().split())
assert names == sorted(sys.argv[2].split()), names
PY
  fi
  "$DEMCRETE" run --restart "$WORK/$name" --threads 2 --quiet > /dev/null || fail "$name: restart failed"
  for f in final.csv series.csv; do cmp "$WORK/$name-ref/$f" "$WORK/$name/$f" || fail "$name: $f differs"; done
  /usr/bin/python3 - "$WORK/$name-ref/summary.json" "$WORK/$name/summary.json" <<'PY' || fail "$name: summary.json differs"
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:])
timing = {"wall_s", "particle_steps_per_s", "threads", "packing"}
diff = [k for k in a if k not in timing and a[k] != b.get(k)]
assert not diff, diff
assert a["stop_reason"] == "unloaded", a.get("stop_reason")
PY
}
specimen_restart hydrostatic.toml hydrostatic "curve_strain curve_stress phase"
specimen_restart oedometric-slab.toml oedometric "axial_lateral_at_max curve_strain curve_stress phase" \
  --set specimen.strain_rate_s=15

# Off a terminal: a progress record every 5 % on stderr; none with --quiet;
# the scenario line on stdout.
write_block_scenario "$WORK/short.toml" 400
"$DEMCRETE" run "$WORK/short.toml" --out "$WORK/progress" --threads 1 > "$WORK/progress.out" 2> "$WORK/progress.err" ||
  fail "progress run"
head -1 "$WORK/progress.out" | grep -q "^demcrete: scenario block" || fail "no scenario line first on stdout"
for p in $(seq 5 5 95); do
  grep -q "^progress: $p %, step $((p * 4))/400, t = " "$WORK/progress.err" || fail "no progress record at $p %"
done
"$DEMCRETE" run "$WORK/short.toml" --out "$WORK/quiet" --threads 1 --quiet > /dev/null 2> "$WORK/quiet.err"
[ ! -s "$WORK/quiet.err" ] || fail "--quiet still writes to stderr: $(head -2 "$WORK/quiet.err")"

# The checkpoint, read with a real HDF5 reader.
ck="$WORK/ref/checkpoint-0.h5"
if /usr/bin/python3 -c "import h5py" 2> /dev/null; then
  /usr/bin/python3 - "$ck" <<'PY' || fail "the checkpoint does not read back with h5py"
import sys, h5py
with h5py.File(sys.argv[1], "r") as f:
    assert f.attrs["format"] == b"demcrete checkpoint"
    assert f.attrs["format_version"] == 1
    assert f["particles/position"].shape == (256, 3)
    assert f["interactions/d_init"].shape == f["interactions/first"].shape
    assert f["simulation"].attrs["step_count"] % 50 == 0
    assert b"fcc_block_m" in f["run/scenario_text"][()]
PY
else
  echo "note: /usr/bin/python3 has no h5py (Debian python3-h5py): the HDF5 read-back is skipped"
fi

# Bad checkpoints: one line "error: FILE: ...", exit 2, nothing run.
expect_refused() {  # folder pattern what
  local status=0
  "$DEMCRETE" run --restart "$1" > "$WORK/bad.out" 2> "$WORK/bad.err" || status=$?
  [ "$status" -eq 2 ] || fail "$3: exit status $status, expected 2"
  [ "$(wc -l < "$WORK/bad.err")" -eq 1 ] || fail "$3: not one line: $(cat "$WORK/bad.err")"
  grep -Eq "$2" "$WORK/bad.err" || fail "$3: unexpected message: $(cat "$WORK/bad.err")"
}
bad_copy() {  # name: a copy of the reference folder with only checkpoint-0.h5
  rm -rf "$WORK/$1"
  cp -r "$WORK/ref" "$WORK/$1"
  rm -f "$WORK/$1/checkpoint-1.h5"
  echo "$WORK/$1/checkpoint-0.h5"
}
f=$(bad_copy truncated)
truncate -s 5000 "$f"
expect_refused "$WORK/truncated" "^error: .*checkpoint-0\.h5: " "a truncated checkpoint"
if /usr/bin/python3 -c "import h5py" 2> /dev/null; then
  f=$(bad_copy flipped)
  /usr/bin/python3 - "$f" <<'PY'
import sys, h5py
with h5py.File(sys.argv[1], "r") as h:
    offset = h["particles/velocity"].id.get_offset() + 100
with open(sys.argv[1], "r+b") as out:
    out.seek(offset)
    byte = out.read(1)
    out.seek(offset)
    out.write(bytes([byte[0] ^ 0x10]))
PY
  expect_refused "$WORK/flipped" "^error: .*checkpoint-0\.h5: damaged: the checksum" "a flipped byte"
  f=$(bad_copy version)
  /usr/bin/python3 -c "import sys, h5py, numpy; h5py.File(sys.argv[1], 'r+').attrs['demcrete_version'] = numpy.bytes_('0.0.1')" "$f"
  expect_refused "$WORK/version" "^error: .*checkpoint-0\.h5: written by demcrete 0\.0\.1, this is demcrete " "another version"
  f=$(bad_copy format)
  /usr/bin/python3 -c "import sys, h5py, numpy; h5py.File(sys.argv[1], 'r+').attrs['format_version'] = numpy.int64(99)" "$f"
  expect_refused "$WORK/format" "^error: .*checkpoint-0\.h5: checkpoint format 99" "another format"
fi
mkdir -p "$WORK/empty"
expect_refused "$WORK/empty" "^error: .*empty: no checkpoint" "a folder without checkpoints"
status=0
"$DEMCRETE" run --restart "$WORK/ref" --set simulation.steps=5 > /dev/null 2> "$WORK/bad.err" || status=$?
[ "$status" -eq 2 ] && grep -q "^error: --restart" "$WORK/bad.err" || fail "--restart with --set: status $status"
echo "1 passed, 0 failed"
