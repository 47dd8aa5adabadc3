#!/usr/bin/python3
"""The frictional L = 100 paper pile in LAMMPS, as an outside check of granpile's row-1 stresses.

    bench/lammps/friction_pile.py GRANPILE_RUN_DIR WORK_DIR [--steps N]

GRANPILE_RUN_DIR is a granpile run of scenarios/friction/linear-mu*.toml (or any lattice pile of
disks with the linear law and friction, fixed global damping): its summary.json gives the
constants (k_n, the dashpot, mu, k_t, dt, the global damping, the ramp). WORK_DIR gets the LAMMPS
data file, input script, log and dump; the script then prints row 1's S_zz and S_xx/S_zz of both
codes and their largest difference. Needs `lmp` (Debian's lammps package) on PATH.

LAMMPS: units si, 2D, atom_style sphere, pair granular hooke with tangential linear_history,
fix nve/sphere disc on the mobile grains, fix gravity with the same ramp, fix viscous for the
global damping (it damps translations only: granpile damps spins too), fix enforce2d. For equal
disks the per-atom virial of compute stress/atom, which splits each pair's r_ij f_ij in halves,
is exactly Eq. 3's sum over the contact points: sigma V = -S_lammps.
"""

import argparse
import json
import math
import os
import subprocess
import sys

import numpy as np

from lammps_dump import last_snapshot, preamble


def lattice(L, d0):
    """(x, z, fixed) of the 30-degree pile: layer M holds L - 3M grains, spacing d0."""
    grains = []
    layers = (L - 1) // 3 + 1
    for m in range(layers):
        count = L - 3 * m
        for k in range(count):
            grains.append(((k - (count - 1) / 2) * d0, m * d0 * math.sqrt(3) / 2, m == 0, m))
    return grains


def write_inputs(summary, work, steps):
    s = summary["scenario"]
    d0, L = s["pile"]["d0"], s["pile"]["L"]
    der = summary["derived"]
    mass = der["grain_mass"]
    mu = s["contact"]["friction"]
    ratio = s["contact"]["tangential_ratio"] or 2.0 / 7.0
    grains = lattice(L, d0)
    with open(os.path.join(work, "pile.data"), "w") as f:
        f.write(f"granpile lattice pile L = {L}\n\n{len(grains)} atoms\n2 atom types\n\n")
        f.write(f"{-L * d0} {L * d0} xlo xhi\n{-d0} {L * d0} ylo yhi\n-0.5 0.5 zlo zhi\n\n")
        f.write("Atoms # sphere\n\n")
        # density for a 2D disc: mass / area, so that mass = density pi r^2 (set below).
        for k, (x, z, fixed, _) in enumerate(grains):
            f.write(f"{k + 1} {2 if fixed else 1} {d0} 1.0 {x!r} {z!r} 0.0\n")
    b = der["global_damping"] * mass
    script = preamble("pile.data", mass) + f"""group mobile type 1
group fixed type 2
pair_style granular
pair_coeff * * hooke {der['stiffness']!r} {der['damping']!r} tangential linear_history {ratio * der['stiffness']!r} 0.0 {mu!r} damping velocity
neighbor {der['skin']!r} bin
neigh_modify delay 0 every 1 check yes exclude type 2 2
variable T equal {der['ramp_time']!r}
variable g equal "9.81*((time<v_T)*0.5*(1-cos(PI*time/v_T))+(time>=v_T))"
fix grav mobile gravity v_g vector 0 -1 0
fix visc mobile viscous {b!r}
fix move mobile nve/sphere disc
fix plane all enforce2d
timestep {der['dt']!r}
compute sigma all stress/atom NULL pair
compute ke mobile ke
compute rke mobile erotate/sphere
thermo_style custom step time c_ke c_rke
thermo 1000
dump final all custom {steps} final.dump id type x y c_sigma[1] c_sigma[2] c_sigma[4]
dump_modify final sort id format float %.17g
run {steps}
"""
    with open(os.path.join(work, "in.pile"), "w") as f:
        f.write(script)
    return grains


def lammps_row1(work, grains, summary):
    s = summary["scenario"]
    d0, L = s["pile"]["d0"], s["pile"]["L"]
    mass = summary["derived"]["grain_mass"]
    data = last_snapshot(os.path.join(work, "final.dump"))
    mobile = sum(1 for g in grains if not g[2])
    volume = math.sqrt(3) / 2 * d0 * d0
    scale = L * d0 / (mobile * mass * 9.81) / volume
    row = [k for k, g in enumerate(grains) if g[3] == 1]
    x = data[row, 2]
    sxx, szz = -data[row, 4] * scale, -data[row, 5] * scale
    order = np.argsort(x)
    return (x[order] + L * d0 / 2) / (L * d0), sxx[order], szz[order]


def granpile_row1(run):
    rows = np.genfromtxt(os.path.join(run, "rows.csv"), delimiter=",", names=True)
    r = rows[rows["row"] == 1]
    order = np.argsort(r["X"])
    return r["X"][order], r["Sxx"][order], r["Szz"][order]


def main(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("run")
    p.add_argument("work")
    p.add_argument("--steps", type=int, default=40000)
    a = p.parse_args(argv)
    with open(os.path.join(a.run, "summary.json")) as f:
        summary = json.load(f)
    os.makedirs(a.work, exist_ok=True)
    grains = write_inputs(summary, a.work, a.steps)
    subprocess.run(["lmp", "-in", "in.pile", "-log", "log.lammps", "-screen", "none"],
                   cwd=a.work, check=True)
    X, gxx, gzz = granpile_row1(a.run)
    LX, lxx, lzz = lammps_row1(a.work, grains, summary)
    peak = gzz.max()
    print("X        S_zz granpile  S_zz LAMMPS   Sxx/Szz granpile  Sxx/Szz LAMMPS")
    for k in range(0, len(X), 8):
        print(f"{X[k]:.3f}  {gzz[k]:12.5f}  {lzz[k]:12.5f}   {gxx[k] / gzz[k]:14.4f}  "
              f"{lxx[k] / lzz[k]:14.4f}")
    centre = np.abs(X - 0.5) < 0.1
    print(f"largest |dS_zz| / peak: {np.max(np.abs(gzz - lzz)) / peak:.2e}")
    print(f"centre S_xx/S_zz: granpile {np.mean(gxx[centre] / gzz[centre]):.4f}, "
          f"LAMMPS {np.mean(lxx[centre] / lzz[centre]):.4f}")
    print(f"sum S_zz dX: granpile {np.sum(gzz) * (1 / summary['scenario']['pile']['L']):.5f}, "
          f"LAMMPS {np.sum(lzz) / summary['scenario']['pile']['L']:.5f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
