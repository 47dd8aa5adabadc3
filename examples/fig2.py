#!/usr/bin/python3
"""Fig. 2 of Luding & Matuttis from Python: the stresses of row 1 of the L = 100 pile under the
linear and the Hertz law.

    PYTHONPATH=build/release/python examples/fig2.py [OUT.png]
"""

import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import granpile  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))

fig, ax = plt.subplots(figsize=(8, 4.5), layout="constrained")
for law, style in (("linear", "-"), ("hertz", "--")):
    scenario = granpile.Scenario.from_file(os.path.join(HERE, "..", "scenarios", "paper",
                                                        law + ".toml"))
    result = granpile.run(scenario)
    rows, p = result.rows, result.particles
    row1 = np.flatnonzero(rows["row"] == 1)
    order = row1[np.argsort(rows["X"][row1])]
    for name, color in (("Sxz", "tab:green"), ("Sxx", "tab:blue"), ("Szz", "tab:red")):
        ax.plot(rows["X"][order], p[name][order], style, color=color, label=f"{name}, {law}")
ax.set(xlabel="X", ylabel="S (row 1)", title="Fig. 2: stresses of row 1")
ax.legend(fontsize=8)
out = sys.argv[1] if len(sys.argv) > 1 else "fig2.png"
fig.savefig(out, dpi=150)
print(f"wrote {out}")
