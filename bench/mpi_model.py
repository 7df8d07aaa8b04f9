#!/usr/bin/env python3
"""Strong and weak scaling of one run over MPI ranks, modelled from the figures
measured on this machine (docs/performance.md, "MPI ranks: measured, and
modelled to 64 nodes"). Prints, for P nodes of one rank each, the time of a step
split into its parts and the parallel efficiency, for the exchange as it is and,
for comparison, with the checkpoints gathered on rank 0 and written by it.

usage: bench/mpi_model.py [DES=2e6] [CHECKPOINT_EVERY=0]  (a checkpoint every
CHECKPOINT_EVERY steps, 0: none; each rank writes its own DEs and interactions
in its piece, nothing copied; a VTK snapshot, written in pieces, and a series
row copy nothing; a section, a handful in an impact, sends rank 0 the rows of
the DEs and links at its plane, and is left out)
"""
import math
import sys

DES = float(sys.argv[1]) if len(sys.argv) > 1 else 2e6
CHECKPOINT_EVERY = int(sys.argv[2]) if len(sys.argv) > 2 else 0

# Assumed: a node of 16 cores steps 2e7 DEs a second (this machine's 2 cores
# step 5.3e6 on the 320k block); a network of 10 GB/s and 2 us a message.
NODE_RATE = 2e7          # particle-steps/s
BANDWIDTH = 10e9         # B/s
LATENCY = 2e-6           # s per message
STEPS_PER_BUILD = 50     # the reference impact: 95 builds in its first 4,400 steps

# Measured (bench/mpi_border.sh 320000 10 "2 4 8 16 32", the block in Morton order):
# the messages a rank sends a step, as measured up to 32 ranks, taken as 20 on
# 64; and (bench/partition_cut.py on the same block) the bytes the busiest rank
# sends a step, which the step waits for, about BORDER_B x m^(2/3) for m DEs a
# rank (2.49 kB at 16 ranks, 2.59 kB at 32, 3.01 kB at 64; the mean rank sends
# 1.9 kB; on a plate 6:6:1, the wall's shape, 2.16, 2.49 and 2.67 kB).
BORDER_B = 2.6e3
MESSAGES = {1: 0.0, 2: 1.5, 4: 4.5, 8: 9.38, 16: 14.44, 32: 18.38}
def messages(p):
    return MESSAGES.get(p, 20.0)

# Counted (bench/partition_cut.py --morton on the plate of 385,574 DEs): the
# work of the busiest rank over the mean, against the DEs a rank: the shares are
# whole blocks of 2,048 DEs, whose granularity tells below about 10,000 DEs a rank.
IMBALANCE = [(6024, 1.321), (12049, 1.047), (24098, 1.030), (48196, 1.025), (96393, 1.020), (192787, 1.010)]
def imbalance(m):
    if m <= IMBALANCE[0][0]:
        return IMBALANCE[0][1]
    for (m0, i0), (m1, i1) in zip(IMBALANCE, IMBALANCE[1:]):
        if m <= m1:
            t = math.log(m / m0) / math.log(m1 / m0)
            return i0 + t * (i1 - i0)
    return IMBALANCE[-1][1]

# Measured: the build of the neighbour list is 3.9 % of the reference impact's
# step (bench/README.md); 3.65 % is the search for candidate pairs (perf, its
# first 2 ms on 1 thread) and 0.25 % the merge into the store and the wall and
# missile contact lists, both of which each rank does for its share.
SEARCH_FRACTION, MERGE_FRACTION = 0.0365, 0.0025
# Measured (bench/mpi_build.sh 3e-4 "2 4 8 16", the reference impact on 2 to 16
# ranks): at a build a rank sends the ghost layer of its neighbours' shares and
# the DEs the new shares lack, 2.9-3.1 times the DE records it sends a step
# (80 B against 72 B each); every rank receives every rank's list of cells, one
# cell per 6.8 DEs (8 B each); about ten collectives (the tables of counts,
# the lists of cells and contacts, a flag). On the block, the DE records are 36 %
# of the bytes a step sends (bench/mpi_border.sh, 16 and 32 ranks).
GHOST_OVER_STEP_DES = 3.1
DE_SHARE_OF_BORDER = 0.36
DES_PER_CELL, CELL_B = 6.8, 8
BUILD_COLLECTIVES = 10
# Assumed: each rank tests every other rank's cells against its own (a box,
# then a binary search for the few inside it) at 2 ns a cell.
CELL_TEST_S = 2e-9
# A checkpoint: each rank writes its own DEs (140 B each) and interactions (92 B
# each, 8.5 a DE: docs/reliability.md) in its piece. Gathered instead: every DE
# (120 B: position, velocity, spin, force, torque) copied to every rank, every
# interaction (84 B) to rank 0, which writes them all. Assumed: each node writes
# 1 GB/s, the file system taking all nodes' at once.
DE_COPY_B, INTERACTION_COPY_B = 120, 84 * 8.5
DE_FILE_B, INTERACTIONS_FILE_B = 140, 92 * 8.5
WRITE_BANDWIDTH = 1e9    # B/s a node


def step_parts(des, p, gathered):
    """Seconds of a step on each of P ranks: the divided computing, the list's
    build, the border exchange, and the copies at a build and the writing at a
    checkpoint (a step's share of them). At a build: the ghost layer, the lists
    of cells and the collectives. A checkpoint: each rank writing its piece, or,
    gathered, copied whole to rank 0 and written by it."""
    m = des / p
    compute = des / NODE_RATE
    busiest = 1.0 if p == 1 else imbalance(m)  # the step waits for the busiest rank
    divided = compute * (1 - SEARCH_FRACTION - MERGE_FRACTION) / p * busiest
    build = compute * (SEARCH_FRACTION + MERGE_FRACTION) / p * busiest
    border = 0.0 if p == 1 else BORDER_B * m ** (2 / 3) / BANDWIDTH + messages(p) * LATENCY
    if p > 1:
        ghost = GHOST_OVER_STEP_DES * DE_SHARE_OF_BORDER * 80 / 72 * BORDER_B * m ** (2 / 3) / BANDWIDTH
        cells = des / DES_PER_CELL * (CELL_B * (p - 1) / p / BANDWIDTH + CELL_TEST_S)
        collectives = BUILD_COLLECTIVES * math.log2(p) * LATENCY + messages(p) * LATENCY
        build += (ghost + cells + collectives) / STEPS_PER_BUILD
    checkpoint = 0.0
    if CHECKPOINT_EVERY:
        if gathered:
            copy = (DE_COPY_B + INTERACTION_COPY_B) * des * (p - 1) / p / BANDWIDTH
            checkpoint = copy + (INTERACTIONS_FILE_B + DE_FILE_B) * des / WRITE_BANDWIDTH
        else:
            checkpoint = (INTERACTIONS_FILE_B + DE_FILE_B) * m / WRITE_BANDWIDTH
        checkpoint /= CHECKPOINT_EVERY
    return divided, build, border, checkpoint


def table(title, des_of):
    print(title)
    print(f"{'nodes':>5}  {'DEs a rank':>10}  {'computing':>9}  {'list':>7}  {'border':>7}  {'ckpt':>7}  "
          f"{'step':>9}  {'eff.':>4}  {'gathered: step':>14}  {'eff.':>4}")
    for p in (1, 4, 16, 64):
        des = des_of(p)
        d, b, x, w = step_parts(des, p, False)
        step, gathered = d + b + x + w, sum(step_parts(des, p, True))
        ideal = sum(step_parts(des, 1, False)) / p  # one node's step, checkpoints included, divided
        ms = lambda t: f"{t * 1e3:.2f} ms"
        print(f"{p:5d}  {des / p:10.0f}  {ms(d):>9}  {ms(b):>7}  {ms(x):>7}  {ms(w):>7}  "
              f"{ms(step):>9}  {ideal / step:4.0%}  {ms(gathered):>14}  {ideal / gathered:4.0%}")
    print()


print(f"a checkpoint every {CHECKPOINT_EVERY} steps" if CHECKPOINT_EVERY else "no checkpoints (VTK snapshots copy nothing)")
table(f"strong scaling: {DES:.0f} DEs on P nodes", lambda p: DES)
table(f"weak scaling: {DES / 16:.0f} DEs a node", lambda p: DES / 16 * p)
