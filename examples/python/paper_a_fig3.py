"""Paper A (Garcia et al., 2023), Fig. 3: the friction force and the friction moment over the
normal force, F_TP/N and M_TP/N, along the motion that brings the exoskeleton upright.

Run from anywhere: ``python examples/python/paper_a_fig3.py [OUT_DIR]`` (default
``out/python``, relative to where it is run); it writes ``paper_a_fig3.png`` there, beside
the command's own ``motion.csv`` and SVG figures.
"""

import sys
from pathlib import Path

import matplotlib.pyplot as plt

import exo_dynamics

repository = Path(__file__).resolve().parents[2]
out_dir = Path(sys.argv[1] if len(sys.argv) > 1 else "out/python")
model = exo_dynamics.load(repository / "model-spec/models/garcia2023_exoskeleton.yaml")
# No scenario given: feasibility runs paper A's own motion (scenarios/garcia2023_figs2_3.yaml).
motion = exo_dynamics.feasibility(model, out=out_dir)["series"]["motion"]

figure, panels = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
# Each ratio with the bound the paper reads off its peak (f > 0.005, a > 16.5 cm).
for axes, column, label, paper_bound, bound_text in [
    (panels[0], "F_over_N", "$F_{TP}/N$ (–)", 0.005, "paper: f > 0.005"),
    (panels[1], "M_over_N", "$M_{TP}/N$ (m)", 0.165, "paper: a > 16.5 cm"),
]:
    axes.plot(motion["t_s"], motion[column], label="exo_dynamics")
    axes.axhline(paper_bound, color="gray", linestyle="--", label=bound_text)
    axes.set(ylabel=label)
    axes.legend()
    axes.grid(alpha=0.3)
panels[1].set(xlabel="t (s)")
figure.suptitle("Paper A (Garcia et al. 2023), Fig. 3: friction force and moment over N")
figure.savefig(out_dir / "paper_a_fig3.png", dpi=120)
print(f"wrote {out_dir / 'paper_a_fig3.png'}")
