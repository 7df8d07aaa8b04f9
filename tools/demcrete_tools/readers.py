"""Readers of a run's output folder: summary.json, series.csv, the CSV tables (final.csv,
damage.csv, sections/links_<tag>.csv) and the VTK snapshot index. Column names carry
their units (t_s, penetration_m, axial_stress_pa) as the files do.

InputError is a bad input that stops a command (exit 2); Skip is an optional plot that
cannot be made from the run's data (a warning, the other plots are still made)."""
import csv
import json
import math
import os
import sys
import xml.etree.ElementTree as ET

import numpy as np


class InputError(Exception):
    """A bad input file: where (path:line) and what."""

    def __init__(self, where, what):
        super().__init__(f"{where}: {what}")
        self.where = where
        self.what = what


class Skip(Exception):
    """An optional plot that cannot be made from this run's data."""


def warn(msg):
    print(f"warning: {msg}", file=sys.stderr)


def read_series(out):
    """Columns of OUT/series.csv as {name: numpy array}, in file order.
    A truncated last row (a run still writing) is dropped with a warning."""
    path = os.path.join(out, "series.csv")
    if not os.path.isfile(path):
        raise InputError(f"{out}:0", "no series.csv in this folder")
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f)]
    if not rows or not rows[0]:
        raise InputError(f"{path}:1", "empty file, expected a header line of column names")
    header = [h.strip() for h in rows[0]]
    data = []
    for number, row in enumerate(rows[1:], start=2):
        if not row:
            continue
        if len(row) != len(header):
            if number == len(rows):
                warn(f"{path}:{number}: truncated last row dropped")
                continue
            raise InputError(f"{path}:{number}", f"{len(row)} fields, the header has {len(header)}")
        try:
            data.append([float(v) for v in row])
        except ValueError as e:
            raise InputError(f"{path}:{number}", f"not a number ({e})") from None
    if not data:
        raise InputError(f"{path}:2", "no data rows")
    table = np.array(data, dtype=float)
    return {name: table[:, i] for i, name in enumerate(header)}


def read_summary(out):
    path = os.path.join(out, "summary.json")
    if not os.path.isfile(path):
        return {}
    try:
        with open(path) as f:
            value = json.load(f)
        return value if isinstance(value, dict) else {}
    except (OSError, ValueError) as e:
        warn(f"{path}:0: unreadable summary ({e}), plotting without it")
        return {}


def need(series, *names):
    missing = [n for n in names if n not in series]
    if missing:
        raise Skip("series.csv lacks " + ", ".join(missing))
    return [series[n] for n in names]


def number(summary, key):
    v = summary.get(key)
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) else None


def nested(summary, *keys):
    """summary[k1][k2]... or None when a level is missing."""
    value = summary
    for key in keys:
        if not isinstance(value, dict) or key not in value:
            return None
        value = value[key]
    return value


def nested_number(summary, *keys):
    """A finite number at summary[k1][k2]..., else None."""
    value = nested(summary, *keys)
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    return float(value) if ok else None


def concrete_law(summary):
    """The concrete law of a run ("hardening", "brittle") when its summary names it, else None."""
    for keys in (("concrete_law",), ("concrete", "law"), ("law",), ("parameters", "concrete.law"),
                 ("parameters", "concrete", "law"), ("params", "concrete", "law")):
        value = nested(summary, *keys)
        if isinstance(value, str) and value:
            return value
    return None


def slab_geometry(summary):
    """(thickness H, [Lx, Ly, Lz] or None, rebar layer depths from the impact face) from the summary."""
    size = nested(summary, "slab", "size_m")
    if not (isinstance(size, list) and len(size) == 3
            and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in size)):
        size = None
    thickness = nested_number(summary, "slab", "thickness_m")
    if thickness is None and size is not None:
        thickness = float(size[2])
    depths = nested(summary, "slab", "rebar_layer_depths_m")
    depths = sorted(float(d) for d in depths if isinstance(d, (int, float)) and not isinstance(d, bool)) \
        if isinstance(depths, list) else []
    return thickness, ([float(v) for v in size] if size is not None else None), depths


def read_table(path, comment=True):
    """A CSV file with a header as ({comment key: value}, {column: array}); numeric columns as
    floats, the others as arrays of strings. A first line "# k=v k2=v2 ..." gives the dict."""
    meta = {}
    with open(path, newline="") as f:
        lines = f.read().splitlines()
    first = 0
    if comment and lines and lines[0].startswith("#"):
        for word in lines[0][1:].split():
            if "=" in word:
                key, value = word.split("=", 1)
                try:
                    meta[key] = float(value)
                except ValueError:
                    meta[key] = value
        first = 1
    rows = [r for r in csv.reader(lines[first:]) if r]
    if not rows:
        raise Skip(f"{path}: empty file")
    header = [h.strip() for h in rows[0]]
    body = [r for r in rows[1:] if len(r) == len(header)]
    columns = {}
    for i, column in enumerate(header):
        values = [r[i].strip() for r in body]
        try:
            columns[column] = np.array([float(v) for v in values], dtype=float)
        except ValueError:
            columns[column] = np.array(values, dtype=object)
    return meta, columns


def need_columns(table, path, *names):
    missing = [n for n in names if n not in table]
    if missing:
        raise Skip(f"{path} lacks " + ", ".join(missing))
    return [table[n] for n in names]


# Categories of the links in a section: (key, legend label, colour, dot size factor).


def read_final_des(out):
    """final.csv and damage.csv of a run: (xyz, radius, steel, damage) or None without final.csv."""
    final_path = os.path.join(out, "final.csv")
    damage_path = os.path.join(out, "damage.csv")
    if not os.path.isfile(final_path):
        return None
    if not os.path.isfile(damage_path):
        raise Skip(f"{damage_path} is missing")
    _, final = read_table(final_path, comment=False)
    x, y, z, radius, material = need_columns(final, final_path, "x", "y", "z", "radius", "material")
    _, dmg = read_table(damage_path, comment=False)
    (damage,) = need_columns(dmg, damage_path, "damage")
    if len(damage) != len(x):
        raise Skip(f"{damage_path} has {len(damage)} rows, {final_path} {len(x)} DEs")
    if material.dtype == object:
        steel = np.array([str(m).lower() in ("steel", "1") for m in material])
    else:
        steel = material > 0.5
    return np.column_stack([x, y, z]), radius, steel, damage


def section_files(out):
    """(tag, path) of the link sections in OUT/sections/, in time order with 'final' last."""
    folder = os.path.join(out, "sections")
    if not os.path.isdir(folder):
        return []
    found = []
    for entry in os.listdir(folder):
        if entry.startswith("links_") and entry.endswith(".csv"):
            tag = entry[len("links_"):-len(".csv")]
            try:
                key = float(tag[1:-2]) if tag.startswith("t") and tag.endswith("ms") else math.inf
            except ValueError:
                key = math.inf
            found.append((key, tag, os.path.join(folder, entry)))
    return [(tag, p) for _, tag, p in sorted(found)]


def vtk_snapshot_reader(path):
    """A VTK reader for a snapshot listed in a .pvd: one file (.vtu), or a parallel file
    (.pvtu, a run on several MPI ranks) whose pieces it reads as one grid."""
    import vtk

    if path.endswith(".pvtu"):
        return vtk.vtkXMLPUnstructuredGridReader()
    return vtk.vtkXMLUnstructuredGridReader()


def last_snapshot(out):
    pvd = os.path.join(out, "vtk", "particles.pvd")
    if not os.path.isfile(pvd):
        return None
    try:
        sets = ET.parse(pvd).getroot().findall(".//DataSet")
    except ET.ParseError as e:
        raise Skip(f"{pvd}: unreadable ({e})") from None
    if not sets:
        return None
    last = max(enumerate(sets), key=lambda s: (float(s[1].get("timestep", "0")), s[0]))[1]
    return os.path.join(out, "vtk", last.get("file", "")), float(last.get("timestep", "nan"))


def read_damage_snapshot(out):
    """The DEs of the last VTK snapshot with a damage field: (xyz, radius, damage, time), or
    None when the run has no snapshot or the last one has no damage field."""
    found = last_snapshot(out)
    if found is None:
        return None
    vtu, time = found
    if not os.path.isfile(vtu):
        raise Skip(f"{vtu} listed in particles.pvd is missing")
    try:
        import vtk
        from vtk.util.numpy_support import vtk_to_numpy
    except ImportError as e:
        raise Skip(f"cannot import vtk ({e})") from None
    reader = vtk_snapshot_reader(vtu)
    reader.SetFileName(vtu)
    reader.Update()
    grid = reader.GetOutput()
    if reader.GetErrorCode() != 0 or grid is None or grid.GetPoints() is None:
        raise Skip(f"{vtu}: unreadable")
    data = grid.GetPointData()
    if data.GetArray("damage") is None:
        return None
    if data.GetArray("radius_m") is None:
        raise Skip(f"{vtu}: no radius_m field")
    xyz = vtk_to_numpy(grid.GetPoints().GetData()).reshape(-1, 3)
    radius = vtk_to_numpy(data.GetArray("radius_m")).reshape(-1)
    damage = vtk_to_numpy(data.GetArray("damage")).reshape(-1)
    return xyz, radius, damage, time
