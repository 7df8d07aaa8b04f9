#!/usr/bin/python3
"""Every file a run left in its folder is whole and readable, whenever it was
stopped (SIGKILL included): summary.json, final.csv, series.csv (every row
complete), the .pvd indexes and each snapshot they list (with VTK's own reader; a
.pvtu of a run on several MPI ranks with every piece it lists),
damage.csv and the sections, and the checkpoints (with HDF5's, h5py, when installed;
a checkpoint of several ranks with every piece it lists, and no other piece).
Hidden ".NAME.tmp" temporaries are not outputs and are left out.
usage: check_run_files.py OUT_DIR N_DES"""
import csv, json, os, sys
import xml.etree.ElementTree as ET

out, n = sys.argv[1], int(sys.argv[2])
failures = []
def check(cond, what):
    if not cond:
        failures.append(what)

def path(*parts):
    return os.path.join(out, *parts)

if os.path.exists(path("summary.json")):
    summary = json.load(open(path("summary.json")))
    check(isinstance(summary.get("completed"), bool), "summary.json has completed: true or false")
if os.path.exists(path("final.csv")):
    rows = list(csv.reader(open(path("final.csv"))))
    check(rows[0] == "x,y,z,radius,vx,vy,vz,material,fixed".split(","), "final.csv header")
    check(len(rows) == n + 1 and all(len(r) == 9 for r in rows[1:]), "final.csv: one whole row per DE")
if os.path.exists(path("series.csv")):
    text = open(path("series.csv")).read()
    check(text.endswith("\n"), "series.csv ends with a whole row")
    rows = list(csv.reader(text.splitlines()))
    check(len(rows) >= 1 and rows[0][0] == "t_s", "series.csv header")
    check(all(len(r) == len(rows[0]) for r in rows), "series.csv: every row has every column")
    for r in rows[1:]:
        [float(v) for v in r]
for name in ["damage.csv"] + [os.path.join("sections", f) for f in
                              (os.listdir(path("sections")) if os.path.isdir(path("sections")) else [])]:
    if os.path.exists(path(name)) and not os.path.basename(name).startswith("."):
        text = open(path(name)).read()
        check(text.endswith("\n"), f"{name} ends with a whole line")
for pvd in ["particles.pvd", "links.pvd", "bodies.pvd"]:
    if not os.path.exists(path("vtk", pvd)):
        continue
    root = ET.parse(path("vtk", pvd)).getroot()
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
    from demcrete_tools.readers import vtk_snapshot_reader
    for d in root.findall(".//DataSet"):
        f = path("vtk", d.get("file"))
        check(os.path.exists(f), f"{pvd} lists {d.get('file')}, which exists")
        if f.endswith(".pvtu"):  # a run on several MPI ranks: every piece it lists is there
            for piece in ET.parse(f).getroot().findall(".//Piece"):
                check(os.path.exists(path("vtk", piece.get("Source"))), f"{d.get('file')} lists {piece.get('Source')}")
        reader = vtk_snapshot_reader(f)
        reader.SetFileName(f)
        reader.Update()
        check(reader.GetOutput().GetNumberOfPoints() > 0, f"{d.get('file')} reads with points")
try:
    import h5py
except ImportError:
    h5py = None
    print("check_run_files: h5py is missing (Debian python3-h5py): the checkpoints are not read back here")
listed = set()
for k in range(2):
    f = path(f"checkpoint-{k}.h5")
    if h5py is None or not os.path.exists(f):
        continue
    with h5py.File(f, "r") as h:
        check(h.attrs["format"] == b"demcrete checkpoint", f"{f}: format attribute")
        h.visititems(lambda name, item: item[()] if isinstance(item, h5py.Dataset) else None)
        if h.attrs["format_version"] == 1:
            check(h["particles/position"].shape == (n, 3), f"{f}: particles/position is N x 3")
            continue
        # Written on several MPI ranks: its DEs and interactions in pieces, one a rank.
        files = h["pieces/files"][()].decode().split()
        des, interactions = h["pieces/des"][()], h["pieces/interactions"][()]
        check(len(files) == len(des) == len(interactions) > 0, f"{f}: lists its pieces and their rows")
        check(sum(des) == n, f"{f}: its pieces hold the N DEs")
        for r, (piece, m, k) in enumerate(zip(files, des, interactions)):
            listed.add(piece)
            with h5py.File(path(piece), "r") as p:
                check(p.attrs["format"] == b"demcrete checkpoint piece", f"{piece}: format attribute")
                check(p["piece"].attrs["rank"] == r, f"{piece}: is the piece of rank {r}")
                check(p["particles/position"].shape == (m, 3), f"{piece}: holds the {m} DEs {f} lists")
                check(p["interactions/first"].shape == (k,), f"{piece}: holds the {k} interactions {f} lists")
                p.visititems(lambda name, item: item[()] if isinstance(item, h5py.Dataset) else None)
# The pieces in the folder are those the checkpoints list (those they replaced
# are removed) once the run has ended (summary.json): a killed run may leave the
# pieces of a checkpoint whose main file it had not written yet.
if h5py is not None and os.path.exists(path("summary.json")):
    for name in os.listdir(out):
        if name.startswith("checkpoint-") and name.count(".") > 1:
            check(name in listed, f"{name}: a checkpoint piece that no checkpoint lists")

if failures:
    print("FAIL:", "; ".join(failures))
    sys.exit(1)
