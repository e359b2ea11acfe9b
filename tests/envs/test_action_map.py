"""The one action <-> stiffness map (rotor_env.envs.action_map): closed forms and the round trip the fixed laws
make (C -> action -> u -> C), for every mode and mapping."""

import numpy as np
import pytest

from rotor_env.envs.action_map import ActionMap


@pytest.mark.parametrize("mapping", ["linear", "log"])
def test_round_trip_commanded_stiffness(mapping):
    am = ActionMap("continuous", mapping, 3.0, 1e6)
    c = np.array([0.0, 1e3, 1e4, 2.5e5, 5e5, 1e6])
    back = am.stiffness(am.unit_command(am.action_for(c), 6))
    # float32 actions: the round trip is exact to float32 resolution of the action (2^-24 relative)
    np.testing.assert_allclose(back, c, rtol=2e-6 if mapping == "linear" else 5e-5, atol=0.2)


def test_linear_closed_form_and_clipping():
    am = ActionMap("continuous", "linear", 3.0, 1e6)
    np.testing.assert_allclose(am.stiffness(am.unit_command([-1.0, -0.5, 0.0, 0.5, 1.0], 5)),
                               [0.0, 2.5e5, 5e5, 7.5e5, 1e6])
    # out-of-box actions are clipped (Gymnasium practice), stiffness beyond C_max maps to +1
    np.testing.assert_array_equal(am.unit_command([-3.0, 7.0], 2), [0.0, 1.0])
    assert am.action_for(2e6) == np.float32(1.0)


def test_binary_mode():
    am = ActionMap("binary", "linear", 3.0, 1e6)
    np.testing.assert_array_equal(am.action_for([0.0, 4.9e5, 5e5, 1e6]), [0, 0, 1, 1])
    np.testing.assert_array_equal(am.stiffness(am.unit_command([0, 1], 2)), [0.0, 1e6])
    with pytest.raises(ValueError, match="binary"):
        am.unit_command([0.5, 1.0], 2)


def test_bad_actions_are_clear_errors():
    am = ActionMap("continuous", "linear", 3.0, 1e6)
    with pytest.raises(ValueError, match="NaN"):
        am.unit_command([np.nan, 0.0], 2)
    with pytest.raises(ValueError, match="shape"):
        am.unit_command([0.0, 0.0, 0.0], 2)
    with pytest.raises(Exception, match="action_mapping"):
        ActionMap("continuous", "cubic", 3.0, 1e6)


def test_non_real_actions_are_refused():
    """step() used to accept lists of numeric strings, complex numbers (imaginary part dropped) and booleans
    (reliability issue, item 9): now a ValueError naming the expected real numbers."""
    am = ActionMap("continuous", "linear", 3.0, 1e6)
    for bad in (["0.5", "0.1"], [0.5 + 1j, 0.0], [True, False]):
        with pytest.raises(ValueError, match="real numbers"):
            am.unit_command(bad, 2)
    np.testing.assert_array_equal(ActionMap("binary", "linear", 3.0, 1e6).unit_command([True, False], 2), [1.0, 0.0])
