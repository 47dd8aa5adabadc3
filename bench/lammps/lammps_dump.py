"""The last snapshot of a LAMMPS custom dump, as rows of numbers (sorted by id)."""

import numpy as np


def last_snapshot(path):
    with open(path) as f:
        lines = f.read().splitlines()
    start = max(k for k, line in enumerate(lines) if line.startswith("ITEM: ATOMS")) + 1
    return np.array([[float(v) for v in line.split()] for line in lines[start:]])
