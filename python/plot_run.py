"""granpile plot: figures of one run folder (contact network, row profiles, principal axes,
the coarse-grained fields where the run wrote them, and with --field a stress map), or of an
ensemble folder (plot_ensemble.py). Reads only the documented output files."""

import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import matplotlib.pyplot as plt  # noqa: E402

import granpile_figures as figures  # noqa: E402
import plot_ensemble  # noqa: E402
import plot_fields  # noqa: E402
from granpile_run import Run, RunFolderError  # noqa: E402


def main(argv):
    parser = argparse.ArgumentParser(prog="granpile plot", description=__doc__)
    parser.add_argument("run_dir", help="a folder written by 'granpile run'")
    parser.add_argument("--row", type=int, default=1, help="layer for the profiles (default 1)")
    parser.add_argument("--field", choices=sorted(figures.FIELDS),
                        help="also draw a stress map coloured by this field")
    parser.add_argument("--out", help="folder for the figures (default: the run folder)")
    parser.add_argument("--reference", help="a run folder to compare with: its S_zz subtracted "
                        "grain by grain (ensembles: its row profile drawn beside theirs)")
    args = parser.parse_args(argv)
    ensemble = os.path.isfile(os.path.join(args.run_dir, "ensemble_summary.json"))
    try:
        written = plot_ensemble.draw(args) if ensemble else draw(args)
    except RunFolderError as e:
        print(f"granpile plot: error: {e}", file=sys.stderr)
        return 2
    except UnicodeDecodeError as e:
        print(f"granpile plot: error: {args.run_dir}: a file is not text ({e.reason})",
              file=sys.stderr)
        return 2
    except OSError as e:
        print(f"granpile plot: error: {e.filename or args.run_dir}: {e.strerror or e}",
              file=sys.stderr)
        return 2
    for path in written:
        print(f"granpile plot: wrote {path}", file=sys.stderr)
    return 0


def draw(args):
    """Reads the run folder and writes its figures; returns their paths."""
    run = Run(args.run_dir)
    run.row(args.row)
    out = args.out or args.run_dir
    os.makedirs(out, exist_ok=True)
    written = []

    fig, ax = plt.subplots(figsize=(10, 5), layout="constrained")
    figures.draw_contact_network(ax, run)
    ax.set_title(f"contact network, {run.label}")
    written += figures.save(fig, os.path.join(out, "contact_network"))

    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.5), layout="constrained")
    figures.draw_stress_components(a, b, [run], args.row)
    written += figures.save(fig, os.path.join(out, f"row{args.row}_profiles"))

    fig, axes = plt.subplots(1, 3, figsize=(14, 4.2), layout="constrained")
    figures.draw_principal_axes(*axes, [run], args.row)
    written += figures.save(fig, os.path.join(out, f"row{args.row}_principal_axes"))

    if run.summary.get("disorder"):
        fig, ax = plt.subplots(figsize=(10, 5), layout="constrained")
        figures.draw_contact_network(ax, run)
        figures.draw_arches(ax, run)
        ax.set_title(f"contact network and the grains carrying nothing from above, {run.label}")
        written += figures.save(fig, os.path.join(out, "arches"))

    if args.reference:
        fig, ax = plt.subplots(figsize=(10, 5), layout="constrained")
        figures.draw_delta_field(fig, ax, run, Run(args.reference))
        ax.set_title(f"S_zz minus that of {args.reference}")
        written += figures.save(fig, os.path.join(out, "delta_Szz"))

    fields = os.path.join(args.run_dir, "fields.csv")  # a scenario's [fields]
    if os.path.isfile(fields):
        written += plot_fields.draw(fields, out, run.diameter)

    if args.field:
        fig, ax = plt.subplots(figsize=(10, 5), layout="constrained")
        figures.draw_stress_field(fig, ax, run, args.field)
        ax.set_title(f"{figures.FIELDS[args.field][0]}, {run.label}")
        written += figures.save(fig, os.path.join(out, f"field_{args.field}"))
    return written


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
