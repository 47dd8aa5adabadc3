"""Figures of granpile runs: contact network, row profiles, principal axes, stress field.

Each function draws into axes it is given; the scripts decide the layout and the files.
"""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection, PatchCollection  # noqa: E402
from matplotlib.patches import Circle, Polygon  # noqa: E402

DPI = 150
LAW_STYLES = ["-", "--", ":"]
FIXED_COLOR = "0.55"


def _centre_x(run):
    bottom = run.particles["layer"] == 0
    return 0.5 * (run.particles["x"][bottom].min() + run.particles["x"][bottom].max())


def grain_patches(run, indices):
    """A patch per particle (a disk, or the polygon at its angle), in units of d0."""
    d0 = run.diameter
    p = run.particles
    patches = []
    for k in indices:
        outline = run.outline(k)
        if outline is None:
            patches.append(Circle((p["x"][k] / d0, p["z"][k] / d0), 0.5 * p["diameter"][k] / d0))
        else:
            patches.append(Polygon(outline / d0, closed=True))
    return patches


def draw_contact_network(ax, run, side=None, color="k"):
    """Lines between the centres of every pair in contact, width proportional to fn.

    side: None for the whole pile, "left" or "right" for the half view of the paper's Fig. 1.
    """
    p, c = run.particles, run.contacts
    i, j = c["i"].astype(int), c["j"].astype(int)
    xc = _centre_x(run)
    d0 = run.diameter
    keep = np.ones(len(i), dtype=bool)
    if side == "left":
        keep = 0.5 * (p["x"][i] + p["x"][j]) <= xc + 1e-9 * d0
    elif side == "right":
        keep = 0.5 * (p["x"][i] + p["x"][j]) >= xc - 1e-9 * d0
    segments = np.stack([np.column_stack([p["x"][i], p["z"][i]]),
                         np.column_stack([p["x"][j], p["z"][j]])], axis=1)[keep] / d0
    fn = c["fn"][keep]
    widths = 2.5 * fn / fn.max() if fn.size and fn.max() > 0 else 1.0
    ax.add_collection(LineCollection(segments, linewidths=widths, colors=color))
    fixed = p["fixed"] == 1
    if side == "left":
        fixed &= p["x"] <= xc
    elif side == "right":
        fixed &= p["x"] >= xc
    ax.add_collection(PatchCollection(grain_patches(run, np.flatnonzero(fixed)),
                                      facecolor=FIXED_COLOR, edgecolor="none"))
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_xlabel("x / d0")
    ax.set_ylabel("z / d0")


def draw_stress_components(ax_components, ax_ratios, runs, row):
    """Fig. 2: S_xz, S_xx, S_zz of one row against X, and the ratios with 1/3 marked."""
    for k, run in enumerate(runs):
        r = run.row(row)
        style = LAW_STYLES[k % len(LAW_STYLES)]
        for name, color in (("Sxz", "tab:green"), ("Sxx", "tab:blue"), ("Szz", "tab:red")):
            ax_components.plot(r["X"], r[name], style, color=color,
                               label=f"{name[0]}_{name[1:]}, {run.label}")
        with np.errstate(divide="ignore", invalid="ignore"):
            ax_ratios.plot(r["X"], r["Sxz"] / r["Szz"], style, color="tab:green",
                           label=f"S_xz/S_zz, {run.label}")
            ax_ratios.plot(r["X"], r["Sxx"] / r["Szz"], style, color="tab:blue",
                           label=f"S_xx/S_zz, {run.label}")
    ax_ratios.axhline(1.0 / 3.0, color="0.3", lw=0.8, ls="-.", label="1/3 = tan² 30°")
    ax_components.set_xlabel("X")
    ax_components.set_ylabel(f"S (row {row})")
    ax_ratios.set_xlabel("X")
    ax_ratios.set_ylabel("ratio")
    ax_components.legend(fontsize=7)
    ax_ratios.legend(fontsize=7)


def axis_angle(phi_deg):
    """An axis has no sense: phi and phi + 180 are the same axis. rows.csv gives Eq. 4's
    arctan in (-90, 90], which jumps from +90 to -90 where the major axis passes the vertical;
    plotted in [0, 180) the curve is continuous through the pile's centre."""
    return np.mod(phi_deg, 180.0)


def draw_principal_axes(ax_ratio, ax_phi, ax_values, runs, row):
    """Fig. 3: S_min/S_max, phi and the eigenvalues of one row against X."""
    for k, run in enumerate(runs):
        r = run.row(row)
        style = LAW_STYLES[k % len(LAW_STYLES)]
        with np.errstate(divide="ignore", invalid="ignore"):
            ax_ratio.plot(r["X"], r["Smin"] / r["Smax"], style, color="k", label=run.label)
        ax_phi.plot(r["X"], axis_angle(r["phi_deg"]), style, color="k", label=run.label)
        ax_values.plot(r["X"], r["Smax"], style, color="tab:red", label=f"S_max, {run.label}")
        ax_values.plot(r["X"], r["Smin"], style, color="tab:blue", label=f"S_min, {run.label}")
    ax_ratio.set_ylabel("S_min / S_max")
    ax_phi.set_ylabel("φ (degrees, axis taken in [0°, 180°))")
    ax_values.set_ylabel("S")
    for ax in (ax_ratio, ax_phi, ax_values):
        ax.set_xlabel("X")
        ax.legend(fontsize=7)
    ax_ratio.set_title(f"(a) row {row}", fontsize=9)
    ax_phi.set_title("(b)", fontsize=9)
    ax_values.set_title("(c)", fontsize=9)


FIELDS = {
    "Szz": ("S_zz", lambda p: p["Szz"]),
    "ratio": ("S_xx / S_zz", lambda p: np.divide(p["Sxx"], p["Szz"], out=np.zeros_like(p["Szz"]),
                                                 where=p["Szz"] > 0)),
    "phi": ("φ (degrees)", None),
}


def draw_stress_field(fig, ax, run, field):
    """Each particle (disk or polygon) coloured by the field, with its major principal axis."""
    p, rows = run.particles, run.rows
    d0 = run.diameter
    label, values = FIELDS[field]
    color = rows["phi_deg"] if values is None else values(p)
    patches = grain_patches(run, range(len(p["x"])))
    collection = PatchCollection(patches, cmap="twilight" if field == "phi" else "viridis",
                                 edgecolor="none")
    collection.set_array(color)
    ax.add_collection(collection)
    fig.colorbar(collection, ax=ax, label=label, shrink=0.8)
    # Major axis at angle phi from the horizontal; its length grows with S_max but stays visible
    # on lightly loaded grains.
    phi = np.radians(rows["phi_deg"])
    smax = rows["Smax"]
    half = 0.45 * (0.3 + 0.7 * smax / smax.max()) if smax.max() > 0 else np.zeros_like(smax)
    dx, dz = half * np.cos(phi), half * np.sin(phi)
    cx, cz = p["x"] / d0, p["z"] / d0
    segments = np.stack([np.column_stack([cx - dx, cz - dz]), np.column_stack([cx + dx, cz + dz])],
                        axis=1)
    ax.add_collection(LineCollection(segments, colors="k", linewidths=0.8))
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_xlabel("x / d0")
    ax.set_ylabel("z / d0")


def _has_grain_above(run):
    """Whether each grain has a grain of the next layer within 0.75 d0 in x (a lattice site
    above it; the surface grains of the flanks have none)."""
    p = run.particles
    layer = p["layer"].astype(int)
    above = np.zeros(len(layer), dtype=bool)
    for m in np.unique(layer):
        upper = np.sort(p["x"][layer == m + 1])
        mine = np.flatnonzero(layer == m)
        if not len(upper):
            continue
        lo = np.searchsorted(upper, p["x"][mine] - 0.75 * run.diameter)
        hi = np.searchsorted(upper, p["x"][mine] + 0.75 * run.diameter)
        above[mine] = hi > lo
    return above


def unsupported_from_above(run):
    """Mobile grains with grains above them that touch none of them: where the load passes them
    by (Luding's arches in disordered piles)."""
    p, c = run.particles, run.contacts
    layer = p["layer"].astype(int)
    i, j = c["i"].astype(int), c["j"].astype(int)
    touched = np.zeros(len(layer), dtype=bool)
    touched[i[layer[j] == layer[i] + 1]] = True
    touched[j[layer[i] == layer[j] + 1]] = True
    return np.flatnonzero((p["fixed"] == 0) & _has_grain_above(run) & ~touched)


def draw_arches(ax, run):
    """Marks the grains that carry nothing from above on a contact network (units of d0)."""
    d0 = run.diameter
    k = unsupported_from_above(run)
    p = run.particles
    ax.scatter(p["x"][k] / d0, p["z"][k] / d0, s=12, color="tab:red", zorder=3,
               label=f"{len(k)} grains touching none of the grains above them")
    ax.legend(loc="upper right", fontsize=8)


def matched_to(run, reference):
    """For each grain of `run`, the grain of `reference` on the same lattice site (rows.csv's
    row and index, which skip a vacancy's site), or -1 where `reference` has none there."""
    site = {(m, k): i for i, (m, k) in
            enumerate(zip(reference.rows["row"].astype(int), reference.rows["index"].astype(int)))}
    return np.array([site.get((m, k), -1) for m, k in
                     zip(run.rows["row"].astype(int), run.rows["index"].astype(int))])


def draw_delta_field(fig, ax, run, reference):
    """Each grain coloured by its S_zz minus that of the same site in `reference` (a vacancy's
    shadow against the intact pile), on a scale symmetric about 0."""
    match = matched_to(run, reference)
    keep = match >= 0
    delta = np.zeros(len(match))
    delta[keep] = run.particles["Szz"][keep] - reference.particles["Szz"][match[keep]]
    limit = np.abs(delta).max() or 1.0
    collection = PatchCollection(grain_patches(run, range(len(match))), cmap="RdBu_r",
                                 edgecolor="none")
    collection.set_array(delta)
    collection.set_clim(-limit, limit)
    ax.add_collection(collection)
    fig.colorbar(collection, ax=ax, label="ΔS_zz", shrink=0.8)
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_xlabel("x / d0")
    ax.set_ylabel("z / d0")


def save(fig, stem, formats=("png",)):
    """Writes the figure as stem.<format> for each format; returns the paths."""
    paths = []
    for fmt in formats:
        path = f"{stem}.{fmt}"
        fig.savefig(path, dpi=DPI)
        paths.append(path)
    plt.close(fig)
    return paths
