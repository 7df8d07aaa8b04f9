#!/usr/bin/python3
"""The concrete links of an impact's section by state, and of them those that have
ever hardened (docs/validation.md, What does not match).

usage: tools/section_states.py OUT/sections/links_TAG.csv [...]

For each section file (written by an impact run at its section times and at the end:
the links within the band around the mid-plane), the concrete links (steel links left
out) in each state (SPEC 3.1), split by `ever_hardened`, and the links that have ever
hardened and are broken now, and of them those that lost their cohesion by sliding."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from demcrete_tools.impact_tables import for_each, section_states  # noqa: E402

if __name__ == "__main__":
    sys.exit(for_each(sys.argv, __doc__.split("\n\n")[1], section_states))
