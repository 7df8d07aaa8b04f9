#!/usr/bin/env python3
"""What the shares' shape costs at the borders: the shares demcrete uses (whole
blocks of 2,048 DEs, contiguous in the DEs' Morton order, cut at equal work;
docs/parallel.md) against recursive coordinate bisection (RCB, the partition
Zoltan's RCB computes: each cut along the longest extent at the weighted
median), of the DEs one by one and of the 2,048-DE blocks (what the summation
rule of docs/parallel.md would allow). Counted, for P ranks, from a one-rank
checkpoint's DE positions and interactions: the work imbalance (the largest
rank's work over the mean), the bytes the busiest rank sends a step (72 B a DE
record, one for each other rank that reads the DE; 88 B an interaction record,
to the rank that steps its `second`), the mean over the ranks, and the most
ranks one rank sends to. Nothing is run: counts from the state.

usage: bench/partition_cut.py [--morton] CHECKPOINT.h5 [RANKS="2 4 8 16 32 64"]
(a format-1 checkpoint: written by one rank; /usr/bin/python3 has h5py).
--morton: the DEs put in Morton order first (cells R_min wide, as the slab and
specimen builders order them: build/spatial_order.cpp), for a state in another
order (an FCC block of the free scenario comes in lattice order).
"""
import sys

import h5py
import numpy as np

BLOCK = 2048           # DEs a unit of the shares (core/parallel.hpp, kBlock)
MAX_FORCE_BLOCK = 1024  # core/simulation.hpp, kMaxForceBlock
DE_RECORD, INTERACTION_RECORD = 72, 88  # bytes (docs/parallel.md)


def force_block_size(n):
    size = 1
    while size < (n + 31) // 32:
        size *= 2
    return min(max(size, 64), MAX_FORCE_BLOCK)


def weights(n, first, second):
    """Each DE's work as the shares weigh it: itself, its interactions as `first`,
    and those as `second` that the gather adds (their `first` in an earlier force block)."""
    fb = force_block_size(n)
    w = np.ones(n)
    np.add.at(w, first, 1.0)
    gathered = first < (second // fb) * fb
    np.add.at(w, second[gathered], 1.0)
    return w


def morton_shares(w, ranks):
    """demcrete's rule (core/decomposition.cpp, assign_ranks): whole blocks in
    order, cut where the running work reaches r/P of the total."""
    n = len(w)
    units = (n + BLOCK - 1) // BLOCK
    block_w = np.add.reduceat(w, np.arange(0, n, BLOCK))
    before = np.concatenate([[0.0], np.cumsum(block_w)])
    cuts = [0]
    for r in range(1, ranks):
        u = int(np.searchsorted(before, before[units] * r / ranks, side="left"))
        cuts.append(min(n, max(cuts[-1], u * BLOCK)))
    cuts.append(n)
    owner = np.empty(n, dtype=np.int64)
    for r in range(ranks):
        owner[cuts[r]:cuts[r + 1]] = r
    return owner


def rcb(points, w, ranks):
    """Recursive coordinate bisection: the parts split in two (P/2 and P - P/2),
    along the longest extent, at the weighted quantile of the first half."""
    owner = np.empty(len(w), dtype=np.int64)

    def split(index, parts, first_part):
        if parts == 1:
            owner[index] = first_part
            return
        p = points[index]
        axis = int(np.argmax(p.max(axis=0) - p.min(axis=0)))
        order = index[np.argsort(p[:, axis], kind="stable")]
        running = np.cumsum(w[order])
        left = parts // 2
        at = int(np.searchsorted(running, running[-1] * left / parts, side="left")) + 1
        split(order[:at], left, first_part)
        split(order[at:], parts - left, first_part + left)

    split(np.arange(len(w)), ranks, 0)
    return owner


def rcb_of_blocks(positions, w, ranks):
    """RCB of the 2,048-DE blocks (at their centroids, weighed by their work): each
    block wholly on one rank."""
    n = len(w)
    starts = np.arange(0, n, BLOCK)
    counts = np.diff(np.append(starts, n))
    centroids = np.add.reduceat(positions, starts, axis=0) / counts[:, None]
    block_owner = rcb(centroids, np.add.reduceat(w, starts), ranks)
    return np.repeat(block_owner, counts)


def border(owner, w, first, second, ranks):
    a, b = owner[first], owner[second]
    cut = a != b
    sent = np.zeros(ranks)
    # An interaction record from the rank that computes it (first's) to second's.
    np.add.at(sent, a[cut], INTERACTION_RECORD)
    # A DE record to each other rank that reads the DE: (DE, reader) pairs, once each.
    de = np.concatenate([first[cut], second[cut]])
    reader = np.concatenate([b[cut], a[cut]])
    pairs = np.unique(de * ranks + reader)
    de, reader = pairs // ranks, pairs % ranks
    np.add.at(sent, owner[de], DE_RECORD)
    peers = np.zeros(ranks)
    links = np.unique(np.concatenate([owner[de] * ranks + reader, a[cut] * ranks + b[cut]]))
    np.add.at(peers, links // ranks, 1)
    work = np.bincount(owner, weights=w, minlength=ranks)
    return work.max() / work.mean(), sent.max(), sent.mean(), int(peers.max())


def morton_order(positions, cell):
    """The DEs' order along the Z-curve of cells `cell` wide (x the lowest bit)."""
    c = ((positions - positions.min(axis=0)) / cell).astype(np.int64)
    key = np.zeros(len(positions), dtype=np.int64)
    for bit in range(21):
        for a in range(3):
            key |= ((c[:, a] >> bit) & 1) << (3 * bit + a)
    return np.argsort(key, kind="stable")


def kd_order(positions, leaf=32):
    """The leaves of a k-d tree in order: each node split in two halves of its DEs
    along its longest extent, down to `leaf` DEs (an order that could stand in for
    the Morton one: fixed at the set-up, whatever the ranks)."""
    out = []
    stack = [np.arange(len(positions))]
    while stack:
        index = stack.pop()
        if len(index) <= leaf:
            out.append(index)
            continue
        p = positions[index]
        axis = int(np.argmax(p.max(axis=0) - p.min(axis=0)))
        order = index[np.argsort(p[:, axis], kind="stable")]
        half = len(order) // 2
        stack.append(order[half:])  # (popped after the first half: the halves in order)
        stack.append(order[:half])
    return np.concatenate(out)


def renumbered(order, positions, first, second):
    """The state with DE order[k] renumbered k (each interaction's ends kept lower first)."""
    new_index = np.empty(len(order), dtype=np.int64)
    new_index[order] = np.arange(len(order))
    a, b = new_index[first], new_index[second]
    return positions[order], np.minimum(a, b), np.maximum(a, b)


def main():
    args = sys.argv[1:]
    reorder = bool(args) and args[0] == "--morton"
    args = args[1:] if reorder else args
    if not args:
        sys.exit(__doc__)
    rank_counts = [int(r) for r in (args[1] if len(args) > 1 else "2 4 8 16 32 64").split()]
    with h5py.File(args[0], "r") as f:
        positions = np.asarray(f["particles/position"]).reshape(-1, 3)
        radius = np.asarray(f["particles/radius"])
        first = np.asarray(f["interactions/first"]).astype(np.int64)
        second = np.asarray(f["interactions/second"]).astype(np.int64)
    n = len(positions)
    if reorder:
        positions, first, second = renumbered(morton_order(positions, radius.min()), positions, first, second)
    w = weights(n, first, second)
    print(f"{n} DEs, {len(first)} interactions ({len(first) / n:.2f} a DE)")
    print("| ranks | DEs a rank | shares | work imbalance | kB sent by the busiest rank | mean kB a rank | most peers |")
    print("|---:|---:|---|---:|---:|---:|---:|")
    kd_positions, kd_first, kd_second = renumbered(kd_order(positions), positions, first, second)
    kd_w = weights(n, kd_first, kd_second)
    for ranks in rank_counts:
        for name, owner, state in (
                ("Morton runs of blocks (demcrete)", morton_shares(w, ranks), (w, first, second)),
                ("RCB of the DEs", rcb(positions, w, ranks), (w, first, second)),
                ("RCB of the blocks", rcb_of_blocks(positions, w, ranks), (w, first, second)),
                ("k-d order runs of blocks", morton_shares(kd_w, ranks), (kd_w, kd_first, kd_second))):
            imbalance, busiest, mean, peers = border(owner, *state, ranks)
            print(f"| {ranks} | {n // ranks:,} | {name} | {imbalance:.3f} | {busiest / 1e3:,.0f} | {mean / 1e3:,.0f} | "
                  f"{peers} |")


if __name__ == "__main__":
    main()
