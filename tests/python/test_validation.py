# SPDX-License-Identifier: BSD-3-Clause
"""Bad parameters and options raise ValueError naming the field (and the
joint index) as the C++ validate() reports it; unknown keywords TypeError."""

import math

import numpy as np
import pytest

import fingersmc


def test_params_validate_names_field_and_index():
    p = fingersmc.Params()
    p.validate()  # Table 1 is valid
    p.inertia_kgm2[2] = -1.0
    with pytest.raises(ValueError, match=r"^inertia_kgm2\[2\]: must be positive \(got -1\)$"):
        p.validate()
    assert not p.is_valid()
    p = fingersmc.Params(com_m=[0.05, 0.0091, 0.0068], gravity_mps2=[math.nan, -9.81])
    with pytest.raises(ValueError) as e:
        p.validate()
    assert str(e.value) == (
        "com_m[0]: lies beyond the end of its link (length_m) (got 0.05); gravity_mps2[0]: must be finite (got nan)"
    )


def test_every_params_field_is_checked():
    for name in fingersmc.Params.field_names():
        p = fingersmc.Params()
        getattr(p, name)[1] = math.inf
        with pytest.raises(ValueError, match=rf"^{name}\[1\]: "):
            p.validate()


def test_model_refuses_invalid_params():
    with pytest.raises(ValueError, match=r"length_m\[0\]: must be positive"):
        fingersmc.Model(fingersmc.Params(length_m=[0, 0.021, 0.016]))


def test_params_fields_and_shapes():
    p = fingersmc.Params(mass_kg=[1, 2, 3])
    assert p.mass_kg.tolist() == [1, 2, 3] and p.mass_kg.dtype == np.float64
    p.mass_kg[0] = 5  # a view of the C++ storage
    assert p.mass_kg[0] == 5
    with pytest.raises(ValueError, match="mass_kg: expected 3 values"):
        p.mass_kg = [1, 2]
    with pytest.raises(ValueError, match="gravity_mps2: expected 2 values"):
        fingersmc.Params(gravity_mps2=[0, 0, 1])
    with pytest.raises(TypeError, match="unexpected keyword argument 'mass'"):
        fingersmc.Params(mass=[1, 2, 3])
    import pickle

    q = pickle.loads(pickle.dumps(p))
    assert q == p and q is not p


def bad_values(value):
    """A value of the option's kind with joint 1 (or the scalar) at -1."""
    if isinstance(value, np.ndarray):
        v = value.copy()
        v[1] = -1.0
        return v, "[1]"
    return -1.0, ""


@pytest.mark.parametrize("name", list(fingersmc.CONTROLLERS))
def test_every_numeric_option_is_validated_by_name(name):
    cls = fingersmc.CONTROLLERS[name]
    defaults = cls().options
    # The prefix of the C++ validation messages (ControllerTraits::kField).
    prefix = name.replace("-", "_")
    checked = 0
    for key, value in defaults.items():
        if isinstance(value, (bool, str, fingersmc.Params)):
            continue
        bad, index = bad_values(value)
        with pytest.raises(ValueError) as e:
            cls(**{key: bad})
        assert str(e.value).startswith(f"{prefix}.{key}{index}: "), str(e.value)
        assert "(got -1)" in str(e.value)
        checked += 1
    assert checked >= 8  # dt_s, the safety and allocation limits, the gains


@pytest.mark.parametrize("name", list(fingersmc.CONTROLLERS))
def test_bad_kinds_of_options(name):
    cls = fingersmc.CONTROLLERS[name]
    prefix = name.replace("-", "_")
    with pytest.raises(TypeError, match="unexpected keyword argument 'no_such_option'"):
        cls(no_such_option=1)
    with pytest.raises(ValueError, match=rf"^{prefix}\.max_abs_torque_Nm: expected 3 values"):
        cls(max_abs_torque_Nm=[1, 2])
    with pytest.raises(ValueError, match=rf"^{prefix}\.dt_s: expected a number \(got 'fast'\)$"):
        cls(dt_s="fast")
    with pytest.raises(ValueError, match=rf"^{prefix}\.model: expected a Params"):
        cls(model={"mass_kg": [1, 1, 1]})
    with pytest.raises(ValueError, match=rf"^{prefix}\.model\.mass_kg\[0\]: must be positive"):
        cls(model=fingersmc.Params(mass_kg=[-1, 0.0032, 0.001]))


def test_switch_option_takes_a_bool():
    assert fingersmc.Pid(gravity_feedforward=False).options["gravity_feedforward"] is False
    with pytest.raises(ValueError, match=r"^pid\.gravity_feedforward: expected True or False \(got 0\)$"):
        fingersmc.Pid(gravity_feedforward=0)


def test_enum_option_names_its_values():
    with pytest.raises(ValueError, match=r"^smc\.filter_start: must be one of gravity, zero \(got 'warm'\)$"):
        fingersmc.Smc(filter_start="warm")
    assert fingersmc.Smc(filter_start="zero").options["filter_start"] == "zero"


def test_scalar_broadcasts_to_every_joint():
    assert fingersmc.Smc(lambda_per_s=40).options["lambda_per_s"].tolist() == [40, 40, 40]


def test_array_shapes_are_checked():
    m = fingersmc.Model()
    with pytest.raises(ValueError, match=r"theta: expected shape \(3,\) or \(N, 3\), got \(4,\)"):
        m.mass_matrix([0, 0, 0, 0])
    with pytest.raises(ValueError, match="omega: must have the shape of theta"):
        m.coriolis_vector(np.zeros((5, 3)), np.zeros((4, 3)))
    with pytest.raises(IndexError, match="link must be 0"):
        m.centre_of_mass([0, 0, 0], 3)
    with pytest.raises(ValueError, match=r"^pretension_N: must be finite and not negative"):
        m.allocate_tendon_forces([0, 0, 0], [0, 0, 0], pretension_N=-1)
