"""What a policy trained outside pinpoint must compute as the flight module does, without
PyTorch: the frame standardisation, the vector input of flight::policy_step and the
executive's command from the action (numpy only; onnx_policy.py re-exports them)."""
import numpy as np


def standardise(frame):
    """The flight module's frame standardisation (train.frame_norm = "standardise"):
    (p - mean) / sqrt(var + 2^-16) over the frame, float32."""
    f = np.asarray(frame, dtype=np.float32)
    mean = f.mean(dtype=np.float32)
    var = np.square(f - mean).mean(dtype=np.float32)
    return ((f - mean) * np.float32(1.0 / np.sqrt(np.float64(var) + 2.0 ** -16))).astype(np.float32)


def vector_input(altimeter, prev_thrust_n, sun_dir, tmax_n):
    """flight::policy_step's vector: altitude [m], vertical velocity [m/s], the previous
    command / Tmax (3), the sun direction (3), float32."""
    prev = np.asarray(prev_thrust_n, dtype=np.float32) / np.float32(tmax_n)
    return np.concatenate([np.asarray(altimeter, dtype=np.float32), prev,
                           np.asarray(sun_dir, dtype=np.float32)]).astype(np.float32)


def action_to_thrust(action, tmax_n):
    """The executive's command [N] from the network's action: every axis clamped to
    [-1, 1], times Tmax, the norm limited to Tmax (flight/thrust.hpp)."""
    t = np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0) * tmax_n
    n = np.linalg.norm(t)
    if n > tmax_n:
        t = t * ((1.0 - 1.0 / 1048576.0) * tmax_n / n)
    return t.astype(np.float32).astype(np.float64)
