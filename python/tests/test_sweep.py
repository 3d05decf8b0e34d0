"""A design study over a grid: in process against `exo sweep` and `exo feasibility --params`,
and on executors (a process pool, a Dask cluster on loopback) against in process."""

import concurrent.futures

import numpy as np
import pytest

import exo_dynamics as exo
from conftest import PAPER_A, exo_json, exo_run

RESULTS = ("required_friction_coefficient", "required_half_foot_length_m", "min_normal_force_n")


def test_a_rate_and_deviation_grid_matches_exo_sweep(tmp_path):
    cli = exo_json(
        "sweep", PAPER_A, "--rates", "0.3:0.7:3", "--deviations", "0.5:1:2", "--out", tmp_path
    )
    rates = sorted({point["rate"] for point in cli["grid"]})
    deviations = sorted({point["deviation"] for point in cli["grid"]})
    table = exo.sweep(
        exo.load(PAPER_A), grid={"rate": rates, "deviation": deviations}
    )
    # Both run rates outer, deviations inner.
    for key in ("rate", "deviation", *RESULTS):
        expected = [point[key] for point in cli["grid"]]
        np.testing.assert_allclose(table[key], expected, rtol=1e-12, err_msg=key)


def test_a_parameter_grid_matches_exo_feasibility_with_params(tmp_path):
    masses = [30.0, 60.0]
    table = exo.sweep(exo.load(PAPER_A), grid={"m": masses}, )
    for k, mass in enumerate(masses):
        cli = exo_json("feasibility", PAPER_A, "--params", f"m={mass}", "--out", tmp_path / str(k))
        np.testing.assert_allclose(
            table["required_friction_coefficient"][k], cli["required_friction_coefficient"], rtol=1e-12
        )
        np.testing.assert_allclose(table["min_normal_force_n"][k], cli["min_normal_force_n"], rtol=1e-12)
        assert table["feasible"][k] == cli["feasible"]


def grid():
    return {"l": [0.45, 0.5, 0.55], "rate": [0.4, 0.8]}


def test_a_process_pool_forked_after_a_parallel_call_gives_the_in_process_table():
    # The parent runs the grid on its threads first; a forked worker inherits no threads.
    model = exo.load(PAPER_A)
    here = exo.sweep(model, grid=grid(), )
    with concurrent.futures.ProcessPoolExecutor(max_workers=2) as pool:
        there = exo.sweep(model, grid=grid(), executor=pool, chunks=3, )
    assert set(here) == set(there)
    for key, column in here.items():
        np.testing.assert_array_equal(there[key], column, err_msg=key)


def test_a_dask_cluster_on_loopback_gives_the_in_process_table():
    distributed = pytest.importorskip("distributed")
    model = exo.load(PAPER_A)
    here = exo.sweep(model, grid=grid(), )
    with distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address=None,
    ) as cluster, distributed.Client(cluster) as client:
        there = exo.sweep(model, grid=grid(), executor=client, )
    for key, column in here.items():
        np.testing.assert_array_equal(there[key], column, err_msg=key)


def test_a_bad_grid_name_is_refused_with_the_allowed_ones():
    with pytest.raises(ValueError, match="`mass` is not a grid name") as raised:
        exo.sweep(exo.load(PAPER_A), grid={"mass": [1.0]})
    assert raised.value.argument == "grid"


def test_a_row_whose_foot_lifts_off_is_infeasible_and_the_study_goes_on():
    # At λ = 8 1/s from twice the scenario's deviation the foot lifts off at once: the command
    # refuses that motion, the study reports it and the other row.
    code, cli = exo_run("sweep", PAPER_A, "--rates", "8:8:1", "--deviations", "2:2:1")
    assert code == 1 and "the foot lifts off" in cli["errors"][0]["message"]
    table = exo.sweep(exo.load(PAPER_A), grid={"rate": [0.5, 8.0], "deviation": [2.0]})
    assert list(table["lifts_off"]) == [False, True]
    assert not table["feasible"][1]
    assert np.isinf(table["required_friction_coefficient"][1])
    assert np.isinf(table["required_half_foot_length_m"][1])
    assert table["min_normal_force_n"][1] <= 0.0
    assert np.isfinite(table["required_friction_coefficient"][0])
