"""Design study on paper A's exoskeleton: for which upper-body masses m and approach rates λ
does the motion of Figs. 2-3 (from 82°, 80°, 78° up to the vertical) keep the foot flat,
neither lifting, slipping nor tipping, on the model's foot of half-length a = 0.1 m?

Colour: the half foot length |M_TP|/N needs; black line: where it equals a; white dots: grid
points where every condition holds. The valley near λ ≈ 2.7 1/s is where the start's
deceleration moment cancels gravity's. Run ``python examples/python/design_study.py
[OUT_DIR]`` (default ``out/python``); it writes ``design_study.png`` there.
"""

import sys
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import exo_dynamics

repository = Path(__file__).resolve().parents[2]
out_dir = Path(sys.argv[1] if len(sys.argv) > 1 else "out/python")
model = exo_dynamics.load(repository / "model-spec/models/garcia2023_exoskeleton.yaml")
masses_kg, rates_per_s = np.linspace(20, 100, 15), np.linspace(0.25, 4, 15)
# In process by default; to spread the rows over processes or a cluster, pass e.g.
# executor=concurrent.futures.ProcessPoolExecutor() or executor=dask.distributed.Client().
table = exo_dynamics.sweep(model, grid={"m": masses_kg, "rate": rates_per_s})
# Rows are every combination with the first name outermost, so they reshape to (m, rate).
needed_half_length = table["required_half_foot_length_m"].reshape(len(masses_kg), -1)
# Printed because the plot shows only the tipping condition: friction must not bind either.
print(f"max |F|/N = {table['required_friction_coefficient'].max():.3f}, f = {model.parameters['f']}")

figure, axes = plt.subplots(figsize=(7, 5))
filled = axes.contourf(rates_per_s, masses_kg, needed_half_length, levels=20)
figure.colorbar(filled, label="required half foot length $|M_{TP}|/N$ (m)")
foot = model.parameters["a"]
axes.clabel(axes.contour(rates_per_s, masses_kg, needed_half_length, [foot], colors="k"), fmt="a = %.2f m")
feasible = table["feasible"]
axes.plot(table["rate"][feasible], table["m"][feasible], "w.", label="feasible grid point")
axes.plot(0.5, 40, "r*", markersize=12, label="paper A: λ = 0.5 1/s, m = 40 kg")
axes.set(xlabel="approach rate λ (1/s)", ylabel="upper-body mass m (kg)")
axes.set_title(f"Paper A exoskeleton: where a foot of a = {foot} m stays flat")
axes.legend(loc="upper left")
out_dir.mkdir(parents=True, exist_ok=True)
figure.savefig(out_dir / "design_study.png", dpi=120)
print(f"wrote {out_dir / 'design_study.png'}")
