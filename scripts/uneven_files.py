"""Readers for the files `uneven` writes (runs.csv, config.yaml, variants.yaml, map PLY exports),
shared by the plot scripts. Standard library and numpy only (Debian's python3-matplotlib)."""
import csv
import os
import struct

import numpy as np


def read_csv(path):
    """Rows of a CSV with a header as dicts of strings."""
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def number(text):
    """float of a CSV field, None when empty."""
    return float(text) if text not in (None, "") else None


def read_columns(path):
    """A numeric CSV (trajectory.csv, tracking.csv) as a dict of numpy arrays."""
    rows = read_csv(path)
    if not rows:
        return {}
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def read_config(path):
    """config.yaml as written by uneven ("section:" then "  key: value") -> {"section.key": text}."""
    out, section = {}, None
    with open(path) as f:
        for line in f:
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            if not line.startswith(" "):
                section = line.strip().rstrip(":")
            else:
                key, _, value = line.strip().partition(":")
                out[f"{section}.{key.strip()}"] = value.split("#")[0].strip()
    return out


def read_variants(path):
    """variants.yaml -> [(name, {key: value})] in run order."""
    variants = []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if line.startswith("- name: "):
                name = line[len("- name: "):]
                if name.startswith('"'):
                    name = name[1:-1].replace('\\"', '"').replace("\\\\", "\\")
                variants.append((name, {}))
            elif line.startswith("set: {") and variants:
                body = line[len("set: {"):-1].strip()
                if body:
                    for item in body.split(", "):
                        k, _, v = item.partition(": ")
                        variants[-1][1][k] = v
    return variants


def read_meta(path):
    """meta.yaml top-level scalars."""
    out = {}
    if not os.path.exists(path):
        return out
    with open(path) as f:
        for line in f:
            if line.startswith(" ") or ":" not in line:
                continue
            k, _, v = line.partition(":")
            out[k.strip()] = v.strip().strip('"')
    return out


def read_map_ply(path):
    """A `uneven map --export-ply` file -> dict of grids (x, y, z, nx, ny, nz, sigma, traversable,
    unknown) shaped (ny, nx), rows by increasing y."""
    with open(path, "rb") as f:
        data = f.read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode()
    count = int([l for l in header.splitlines() if l.startswith("element vertex")][0].split()[2])
    types = {"float": "<f4", "double": "<f8", "uchar": "u1"}
    rec = np.dtype([(l.split()[2], types[l.split()[1]]) for l in header.splitlines()
                    if l.startswith("property ")])
    v = np.frombuffer(data, dtype=rec, count=count, offset=end)
    xs, ys = np.unique(v["x"]), np.unique(v["y"])
    ix = np.searchsorted(xs, v["x"])
    iy = np.searchsorted(ys, v["y"])
    grids = {}
    for name in rec.names:
        g = np.full((len(ys), len(xs)), np.nan)
        g[iy, ix] = v[name]
        grids[name] = g
    grids["xs"], grids["ys"] = xs, ys
    return grids


def limits(config):
    """The limits the plots draw, from a config.yaml dict."""
    wheelbase = float(config["vehicle.wheelbase_m"])
    steer = float(config["vehicle.max_steer_rad"])
    return {
        "vx": float(config["limits.v_max_mps"]),
        "ax": float(config["limits.a_lon_mps2"]),
        "ay": float(config["limits.a_lat_mps2"]),
        "kappa": float(np.tan(steer) / wheelbase),
        "cos_xi": float(config["limits.c_min"]),
        "sigma": float(config["limits.sigma_max"]),
    }
