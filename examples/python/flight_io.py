"""What a policy trained outside pinpoint must compute as the flight module does, without
PyTorch: the frame standardisation, the vector input of flight::policy_step (with the
acceleration residual) and the
executive's command from the action (numpy only; onnx_policy.py re-exports them)."""
import numpy as np


def standardise(frame):
    """The flight module's frame standardisation (train.frame_norm = "standardise"):
    (p - mean) / sqrt(var + 2^-16) over the frame, float32."""
    f = np.asarray(frame, dtype=np.float32)
    mean = f.mean(dtype=np.float32)
    var = np.square(f - mean).mean(dtype=np.float32)
    return ((f - mean) * np.float32(1.0 / np.sqrt(np.float64(var) + 2.0 ** -16))).astype(np.float32)


def vector_input(altimeter, prev_thrust_n, sun_dir, tmax_n, accel_residual=0.0):
    """flight::policy_step's vector (10, float32): altitude [m], vertical velocity [m/s],
    the previous command / Tmax (3), the sun direction (3), the acceleration residual
    (AccelResidual.step), the altitude again [m] (the terminal altitude, which the
    network takes through tanh about the target's height: onnx_policy.FlightNet)."""
    alt = np.asarray(altimeter, dtype=np.float32)
    prev = np.asarray(prev_thrust_n, dtype=np.float32) / np.float32(tmax_n)
    return np.concatenate([alt, prev, np.asarray(sun_dir, dtype=np.float32),
                           np.asarray([accel_residual], dtype=np.float32), alt[:1]]).astype(np.float32)


class AccelResidual:
    """The context's vertical acceleration residual (flight/context.hpp), float32 in the
    executive's order: the altimeter's vertical acceleration over the last period less
    the one the previous command gives the nominal vehicle, / (Tmax / mass), clamped to
    [-1, 1] and low-passed. The defaults are the embedded world's nominal vehicle."""

    PERIOD_S = np.float32(0.2)
    ALPHA = np.float32(0.3)

    def __init__(self, tmax_n=6000.0, wet_mass_kg=1500.0, exhaust_velocity_mps=225.0 * 9.80665,
                 gravity_mps2=1.62):
        f = np.float32
        self.tmax, self.wet, self.ve, self.g = f(tmax_n), f(wet_mass_kg), f(exhaust_velocity_mps), f(gravity_mps2)
        self.reset()

    def reset(self):
        self.mass, self.prev_vz, self.residual, self.has_prev = self.wet, np.float32(0.0), np.float32(0.0), False

    def step(self, prev_thrust_n, vz_mps, valid=True):
        """Before the network runs: prev_thrust_n the command output the step before [N],
        vz_mps the altimeter's vertical velocity now. Returns this step's residual."""
        f = np.float32
        prev = np.asarray(prev_thrust_n, dtype=np.float32)
        vz = f(vz_mps)
        if valid and self.has_prev:
            measured = (vz - self.prev_vz) * (f(1.0) / self.PERIOD_S)
            predicted = prev[2] / self.mass - self.g
            r = min(f(1.0), max(f(-1.0), f((measured - predicted) * (self.mass / self.tmax))))
            self.residual = f(self.residual + self.ALPHA * f(r - self.residual))
        norm = np.sqrt(np.sum(np.square(prev.astype(np.float64))))
        burnt = f(f(norm) * self.PERIOD_S) / self.ve
        floor = f(0.1) * self.wet
        self.mass = f(self.mass - burnt) if self.mass - burnt > floor else floor
        self.has_prev = bool(valid)
        self.prev_vz = vz if valid else self.prev_vz
        return self.residual


def action_to_thrust(action, tmax_n):
    """The executive's command [N] from the network's action: every axis clamped to
    [-1, 1], times Tmax, the norm limited to Tmax (flight/thrust.hpp)."""
    t = np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0) * tmax_n
    n = np.linalg.norm(t)
    if n > tmax_n:
        t = t * ((1.0 - 1.0 / 1048576.0) * tmax_n / n)
    return t.astype(np.float32).astype(np.float64)
