"""The reproduction report's friction section: the paper's pile with Coulomb friction against
the frictionless one (figures 5 and 6, a table and what the numbers say)."""

import os

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import LineCollection

import granpile_figures as figures

STYLES = ["-", "--", "-.", ":"]


def mu(run):
    """The run's friction coefficient."""
    return float(run.summary["scenario"]["contact"].get("friction", 0.0))


def mobilisation(run):
    """|F_t| / (mu |F_n|) of every contact: 1 at the Coulomb limit."""
    c = run.contacts
    limit = mu(run) * np.abs(c["fn"])
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(limit > 0, np.abs(c["ft"]) / limit, 0.0)


def figure_row1(runs, out, formats):
    """Fig. 5: S_zz and S_xx/S_zz of row 1 for every friction coefficient."""
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 4.8), layout="constrained")
    for k, run in enumerate(runs):
        r = run.row(1)
        style = STYLES[k % len(STYLES)]
        a.plot(r["X"], r["Szz"], style, label=f"μ = {mu(run):g}")
        with np.errstate(divide="ignore", invalid="ignore"):
            b.plot(r["X"], r["Sxx"] / r["Szz"], style, label=f"μ = {mu(run):g}")
    b.axhline(1.0 / 3.0, color="0.3", lw=0.8, ls="-.", label="1/3 = tan² 30°")
    b.set_ylim(0.0, 0.6)
    a.set(xlabel="X", ylabel="S_zz (row 1)", title="(a) S_zz of row M = 1")
    b.set(xlabel="X", ylabel="S_xx / S_zz", title="(b) S_xx / S_zz of row M = 1")
    a.legend(fontsize=8)
    b.legend(fontsize=8)
    return figures.save(fig, os.path.join(out, "fig5_friction_row1"), formats)


def figure_network(frictionless, frictional, out, formats):
    """Fig. 6: the frictionless network on the left, the frictional one on the right coloured
    by how much of its friction each contact uses; sliding contacts red."""
    fig, ax = plt.subplots(figsize=(12, 5.4), layout="constrained")
    figures.draw_contact_network(ax, frictionless, side="left", color="k")
    figures.draw_contact_network(ax, frictional, side="right", color="none")
    p, c, d0 = frictional.particles, frictional.contacts, frictional.diameter
    i, j = c["i"].astype(int), c["j"].astype(int)
    right = 0.5 * (p["x"][i] + p["x"][j]) >= figures._centre_x(frictional) - 1e-9 * d0
    segments = np.stack([np.column_stack([p["x"][i], p["z"][i]]),
                         np.column_stack([p["x"][j], p["z"][j]])], axis=1) / d0
    widths = 2.5 * c["fn"] / c["fn"].max()
    sliding = c["slip"] == 1
    sticking = LineCollection(segments[right & ~sliding], linewidths=widths[right & ~sliding],
                              cmap="viridis", norm=plt.Normalize(0.0, 1.0))
    sticking.set_array(mobilisation(frictional)[right & ~sliding])
    ax.add_collection(sticking)
    ax.add_collection(LineCollection(segments[right & sliding], colors="tab:red",
                                     linewidths=np.maximum(widths[right & sliding], 1.5)))
    fig.colorbar(sticking, ax=ax, shrink=0.7, label="|F_t| / (μ |F_n|)")
    ax.axvline(0.0, color="0.6", lw=0.6, ls=":")
    ax.set_title(f"Fig. 6: contact network, left μ = 0, right μ = {mu(frictional):g} coloured by "
                 f"the friction used ({int(sliding.sum())} sliding, red); width ∝ normal force")
    return figures.save(fig, os.path.join(out, "fig6_friction_network"), formats)


def table(runs):
    rows = [["", *[f"μ = {mu(r):g}" for r in runs]]]

    def row(name, fn):
        rows.append([name, *[fn(r) for r in runs]])

    row("steps to static", lambda r: str(r.summary["steps"]))
    row("S_xx/S_zz, row 1 centre", lambda r: f"{r.summary['row1_center_Sxx_over_Szz']:.4f}")
    row("Σ S_zz ΔX, row 1", lambda r: f"{r.summary['row1_sum_Szz_dX']:.5f}")
    row("bottom load / weight", lambda r: f"{r.summary['bottom_load_over_weight']:.7f}")
    row("closed contacts", lambda r: str(r.summary["n_contacts"]))
    row("horizontal open / closed, centre",
        lambda r: f"{r.summary['contact_network']['centre']['horizontal_open']} / "
                  f"{r.summary['contact_network']['centre']['horizontal_closed']}")
    row("sliding contacts", lambda r: str((r.summary["friction"] or {}).get("sliding_contacts", 0)))
    row("mean |F_t| / (μ |F_n|)",
        lambda r: f"{float(np.mean(mobilisation(r))):.3f}" if mu(r) > 0 else "–")
    row("largest |S_xz − S_zx|",
        lambda r: f"{(r.summary['friction'] or {}).get('max_stress_asymmetry', 0.0):.2g}")
    return rows


def section(runs, paths):
    """The report's friction sections; runs[0] is the frictionless pile."""
    base = runs[0].row(1)
    peak = base["Szz"].max()
    diffs = [float(np.max(np.abs(r.row(1)["Szz"] - base["Szz"]))) / peak for r in runs[1:]]
    ratios = ", ".join(f"{r.summary['row1_center_Sxx_over_Szz']:.3f} at μ = {mu(r):g}"
                       for r in runs[1:])
    opened = [r.summary["contact_network"]["centre"]["horizontal_open"] for r in runs]
    high = min(runs[1:], key=mu)  # the one of figure 6, whose friction is used most
    centre = [float(np.interp(0.5, r.row(1)["X"], r.row(1)["Szz"])) for r in runs]
    most = [float(np.max(mobilisation(r))) for r in runs[1:]]
    top = float(np.max(np.abs(runs[-1].row(1)["Szz"] - runs[-2].row(1)["Szz"]))) / peak
    text5 = (
        "The paper's outlook asks for friction. The same pile with Cundall–Strack friction and "
        "k_t = 2/7 k_n, relaxed by the paper's procedure (Gear MD with the gravity ramp, here "
        "with a fixed global damping; the frictionless pile is that of figures 1–4): friction "
        "lowers the horizontal stress in the centre of row 1, S_xx/S_zz falls from "
        f"{runs[0].summary['row1_center_Sxx_over_Szz']:.3f} without friction to {ratios}. "
        f"S_zz under the apex rises from {centre[0]:.3f} to "
        + ", ".join(f"{c:.3f}" for c in centre[1:])
        + ": the flat top of the frictionless profile becomes a peak, and there is no dip. S_zz "
        "changes by at most "
        + ", ".join(f"{100 * d:.1f} %" for d in diffs)
        + " of its maximum. Σ S_zz ΔX stays the weight row 1 carries, and the fixed row carries "
        "the whole weight, friction or not. The largest share of its friction a contact uses is "
        + ", ".join(f"{m:.3f} at μ = {mu(r):g}" for m, r in zip(most, runs[1:]))
        + f". The two largest μ differ in S_zz by {100 * top:.2g} % of its maximum.")
    text6 = (
        "With friction the horizontal contacts in the centre close less often: "
        + ", ".join(f"{o} open at μ = {mu(r):g}" for o, r in zip(opened, runs))
        + f". The colour shows how much of its friction a contact uses at μ = {mu(high):g}: the "
        f"mean is {float(np.mean(mobilisation(high))):.2f}; "
        f"{(high.summary['friction'] or {}).get('sliding_contacts', 0)} contacts slide in the "
        "static state. Each grain's torque balance leaves S_xz = S_zx to the residual (table).")
    return [
        {"heading": "Friction: runs", "table": table(runs),
         "text": [f"μ = {mu(r):g}: `{r.summary['scenario']['source']}`" for r in runs]},
        {"heading": "Figure 5: row 1 with friction", "figure": paths["fig5"][0], "text": [text5]},
        {"heading": "Figure 6: contact network with friction", "figure": paths["fig6"][0],
         "text": [text6]},
    ]


def figures_of(runs, out, formats):
    """Figures 5 and 6 of runs (the frictionless first, then the frictional by mu)."""
    return {"fig5": figure_row1(runs, out, formats),
            "fig6": figure_network(runs[0], min(runs[1:], key=mu), out, formats)}
