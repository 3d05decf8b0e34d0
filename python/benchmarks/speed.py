"""The package's speed against the Rust it wraps, in one run (BENCHMARKS.md, "From Python").

- Batched ``mass_matrix_and_bias`` of paper B's biped over 100,000 states: time per state,
  to set beside ``cargo bench --bench batched``'s one-state call (the issue's bound: 2x).
  Both as new arrays and into the caller's arrays (``out=``).
- One unbatched call: the overhead of crossing into Rust for a single state.
- A design study in process (paper A's scenario over approach rates x deviations) against the
  same grid through ``exo sweep`` as a whole process.

Run with a release build of the package (``pip install ./python``) and of ``exo``
(``cargo build --release``): ``python python/benchmarks/speed.py [path/to/exo]``.
"""

import pathlib
import subprocess
import sys
import tempfile
import time

import numpy as np

import exo_dynamics as exo

REPOSITORY = pathlib.Path(__file__).resolve().parents[2]
BIPED = REPOSITORY / "model-spec" / "models" / "lavrovsky2014_biped.yaml"
PAPER_A = REPOSITORY / "model-spec" / "models" / "garcia2023_exoskeleton.yaml"


def best(run, repeats):
    """The fastest of ``repeats`` runs, in seconds: the machine's quietest moment."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        run()
        times.append(time.perf_counter() - start)
    return min(times)


def main():
    exo_binary = sys.argv[1] if len(sys.argv) > 1 else str(REPOSITORY / "target/release/exo")
    model = exo.load(BIPED)
    n = len(model.coordinates)
    states = 100_000
    k = np.arange(states * n, dtype=float)
    # The states of benches/batched.rs: different at every entry, of the size of a step's.
    q = (2.5 * np.sin(0.37 * k) + 0.05 * (k % n)).reshape(states, n)
    qd = (1.5 * np.sin(0.37 * (k + 11)) + 0.05 * ((k + 11) % n)).reshape(states, n)
    batched = best(lambda: model.mass_matrix_and_bias(q, qd), 7) / states
    # The same into arrays the caller keeps (numpy's out=): no memory mapped in per call.
    out = (np.empty((states, n, n)), np.empty((states, n)))
    into_out = best(lambda: model.mass_matrix_and_bias(q, qd, out=out), 7) / states
    single_q, single_qd = q[0].copy(), qd[0].copy()
    calls = 20_000
    one = best(lambda: [model.mass_matrix_and_bias(single_q, single_qd) for _ in range(calls)], 5)
    print(f"biped mass_matrix_and_bias, {states} states in one call: {batched * 1e9:.1f} ns per state, "
          f"into out= arrays {into_out * 1e9:.1f} ns per state")
    print(f"biped mass_matrix_and_bias, one state per call: {one / calls * 1e6:.2f} us per call")

    rates, deviations = np.linspace(0.1, 2.0, 10), np.linspace(0.1, 2.0, 10)
    paper_a = exo.load(PAPER_A)
    study = best(lambda: exo.sweep(paper_a, grid={"rate": rates, "deviation": deviations}), 3)
    with tempfile.TemporaryDirectory() as out:
        command = [exo_binary, "sweep", str(PAPER_A), "--rates", "0.1:2:10", "--deviations",
                   "0.1:2:10", "--json", "--out", out]
        through_cli = best(lambda: subprocess.run(command, check=True, capture_output=True), 3)
    print(f"paper A design study, 10 x 10 rates x deviations: in process {study:.3f} s, "
          f"exo sweep {through_cli:.3f} s")


if __name__ == "__main__":
    main()
