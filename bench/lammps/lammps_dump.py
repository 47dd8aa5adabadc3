"""What the LAMMPS side-by-side scripts share: the 2D granular set-up of an input script, and the
last snapshot of a custom dump."""

import numpy as np


def preamble(data_file, mass):
    """The input script's start: SI units, 2D disks of atom_style sphere read from `data_file`,
    every grain of `mass` (kg)."""
    return f"""units si
dimension 2
boundary f f p
atom_style sphere
atom_modify map array
comm_modify vel yes
newton off
read_data {data_file}
set type * mass {mass!r}
"""


def last_snapshot(path):
    with open(path) as f:
        lines = f.read().splitlines()
    start = max(k for k, line in enumerate(lines) if line.startswith("ITEM: ATOMS")) + 1
    return np.array([[float(v) for v in line.split()] for line in lines[start:]])
