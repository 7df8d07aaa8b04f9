# Sourced by the bonded-block benchmarks (scale.sh, yade_block.sh, mpi_block.sh):
# the peer benchmark's FCC block (../shared/bench/make_block.py) as DIR/block.csv and
# the demcrete scenario that runs it, DIR/block.toml: links within 1.5 (R_i + R_j),
# Cundall damping 0.1, no VTK, a series row every SERIES_EVERY steps.
write_block_scenario() {  # python make_block n dir steps series_every
  "$1" "$2" "$3" "$4/block.csv" > /dev/null
  cat > "$4/block.toml" <<TOML
[simulation]
type = "free"
steps = $5
cohesive = true
damping = 0.1
vtk_every = -1
series_every = $6
[particles]
file = "block.csv"
[concrete]
interaction_range = 1.5
TOML
}
