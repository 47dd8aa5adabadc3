"""granpile reproduce, second half: the paper's figures and the reproduction report.

Reads the run folders written by 'granpile reproduce' (DIR/linear, DIR/hertz, DIR/polygon) and writes into
DIR: fig1_contact_network, fig2_stress_components, fig3_principal_axes, fig4_stress_field (PNG
and SVG), report.md and report.html (self-contained: images embedded).
"""

import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import friction_report  # noqa: E402
import granpile_figures as figures  # noqa: E402
import granpile_report as report  # noqa: E402
from granpile_run import Run, RunFolderError  # noqa: E402

FORMATS = ("png", "svg")


def figure1(runs, out):
    fig, ax = plt.subplots(figsize=(12, 5), layout="constrained")
    figures.draw_contact_network(ax, runs[0], side="left", color="k")
    figures.draw_contact_network(ax, runs[1], side="right", color="tab:red")
    ax.axvline(0.0, color="0.6", lw=0.6, ls=":")
    ax.set_title(f"Fig. 1: contact network, left {runs[0].label}, right {runs[1].label}; "
                 "line width ∝ normal force, fixed row in grey")
    return figures.save(fig, os.path.join(out, "fig1_contact_network"), FORMATS)


def figure2(runs, out):
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 4.8), layout="constrained")
    figures.draw_stress_components(a, b, runs, 1)
    a.set_title("(a) S_xz, S_xx, S_zz of row M = 1", fontsize=9)
    b.set_title("(b) ratios", fontsize=9)
    return figures.save(fig, os.path.join(out, "fig2_stress_components"), FORMATS)


def figure3(runs, out):
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5), layout="constrained")
    figures.draw_principal_axes(*axes, runs, 1)
    return figures.save(fig, os.path.join(out, "fig3_principal_axes"), FORMATS)


def figure4(runs, out):
    fig, axes = plt.subplots(len(runs), 1, figsize=(11, 4.2 * len(runs)), layout="constrained")
    for ax, run in zip(np.atleast_1d(axes), runs):
        figures.draw_stress_field(fig, ax, run, "Szz")
        ax.set_title(f"S_zz and major principal axes, {run.label}", fontsize=10)
    return figures.save(fig, os.path.join(out, "fig4_stress_field"), FORMATS)


def centre_mean(run, name, half_width=0.1):
    r = run.row(1)
    mask = np.abs(r["X"] - 0.5) < half_width
    return float(np.mean(r[name][mask]))


def closed_pairs(run):
    return set(zip(run.contacts["i"].astype(int), run.contacts["j"].astype(int)))


def table(runs):
    header = ["", *[r.label for r in runs]]
    def row(name, fn):
        return [name, *[fn(r) for r in runs]]
    s = lambda r: r.summary  # noqa: E731
    net = lambda r, region, key: s(r)["contact_network"][region][key]  # noqa: E731
    return [header,
            row("N (mobile)", lambda r: f"{s(r)['n_particles']} ({s(r)['n_mobile']})"),
            row("k_e (polygons: E)", lambda r: f"{s(r)['derived']['stiffness']:.4g}"),
            row("μ_e (polygons: η)", lambda r: f"{s(r)['derived']['damping']:.4g}"),
            row("dt (s)", lambda r: f"{s(r)['derived']['dt']:.4g}"),
            row("global damping γ (1/s)", lambda r: f"{s(r)['derived']['global_damping']:.4g}"),
            row("steps", lambda r: f"{s(r)['steps']}"),
            row("simulated time (s)", lambda r: f"{s(r)['sim_time']:.4g}"),
            row("wall time (s)", lambda r: f"{s(r)['wall_seconds']:.3f}"),
            row("E_kin/E_pot", lambda r: f"{s(r)['ke_over_pe']:.2e}"),
            row("max residual / weight", lambda r: f"{s(r)['max_residual_force_over_weight']:.2e}"),
            row("Σ_row1 S_zz ΔX", lambda r: f"{s(r)['row1_sum_Szz_dX']:.5f}"),
            row("centre S_xx/S_zz (row 1)", lambda r: f"{s(r)['row1_center_Sxx_over_Szz']:.4f}"),
            row("max overlap / d0", lambda r: f"{s(r)['max_overlap_over_d0']:.3e}"),
            row("centre: horizontal open / closed",
                lambda r: f"{net(r, 'centre', 'horizontal_open')} / "
                          f"{net(r, 'centre', 'horizontal_closed')}"),
            row("shoulders: horizontal open / closed",
                lambda r: f"{net(r, 'shoulders', 'horizontal_open')} / "
                          f"{net(r, 'shoulders', 'horizontal_closed')}")]


def paragraphs(runs):
    a, b = runs[0], runs[1]
    pa, pb = closed_pairs(a), closed_pairs(b)
    differ = len(pa ^ pb)
    ra, rb = a.row(1), b.row(1)
    peak = max(ra["Szz"].max(), rb["Szz"].max())
    dzz = float(np.max(np.abs(ra["Szz"] - rb["Szz"]))) / peak
    na = a.summary["contact_network"]
    phi_q = [float(np.interp(x, ra["X"], figures.axis_angle(ra["phi_deg"]))) for x in (0.2, 0.3)]
    return {
        "fig1": (
            "The paper finds a triangular region with a diamond-lattice contact network in the "
            "centre (horizontal contacts open), a triangular network at the shoulders, and the "
            "same structure for both laws except for weak deviations. "
            f"This run shows the same picture: in the centre triangle {na['centre']['horizontal_open']} "
            f"horizontal contacts are open and {na['centre']['horizontal_closed']} closed, on the "
            f"shoulders {na['shoulders']['horizontal_closed']} are closed and "
            f"{na['shoulders']['horizontal_open']} open ({a.label}). The two laws' sets of closed "
            f"contacts differ in {differ} of {len(pa | pb)} pairs."),
        "fig2": (
            "The paper plots S_xz, S_xx and S_zz of row M = 1 and finds them the same for all e "
            "besides small deviations, with S_xx/S_zz about 1/3 inside the pile. "
            f"Here S_xx/S_zz averaged over |X − 0.5| < 0.1 is "
            f"{a.summary['row1_center_Sxx_over_Szz']:.4f} ({a.label}) and "
            f"{b.summary['row1_center_Sxx_over_Szz']:.4f} ({b.label}); the largest difference in "
            f"S_zz between the laws is {100 * dzz:.1f} % of its maximum. Σ S_zz ΔX over row 1 is "
            f"{a.summary['row1_sum_Szz_dX']:.5f} and {b.summary['row1_sum_Szz_dX']:.5f}, against "
            "1 − (weight of row 1)/(2 × mobile weight) = "
            f"{1 - 0.5 * len(ra['X']) / a.summary['n_mobile']:.5f} from force balance."
            + "".join(
                f" The pile of {c.summary['scenario']['pile']['sides']}-gons ({c.label}) has "
                f"S_xx/S_zz = {c.summary['row1_center_Sxx_over_Szz']:.4f} in the centre and its "
                f"S_zz differs from {a.label}'s by at most "
                f"{100 * float(np.max(np.abs(c.row(1)['Szz'] - ra['Szz']))) / peak:.2g} % of the "
                "maximum."
                for c in runs[2:] if c.summary["scenario"]["pile"].get("shape") == "polygon")),
        "fig3": (
            "The paper sees three regions matching the contact network: nearly constant stresses "
            "in the centre, decreasing outwards to zero at the boundary, the major axis oriented "
            "outwards except in the centre, φ almost constant in the outer regions with a "
            "transition in the inner one. "
            f"Here S_min/S_max is {centre_mean(a, 'Smin') / centre_mean(a, 'Smax'):.3f} in the "
            f"centre ({a.label}), S_max is flat over the centre and falls towards both edges, and φ "
            f"(taken in [0°, 180°)) is {phi_q[0]:.1f}° at X = 0.2 and {phi_q[1]:.1f}° at X = 0.3, "
            "passing through 90° (vertical) at the centre and mirrored on the right half."),
        "fig4": (
            "Not in the paper: the whole stress field. Each grain is coloured by S_zz and carries "
            "its major principal axis (longer where S_max is larger). The largest vertical stress "
            "sits at the bottom under the apex. The major axes are vertical on the centre line; on "
            "the left half they lean so that their lower end points away from the centre "
            "(φ < 90°), mirrored on the right: the load spreads outwards on its way down."),
    }


def write_reports(runs, out, figure_paths, frictional=()):
    """report.md and report.html: the runs, the table, and each figure with its reading; with
    frictional runs, their section after the paper's (friction_report.py)."""
    text = paragraphs(runs)
    scen = [f"{r.label}: `{r.summary['scenario']['source']}`, "
            f"L = {r.summary['scenario']['pile']['L']}, "
            f"d0 = {r.summary['scenario']['pile']['d0']} m, "
            f"max_overlap = {r.summary['scenario']['contact']['max_overlap']} d0" for r in runs]
    sections = [{"heading": f"Runs (granpile {runs[0].summary['version']})", "text": scen,
                 "table": table(runs)}]
    for key, title in (("fig1", "Figure 1: contact network"),
                       ("fig2", "Figure 2: stress components of row 1"),
                       ("fig3", "Figure 3: principal axes of row 1"),
                       ("fig4", "Figure 4: stress field")):
        sections.append({"heading": title, "figure": figure_paths[key][0], "text": [text[key]]})
    if frictional:
        sections += friction_report.section([runs[0], *frictional], figure_paths)
    title = "Reproduction of Luding & Matuttis, frictionless 30° piles"
    report.write(out, "report", title + (", and the same with friction" if frictional else ""),
                 sections)


def main(argv):
    parser = argparse.ArgumentParser(prog="granpile reproduce", description=__doc__)
    parser.add_argument("out", help="folder holding the runs; the figures and report go here")
    parser.add_argument("--runs", nargs="+", default=["linear", "hertz", "polygon"],
                        help="run sub-folders, in the order of the legend")
    parser.add_argument("--friction", nargs="*", default=[],
                        help="run sub-folders of the first run's pile with friction, compared "
                             "with it in figures 5 and 6")
    args = parser.parse_args(argv)
    try:
        runs = [Run(os.path.join(args.out, name)) for name in args.runs]
        frictional = sorted((Run(os.path.join(args.out, name)) for name in args.friction),
                            key=friction_report.mu)
    except RunFolderError as e:
        print(f"granpile reproduce: error: {e}", file=sys.stderr)
        return 2
    paths = {"fig1": figure1(runs, args.out), "fig2": figure2(runs, args.out),
             "fig3": figure3(runs, args.out), "fig4": figure4(runs, args.out)}
    if frictional:
        paths.update(friction_report.figures_of([runs[0], *frictional], args.out, FORMATS))
    write_reports(runs, args.out, paths, frictional)
    for p in [*sum(paths.values(), []), "report.md", "report.html"]:
        print(f"granpile reproduce: wrote {os.path.join(args.out, os.path.basename(p))}",
              file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
