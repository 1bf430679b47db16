# pinpoint.Env: the Gymnasium API over the simulator's Environment, its spaces, the
# numbering of its episodes, the split of obs (what a policy sees) and info (the truth),
# and the refusal of bad input with a ValueError naming the field.
import numpy as np
import pytest

import pinpoint


@pytest.fixture(scope="module")
def env():
    return pinpoint.Env(seed=3)


def fly(env, steps, action=(0.0, 0.0, 4000.0)):
    """Steps with a fixed thrust; returns the frames, altimeter samples and rewards."""
    frames, alts, rewards = [], [], []
    for _ in range(steps):
        obs, reward, terminated, truncated, _ = env.step(np.array(action))
        frames.append(obs["frame"])
        alts.append(obs["altimeter"])
        rewards.append(reward)
        if terminated or truncated:
            break
    return np.array(frames), np.array(alts), np.array(rewards)


def test_spaces_describe_the_observation(env):
    obs, info = env.reset()
    space = env.observation_space
    assert set(obs) == set(space) == {"frame", "sun_dir", "altimeter", "altimeter_valid", "t"}
    assert space["frame"] == {"shape": (16, 16), "dtype": "float32", "low": 0.0, "high": 1.0}
    assert obs["frame"].shape == (16, 16) and obs["frame"].dtype == np.float32
    assert obs["altimeter"].shape == (2,) and obs["altimeter"].dtype == np.float64
    assert isinstance(obs["altimeter_valid"], bool) and obs["t"] == 0.0
    assert 0.0 <= obs["frame"].min() and obs["frame"].max() <= 1.0 and obs["frame"].std() > 0.0
    assert env.action_space == {"shape": (3,), "dtype": "float64", "low": -6000.0, "high": 6000.0}


def test_info_holds_the_truth_apart_from_obs(env):
    obs, info = env.reset(seed=3)
    assert "state" not in obs and "scenario" not in obs
    s = info["scenario"]
    assert info["episode"] == s["id"] == 0
    np.testing.assert_array_equal(info["state"]["r_m"], s["r0_m"])
    np.testing.assert_array_equal(info["state"]["v_mps"], s["v0_mps"])
    assert info["state"]["m_kg"] == pytest.approx(1500.0 * s["m0_scale"])
    assert info["state"]["gravity_mps2"][2] == pytest.approx(-1.62 * s["g_scale"])
    # The altimeter sees the height above the ground, 1000 m below the target.
    assert obs["altimeter"][0] == pytest.approx(s["r0_m"][2] + 1000.0, abs=300.0)
    assert set(info["camera"]) >= {"sun_elevation_deg", "gain"}
    _, _, _, _, info = env.step(np.zeros(3))
    assert set(info) >= {"thrust_n", "saturated", "reward_terms", "violations"} and "record" not in info


def test_episodes_are_numbered_as_eval_numbers_them():
    env = pinpoint.Env(seed=7)
    ids = [env.reset()[1]["scenario"]["id"] for _ in range(3)]
    assert ids == [0, 1, 2]
    expected = pinpoint.scenarios(3, seed=7)
    _, info = env.reset(seed=7)
    np.testing.assert_array_equal(info["scenario"]["r0_m"], expected[0]["r0_m"])
    _, info = env.reset(options={"episode": 2})
    np.testing.assert_array_equal(info["scenario"]["v0_mps"], expected[2]["v0_mps"])
    assert env.reset()[1]["episode"] == 3  # counting goes on after the chosen episode


def test_same_seed_same_bits_other_seed_other_bits():
    a, b = pinpoint.Env(seed=11), pinpoint.Env(seed=11)
    a.reset()
    b.reset()
    fa, aa, ra = fly(a, 40)
    fb, ab, rb = fly(b, 40)
    np.testing.assert_array_equal(fa, fb)
    np.testing.assert_array_equal(aa, ab)
    np.testing.assert_array_equal(ra, rb)
    c = pinpoint.Env(seed=12)
    c.reset()
    fc, _, _ = fly(c, 40)
    assert not np.array_equal(fa[: len(fc)], fc[: len(fa)])


def test_scenario_option_flies_that_scenario(env):
    scenario = pinpoint.scenarios(1, seed=3, first=4)[0]
    env.reset(seed=3, options={"episode": 4})
    f1, a1, _ = fly(env, 10)
    env.reset(seed=3, options={"scenario": scenario})
    f2, a2, _ = fly(env, 10)
    np.testing.assert_array_equal(f1, f2)
    np.testing.assert_array_equal(a1, a2)


def test_an_episode_ends_with_its_record():
    env = pinpoint.Env(config={"episode.max_time_s": 2.0}, seed=1)
    env.reset()
    for k in range(20):
        obs, reward, terminated, truncated, info = env.step(np.zeros(3))
        if terminated or truncated:
            break
    assert truncated and not terminated and k == 9  # 2 s at 5 Hz, the time limit
    assert info["record"]["violations"] == "timeout" and info["record"]["steps"] == 10
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(3))


def test_render_is_the_frame(env):
    obs, _ = env.reset()
    frame = env.render()
    assert frame.dtype == np.float32 and frame.shape == (16, 16)
    np.testing.assert_array_equal(frame, obs["frame"])


def test_without_camera_there_is_no_frame():
    env = pinpoint.Env(config={"camera.enabled": False})
    obs, _ = env.reset()
    assert "frame" not in obs and "frame" not in env.observation_space
    with pytest.raises(RuntimeError, match="camera"):
        env.render()


@pytest.mark.parametrize(
    "action, field",
    [([1.0, 2.0], "action"), ([np.nan, 0.0, 0.0], "action"), ("thrust", "action"), ([[1.0, 2.0, 3.0]], "action")],
)
def test_bad_actions_raise_value_error(env, action, field):
    env.reset()
    with pytest.raises(ValueError, match=field):
        env.step(action)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"config": {"camera.sizes": 16}}, "camera.sizes"),
        ({"config": {"vehicle.tmax_n": -1.0}}, "tmax_n"),
        ({"config": {"camera.size": "big"}}, "camera.size"),
        ({"config": 5}, "config"),
        ({"config": "no/such/config.toml"}, "no/such/config.toml"),
        ({"seed": -1}, "seed"),
        ({"seed": 1.5}, "seed"),
    ],
)
def test_bad_construction_raises_value_error(kwargs, message):
    with pytest.raises(ValueError, match=message):
        pinpoint.Env(**kwargs)


def test_bad_reset_options_raise_value_error(env):
    with pytest.raises(ValueError, match="options: unknown key 'episodes'"):
        env.reset(options={"episodes": 1})
    with pytest.raises(ValueError, match="options.episode"):
        env.reset(options={"episode": -2})
    scenario = pinpoint.scenarios(1)[0]
    del scenario["g_scale"]
    with pytest.raises(ValueError, match="g_scale"):
        env.reset(options={"scenario": scenario})
    scenario = pinpoint.scenarios(1)[0]
    scenario["r0_m"] = [0.0, 0.0, -5.0]
    with pytest.raises(ValueError, match="'z'"):
        env.reset(options={"scenario": scenario})
    scenario["r0_m"] = [9e5, 0.0, 2000.0]
    with pytest.raises(ValueError, match="options.scenario: .*outside the terrain"):
        env.reset(options={"scenario": scenario})
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(3))  # the refused reset started no episode


def test_step_before_reset_raises():
    with pytest.raises(RuntimeError, match="reset"):
        pinpoint.Env().step(np.zeros(3))
