"""granpile reproduce --disorder, second half: Luding's disorder and vacancy figures and report.

Reads the folders written by 'granpile reproduce --disorder' into DIR (ensemble-r2_3000,
ensemble-r2_300, ensemble-r1_30, disordered-r1_30, intact-linear, intact-hertz,
vacancy-LAW-RN) and writes into DIR: disorder_row1, disorder_realisations, disorder_network,
vacancy_row1, vacancy_field (PNG), report-disorder.md and report-disorder.html.
"""

import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import granpile_figures as figures  # noqa: E402
import granpile_report as report  # noqa: E402
from granpile_ensemble import Ensemble, centre_contrast  # noqa: E402
from granpile_run import Run, RunFolderError  # noqa: E402

SIZES = [("r2_3000", "2/3000"), ("r2_300", "2/300"), ("r1_30", "1/30")]
FROM_RIGHT = [3, 5, 7]
LAWS = ["linear", "hertz"]
VACANCY_ROW = 7


def shape_of(c, error):
    """Hump, dip, or neither, at two standard errors."""
    if c - 2 * error > 1:
        return "hump"
    if c + 2 * error < 1:
        return "dip"
    return "neither (within 2 errors of 1)"


def ensemble_figures(ensembles, mono, disordered, out):
    """Row 1's mean S_zz with its error band per r against the monodisperse pile; three single
    realisations of the largest r; the contact network of one realisation with its arches."""
    ref = mono.row(1)
    fig, axes = plt.subplots(1, len(ensembles), figsize=(14, 4.2), sharey=True,
                             layout="constrained")
    for ax, (label, ens) in zip(axes, ensembles):
        r = ens.row(1)
        c, e = ens.centre_contrast(1)
        ax.fill_between(r["X"], r["Szz_mean"] - r["Szz_se"], r["Szz_mean"] + r["Szz_se"],
                        color="C0", alpha=0.35, linewidth=0)
        ax.plot(r["X"], r["Szz_mean"], "C0", label=f"mean ± s.e. ({len(ens.seeds)} realisations)")
        ax.plot(ref["X"], ref["Szz"], "k--", linewidth=1, label="monodisperse")
        ax.set_title(f"r = {label}: C = {c:.3f} ± {e:.3f}")
        ax.set_xlabel("X")
    axes[0].set_ylabel("S_zz, row 1")
    axes[0].legend(fontsize=8)
    paths = {"row1": figures.save(fig, os.path.join(out, "disorder_row1"))[0]}

    label, ens = ensembles[-1]
    fig, ax = plt.subplots(figsize=(8, 4.5), layout="constrained")
    for k, seed in enumerate(ens.seeds[:3]):
        x, szz = ens.realisation_row(seed, 1)
        ax.plot(x, szz, color=f"C{k + 2}", linewidth=0.8, label=f"seed {seed}")
    ax.plot(ens.row(1)["X"], ens.row(1)["Szz_mean"], "k", linewidth=2, label="ensemble mean")
    ax.set_xlabel("X")
    ax.set_ylabel("S_zz, row 1")
    ax.set_title(f"r = {label}: single realisations against the mean")
    ax.legend()
    paths["realisations"] = figures.save(fig, os.path.join(out, "disorder_realisations"))[0]

    fig, ax = plt.subplots(figsize=(12, 5), layout="constrained")
    figures.draw_contact_network(ax, disordered)
    figures.draw_arches(ax, disordered)
    ax.legend(loc="upper right")
    ax.set_title(f"r = {label}, seed {disordered.summary['scenario']['disorder']['seed']}: "
                 "force chains and the grains carrying nothing from above")
    paths["network"] = figures.save(fig, os.path.join(out, "disorder_network"))[0]
    return paths


def site_values(run, column="Szz"):
    """{(row, site): value} of one run."""
    rows = run.rows
    return {(int(m), int(k)): v for m, k, v in zip(rows["row"], rows["index"], rows[column])}


def vacancy_numbers(run, intact):
    """Row 1's most negative S_zz difference (its X and site), the change of row 1's load, and
    the difference summed along the two 60-degree lattice lines from the vacancy down to row 1:
    towards the centre (site k + d in row 7 - d) and towards the right edge (k + 2d)."""
    k = run.summary["scenario"]["pile"]["vacancies"][0][1]
    mine, theirs = site_values(run), site_values(intact)
    row1 = sorted(s for s in mine if s[0] == 1)
    delta = np.array([mine[s] - theirs[s] for s in row1])
    x = site_values(run, "X")
    lowest = int(np.argmin(delta))
    # Row 1's S_zz dX in grain weights: S divides by the pile's weight (n_mobile equal grains),
    # and dX = d0 / l = 1/L.
    n, n_intact = run.summary["n_mobile"], intact.summary["n_mobile"]
    load = sum(mine[s] * n - theirs[s] * n_intact for s in row1) / \
        run.summary["scenario"]["pile"]["L"]
    lines = {}
    for name, step in (("centre", 1), ("edge", 2)):
        sites = [(VACANCY_ROW - d, k + step * d) for d in range(1, VACANCY_ROW)]
        lines[name] = sum(mine[s] - theirs[s] for s in sites if s in mine and s in theirs)
    return {"site": k, "X": x[row1[lowest]], "row1_site": row1[lowest][1],
            "lowest": delta[lowest], "load": load, "lines": lines,
            "X_row1": [x[s] for s in row1], "delta": delta}


def vacancy_figures(vacancies, out):
    """Row 1's S_zz difference against the intact pile for each R and law, and the map of one."""
    fig, axes = plt.subplots(1, len(LAWS), figsize=(13, 4.2), sharey=True, layout="constrained")
    for ax, law in zip(axes, LAWS):
        for n, (_, r, run, intact, v) in enumerate(x for x in vacancies if x[0] == law):
            ax.plot(v["X_row1"], v["delta"], color=f"C{n}", label=f"R = {r} (site {v['site']})")
            ax.axvline(v["X"], color=f"C{n}", linewidth=0.6, linestyle=":")
        ax.axhline(0, color="0.6", linewidth=0.6)
        ax.set_title(f"{law} law: vacancy in row {VACANCY_ROW}, R grains from the right end")
        ax.set_xlabel("X")
        ax.legend(fontsize=8)
    axes[0].set_ylabel("ΔS_zz, row 1")
    paths = {"row1": figures.save(fig, os.path.join(out, "vacancy_row1"))[0]}
    _, r, run, intact, _ = next(x for x in vacancies if x[0] == LAWS[0] and x[1] == FROM_RIGHT[1])
    fig, ax = plt.subplots(figsize=(12, 5), layout="constrained")
    figures.draw_delta_field(fig, ax, run, intact)
    ax.set_title(f"{LAWS[0]} law, R = {r}: S_zz minus that of the intact pile, grain by grain")
    paths["field"] = figures.save(fig, os.path.join(out, "vacancy_field"))[0]
    return paths


def ensemble_section(ensembles, mono, disordered, paths):
    c0 = centre_contrast(mono.row(1)["X"], mono.row(1)["Szz"])
    rows = [["r", "misfit / overlap", "static", "at a verified minimum", "C ± bootstrap s.e.",
             "shape", "wall time"]]
    rows.append(["0 (monodisperse)", "0", "1 of 1",
                 "yes" if mono.summary.get("minimum_verified") else "no",
                 f"{c0:.3f}", shape_of(c0, 0.0), f"{mono.summary['wall_seconds']:.2f} s"])
    shapes = []
    for label, ens in ensembles:
        c, e = ens.centre_contrast(1)
        with open(os.path.join(ens.folder, f"realisation-{ens.seeds[0]}", "summary.json"),
                  encoding="utf-8") as f:
            ratio = json.load(f)["disorder"]["misfit_over_overlap"]
        s = ens.summary
        shapes.append((label, ratio, c, e, shape_of(c, e)))
        rows.append([label, f"{ratio:.1f}", f"{s['converged']} of {s['realisations_asked']}",
                     f"{s['minimum_verified']}", f"{c:.3f} ± {e:.3f}", shape_of(c, e),
                     f"{s['wall_seconds']:.1f} s"])
    trend = "; ".join(f"r = {label} (misfit/overlap {ratio:.0f}): C = {c:.3f} ± {e:.3f}, {shape}"
                      for label, ratio, c, e, shape in shapes)
    pile = mono.summary["scenario"]["pile"]
    text = [
        f"Luding (Phys. Rev. E 55, 4720, 1997): the L = {pile['L']} pile, contact stiffness "
        f"{mono.summary['scenario']['contact']['stiffness']} N/m (1e5 m g/d0 for the paper's "
        "grains), masses by area, sizes grown from the settled monodisperse pile in "
        f"{mono.summary['scenario']['disorder']['steps']} steps, each relaxed "
        "by FIRE to 1e-6 of a grain's weight and checked to be a minimum of the energy. C is the "
        "mean S_zz of row 1 under the apex (|X − 1/2| < 0.05) over that of its flanks "
        "(0.1 ≤ |X − 1/2| < 0.2), with its bootstrap standard error over the realisations: above "
        "1 a hump under the apex, below 1 a dip.",
        f"Monodisperse: C = {c0:.3f}. {trend}.",
    ]
    label, ens = ensembles[-1]
    r, centre = ens.row(1), np.abs(ens.row(1)["X"] - 0.5) < 0.05
    ref = mono.row(1)
    spread = (f"Under the apex (|X − 1/2| < 0.05) the realisations of r = {label} scatter by a "
              f"standard deviation of {r['Szz_sd'][centre].mean():.3f} in S_zz about their mean "
              f"{r['Szz_mean'][centre].mean():.3f} (standard error {r['Szz_se'][centre].mean():.3f}"
              f"); the monodisperse pile has {ref['Szz'][np.abs(ref['X'] - 0.5) < 0.05].mean():.3f}"
              " there.")
    return [{"heading": "Size disorder: row 1 of the ensembles", "text": text, "table": rows,
             "figure": paths["row1"]},
            {"heading": "Single realisations", "figure": paths["realisations"],
             "text": [spread]},
            {"heading": "Contact network and arches", "figure": paths["network"],
             "text": [f"{len(figures.unsupported_from_above(disordered))} grains of this "
                      "realisation touch none of the grains above them: the load passes them "
                      "by."]}]


def vacancy_section(vacancies, paths):
    rows = [["law", "R", "row-7 site", "row-1 ΔS_zz lowest at X (site)", "lowest ΔS_zz",
             "Δ row-1 load (grain weights)", "Σ ΔS_zz towards centre", "Σ ΔS_zz towards edge",
             "shadow follows"]]
    for law, r, run, intact, v in vacancies:
        centre, edge = v["lines"]["centre"], v["lines"]["edge"]
        line = ("both alike (the hole is on the centre line)"
                if abs(centre - edge) <= 1e-9 * max(abs(centre), abs(edge))
                else "the 60° line towards the " + ("centre" if centre < edge else "edge"))
        rows.append([law, str(r), str(v["site"]), f"{v['X']:.4f} ({v['row1_site']})",
                     f"{v['lowest']:.4f}", f"{v['load']:.3f}", f"{v['lines']['centre']:.4f}",
                     f"{v['lines']['edge']:.4f}", line])
    text = ["One grain removed from row 7, R grains from its right end (R = 1: the last grain), "
            "against the intact pile of the same law; ΔS_zz is each site's S_zz minus that of "
            "the intact pile. The two 60° lattice lines from the hole down to row 1 end at row-1 "
            "sites k + 6 (towards the centre) and k + 12 (towards the edge); the sums are over "
            "their grains in rows 1 to 6. Δ row-1 load is row 1's Σ S_zz ΔX in grain weights, "
            "the intact pile's subtracted."]
    return [{"heading": "Vacancies: the shadow in row 1", "text": text, "table": rows,
             "figure": paths["row1"]},
            {"heading": "A vacancy's shadow over the pile", "figure": paths["field"]}]


def main(argv):
    parser = argparse.ArgumentParser(prog="granpile reproduce --disorder", description=__doc__)
    parser.add_argument("out", help="folder holding the runs; the figures and report go here")
    args = parser.parse_args(argv)
    try:
        ensembles = [(label, Ensemble(os.path.join(args.out, f"ensemble-{name}")))
                     for name, label in SIZES]
        mono = Run(os.path.join(args.out, "intact-linear"))
        disordered = Run(os.path.join(args.out, f"disordered-{SIZES[-1][0]}"))
        vacancies = []
        for law in LAWS:
            intact = Run(os.path.join(args.out, f"intact-{law}"))
            for r in FROM_RIGHT:
                run = Run(os.path.join(args.out, f"vacancy-{law}-R{r}"))
                vacancies.append((law, r, run, intact, vacancy_numbers(run, intact)))
    except RunFolderError as e:
        print(f"granpile reproduce: error: {e}", file=sys.stderr)
        return 2
    ensemble_paths = ensemble_figures(ensembles, mono, disordered, args.out)
    vacancy_paths = vacancy_figures(vacancies, args.out)
    sections = (ensemble_section(ensembles, mono, disordered, ensemble_paths) +
                vacancy_section(vacancies, vacancy_paths))
    written = report.write(args.out, "report-disorder",
                           "Disorder and vacancies in the frictionless 30° pile", sections)
    for p in [*ensemble_paths.values(), *vacancy_paths.values(), *written]:
        print(f"granpile reproduce: wrote {p}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
