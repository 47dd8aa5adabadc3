"""Reads one granpile run folder: only the documented files (docs/outputs.md).

Every problem with a file raises RunFolderError naming that file, so a user sees at once which
file is missing or malformed.
"""

import json
import os

import numpy as np

PARTICLE_COLUMNS = ["id", "layer", "fixed", "x", "z", "angle", "vx", "vz",
                    "Sxx", "Szz", "Sxz", "Szx", "omega", "shape", "diameter",
                    "volume"]
CONTACT_COLUMNS = ["i", "j", "cx", "cz", "nx", "nz", "overlap", "fn", "area", "ft", "slip"]
ROW_COLUMNS = ["row", "index", "x", "X", "Sxx", "Szz", "Sxz", "Szx", "Smax", "Smin", "phi_deg",
               "angle"]
SUMMARY_KEYS = ["n_particles", "n_mobile", "steps", "scenario", "version"]


class RunFolderError(Exception):
    """A file of a run folder is missing or malformed; the message names it."""


def _read_csv(path, columns):
    if not os.path.isfile(path):
        raise RunFolderError(f"{path}: file not found")
    try:
        with open(path, encoding="utf-8") as f:
            header = f.readline().strip().split(",")
    except UnicodeDecodeError:
        raise RunFolderError(f"{path}: not a text file") from None
    if header != columns:
        raise RunFolderError(f"{path}: header is {','.join(header)!r}, "
                             f"expected {','.join(columns)!r}")
    try:
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    except (ValueError, UnicodeDecodeError) as e:
        raise RunFolderError(f"{path}: malformed row ({e})") from None
    if data.size and data.shape[1] != len(columns):
        raise RunFolderError(f"{path}: rows have {data.shape[1]} columns, expected {len(columns)}")
    if not np.all(np.isfinite(data)):
        raise RunFolderError(f"{path}: contains non-finite numbers")
    return {name: data[:, k] if data.size else np.empty(0) for k, name in enumerate(columns)}


class Run:
    """The tables and summary of one run folder, as numpy columns."""

    def __init__(self, folder):
        self.folder = folder
        summary_path = os.path.join(folder, "summary.json")
        if not os.path.isfile(summary_path):
            raise RunFolderError(f"{summary_path}: file not found")
        try:
            with open(summary_path, encoding="utf-8") as f:
                self.summary = json.load(f)
        except (json.JSONDecodeError, UnicodeDecodeError) as e:
            raise RunFolderError(f"{summary_path}: not valid JSON ({e})") from None
        missing = [k for k in SUMMARY_KEYS if k not in self.summary]
        if missing:
            raise RunFolderError(f"{summary_path}: missing keys {', '.join(missing)}")
        self.particles = _read_csv(os.path.join(folder, "particles.csv"), PARTICLE_COLUMNS)
        self.contacts = _read_csv(os.path.join(folder, "contacts.csv"), CONTACT_COLUMNS)
        self.rows = _read_csv(os.path.join(folder, "rows.csv"), ROW_COLUMNS)
        n = len(self.particles["id"])
        if n != self.summary["n_particles"]:
            raise RunFolderError(f"{os.path.join(folder, 'particles.csv')}: {n} particles, "
                                 f"summary.json says {self.summary['n_particles']}")
        if len(self.rows["row"]) != n:
            raise RunFolderError(f"{os.path.join(folder, 'rows.csv')}: {len(self.rows['row'])} "
                                 f"rows, expected one per particle ({n})")
        ids = np.concatenate([self.contacts["i"], self.contacts["j"]])
        if ids.size and (ids.min() < 0 or ids.max() >= n):
            raise RunFolderError(f"{os.path.join(folder, 'contacts.csv')}: particle id out of range")

    def outline(self, k):
        """Vertices (n x 2, m) of particle k in the world frame, or None for a disk."""
        shape = int(self.particles["shape"][k])
        if shape < 0:
            return None
        shapes = self.summary.get("shapes", [])
        if shape >= len(shapes):
            raise RunFolderError(f"{os.path.join(self.folder, 'particles.csv')}: particle {k} has "
                                 f"shape {shape}, summary.json lists {len(shapes)} shapes")
        body = np.asarray(shapes[shape]["vertices"], dtype=float)
        c, s = np.cos(self.particles["angle"][k]), np.sin(self.particles["angle"][k])
        turned = body @ np.array([[c, s], [-s, c]])
        return turned + [self.particles["x"][k], self.particles["z"][k]]

    @property
    def diameter(self):
        """Grain diameter d0 from the echoed scenario, m."""
        return self.summary["scenario"]["pile"]["d0"]

    @property
    def label(self):
        """Short legend label: the law and its exponent."""
        e = self.summary["scenario"]["contact"]["e"]
        return f"e = {e:g} ({self.summary.get('contact_law', 'law')})"

    def row(self, m):
        """Columns of rows.csv restricted to layer m, ordered by X."""
        mask = self.rows["row"] == m
        if not np.any(mask):
            raise RunFolderError(f"{os.path.join(self.folder, 'rows.csv')}: no particle in row {m}")
        order = np.argsort(self.rows["X"][mask])
        return {k: v[mask][order] for k, v in self.rows.items()}
