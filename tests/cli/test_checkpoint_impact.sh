# Checkpoint and restart on a short impact (a coarse reinforced slab, the
# missile, its contacts with their compaction history, the damping regions, the
# scenario's own maxima): stopped once by SIGTERM and once by SIGKILL at some
# moment, restarted on the other thread count, it ends with final.csv,
# series.csv, damage.csv and the final sections identical to the bit with the
# run never stopped. The checkpoint keeps the names of its format.
source "$(dirname "$0")/common.sh"
# The shared small impact, stopped earlier, sampled by default, checkpointed often.
sed -e 's/^duration_s = .*/duration_s = 0.0002/' -e '/^series_every = /d' -e 's/^vtk_every = .*/vtk_every = 200/' \
    -e 's/^damping = 0.1$/damping = 0.1\ncheckpoint_every_steps = 50/' "$SRC/tests/data/small-impact.toml" > "$WORK/small.toml"
grep -q "^checkpoint_every_steps = 50" "$WORK/small.toml" || fail "the scenario was not derived"
export DEMCRETE_CACHE="$WORK/cache"
export DEMCRETE_TOOLS="$WORK/no-tools"  # no plots: not what is tested here, and slow
"$DEMCRETE" run "$WORK/small.toml" --out "$WORK/ref" --threads 2 --quiet > /dev/null || fail "reference run"

# The names in the file are its format: a checkpoint written by an earlier build of
# the same format_version must still restart. Renaming a group, dataset or attribute
# (or a scenario's state) needs kCheckpointFormat raised and the list refreshed.
check_names() {  # checkpoint
  if ! /usr/bin/python3 -c "import h5py" 2> /dev/null; then
    echo "note: /usr/bin/python3 has no h5py (Debian python3-h5py): the checkpoint's names are not checked"
    return 0
  fi
  /usr/bin/python3 - "$1" "$SRC/tests/data/checkpoint-format-1-impact-names.txt" <<'PY' || fail "the checkpoint's names are not those of format 1"
import sys, h5py
names = []
with h5py.File(sys.argv[1], "r") as f:
    assert f.attrs["format_version"] == 1, "format_version is not 1: write the new format's list"
    names += ["@" + a for a in f.attrs]
    def visit(name, o):
        names.append(name + ("/" if isinstance(o, h5py.Group) else ""))
        names.extend(name + "@" + a for a in o.attrs)
    f.visititems(visit)
expected = open(sys.argv[2]).read().split()
missing, extra = sorted(set(expected) - set(names)), sorted(set(names) - set(expected))
if missing or extra:
    print("missing:", " ".join(missing), "| new:", " ".join(extra))
    sys.exit(1)
PY
}

stop_and_restart() {  # signal threads_before threads_after
  local dir="$WORK/$1"
  "$DEMCRETE" run "$WORK/small.toml" --out "$dir" --threads "$2" --quiet > /dev/null 2> "$dir.err" &
  local pid=$!
  signal_mid_run "$1" "$pid" "$dir" "$WORK/ref/series.csv"
  wait "$pid" || true
  [ "$1" = TERM ] && check_names "$dir/checkpoint-0.h5"
  "$DEMCRETE" run --restart "$dir" --threads "$3" --quiet > /dev/null || fail "SIG$1: restart failed"
  for f in final.csv series.csv damage.csv sections/des_final.csv sections/links_final.csv; do
    cmp "$WORK/ref/$f" "$dir/$f" || fail "SIG$1 at $2 threads, restart at $3: $f differs"
  done
  grep -q '"completed": true' "$dir/summary.json" || fail "SIG$1: the restarted run lacks completed: true"
}
stop_and_restart TERM 1 2
stop_and_restart KILL 2 1
echo "1 passed, 0 failed"
