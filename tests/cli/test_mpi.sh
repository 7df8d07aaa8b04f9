# One run on 1, 2 and 3 MPI ranks, 1 and 2 threads each (and 4 ranks for the
# block), gives the same bits (final.csv, series.csv, the sections): a bonded block, the
# uniaxial test and 0.5 ms of the reference impact (also with the shares moved
# at every other build of the list); the energy at t = 0 of overlapping spheres,
# set up by share, to the last bit. A run stopped on 2 ranks, its checkpoints in
# pieces, restarts on 1 and on 3 to the same bits (the block; the reference impact
# on 3, through its builds); killed by SIGKILL again and again on 2 ranks, it
# restarts to the same bits; a divergence one rank finds stops every rank with
# one rank's line; a refused folder stops every rank with exit 2 (docs/parallel.md).
source "$(dirname "$0")/common.sh"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1  # CI runs as root
export OMPI_MCA_rmaps_base_oversubscribe=1
# More threads than cores when 3 ranks take 2 each: idle threads sleep instead of spinning.
export OMP_WAIT_POLICY=PASSIVE
export DEMCRETE_CACHE=${DEMCRETE_CACHE:-$SRC/cache/packings}
on_ranks() {  # ranks threads out args...
  local ranks=$1 threads=$2 out=$3
  shift 3
  mpirun -np "$ranks" "$DEMCRETE" run "$@" --out "$out" --threads "$threads" --quiet --set simulation.vtk_every=-1
}
same_as() {  # reference_dir dir what
  cmp "$1/final.csv" "$2/final.csv" || fail "$3: final.csv differs from one rank's"
  cmp "$1/series.csv" "$2/series.csv" || fail "$3: series.csv differs from one rank's"
}
# Runs NAME on each RANKSxTHREADS pair, and compares it with the one-rank REFERENCE (and FILES).
check_on() {  # name reference files pairs args...
  local name=$1 reference=$2 files=$3 pairs=$4 f ranks threads
  shift 4
  for pair in $pairs; do
    ranks=${pair%x*} threads=${pair#*x}
    on_ranks "$ranks" "$threads" "$WORK/$name-$pair" "$@"
    same_as "$reference" "$WORK/$name-$pair" "$name, $ranks ranks x $threads threads"
    for f in $files; do cmp "$reference/$f" "$WORK/$name-$pair/$f" || fail "$name: $f differs"; done
  done
}

# Runs ARGS on 2 ranks into OUT and stops it by SIGTERM sent to one rank alone
# (the last started), as a rank's process may get it, once it has checkpointed
# and passed a quarter of REF_SERIES's rows: the ranks agree on it after the step
# and all stop there, not completed.
stop_on_2_ranks() {  # out ref_series args...
  local out=$1 ref_series=$2 pid ranks rank_pid="" status=0
  shift 2
  mpirun -np 2 "$DEMCRETE" run "$@" --out "$out" --threads 1 --quiet --set simulation.vtk_every=-1 < /dev/null &
  pid=$!
  # (One listing a poll: the ranks may start between two.)
  for _ in $(seq 3000); do
    ranks=$(pgrep -P "$pid" || true)
    if [ "$(grep -c . <<< "$ranks")" -ge 2 ]; then
      rank_pid=$(tail -1 <<< "$ranks")
      break
    fi
    sleep 0.01
  done
  [ -n "$rank_pid" ] || fail "no rank process found under mpirun"
  signal_mid_run TERM "$rank_pid" "$out" "$ref_series"
  wait "$pid" || status=$?
  [ "$status" -ne 0 ] || fail "the stopped run ($out) exited 0"
  grep -q '"completed": false' "$out/summary.json" || fail "the stopped run's summary ($out) does not say so"
}

passed=0

# A bonded block of 13,500 DEs: 7 blocks of 2,048 DEs to share out.
sed -e 's/fcc_block_m = \[0.06, 0.06, 0.06\]/fcc_block_m = [0.22, 0.22, 0.22]/' -e 's/0.062/0.222/' \
  "$SRC/tests/data/bonded-block.toml" > "$WORK/block.toml"
block_args=("$WORK/block.toml" --set simulation.steps=300 --set simulation.checkpoint_every_steps=0)
"$DEMCRETE" run "${block_args[@]}" --out "$WORK/block-1x1" --threads 1 --quiet --set simulation.vtk_every=-1
grep -q '"n_particles": 13500' "$WORK/block-1x1/summary.json" || fail "the block is not of 13,500 DEs"
check_on block "$WORK/block-1x1" "" "1x2 2x1 2x2 3x1 3x2 4x1" "${block_args[@]}"
grep -q '"ranks": 3' "$WORK/block-3x2/summary.json" || fail "summary.json does not say 3 ranks"
grep -q '"threads": 2' "$WORK/block-3x2/summary.json" || fail "summary.json does not say 2 threads"
[ -z "$(find "$WORK/block-2x1" -name '*.h5')" ] || fail "a checkpoint was written with checkpoints off"
# VTK snapshots at steps that are not series rows, written in pieces (each rank
# its DEs and links, rank 0 the .pvtu listing them; the first, at t = 0, too: each
# rank holds its share from the set-up on): the same DEs and links as one rank's.
"$DEMCRETE" run "${block_args[@]}" --out "$WORK/block-vtk-1" --threads 1 --quiet --set simulation.vtk_every=70
timeout 300 mpirun -np 2 "$DEMCRETE" run "${block_args[@]}" --out "$WORK/block-vtk-2" --threads 1 --quiet \
  --set simulation.vtk_every=70 || fail "2 ranks with VTK snapshots: exit $?"
same_as "$WORK/block-vtk-1" "$WORK/block-vtk-2" "block with VTK, 2 ranks"
[ -f "$WORK/block-vtk-2/vtk/links_00000000_1.vtu" ] || fail "no piece of rank 1 at t = 0"
[ -f "$WORK/block-vtk-2/vtk/particles_00000140_1.vtu" ] || fail "no piece of rank 1 at step 140"
/usr/bin/python3 "$SRC/tests/data/same_snapshots.py" "$WORK/block-vtk-1" "$WORK/block-vtk-2" ||
  fail "the snapshots on 2 ranks differ from one rank's"
/usr/bin/python3 "$SRC/tests/data/check_run_files.py" "$WORK/block-vtk-2" 13500 || fail "a file of the run on 2 ranks"
passed=$((passed + 1))

# The uniaxial test (2,338 DEs: one block of 2,048 on a rank, the rest on another; a third rank has none).
uni_args=("$SRC/examples/uniaxial.toml" --set simulation.steps=1500)
on_ranks 1 1 "$WORK/uni-1x1" "${uni_args[@]}"
check_on uniaxial "$WORK/uni-1x1" "" "2x1 3x2" "${uni_args[@]}"
passed=$((passed + 1))

# 0.5 ms of the reference impact (39,023 DEs).
ref_args=("$SRC/examples/impact-reference.toml" --set simulation.duration_s=0.0005)
on_ranks 1 2 "$WORK/ref-1x2" "${ref_args[@]}"
# The sections (at 0.35 and 0.5 ms and at the end), of each rank's rows: the same files.
ref_files="damage.csv $(cd "$WORK/ref-1x2" && echo sections/*.csv)"
[ "$(wc -w <<< "$ref_files")" -eq 7 ] || fail "the reference's 0.5 ms wrote other sections than three: $ref_files"
check_on reference "$WORK/ref-1x2" "$ref_files" "2x1 3x1" "${ref_args[@]}"
# A build sends each rank the DEs near its share (a layer), not every DE: over the
# 3 ranks, fewer than half the 2 x 39,023 records of every DE to both other ranks.
/usr/bin/python3 - "$WORK/reference-3x1/summary.json" <<'PY' || fail "a build on 3 ranks sent more than a layer of DEs"
import json, sys
s = json.load(open(sys.argv[1]))
sent, whole = s["build_de_records"], s["n_particles"] * (s["ranks"] - 1)
print(f"a build on 3 ranks: {sent:.0f} DE records sent, against {whole} for every DE")
sys.exit(0 if s["neighbour_rebuilds"] > 1 and 0 < sent < 0.5 * whole else 1)
PY
# The same with each cut one block further at every other build of the list, so
# that DEs and their interactions change rank at nearly every build (38 in the run),
# and the ghost layer's cells looked up in their sorted list (as when a DE has flown
# far away) rather than in a table.
export DEMCRETE_TEST_MOVE_SHARES=1 DEMCRETE_TEST_CELL_LIST=1
check_on reference-moved "$WORK/ref-1x2" "$ref_files" "3x1" "${ref_args[@]}"
unset DEMCRETE_TEST_MOVE_SHARES DEMCRETE_TEST_CELL_LIST
passed=$((passed + 1))

# The set-up by share: FCC spheres 1 % larger than their spacing, unbonded, so that
# t = 0 holds the elastic energy of some 50,000 overlapping contacts (their sum
# over the whole store's blocks of 2,048 interactions, which the ranks' shares
# split) and the time step's bound over every DE: the same to the last bit
# (summary.json's 17 digits) on 2 and 3 ranks as on one.
/usr/bin/python3 - "$WORK/overlap.csv" <<'PY'
import sys
r, a, cells = 0.005, 0.005 * 2 * 2 ** 0.5, 13
with open(sys.argv[1], "w") as f:
    f.write("x,y,z,radius,vx,vy,vz,material,fixed\n")
    for i in range(cells):
        for j in range(cells):
            for k in range(cells):
                for bx, by, bz in ((0, 0, 0), (0.5, 0.5, 0), (0.5, 0, 0.5), (0, 0.5, 0.5)):
                    f.write(f"{(i + bx) * a!r},{(j + by) * a!r},{(k + bz) * a!r},{1.01 * r!r},0,0,0,concrete,0\n")
PY
printf '[simulation]\ntype = "free"\nsteps = 20\ncohesive = false\nseries_every = 10\n[particles]\nfile = "overlap.csv"\n' \
  > "$WORK/overlap.toml"
on_ranks 1 1 "$WORK/overlap-1" "$WORK/overlap.toml"
check_on overlap "$WORK/overlap-1" "" "2x1 3x1" "$WORK/overlap.toml"
for r in 2 3; do
  /usr/bin/python3 - "$WORK/overlap-1/summary.json" "$WORK/overlap-${r}x1/summary.json" <<'PY' ||
import json, sys
one, many = (json.load(open(p)) for p in sys.argv[1:])
print(f"t = 0: elastic energy {one['energy_j']['initial_total']!r} J, dt {one['dt_s']!r} s")
sys.exit(0 if one["energy_j"]["initial_total"] > 0 and one["energy_j"]["initial_total"] == many["energy_j"]["initial_total"]
         and one["dt_s"] == many["dt_s"] and one["n_particles"] > 2 * 2048 else 1)
PY
    fail "the set-up on $r ranks: another elastic energy at t = 0 or time step than one rank's"
done
passed=$((passed + 1))

# Stopped by SIGTERM on 2 ranks, continued on 1 and on 3: the bits of a run never stopped.
long_args=("$WORK/block.toml" --set simulation.steps=3000 --set simulation.checkpoint_every_steps=100)
"$DEMCRETE" run "${long_args[@]}" --out "$WORK/whole" --threads 1 --quiet --set simulation.vtk_every=-1
stop_on_2_ranks "$WORK/stopped" "$WORK/whole/series.csv" "${long_args[@]}"
cp -r "$WORK/stopped" "$WORK/stopped-3"
# Its checkpoints are in pieces: each rank's own interactions in a file of its own,
# listed by the main file.
ls "$WORK/stopped"/checkpoint-?.step-*.rank-1-of-2.h5 > /dev/null || fail "no checkpoint piece of rank 1"
/usr/bin/python3 "$SRC/tests/data/check_run_files.py" "$WORK/stopped" 13500 || fail "a file of the run stopped on 2 ranks"
"$DEMCRETE" run --restart "$WORK/stopped" --threads 1 --quiet || fail "restart on 1 rank"
mpirun -np 3 "$DEMCRETE" run --restart "$WORK/stopped-3" --threads 1 --quiet || fail "restart on 3 ranks"
same_as "$WORK/whole" "$WORK/stopped" "stopped on 2 ranks, continued on 1"
same_as "$WORK/whole" "$WORK/stopped-3" "stopped on 2 ranks, continued on 3"
# The checkpoints written since are one file on 1 rank, 3 pieces on 3; the pieces they replaced are gone.
[ -z "$(find "$WORK/stopped" -name 'checkpoint-?.step-*')" ] || fail "continued on 1 rank: pieces left"
[ -z "$(find "$WORK/stopped-3" -name 'checkpoint-?.step-*-of-2.h5')" ] || fail "continued on 3 ranks: 2 ranks' pieces left"
for d in stopped stopped-3; do
  /usr/bin/python3 "$SRC/tests/data/check_run_files.py" "$WORK/$d" 13500 || fail "a file of $d, continued"
done
# A restart on 2 ranks with nothing to restart from: rank 0's line, exit 2 on every rank.
mkdir -p "$WORK/no-checkpoint"
status=0
mpirun -np 2 "$DEMCRETE" run --restart "$WORK/no-checkpoint" --quiet 2> "$WORK/err.txt" || status=$?
[ "$status" -eq 2 ] || fail "a restart without a checkpoint on 2 ranks: exit $status, not 2"
head -1 "$WORK/err.txt" | grep -q "^error: $WORK/no-checkpoint: no checkpoint-0.h5 or checkpoint-1.h5" ||
  fail "a restart without a checkpoint on 2 ranks: $(head -1 "$WORK/err.txt")"
# The same for the reference impact, whose list is built every few tens of steps:
# on 3 ranks the builds after the restart start from the whole state the
# checkpoint holds and move the shares (DEMCRETE_TEST_MOVE_SHARES).
stop_on_2_ranks "$WORK/ref-stopped" "$WORK/ref-1x2/series.csv" "${ref_args[@]}" \
  --set simulation.checkpoint_every_steps=200
DEMCRETE_TEST_MOVE_SHARES=1 mpirun -np 3 "$DEMCRETE" run --restart "$WORK/ref-stopped" --threads 1 --quiet ||
  fail "the reference impact: restart on 3 ranks"
same_as "$WORK/ref-1x2" "$WORK/ref-stopped" "the reference impact stopped on 2 ranks, continued on 3"
passed=$((passed + 1))

# SIGKILL at random moments on 2 ranks (both ranks at once, as when a node is
# lost): restarted on 2 ranks from the last checkpoint (or from the start) each
# time, every file whole after each kill (the checkpoints' pieces listed and
# readable), and each run, finished at last, has the bits of one rank's run.
export DEMCRETE_TOOLS="$WORK/no-tools"  # no plots: the kills are for the time loop
kill_args=("$WORK/block.toml" --set simulation.steps=1000 --set simulation.checkpoint_every_steps=25
  --set simulation.vtk_every=-1)
"$DEMCRETE" run "${kill_args[@]}" --out "$WORK/kill-ref" --threads 1 --quiet
kills=0 restarts=0 runs=0
while [ "$kills" -lt "${KILLS:-5}" ]; do
  dir="$WORK/killed-$runs"
  runs=$((runs + 1))
  while true; do
    if [ -e "$dir/checkpoint-0.h5" ]; then
      mpirun -np 2 "$DEMCRETE" run --restart "$dir" --threads 1 --quiet > /dev/null 2> "$WORK/err.txt" < /dev/null &
      restarts=$((restarts + 1))
    else
      rm -rf "$dir"
      mpirun -np 2 "$DEMCRETE" run "${kill_args[@]}" --out "$dir" --threads 1 --quiet > /dev/null 2> "$WORK/err.txt" \
        < /dev/null &
    fi
    pid=$!
    sleep "$((RANDOM % 3)).$((RANDOM % 10))$((RANDOM % 10))"
    ranks=$(pgrep -P "$pid" || true)
    # shellcheck disable=SC2086 # (one pid a word)
    if [ -n "$ranks" ] && kill -KILL $ranks 2> /dev/null; then
      wait "$pid" 2> /dev/null || true
      kills=$((kills + 1))
      /usr/bin/python3 "$SRC/tests/data/check_run_files.py" "$dir" 13500 || fail "after kill $kills on 2 ranks: a file"
      grep -q '"completed": true' "$dir/summary.json" 2> /dev/null && break
    else
      wait "$pid" || fail "2 ranks, after $kills kills: exit $?: $(head -1 "$WORK/err.txt")"
      break
    fi
  done
  same_as "$WORK/kill-ref" "$dir" "run $runs killed on 2 ranks"
done
unset DEMCRETE_TOOLS
echo "2 ranks: $kills kills in $runs runs, $restarts restarts from a checkpoint; each run the bits of one rank's"
passed=$((passed + 1))

# A divergence one rank alone finds (DEMCRETE_TEST_NAN_AT_STEP: the last DE, which
# the last rank steps, turns NaN after that step): every rank stops at the next
# series row, exit 3, with one rank's line and series.csv. At step 20, a row, only
# that DE is NaN; from step 15 it has spread by the row, across the ranks' border.
for at in 20 15; do
  export DEMCRETE_TEST_NAN_AT_STEP=$at
  status=0
  "$DEMCRETE" run "${block_args[@]}" --out "$WORK/nan-$at-1" --threads 1 --quiet --set simulation.vtk_every=-1 \
    2> "$WORK/nan-1.txt" || status=$?
  [ "$status" -eq 3 ] || fail "NaN after step $at, 1 rank: exit $status, not 3"
  head -1 "$WORK/nan-1.txt" | grep -q "^error: diverged at step 20, t = .*: DE " || fail "NaN: $(head -1 "$WORK/nan-1.txt")"
  if [ "$at" = 20 ]; then
    grep -q ": DE 13499 velocity (.*nan" "$WORK/nan-1.txt" || fail "NaN after step 20: $(head -1 "$WORK/nan-1.txt")"
  fi
  for ranks in 2 3; do
    status=0
    timeout 300 mpirun -np "$ranks" "$DEMCRETE" run "${block_args[@]}" --out "$WORK/nan-$at-$ranks" --threads 1 \
      --quiet --set simulation.vtk_every=-1 2> "$WORK/nan-n.txt" || status=$?
    [ "$status" -eq 3 ] || fail "NaN after step $at, $ranks ranks: exit $status, not 3"
    [ "$(head -1 "$WORK/nan-n.txt" | sed "s|$WORK/nan-$at-$ranks|OUT|")" = \
      "$(head -1 "$WORK/nan-1.txt" | sed "s|$WORK/nan-$at-1|OUT|")" ] ||
      fail "NaN after step $at, $ranks ranks: $(head -1 "$WORK/nan-n.txt")"
    cmp "$WORK/nan-$at-1/series.csv" "$WORK/nan-$at-$ranks/series.csv" || fail "NaN after step $at, $ranks ranks: series.csv"
  done
done
unset DEMCRETE_TEST_NAN_AT_STEP
passed=$((passed + 1))

# Bad input on 2 ranks: one line first, exit 2, nothing left behind by the other rank.
status=0
mpirun -np 2 "$DEMCRETE" run "${block_args[@]}" --out "$WORK/block-1x1" --quiet 2> "$WORK/err.txt" || status=$?
[ "$status" -eq 2 ] || fail "a refused folder on 2 ranks: exit $status, not 2"
head -1 "$WORK/err.txt" | grep -q "^error: $WORK/block-1x1:0: output folder exists" || fail "first line: $(head -1 "$WORK/err.txt")"
status=0
mpirun -np 2 "$DEMCRETE" sweep "$WORK/block.toml" --vary simulation.steps=1,2 --out "$WORK/sweep" 2> "$WORK/err.txt" || status=$?
[ "$status" -eq 2 ] || fail "a sweep on 2 ranks: exit $status, not 2"
grep -q "^error: command line:0: only \`demcrete run\` runs on several MPI ranks" "$WORK/err.txt" || fail "sweep on 2 ranks: $(head -1 "$WORK/err.txt")"
[ ! -e "$WORK/sweep" ] || fail "the refused sweep wrote its folder"
passed=$((passed + 1))
echo "$passed passed, 0 failed"
