"""Bad input raises an exception that says where and why: a model file's mistakes with their
lines (as `exo check` reports them), a bad argument as a ValueError naming it, never a panic
or a NaN."""

import numpy as np
import pytest

import exo_dynamics as exo
from conftest import PAPER_A, PAPER_B, exo_run


@pytest.fixture
def broken_model(tmp_path):
    """Paper A's model with a mass misspelled (`vlue`) and a parameter used but not defined."""
    text = PAPER_A.read_text()
    text = text.replace("m0: {value: 2,", "m0: {vlue: 2,", 1)
    text = text.replace("mass: m1", "mass: m_shin", 1)
    path = tmp_path / "broken.yaml"
    path.write_text(text)
    return path


def test_a_model_file_error_lists_every_mistake_as_exo_check_does(broken_model):
    with pytest.raises(exo.ModelFileError) as raised:
        exo.load(broken_model)
    error = raised.value
    code, cli = exo_run("check", broken_model)
    assert code == 1
    expected = [(e["code"], e["line"], e["column"]) for e in cli["errors"]]
    assert [(e["code"], e["line"], e["column"]) for e in error.errors] == expected
    assert len(error.errors) >= 2
    # The first mistake is the misspelled key, on the line of `m0`.
    m0_line = 1 + broken_model.read_text().splitlines().index(
        next(line for line in broken_model.read_text().splitlines() if "vlue" in line)
    )
    assert (error.file, error.line) == (str(broken_model), m0_line)
    assert error.hint == cli["errors"][0]["hint"]
    assert "vlue" in str(error)


def test_a_missing_file_is_an_error_naming_it(tmp_path):
    with pytest.raises(exo.ExoError) as raised:
        exo.load(tmp_path / "absent.yaml")
    assert "absent.yaml" in str(raised.value)
    assert raised.value.code == "io"


def test_a_state_of_the_wrong_length_names_the_argument():
    model = exo.load(PAPER_A)
    with pytest.raises(ValueError, match=r"qd: shape \[4\]: the last axis has 4 entries") as raised:
        model.bias(np.zeros(6), np.zeros(4))
    assert raised.value.argument == "qd"


def test_states_of_different_leading_shapes_are_refused():
    model = exo.load(PAPER_A)
    with pytest.raises(exo.ArgumentError, match="leading shape") as raised:
        model.inverse_dynamics(np.zeros((2, 6)), np.zeros((3, 6)), np.zeros((2, 6)))
    assert raised.value.argument == "qd"


def test_a_nan_in_a_state_is_refused_with_its_place():
    model = exo.load(PAPER_A)
    q = np.zeros((2, 6))
    q[1, 3] = np.nan
    with pytest.raises(ValueError, match=r"q\[1, 3\] \(phi1\) is NaN"):
        model.mass_matrix(q)


def test_a_scalar_state_is_refused():
    with pytest.raises(ValueError, match="not an array of the model's 6 coordinates"):
        exo.load(PAPER_A).mass_matrix(0.5)


def test_overflowing_rates_are_an_error_not_infinity():
    model = exo.load(PAPER_A)
    with pytest.raises(exo.ExoError, match="not finite at state 0"):
        model.bias(np.zeros(6), np.full(6, 1e300))


def test_unknown_names_suggest_the_model_s_own():
    model = exo.load(PAPER_A)
    with pytest.raises(ValueError, match="did you mean `stance`"):
        model.phase("stanse")
    with pytest.raises(ValueError, match="`mm` is not a given parameter") as raised:
        model.with_params(mm=3.0)
    assert raised.value.argument == "mm"
    with pytest.raises(ValueError, match="a derived parameter"):
        model.with_params(I0=1.0)
    with pytest.raises(ValueError, match="must be positive|positive"):
        model.with_params(m=-1.0)


def test_a_bad_backend_names_the_choices():
    with pytest.raises(ValueError, match='"auto", "compiled" or "interpreted"'):
        exo.load(PAPER_A, backend="fast")


def test_a_command_s_bad_value_names_the_keyword():
    with pytest.raises(exo.ArgumentError, match="^T: must be a positive number") as raised:
        exo.walk(PAPER_B, T=-1.0)
    assert raised.value.argument == "T"
    with pytest.raises(ValueError, match="^steps: "):
        exo.gait(PAPER_B, steps=0)


def test_with_params_cannot_reach_a_command_without_params():
    with pytest.raises(exo.ArgumentError, match="runs the model file's parameters"):
        exo.walk(exo.load(PAPER_B).with_params(c=-90.0))
