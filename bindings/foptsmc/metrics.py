"""Tracking and effort metrics of a logged run (the comparison table of ``reproduce``)."""
from __future__ import annotations

import numpy as np


def settling_time(t: np.ndarray, e: np.ndarray, band: float) -> float | None:
    """First time after which max_i |e_i| stays below ``band`` until the end of the run
    (0.0 if it always is; None if the last sample is outside the band)."""
    outside = np.flatnonzero(np.max(np.abs(e), axis=1) >= band)
    if outside.size == 0:
        return 0.0
    last = outside[-1]
    return None if last + 1 >= t.size else float(t[last + 1])


def compute(t: np.ndarray, e: np.ndarray, tau: np.ndarray, dt: float, t_bound: float) -> dict:
    """Metrics of one run; per-joint values are lists of 3.

    IAE = sum |e| dt, ISE = sum e^2 dt (rectangle rule on the controller samples);
    RMS tau; total variation TV = sum |tau_(k+1) - tau_k| (chattering); peak |tau|;
    settling times to 1e-3 and 1e-6 rad; max |e| for t >= t_bound (T1 + T2).
    """
    after = t >= t_bound
    return {
        "iae": (np.sum(np.abs(e), axis=0) * dt).tolist(),
        "ise": (np.sum(e**2, axis=0) * dt).tolist(),
        "settling_time_1e-3": settling_time(t, e, 1e-3),
        "settling_time_1e-6": settling_time(t, e, 1e-6),
        "max_abs_e_after_bound": float(np.max(np.abs(e[after]))) if after.any() else None,
        "peak_abs_tau": np.max(np.abs(tau), axis=0).tolist(),
        "rms_tau": np.sqrt(np.mean(tau**2, axis=0)).tolist(),
        "total_variation_tau": np.sum(np.abs(np.diff(tau, axis=0)), axis=0).tolist(),
    }
