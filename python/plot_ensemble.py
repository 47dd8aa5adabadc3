"""granpile plot of an ensemble folder: the row's mean stresses with their standard-error band
(against a monodisperse run with --reference), and three single realisations over the mean."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import matplotlib.pyplot as plt  # noqa: E402

import granpile_figures as figures  # noqa: E402
from granpile_ensemble import Ensemble  # noqa: E402
from granpile_run import Run  # noqa: E402


def draw(args):
    """Writes the ensemble's figures into args.out (default: the folder); returns their paths."""
    ens = Ensemble(args.run_dir)
    out = args.out or args.run_dir
    os.makedirs(out, exist_ok=True)
    m = args.row
    r = ens.row(m)
    contrast, error = ens.centre_contrast(m)
    written = []

    fig, ax = plt.subplots(figsize=(8, 4.5), layout="constrained")
    for q, colour in (("Szz", "C0"), ("Sxx", "C1")):
        mean, se = r[f"{q}_mean"], r[f"{q}_se"]
        ax.fill_between(r["X"], mean - se, mean + se, color=colour, alpha=0.3, linewidth=0)
        ax.plot(r["X"], mean, color=colour, label=f"{q}, mean ± standard error")
    if args.reference:
        ref = Run(args.reference).row(m)
        ax.plot(ref["X"], ref["Szz"], "k--", label="Szz, reference run")
    ax.set_xlabel("X")
    ax.set_ylabel("S")
    ax.set_title(f"row {m}: {len(ens.seeds)} realisations, C = {contrast:.3f} ± {error:.3f}")
    ax.legend()
    written += figures.save(fig, os.path.join(out, f"ensemble_row{m}"))

    fig, ax = plt.subplots(figsize=(8, 4.5), layout="constrained")
    for k, seed in enumerate(ens.seeds[:3]):
        x, szz = ens.realisation_row(seed, m)
        ax.plot(x, szz, color=f"C{k + 2}", linewidth=0.8, label=f"seed {seed}")
    ax.plot(r["X"], r["Szz_mean"], "k", linewidth=2, label="ensemble mean")
    ax.set_xlabel("X")
    ax.set_ylabel("Szz")
    ax.set_title(f"row {m}: single realisations fluctuate about the mean")
    ax.legend()
    written += figures.save(fig, os.path.join(out, f"ensemble_realisations_row{m}"))

    first = os.path.join(args.run_dir, f"realisation-{ens.seeds[0]}")
    if os.path.isfile(os.path.join(first, "contacts.csv")):  # kept with --keep all
        run = Run(first)
        fig, ax = plt.subplots(figsize=(10, 5), layout="constrained")
        figures.draw_contact_network(ax, run)
        figures.draw_arches(ax, run)
        ax.set_title(f"seed {ens.seeds[0]}: force chains and the grains carrying nothing from above")
        written += figures.save(fig, os.path.join(out, "ensemble_network"))
    return written
