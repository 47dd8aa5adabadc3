"""Reads one ensemble folder written by 'granpile ensemble' (docs/outputs.md, "Ensembles")."""

import json
import os

import numpy as np

from granpile_run import ROW_COLUMNS, RunFolderError, _read_csv

QUANTITIES = ["Sxx", "Szz", "Sxz", "Szx", "Smax", "Smin", "phi"]
ENSEMBLE_COLUMNS = ["row", "index", "X"] + [f"{q}_{s}" for q in QUANTITIES
                                            for s in ("mean", "sd", "se")]


def centre_contrast(x, szz):
    """C = mean S_zz over |X - 1/2| < 0.05 over mean S_zz over 0.1 <= |X - 1/2| < 0.2: above 1 a
    hump under the apex, below 1 a dip."""
    centre = np.abs(x - 0.5) < 0.05
    flank = (np.abs(x - 0.5) >= 0.1) & (np.abs(x - 0.5) < 0.2)
    return szz[centre].mean() / szz[flank].mean()


class Ensemble:
    """ensemble_rows.csv, ensemble_summary.json and the realisations' rows.csv."""

    def __init__(self, folder):
        self.folder = folder
        summary = os.path.join(folder, "ensemble_summary.json")
        try:
            with open(summary, encoding="utf-8") as f:
                self.summary = json.load(f)
        except FileNotFoundError:
            raise RunFolderError(f"{summary}: file not found") from None
        except (json.JSONDecodeError, UnicodeDecodeError) as e:
            raise RunFolderError(f"{summary}: not valid JSON ({e})") from None
        self.rows = _read_csv(os.path.join(folder, "ensemble_rows.csv"), ENSEMBLE_COLUMNS)
        failed = {f["seed"] for f in self.summary.get("failed", [])}
        self.seeds = [s for s in self.summary.get("seeds", []) if s not in failed]

    def row(self, m):
        """Columns of ensemble_rows.csv restricted to layer m, in lattice order."""
        mask = self.rows["row"] == m
        if not np.any(mask):
            raise RunFolderError(f"{os.path.join(self.folder, 'ensemble_rows.csv')}: "
                                 f"no grain in row {m}")
        order = np.argsort(self.rows["index"][mask], kind="stable")
        return {k: v[mask][order] for k, v in self.rows.items()}

    def realisation_row(self, seed, m, column="Szz"):
        """One realisation's X and `column` in layer m, in lattice order: grain k of one
        realisation is grain k of every other."""
        rows = _read_csv(os.path.join(self.folder, f"realisation-{seed}", "rows.csv"), ROW_COLUMNS)
        mask = rows["row"] == m
        order = np.argsort(rows["index"][mask], kind="stable")
        return rows["X"][mask][order], rows[column][mask][order]

    def centre_contrast(self, m=1, resamples=1000):
        """centre_contrast of the realisations' mean S_zz in layer m, and its bootstrap standard
        error over the realisations."""
        profiles = np.array([self.realisation_row(s, m)[1] for s in self.seeds])
        x = self.realisation_row(self.seeds[0], m)[0]

        def contrast(sample):
            return centre_contrast(x, sample.mean(axis=0))

        rng = np.random.default_rng(0)
        n = len(profiles)
        boot = [contrast(profiles[rng.integers(0, n, n)]) for _ in range(resamples)]
        return contrast(profiles), float(np.std(boot, ddof=1)) if n > 1 else 0.0
