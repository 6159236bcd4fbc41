# SPDX-License-Identifier: Apache-2.0
"""State estimation from what a real machine measures (no access to the plant's internals).

Measured: q (joint encoders/inclinometers + base odometry), qd, spool positions, the four
cylinder chamber pressures. Not measured, estimated here:

* the LuGre bristle deflections z_r, z_f: eq. (13)-(14) integrated along the *measured* edge
  slip velocities, each step exactly (z relaxes to its steady state eta(v) sgn(v) / sigma0 with
  rate sigma0 |v| / eta(v) for v held over the step);
* the payload: from the measured pressures, joint torques tau_j = F_cyl,j dL/dtheta_j
  (j = boom, stick) against the model, tau = tau_0(q, qd, qdd) + m_p phi(q, qd, qdd), which is
  affine in the payload mass m_p (a point mass at the grapple). Exponentially weighted least
  squares over both joints and time; ``phi`` weighs the samples, so a far-out load (large
  moment) counts most.
"""

from __future__ import annotations

from dataclasses import replace
import math

import numpy as np

from . import packing as K
from .equilibrium import stroke_position
from .ground import friction_levers, stribeck
from .hydraulics import V_COULOMB, cylinder_length
from .machine import Machine
from .planar_dynamics import inverse_dynamics
from .state import N_X


class BristleObserver:
    """z_r, z_f from measured base motion, eq. (13)-(14), exact per-step update."""

    def __init__(self, machine: Machine) -> None:
        self.P = machine.P
        self.z = np.zeros(2)

    def reset(self) -> None:
        self.z[:] = 0.0

    def update(self, q: np.ndarray, qd: np.ndarray, dt: float) -> np.ndarray:
        P = self.P
        lev_a, lev_b = friction_levers(q[2], P)
        v = (qd[0] + lev_a * qd[2], qd[0] + lev_b * qd[2])
        for i in range(2):
            vi = v[i]
            if vi == 0.0 or dt <= 0.0:
                continue
            eta = stribeck(vi, P)
            z_ss = math.copysign(eta / P[K.SIG0], vi)
            rate = P[K.SIG0] * abs(vi) / eta
            self.z[i] = z_ss + (self.z[i] - z_ss) * math.exp(-rate * dt)
        return self.z.copy()


def joint_torques_from_pressures(machine: Machine, q: np.ndarray, qd: np.ndarray,
                                 pressures: np.ndarray) -> np.ndarray:
    """(tau_boom, tau_stick) N m from chamber pressures (p_bh, p_br, p_sh, p_sr) Pa."""
    P = machine.P
    out = np.empty(2)
    for k, (joint, off) in enumerate(((3, K.CYL_BOOM), (4, K.CYL_STICK))):
        _, dl = cylinder_length(q[joint], P, off)
        yd = dl * qd[joint]
        f = (pressures[2 * k] * P[off + K.AH] - pressures[2 * k + 1] * P[off + K.AR]
             - P[off + K.BVISC] * yd - P[off + K.FCOUL] * math.tanh(yd / V_COULOMB))
        out[k] = f * dl
    return out


END_ZONE = 0.01  # m: within this of a stroke end the stop may carry load the pressures miss


def cylinders_in_stroke(machine: Machine, q: np.ndarray) -> np.ndarray:
    """(boom, stick) True where the cylinder is clear of its end stops (pressures = load)."""
    out = np.empty(2, dtype=bool)
    for k, joint in enumerate((3, 4)):
        y, stroke = stroke_position(machine, joint, q[joint])
        out[k] = END_ZONE < y < stroke - END_ZONE
    return out


class PayloadEstimator:
    """Exponentially weighted least squares of the payload mass (kg) from pressures.

    ``time_constant`` (s) sets the forgetting; ``prior`` (kg) seeds the estimate with weight
    ``prior_weight`` (in units of phi^2 s). ``valid`` turns True once the data outweigh the
    prior ten to one. phi^2 runs at 1.1e3-4e3 (N m/kg)^2 per second of data over the working
    poses (1.1e3 at the seed's start pose q4 0.9, q5 -2.4, where the load hangs close in), so
    the default 30 is 0.01-0.03 s of data and the estimate is valid after 0.1-0.3 s of it.
    (With 300, at that pose and the 3 s forgetting, the sums reach ten times the prior only
    after ~7.5 s at rest: the model kept the prior that long, 3000 kg for a 1000 kg load.)

    The regressor phi and the torque residual tau - tau0 are low-passed alike (first order,
    ``filter_time_constant``) before they enter the sums: phi is linear in the accelerations,
    which come from differentiated joint angles, and their noise in phi alone would bias a plain
    least squares towards zero (errors in variables: ~12 % low with 0.03 deg inclinometer noise);
    the same filter on both sides keeps the relation and removes most of that noise.

    Only plausible samples count: a non-finite one, or one whose own least-squares payload
    (phi . (tau - tau0) / phi . phi) lies outside [-0.5, 1.5] x ``max_payload``, is skipped and
    counted (``n_rejected``), so a burst of bad pressures cannot drag the estimate to 0 or NaN
    for good. The estimate is bounded to [0, ``max_payload``]; ``std`` is the standard deviation
    from the weighted residuals (white-noise assumption: a lower bound when the model errs).
    """

    def __init__(self, machine: Machine, prior: float = 0.0, time_constant: float = 3.0,
                 prior_weight: float = 30.0, max_payload: float = 2.0e4,
                 filter_time_constant: float = 0.15) -> None:
        self.m0 = Machine(replace(machine.params, payload=replace(machine.params.payload,
                                                                  mass=0.0)))
        self.m1 = Machine(replace(machine.params, payload=replace(machine.params.payload,
                                                                  mass=1.0)))
        self.tc = time_constant
        self.max = max_payload
        self.prior = prior
        self.prior_weight = prior_weight
        self.sxx = 0.0
        self.sxy = 0.0
        self.info = 0.0
        self.srr = 0.0            # weighted squared residuals (N m)^2 s
        self.sw = 0.0             # their weight (s)
        self.n_rejected = 0
        self.known = False        # valid once: the forgetting at a pose that says little of
        # the payload (a cylinder in its stop) may take ``valid`` back; the estimate stands
        self.ftc = filter_time_constant
        self._phi_f = np.zeros(2)
        self._res_f = np.zeros(2)
        self._n_filtered = 0
        self._work = (np.empty((7, 2)), np.empty((5, 5)), np.empty(5), np.empty(5))
        self._tau0 = np.empty(5)
        self._tau1 = np.empty(5)

    def _regressor(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> tuple[np.ndarray,
                                                                                 np.ndarray]:
        # the model is affine in the point payload: tau(m) = tau(0) + m (tau(1) - tau(0))
        inverse_dynamics(q, qd, qdd, self.m0.P, *self._work, self._tau0)
        inverse_dynamics(q, qd, qdd, self.m1.P, *self._work, self._tau1)
        return self._tau0[3:5].copy(), self._tau1[3:5] - self._tau0[3:5]

    def update(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, tau: np.ndarray,
               dt: float) -> float:
        """Add one sample (measured joint torques tau of boom, stick); return the estimate.

        A joint whose cylinder sits at an end stop is left out of the sample (the stop, not
        the oil, may carry its load)."""
        q = np.asarray(q, float)
        tau = np.asarray(tau, float)
        if not (dt > 0.0 and np.all(np.isfinite(q)) and np.all(np.isfinite(qd))
                and np.all(np.isfinite(qdd)) and np.all(np.isfinite(tau))):
            self.n_rejected += 1
            return self.estimate
        tau0, phi = self._regressor(q, np.asarray(qd, float), np.asarray(qdd, float))
        use = cylinders_in_stroke(self.m0, q)
        phi = np.where(use, phi, 0.0)
        res = np.where(use, tau - tau0, 0.0)
        a = dt / (self.ftc + dt) if self.ftc > 0 else 1.0
        if self._n_filtered == 0:
            self._phi_f[:], self._res_f[:] = phi, res
        else:
            self._phi_f += a * (phi - self._phi_f)
            self._res_f += a * (res - self._res_f)
        self._n_filtered += 1
        if self._n_filtered * dt < 2.0 * self.ftc:      # the filters settle first
            return self.estimate
        phi, res = self._phi_f, self._res_f
        pp = float(phi @ phi)
        py = float(phi @ res)
        if not math.isfinite(pp + py) or (pp > 1e-9 and not
                                          -0.5 * self.max <= py / pp <= 1.5 * self.max):
            self.n_rejected += 1
            return self.estimate
        lam = math.exp(-dt / self.tc) if self.tc > 0 else 0.0
        self.sxx = lam * self.sxx + pp * dt
        self.sxy = lam * self.sxy + py * dt
        r = res - self.estimate * phi
        self.srr = lam * self.srr + float(r @ r) * dt
        self.sw = lam * self.sw + float(np.count_nonzero(phi)) * dt
        self.info = self.sxx
        self.known = self.known or self.valid
        return self.estimate

    @property
    def estimate(self) -> float:
        w0 = self.prior_weight  # the default: 0.01-0.03 s of data (see the class)
        m = (self.sxy + w0 * self.prior) / (self.sxx + w0)
        return float(min(max(m, 0.0), self.max))

    @property
    def valid(self) -> bool:
        return self.sxx > 10.0 * self.prior_weight

    def std(self, dt: float = 0.01) -> float:
        """Standard deviation (kg) of the estimate for samples ``dt`` apart."""
        if self.sw <= 0.0:
            return math.inf
        var_tau = self.srr / self.sw                       # per joint and sample
        return math.sqrt(var_tau * dt / (self.sxx + self.prior_weight))


def state_from_measurements(q: np.ndarray, qd: np.ndarray, z: np.ndarray, spool: np.ndarray,
                            pressures: np.ndarray) -> np.ndarray:
    """Assemble the 18-state (``state.py``) from measured and estimated parts."""
    x = np.empty(N_X)
    x[0:5] = q
    x[5:10] = qd
    x[10:12] = z
    x[12:14] = spool
    x[14:18] = pressures
    if not np.all(np.isfinite(x)):
        raise ValueError('state estimate contains NaN or inf')
    return x
