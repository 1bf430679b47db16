# pinpoint.Guidance / FlightModule / zemzev / optimal / scenarios: the guidance laws the
# command line flies, reached through its own path, the fuel optimum and the scenario
# generator, with bad input refused by field.
import numpy as np
import pytest

import pinpoint


@pytest.fixture(scope="module")
def env():
    return pinpoint.Env(seed=1)


def test_flight_module_flies_the_shipped_weights(env):
    fm = pinpoint.FlightModule()
    assert fm.label == "policy " + pinpoint.shipped_weights() + " float"
    assert fm.needs_camera and not fm.flies_truth
    obs, info = env.reset()
    fm.reset(info["scenario"])
    thrust, status = fm.step(obs)
    assert thrust.shape == (3,) and thrust.dtype == np.float64
    assert np.linalg.norm(thrust) <= 6000.0 + 1e-3
    assert isinstance(status, int) and status & (1 << 16)  # kStatusInferred: the network ran


def test_fixed_point_is_the_quantised_twin(env):
    obs, info = env.reset(seed=1)
    f, q = pinpoint.FlightModule(arith="float"), pinpoint.FlightModule(arith="fixed")
    f.reset()
    q.reset()
    tf, _ = f.step(obs)
    tq, _ = q.step(obs)
    assert q.label.endswith(" fixed")
    assert not np.array_equal(tf, tq) and np.allclose(tf, tq, atol=0.02 * 6000.0)


def test_zemzev_flies_the_truth_from_info(env):
    zz = pinpoint.zemzev()
    assert zz.flies_truth and zz.label == "zemzev"
    obs, info = env.reset()
    zz.reset(info["scenario"])
    with pytest.raises(ValueError, match="info"):
        zz.step(obs)
    thrust, status = zz.step(obs, info)
    assert status is None and thrust[2] > 0.0  # braking a descent


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"arith": "double"}, "arith.*double"),
        ({"weights": "no/such/weights.bin"}, "no/such/weights.bin"),
        ({"weights": 3}, "weights"),
        ({"config": {"camera.enabled": False}}, "camera"),
    ],
)
def test_bad_flight_module_raises_value_error(kwargs, message):
    with pytest.raises(ValueError, match=message):
        pinpoint.FlightModule(**kwargs)


def test_unknown_guidance_raises_value_error():
    with pytest.raises(ValueError, match="unknown guidance 'zem'"):
        pinpoint.Guidance("zem")


def test_bad_observations_raise_value_error(env):
    fm = pinpoint.FlightModule()
    obs, _ = env.reset()
    fm.reset()
    for broken, message in [
        ({**obs, "frame": np.zeros((16, 8), np.float32)}, "obs.frame"),
        ({**obs, "frame": "pixels"}, "obs.frame"),
        ({**obs, "sun_dir": np.zeros(2)}, "obs.sun_dir"),
        ({k: v for k, v in obs.items() if k != "altimeter"}, "missing field 'altimeter'"),
        ({**obs, "altimeter": [1.0]}, "obs.altimeter"),
        ({**obs, "t": np.inf}, "obs.t"),
        ({k: v for k, v in obs.items() if k != "frame"}, "obs.frame"),
        ([1, 2, 3], "obs: expected a dict"),
    ]:
        with pytest.raises(ValueError, match=message):
            fm.step(broken)


def test_step_before_reset_raises(env):
    obs, _ = env.reset()
    with pytest.raises(RuntimeError, match="reset"):
        pinpoint.FlightModule().step(obs)


def test_scenarios_are_deterministic_and_seeded():
    a, b = pinpoint.scenarios(4, seed=9), pinpoint.scenarios(4, seed=9)
    assert [s["id"] for s in a] == [0, 1, 2, 3]
    for x, y in zip(a, b):
        np.testing.assert_array_equal(x["r0_m"], y["r0_m"])
    assert not np.array_equal(a[0]["r0_m"], pinpoint.scenarios(1, seed=10)[0]["r0_m"])
    np.testing.assert_array_equal(pinpoint.scenarios(1, seed=9, first=2)[0]["v0_mps"], a[2]["v0_mps"])
    assert 1500.0 <= a[0]["r0_m"][0] <= 2000.0 and a[0]["failure_axis"] in (-1, 0, 1, 2)
    with pytest.raises(ValueError, match="count"):
        pinpoint.scenarios(-1)


def test_optimal_solves_a_scenario():
    s = pinpoint.scenarios(1, seed=1)[0]
    s["failure_axis"], s["failure_factor"] = -1, 1.0
    o = pinpoint.optimal(s)
    assert o["status"] == "optimal" and 50.0 < o["fuel_kg"] < 500.0
    n = o["thrust_n"].shape[0]
    assert o["r_m"].shape == (n + 1, 3) and o["m_kg"].shape == (n + 1,)
    np.testing.assert_allclose(o["r_m"][0], s["r0_m"])
    np.testing.assert_allclose(o["r_m"][-1], [0.0, 0.0, 0.0], atol=1e-2)
    assert o["m_kg"][0] - o["m_kg"][-1] == pytest.approx(o["fuel_kg"])
    s["failure_factor"] = 2.0
    with pytest.raises(ValueError, match="failure_factor"):
        pinpoint.optimal(s)
