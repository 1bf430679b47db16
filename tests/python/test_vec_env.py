# pinpoint.VecEnv: n environments stepped in C++ threads. The same bits as Env episode
# by episode and whatever the thread count, same-step resets with the finished episode's
# record, numpy batches of the documented shapes, and bad input refused by field.
import numpy as np
import pytest

import pinpoint

N = 4


def actions(step, n=N):
    """A deterministic, varying batch of thrust commands [N]."""
    k = np.arange(n)[:, None] + step
    return np.hstack([300.0 * np.sin(k), 300.0 * np.cos(k), 3000.0 + 100.0 * k])


def roll(venv, steps):
    obs, _ = venv.reset()
    out = [obs]
    for s in range(steps):
        obs, reward, terminated, truncated, info = venv.step(actions(s, venv.num_envs))
        out.append(obs)
    return out


def test_batches_have_the_documented_shapes():
    venv = pinpoint.VecEnv(N, seed=2, threads=2)
    obs, info = venv.reset()
    assert obs["frame"].shape == (N, 16, 16) and obs["frame"].dtype == np.float32
    assert obs["altimeter"].shape == (N, 2) and obs["altimeter"].dtype == np.float64
    assert obs["altimeter_valid"].dtype == np.bool_ and obs["t"].shape == (N,)
    np.testing.assert_array_equal(info["episode"], np.arange(N))
    obs, reward, terminated, truncated, info = venv.step(actions(0))
    assert reward.shape == (N,) and reward.dtype == np.float64
    assert terminated.dtype == np.bool_ and truncated.dtype == np.bool_
    assert info["r_m"].shape == (N, 3) and info["thrust_n"].shape == (N, 3)
    assert venv.observation_space["frame"]["shape"] == (N, 16, 16)
    assert venv.single_observation_space["frame"]["shape"] == (16, 16)
    assert venv.action_space["shape"] == (N, 3)
    np.testing.assert_array_equal(venv.render(), obs["frame"])


def test_thread_count_does_not_change_the_bits():
    one = roll(pinpoint.VecEnv(N, seed=5, threads=1), 25)
    two = roll(pinpoint.VecEnv(N, seed=5, threads=2), 25)
    for a, b in zip(one, two):
        for key in a:
            np.testing.assert_array_equal(a[key], b[key])


def test_each_environment_flies_the_env_episode():
    venv = pinpoint.VecEnv(N, seed=5, threads=2)
    batches = roll(venv, 12)
    env = pinpoint.Env(seed=5)
    for i in range(N):
        obs, _ = env.reset(options={"episode": i})
        np.testing.assert_array_equal(obs["frame"], batches[0]["frame"][i])
        for s in range(12):
            obs, *_ = env.step(actions(s)[i])
            np.testing.assert_array_equal(obs["frame"], batches[s + 1]["frame"][i])
            np.testing.assert_array_equal(obs["altimeter"], batches[s + 1]["altimeter"][i])
            assert obs["t"] == batches[s + 1]["t"][i]


def test_finished_episodes_reset_in_the_same_step():
    venv = pinpoint.VecEnv(3, config={"episode.max_time_s": 1.0}, seed=1, threads=2)
    venv.reset()
    for s in range(5):
        obs, reward, terminated, truncated, info = venv.step(np.zeros((3, 3)))
        if s < 4:
            assert not truncated.any() and (info["final_episode"] == -1).all()
            assert np.isnan(info["final_pos_err_m"]).all()
    assert truncated.all() and not terminated.any()
    np.testing.assert_array_equal(info["final_episode"], [0, 1, 2])
    assert (info["final_violations"] == pinpoint.VIOLATIONS["timeout"]).all()
    np.testing.assert_array_equal(info["episode"], [3, 4, 5])  # environment i flies i, i + n, ...
    np.testing.assert_array_equal(obs["t"], 0.0)
    first = pinpoint.Env(config={"episode.max_time_s": 1.0}, seed=1).reset(options={"episode": 4})[0]
    np.testing.assert_array_equal(obs["frame"][1], first["frame"])


@pytest.mark.parametrize(
    "batch, message",
    [
        (np.zeros((N, 2)), r"shape \(4, 3\)"),
        (np.zeros((N + 1, 3)), r"shape \(4, 3\)"),
        (np.full((N, 3), np.inf), "row 0 is not finite"),
        ("full thrust", "actions"),
    ],
)
def test_bad_actions_raise_value_error(batch, message):
    venv = pinpoint.VecEnv(N, config={"camera.enabled": False}, threads=1)
    venv.reset()
    with pytest.raises(ValueError, match=message):
        venv.step(batch)


def test_bad_construction_raises_value_error():
    with pytest.raises(ValueError, match="n: "):
        pinpoint.VecEnv(0)
    with pytest.raises(ValueError, match="threads"):
        pinpoint.VecEnv(2, threads=-1)
    with pytest.raises(ValueError, match="seed"):
        pinpoint.VecEnv(2, seed=-3)


def test_step_before_reset_raises():
    with pytest.raises(RuntimeError, match="reset"):
        pinpoint.VecEnv(2, config={"camera.enabled": False}).step(np.zeros((2, 3)))
