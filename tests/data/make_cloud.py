#!/usr/bin/env python3
"""Writes a random, non-overlapping polydisperse cloud of DEs with random
velocities inside the box [0, L]^3 (CSV import format), for the CLI tests.
usage: make_cloud.py N OUT.csv [seed] [box_m]"""
import random, sys
n = int(sys.argv[1]); out = sys.argv[2]
seed = int(sys.argv[3]) if len(sys.argv) > 3 else 1
box = float(sys.argv[4]) if len(sys.argv) > 4 else 0.1
rng = random.Random(seed)
spheres = []
while len(spheres) < n:
    r = rng.uniform(0.003, 0.006)
    x = [rng.uniform(r, box - r) for _ in range(3)]
    if all(sum((a - b) ** 2 for a, b in zip(x, s[:3])) > (r + s[3]) ** 2 for s in spheres):
        spheres.append(x + [r])
with open(out, "w") as f:
    f.write("x,y,z,radius,vx,vy,vz,material,fixed\n")
    for i, (x, y, z, r) in enumerate(spheres):
        v = [rng.uniform(-1, 1) for _ in range(3)]
        mat = "steel" if i % 7 == 0 else "concrete"
        f.write(f"{x!r},{y!r},{z!r},{r!r},{v[0]!r},{v[1]!r},{v[2]!r},{mat},{1 if i % 11 == 0 else 0}\n")
