"""granpile fields, second half: maps of the coarse-grained fields (fields.csv) over the pile:
S_zz, the stress ratio S_min/S_max, and the major principal direction."""

import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import matplotlib  # noqa: E402

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import granpile_figures as figures  # noqa: E402

# Grid points with less packing than this are outside the pile (blank in the maps).
INSIDE = 0.3


def read_fields(path):
    with open(path, encoding="utf-8") as f:
        names = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    columns = {n: data[:, k] for k, n in enumerate(names)}
    xs, zs = np.unique(columns["x"]), np.unique(columns["z"])
    shape = (len(zs), len(xs))
    return xs, zs, {n: v.reshape(shape) for n, v in columns.items()}


def draw(fields_csv, out, diameter):
    """fields.png in `out` from the fields.csv at `fields_csv`; returns its path."""
    xs, zs, f = read_fields(fields_csv)
    inside = f["packing"] > INSIDE
    extent = [xs[0] / diameter, xs[-1] / diameter, zs[0] / diameter, zs[-1] / diameter]
    fig, axes = plt.subplots(3, 1, figsize=(11, 12), layout="constrained")
    szz = np.where(inside, f["Szz"], np.nan)
    image = axes[0].imshow(szz, origin="lower", extent=extent, cmap="viridis")
    fig.colorbar(image, ax=axes[0], shrink=0.8, label="S_zz")
    axes[0].set_title("coarse-grained S_zz")
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(inside, f["Smin"] / f["Smax"], np.nan)
    image = axes[1].imshow(ratio, origin="lower", extent=extent, cmap="magma", vmin=0, vmax=1)
    fig.colorbar(image, ax=axes[1], shrink=0.8, label="S_min / S_max")
    axes[1].set_title("stress ratio")
    axes[2].imshow(szz, origin="lower", extent=extent, cmap="Greys", alpha=0.35)
    step = max(1, len(xs) // 60)
    sub = (slice(None, None, step), slice(None, None, step))
    phi = np.radians(f["phi_deg"][sub])
    keep = inside[sub]
    gx, gz = np.meshgrid(xs / diameter, zs / diameter)
    axes[2].quiver(gx[sub][keep], gz[sub][keep], np.cos(phi)[keep], np.sin(phi)[keep],
                   headwidth=0, headlength=0, headaxislength=0, pivot="middle", scale=60,
                   color="tab:red")
    axes[2].set_title("major principal direction")
    for ax in axes:
        ax.set_xlabel("x / d0")
        ax.set_ylabel("z / d0")
        ax.set_aspect("equal")
    return figures.save(fig, os.path.join(out, "fields"), ("png",))


def main(argv):
    parser = argparse.ArgumentParser(prog="granpile fields", description=__doc__)
    parser.add_argument("run_dir", help="the run folder the fields are of")
    parser.add_argument("--out", help="the folder holding fields.csv (default: the run folder)")
    args = parser.parse_args(argv)
    out = args.out or args.run_dir
    with open(os.path.join(args.run_dir, "summary.json"), encoding="utf-8") as f:
        diameter = json.load(f)["scenario"]["pile"]["d0"]
    for path in draw(os.path.join(out, "fields.csv"), out, diameter):
        print(f"granpile fields: wrote {path}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
