#!/usr/bin/python3
"""Oblique collisions of two equal disks in granpile and in LAMMPS, side by side: an outside check
of granpile's Cundall-Strack conventions (the limit on |F_n| with its dashpot, v_t with the full
radii, the lever arm r - delta/2, the spring reset at the limit).

    bench/lammps/collisions.py GRANPILE WORK_DIR

GRANPILE is the granpile command. For mu in {0.1, 0.5, 1}, k_t/k_n in {2/7, 1/3} and impact
angles 15 to 75 degrees (restitution 0.5), both codes run the same collision (granpile from a
grains file, pile.builder = "file"; LAMMPS with pair granular hooke ... tangential
linear_history and fix nve/sphere disc) at the same time step, t_c/1000, and the script prints
the largest difference of the velocities and spins (times r) after the collision, in units of the
impact speed. Needs `lmp` (Debian's lammps package) on PATH.
"""

import json
import math
import os
import subprocess
import sys

import numpy as np

from lammps_dump import last_snapshot, preamble

D, SPEED, STIFFNESS, DENSITY, THICKNESS = 1.5e-3, 0.1, 1e4, 3773.0, 1.5e-3
GAP = 1e-7


def granpile(command, work, mu, ratio, angle):
    with open(os.path.join(work, "pair.csv"), "w") as f:
        f.write("id,x,z,d,vx,vz,omega,fixed\n")
        f.write(f"0,0,0,{D},0,0,0,0\n")
        f.write(f"1,{D + GAP!r},0,{D},{-SPEED * math.cos(angle)!r},{SPEED * math.sin(angle)!r},0,0\n")
    mass = DENSITY * math.pi * D * D / 4 * THICKNESS
    contact = math.pi * math.sqrt(0.5 * mass / STIFFNESS)
    with open(os.path.join(work, "pair.toml"), "w") as f:
        f.write(f"""[pile]
builder = "file"
file = "pair.csv"
density = {DENSITY}
thickness = {THICKNESS}
[contact]
stiffness = {STIFFNESS}
restitution = 0.5
friction = {mu}
tangential_ratio = {ratio!r}
[gravity]
g = 0
[relax]
global_damping = 0
dt = {contact / 1000!r}
max_time = {8 * contact!r}
check_every = 100
""")
    out = os.path.join(work, "granpile-out")
    subprocess.run([command, "run", os.path.join(work, "pair.toml"), "--out", out, "--force"],
                   check=True, capture_output=True)
    with open(os.path.join(out, "summary.json")) as f:
        derived = json.load(f)["derived"]
    p = np.genfromtxt(os.path.join(out, "particles.csv"), delimiter=",", names=True)
    return derived, np.column_stack([p["vx"], p["vz"], p["omega"] * D / 2])


def lammps(work, derived, mu, ratio, angle):
    mass = derived["grain_mass"]
    with open(os.path.join(work, "pair.data"), "w") as f:
        f.write("two disks\n\n2 atoms\n1 atom types\n\n-0.01 0.01 xlo xhi\n-0.01 0.01 ylo yhi\n"
                "-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n")
        f.write(f"1 1 {D} 1.0 0.0 0.0 0.0\n2 1 {D} 1.0 {D + GAP!r} 0.0 0.0\n\n")
        f.write(f"Velocities\n\n1 0 0 0 0 0 0\n2 {-SPEED * math.cos(angle)!r} "
                f"{SPEED * math.sin(angle)!r} 0 0 0 0\n")
    steps = 8000  # 8 contact times at t_c/1000: the disks are apart long before
    with open(os.path.join(work, "in.pair"), "w") as f:
        f.write(preamble("pair.data", mass) + f"""pair_style granular
pair_coeff * * hooke {STIFFNESS!r} {derived['damping']!r} tangential linear_history {ratio * STIFFNESS!r} 0.0 {mu!r} damping velocity
neighbor 5e-4 bin
neigh_modify delay 0 every 1 check yes
fix move all nve/sphere disc
fix plane all enforce2d
timestep {derived['dt']!r}
dump final all custom {steps} pair.dump id vx vy omegaz
dump_modify final sort id format float %.17g
run {steps}
""")
    subprocess.run(["lmp", "-in", "in.pair", "-log", "log.pair", "-screen", "none"], cwd=work,
                   check=True)
    rows = last_snapshot(os.path.join(work, "pair.dump"))
    return np.column_stack([rows[:, 1], rows[:, 2], rows[:, 3] * D / 2])


def main(argv):
    command, work = argv
    os.makedirs(work, exist_ok=True)
    largest = 0.0
    print("mu    k_t/k_n  angle  largest |difference| / impact speed")
    for mu in (0.1, 0.5, 1.0):
        for ratio in (2 / 7, 1 / 3):
            for degrees in (15, 30, 45, 60, 75):
                angle = math.radians(degrees)
                derived, ours = granpile(command, work, mu, ratio, angle)
                theirs = lammps(work, derived, mu, ratio, angle)
                diff = float(np.max(np.abs(ours - theirs))) / SPEED
                largest = max(largest, diff)
                print(f"{mu:<5} {ratio:.4f}   {degrees:>3}    {diff:.2e}")
    print(f"largest: {largest:.2e}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
