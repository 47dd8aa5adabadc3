#!/usr/bin/python3
"""A small disorder ensemble from Python: 10 realisations of the L = 40 pile with sizes
d0 (1 + xi), xi uniform in [-1/60, 1/60], relaxed by FIRE; row 1's mean S_zz with its standard
error against the monodisperse pile.

    PYTHONPATH=build/release/python examples/disorder_ensemble.py [OUT.png]
"""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import granpile  # noqa: E402

pile = {"pile": {"L": 40}, "relax": {"method": "fire"}}
mono = granpile.run(granpile.Scenario.from_dict(pile))
disordered = granpile.Scenario.from_dict({**pile, "disorder": {"size": 1 / 30}})
e = granpile.ensemble(disordered, realisations=10)

fig, ax = plt.subplots(figsize=(8, 4.5), layout="constrained")
row1 = np.flatnonzero(e["row"] == 1)
ax.fill_between(e["X"][row1], e["Szz_mean"][row1] - e["Szz_se"][row1],
                e["Szz_mean"][row1] + e["Szz_se"][row1], alpha=0.3, label="± standard error")
ax.plot(e["X"][row1], e["Szz_mean"][row1], label=f"mean of {e['realisations']} realisations")
r = mono.rows
mono1 = np.flatnonzero(r["row"] == 1)
ax.plot(r["X"][mono1], mono.particles["Szz"][mono1], "k--", label="monodisperse")
ax.set(xlabel="X", ylabel="S_zz (row 1)", title="disorder r = 1/30, L = 40")
ax.legend(fontsize=8)
out = sys.argv[1] if len(sys.argv) > 1 else "disorder_ensemble.png"
fig.savefig(out, dpi=150)
print(f"wrote {out}")
