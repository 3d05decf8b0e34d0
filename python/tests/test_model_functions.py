"""The package's functions of a model against `exo eval --json` for every model file, and
against relations and methods that do not share its code: τ = M·q̈ + h, central differences,
the interpreter against the compiled code, a batch against one state at a time."""

import pickle

import numpy as np
import pytest

import exo_dynamics as exo
from conftest import PAPER_A, assignments, exo_run, state_near_pose


def eval_json(model, state, *extra):
    code, printed = eval_run(model, state, *extra)
    assert code == 0, printed
    return printed


def eval_run(model, state, *extra):
    q, qd, qdd = state
    names = model.coordinates
    return exo_run(
        "eval",
        model.path,
        "--q",
        assignments(names, q),
        "--qd",
        assignments(names, qd),
        "--qdd",
        assignments(names, qdd),
        *extra,
    )


def close(actual, expected):
    expected = np.asarray(expected, dtype=float)
    scale = max(1.0, float(np.max(np.abs(expected)))) if expected.size else 1.0
    np.testing.assert_allclose(actual, expected, rtol=1e-12, atol=1e-12 * scale)


def test_every_function_matches_exo_eval(model_file):
    model = exo.load(model_file)
    state = state_near_pose(model, seed=1)
    q, qd, qdd = state
    cli = eval_json(model, state, "--derivatives")
    close(model.mass_matrix(q), cli["mass_matrix"])
    close(model.bias(q, qd), cli["bias"])
    close(model.velocity_bias(q, qd), cli["velocity_bias"])
    close(model.gravity_bias(q), cli["gravity_bias"])
    close(model.input_map(q).reshape(len(q), -1), np.reshape(cli["input_map"], (len(q), -1)))
    close(model.kinetic_energy(q, qd), cli["kinetic_energy_j"])
    close(model.potential_energy(q), cli["potential_energy_j"])
    derivatives = model.inverse_dynamics_derivatives(q, qd, qdd)
    close(derivatives["tau"], cli["inverse_dynamics"])
    close(derivatives["d_dq"], cli["d_inverse_dynamics_dq"])
    close(derivatives["d_dqd"], cli["d_inverse_dynamics_dqd"])
    by_parameter = cli["d_inverse_dynamics_dparams"]
    for k, name in enumerate(model.given_parameters):
        close(derivatives["d_dp"][:, k], by_parameter[name])


def test_every_phase_matches_exo_eval(model_file):
    model = exo.load(model_file)
    state = state_near_pose(model, seed=2)
    for phase_name in model.phases:
        phase = model.phase(phase_name)
        code, cli = eval_run(model, state, "--phase", phase_name, "--derivatives")
        if code != 0:
            # A phase the dynamics alone do not determine (double support without its
            # load-sharing law) is refused by both, for the same reason.
            with pytest.raises(exo.ExoError) as refused:
                phase.solve(*state)
            assert cli["errors"][0]["message"] in str(refused.value)
            continue
        solution = phase.solve(*state)
        assert sorted(solution["reactions"]) == sorted(cli["reactions"])
        for name, value in cli["reactions"].items():
            close(solution["reactions"][name], value)
        for name, value in cli["torques"].items():
            close(solution["torques"][name], value)
        close(solution["residual"], cli["residual"])
        derivatives = phase.derivatives(*state)
        for kind in ("torques", "reactions"):
            for name, expected in cli[f"d_{kind}"].items():
                for key in ("dq", "dqd", "dqdd"):
                    close(derivatives[kind][name][key], expected[key])
                for k, parameter in enumerate(model.given_parameters):
                    close(derivatives[kind][name]["dp"][k], expected["dparams"][parameter])


def test_a_phase_solved_at_many_states_gives_each_state_its_own_loads(model_file):
    # 600 states, solved in batches of states (parallel chunks of 256, the last part-full),
    # against each state solved alone: the same numbers to the bit.
    model = exo.load(model_file)
    rng = np.random.default_rng(5)
    near = state_near_pose(model, seed=5)
    states = [part + rng.uniform(-0.01, 0.01, (20, 30, len(part))) for part in near]
    solved_phases = 0
    for phase_name in model.phases:
        phase = model.phase(phase_name)
        try:
            many = phase.solve(*states)
        except exo.ExoError:
            # Double support without its load-sharing law: refused at every state alike.
            with pytest.raises(exo.ExoError):
                phase.solve(*near)
            continue
        solved_phases += 1
        for i, j in ((0, 0), (8, 16), (19, 29), (9, 5)):
            alone = phase.solve(*(part[i, j] for part in states))
            for kind in ("torques", "reactions"):
                for name, value in alone[kind].items():
                    assert many[kind][name][i, j] == value, (phase_name, kind, name, i, j)
            assert many["residual"][i, j] == alone["residual"]
    assert solved_phases > 0


def test_inverse_dynamics_is_mass_matrix_times_acceleration_plus_bias(model_file):
    model = exo.load(model_file)
    rng = np.random.default_rng(3)
    q, qd, qdd = (rng.uniform(-1, 1, (4, 3, len(model.coordinates))) for _ in range(3))
    mass, bias = model.mass_matrix_and_bias(q, qd)
    expected = np.einsum("...ij,...j->...i", mass, qdd) + bias
    close(model.inverse_dynamics(q, qd, qdd), expected)
    close(model.bias(q, qd), model.velocity_bias(q, qd) + model.gravity_bias(q))


def test_state_derivatives_match_central_differences():
    model = exo.load(PAPER_A)
    q, qd, qdd = state_near_pose(model, seed=4)
    exact = model.inverse_dynamics_derivatives(q, qd, qdd)
    step = 1e-6
    for key, moved in (("d_dq", 0), ("d_dqd", 1), ("d_dqdd", 2)):
        columns = []
        for j in range(len(q)):
            plus = [q.copy(), qd.copy(), qdd.copy()]
            minus = [q.copy(), qd.copy(), qdd.copy()]
            plus[moved][j] += step
            minus[moved][j] -= step
            difference = model.inverse_dynamics(*plus) - model.inverse_dynamics(*minus)
            columns.append(difference / (2 * step))
        np.testing.assert_allclose(exact[key], np.stack(columns, axis=1), rtol=1e-6, atol=1e-5)


def test_a_batch_of_any_leading_shape_equals_one_state_at_a_time():
    model = exo.load(PAPER_A)
    n = len(model.coordinates)
    rng = np.random.default_rng(5)
    # More states than one parallel chunk holds, so that the chunks' seams are crossed.
    q = rng.uniform(-1, 1, (3, 1100, n))
    qd = rng.uniform(-1, 1, (3, 1100, n))
    mass = model.mass_matrix(q)
    bias = model.bias(q, qd)
    assert mass.shape == (3, 1100, n, n) and bias.shape == (3, 1100, n)
    for index in [(0, 0), (0, 1023), (1, 1024), (2, 1099)]:
        close(mass[index], model.mass_matrix(q[index]))
        close(bias[index], model.bias(q[index], qd[index]))
    # Many states of M and h together come back as views of one array, few as arrays of
    # their own: the same numbers.
    both_mass, both_bias = model.mass_matrix_and_bias(q, qd)
    close(both_mass, mass)
    close(both_bias, bias)
    few_mass, few_bias = model.mass_matrix_and_bias(q[0, :5], qd[0, :5])
    close(few_mass, mass[0, :5])
    close(few_bias, bias[0, :5])
    solution = model.phase("stance").solve(q, qd, qd)
    one = model.phase("stance").solve(q[2, 700], qd[2, 700], qd[2, 700])
    close(solution["reactions"]["N"][2, 700], one["reactions"]["N"])


def test_interpreted_code_agrees_with_compiled(model_file):
    compiled = exo.load(model_file)
    interpreted = exo.load(model_file, backend="interpreted")
    assert (compiled.backend, interpreted.backend) == ("compiled", "interpreted")
    rng = np.random.default_rng(6)
    q, qd = (rng.uniform(-1, 1, (5, len(compiled.coordinates))) for _ in range(2))
    close(interpreted.mass_matrix(q), compiled.mass_matrix(q))
    close(interpreted.bias(q, qd), compiled.bias(q, qd))
    points = interpreted.point_positions(q)
    for name, position in compiled.point_positions(q).items():
        close(points[name], position)


def test_with_params_matches_exo_eval_params():
    model = exo.load(PAPER_A).with_params(m=45.0, l=0.42)
    assert model.changed_parameters == {"m": 45.0, "l": 0.42}
    state = state_near_pose(model, seed=7)
    cli = eval_json(model, state, "--params", "m=45.0,l=0.42")
    close(model.mass_matrix(state[0]), cli["mass_matrix"])
    close(model.bias(state[0], state[1]), cli["bias"])


def test_a_pickled_model_opens_the_same_file_with_the_same_parameters():
    model = exo.load(PAPER_A).with_params(m=50.0)
    copy = pickle.loads(pickle.dumps(model))
    assert copy.parameters == model.parameters and copy.backend == model.backend
    q = np.full(len(model.coordinates), 0.3)
    close(copy.mass_matrix(q), model.mass_matrix(q))


def test_names_are_the_model_files():
    model = exo.load(PAPER_A)
    assert model.coordinates == ["x_o", "y_o", "phi0", "phi1", "phi2", "phi3"]
    assert model.phases == ["stance", "flight"] and model.contacts == ["floor"]
    assert model.actuators == ["M1", "M2", "M3"]
    assert model.parameters["m"] == 40.0
    assert model.phase("stance").reactions == ["F_TP", "N", "M_TP"]
    assert "garcia2023_exoskeleton" in exo.compiled_models


def test_point_positions_have_a_pair_per_state():
    model = exo.load(PAPER_A)
    q = np.zeros((2, len(model.coordinates)))
    q[:, 3:] = np.pi / 2  # every link upright
    points = model.point_positions(q)
    # The shin's knee is straight above the ankle, a link length l up.
    close(points["shin.knee"], np.tile([0.0, model.parameters["l"]], (2, 1)))


def test_results_go_into_the_caller_s_arrays_when_given():
    model = exo.load(PAPER_A)
    rng = np.random.default_rng(8)
    q, qd = rng.uniform(-1, 1, (2, 1500, 6))
    mass, bias = np.empty((1500, 6, 6)), np.empty((1500, 6))
    returned = model.mass_matrix_and_bias(q, qd, out=(mass, bias))
    assert returned[0] is mass and returned[1] is bias
    close(mass, model.mass_matrix(q))
    close(bias, model.bias(q, qd))
    energy = np.empty(1500)
    assert model.kinetic_energy(q, qd, out=energy) is energy
    close(energy, 0.5 * np.einsum("si,sij,sj->s", qd, mass, qd))
    with pytest.raises(exo.ArgumentError, match=r"out: shape \[1500, 6\]; the result has shape \[1500, 6, 6\]"):
        model.mass_matrix(q, out=np.empty((1500, 6)))
    with pytest.raises(exo.ArgumentError, match="C-contiguous"):
        model.bias(q, qd, out=np.empty((6, 1500)).T)


def test_a_fortran_ordered_or_strided_state_array_is_read_by_its_indices():
    # numpy hands out a Fortran-ordered array's memory as readily as a C-ordered one's; the
    # states must be read by index, not in memory order.
    model = exo.load(PAPER_A)
    rng = np.random.default_rng(9)
    q = rng.uniform(-1, 1, (40, 6))
    expected = model.mass_matrix(q)
    close(model.mass_matrix(np.asfortranarray(q)), expected)
    wide = rng.uniform(-1, 1, (40, 12))
    wide[:, ::2] = q
    close(model.mass_matrix(wide[:, ::2]), expected)
