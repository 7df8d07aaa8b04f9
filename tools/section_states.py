#!/usr/bin/python3
"""The concrete links of an impact's section by state, and of them those that have
ever hardened (docs/validation.md, What does not match).

usage: tools/section_states.py OUT/sections/links_TAG.csv [...]

For each section file (written by an impact run at its section times and at the end:
the links within the band around the mid-plane), the concrete links (steel links left
out) in each state (SPEC 3.1), split by `ever_hardened`, and the links that have ever
hardened and are broken now."""
import csv
import os
import sys
from collections import Counter

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from demcrete_tools.readers import InputError  # noqa: E402

STATES = ("elastic", "hardening1", "hardening2", "unloading", "softening", "broken")


def read_links(path):
    if not os.path.isfile(path):
        raise InputError(f"{path}:0", "no such section file")
    with open(path, newline="") as f:
        lines = [line for line in f if not line.startswith("#")]
    rows = list(csv.DictReader(lines))
    for name in ("state", "ever_hardened", "steel"):
        if rows and name not in rows[0]:
            raise InputError(f"{path}:1", f"no column {name}: not a links section")
    return [r for r in rows if r["steel"] != "1"]


def report(path):
    links = read_links(path)
    count = Counter((r["state"], r["ever_hardened"] == "1") for r in links)
    ever = sum(v for (_, e), v in count.items() if e)
    print(f"{path}: {len(links)} concrete links, {ever} ever hardened")
    print(f"{'state':>12} {'links':>7} {'of them ever hardened':>22}")
    for state in STATES + tuple(sorted({s for s, _ in count} - set(STATES))):
        total = count[(state, False)] + count[(state, True)]
        if total:
            print(f"{state:>12} {total:7d} {count[(state, True)]:22d}")
    broken = count[("broken", True)]
    share = f"{100.0 * broken / ever:.1f} %" if ever else "-"
    print(f"ever hardened and broken now: {broken} of {ever} ({share})\n")


def main(argv):
    if len(argv) < 2:
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2
    try:
        for path in argv[1:]:
            report(path)
    except InputError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
