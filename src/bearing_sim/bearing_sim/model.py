# Copyright 2026 Bearing monitoring team
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.

"""
Equations of motion (2.7) of the 2-DOF rotor-bearing model and its integrators.

Sign convention (SI inside): x horizontal, y vertical **upwards**; the rotor weight W
(plus any radial load) acts in -y. Element i sits at angle
``theta_i = theta_c(t) + 2 pi i / N`` (2.1) measured from +x towards +y, with the cage
angle ``theta_c`` advancing at the cage speed (2.2). Its deformation is
``delta_i = x cos(theta_i) + y sin(theta_i) - e`` (2.3)-(2.4) and it pushes the inner
ring back with ``k delta_i^n`` only when ``delta_i > 0`` (Heaviside condition of
(2.6)); the sum runs over **all** N elements, not a fixed N_c::

    m x'' + c x' + sum_i k delta_i^n H(delta_i) cos(theta_i) = Qx
    m y'' + c y' + sum_i k delta_i^n H(delta_i) sin(theta_i) = -W + Qy

This is (2.7) with the thesis's y axis (positive along W) flipped to point up, so the
equilibrium lies at y < 0 as in (2.16).

The integrators are fixed-step classical RK4 kernels compiled with numba
(``cache=True``). Excitations and the cage angle are passed on the half-step grid
``t0 + j h / 2`` (j = 0..2n) so that every RK4 stage uses exact forcing values.
"""
from __future__ import annotations

from dataclasses import dataclass
import math

from numba import njit
import numpy as np


@dataclass(frozen=True)
class ModelParams:
    """
    Numerical parameters of (2.7) in SI units.

    Attributes
    ----------
    k : element stiffness, N/m^n (eq. 2.5, Appendix I)
    n_exp : load-deflection exponent n (1.5 ball, 1.08 roller)
    clearance_m : radial clearance e of (2.3), m
    mass_kg : rotor mass m
    damping : c, N s/m (section 3.1)
    load_n : total static downward force W (rotor weight + radial load), N
    n_elements : N

    """

    k: float
    n_exp: float
    clearance_m: float
    mass_kg: float
    damping: float
    load_n: float
    n_elements: int

    def offsets(self):
        """Return cos and sin of the element offsets 2 pi i / N (2.1)."""
        a = 2.0 * np.pi * np.arange(self.n_elements) / self.n_elements
        return np.cos(a), np.sin(a)


@njit(cache=True, fastmath=False)
def _contact_force(x, y, ct, st, co, so, k, nexp, e):
    """Sum of element forces (2.6) over all N elements with the Heaviside condition."""
    fx = 0.0
    fy = 0.0
    for i in range(co.shape[0]):
        c = ct * co[i] - st * so[i]
        s = st * co[i] + ct * so[i]
        d = x * c + y * s - e
        if d > 0.0:
            if nexp == 1.5:
                f = k * d * math.sqrt(d)
            else:
                f = k * d ** nexp
            fx += f * c
            fy += f * s
    return fx, fy


@njit(cache=True, nogil=True)    # bearings simulated in one process integrate in parallel
def rk4_chunk(y0, h, n_steps, cth, sth, qx, qy, co, so, k, nexp, e, m, c, w,
              acc_out, state_out, store_state):
    """
    Integrate (2.7) for ``n_steps`` RK4 steps of size ``h``.

    Parameters
    ----------
    y0 : (4,) array
        State [x, vx, y, vy], overwritten with the final state.
    h : float
        Step size, s.
    n_steps : int
        Number of RK4 steps.
    cth, sth : (2 n_steps + 1,) array
        cos/sin of the cage angle on the half-step grid.
    qx, qy : (2 n_steps + 1,) array
        External forces sum Q on the half-step grid, N.
    co, so : (N,) array
        cos/sin of the element offsets.
    k, nexp, e, m, c, w : float
        Stiffness, exponent, clearance, mass, damping, downward load.
    acc_out : (n_steps, >= 2) array
        Accelerations [ax, ay] at the start of every step (written to the first two
        columns; any others are left alone).
    state_out : (n_steps, 4) array
        States at the start of every step (written if ``store_state``).
    store_state : bool
        Whether to fill ``state_out``.

    """
    x, vx, y, vy = y0[0], y0[1], y0[2], y0[3]
    inv_m = 1.0 / m
    for j in range(n_steps):
        i0 = 2 * j
        # stage 1
        fx, fy = _contact_force(x, y, cth[i0], sth[i0], co, so, k, nexp, e)
        a1x = (qx[i0] - c * vx - fx) * inv_m
        a1y = (qy[i0] - w - c * vy - fy) * inv_m
        acc_out[j, 0] = a1x
        acc_out[j, 1] = a1y
        if store_state:
            state_out[j, 0] = x
            state_out[j, 1] = vx
            state_out[j, 2] = y
            state_out[j, 3] = vy
        # stage 2
        x2 = x + 0.5 * h * vx
        y2 = y + 0.5 * h * vy
        vx2 = vx + 0.5 * h * a1x
        vy2 = vy + 0.5 * h * a1y
        fx, fy = _contact_force(x2, y2, cth[i0 + 1], sth[i0 + 1], co, so, k, nexp, e)
        a2x = (qx[i0 + 1] - c * vx2 - fx) * inv_m
        a2y = (qy[i0 + 1] - w - c * vy2 - fy) * inv_m
        # stage 3
        x3 = x + 0.5 * h * vx2
        y3 = y + 0.5 * h * vy2
        vx3 = vx + 0.5 * h * a2x
        vy3 = vy + 0.5 * h * a2y
        fx, fy = _contact_force(x3, y3, cth[i0 + 1], sth[i0 + 1], co, so, k, nexp, e)
        a3x = (qx[i0 + 1] - c * vx3 - fx) * inv_m
        a3y = (qy[i0 + 1] - w - c * vy3 - fy) * inv_m
        # stage 4
        x4 = x + h * vx3
        y4 = y + h * vy3
        vx4 = vx + h * a3x
        vy4 = vy + h * a3y
        fx, fy = _contact_force(x4, y4, cth[i0 + 2], sth[i0 + 2], co, so, k, nexp, e)
        a4x = (qx[i0 + 2] - c * vx4 - fx) * inv_m
        a4y = (qy[i0 + 2] - w - c * vy4 - fy) * inv_m
        x += h / 6.0 * (vx + 2.0 * vx2 + 2.0 * vx3 + vx4)
        y += h / 6.0 * (vy + 2.0 * vy2 + 2.0 * vy3 + vy4)
        vx += h / 6.0 * (a1x + 2.0 * a2x + 2.0 * a3x + a4x)
        vy += h / 6.0 * (a1y + 2.0 * a2y + 2.0 * a3y + a4y)
    y0[0] = x
    y0[1] = vx
    y0[2] = y
    y0[3] = vy


@njit(cache=True)
def _rhs_free(t, s, omega, theta0, co, so, k, nexp, e, m, c, w, out):
    th = theta0 + omega * t
    fx, fy = _contact_force(s[0], s[2], math.cos(th), math.sin(th), co, so, k, nexp, e)
    out[0] = s[1]
    out[1] = (-c * s[1] - fx) / m
    out[2] = s[3]
    out[3] = (-w - c * s[3] - fy) / m


@njit(cache=True)
def sample_periods(y0, t0, steps_per_period, n_periods, period, omega, theta0,
                   co, so, k, nexp, e, m, c, w):
    """
    Integrate the unforced model and sample it once per period.

    Integrate the unforced model (2.7) at constant cage speed ``omega`` (rad/s)
    with ``steps_per_period`` RK4 steps per ``period`` and return the state at the
    end of every period (a stroboscopic / Poincare sampling), shape (n_periods, 4).
    ``y0`` is overwritten with the final state.
    """
    h = period / steps_per_period
    out = np.empty((n_periods, 4))
    k1 = np.empty(4)
    k2 = np.empty(4)
    k3 = np.empty(4)
    k4 = np.empty(4)
    tmp = np.empty(4)
    s = y0.copy()
    t = t0
    for p in range(n_periods):
        for j in range(steps_per_period):
            _rhs_free(t, s, omega, theta0, co, so, k, nexp, e, m, c, w, k1)
            for q in range(4):
                tmp[q] = s[q] + 0.5 * h * k1[q]
            _rhs_free(t + 0.5 * h, tmp, omega, theta0, co, so, k, nexp, e, m, c, w, k2)
            for q in range(4):
                tmp[q] = s[q] + 0.5 * h * k2[q]
            _rhs_free(t + 0.5 * h, tmp, omega, theta0, co, so, k, nexp, e, m, c, w, k3)
            for q in range(4):
                tmp[q] = s[q] + h * k3[q]
            _rhs_free(t + h, tmp, omega, theta0, co, so, k, nexp, e, m, c, w, k4)
            for q in range(4):
                s[q] += h / 6.0 * (k1[q] + 2.0 * k2[q] + 2.0 * k3[q] + k4[q])
            t = t0 + (p * steps_per_period + j + 1) * h
        for q in range(4):
            out[p, q] = s[q]
    for q in range(4):
        y0[q] = s[q]
    return out


@njit(cache=True)
def _rhs_var(t, s, omega, theta0, co, so, k, nexp, e, m, c, w, out):
    """
    Evaluate the model with its variational equations.

    (2.7) plus its variational equations (Jacobian (2.17) summed over the
    elements in contact). s = [x, vx, y, vy, dx, dvx, dy, dvy].
    """
    th = theta0 + omega * t
    ct = math.cos(th)
    st = math.sin(th)
    x = s[0]
    y = s[2]
    fx = 0.0
    fy = 0.0
    jxx = 0.0
    jxy = 0.0
    jyy = 0.0
    for i in range(co.shape[0]):
        cc = ct * co[i] - st * so[i]
        ss = st * co[i] + ct * so[i]
        d = x * cc + y * ss - e
        if d > 0.0:
            f = k * d ** nexp
            g = k * nexp * d ** (nexp - 1.0)
            fx += f * cc
            fy += f * ss
            jxx += g * cc * cc
            jxy += g * cc * ss
            jyy += g * ss * ss
    out[0] = s[1]
    out[1] = (-c * s[1] - fx) / m
    out[2] = s[3]
    out[3] = (-w - c * s[3] - fy) / m
    out[4] = s[5]
    out[5] = (-c * s[5] - jxx * s[4] - jxy * s[6]) / m
    out[6] = s[7]
    out[7] = (-c * s[7] - jxy * s[4] - jyy * s[6]) / m


@njit(cache=True)
def lyapunov_kernel(y0, t0, steps_per_period, n_periods, period, omega, theta0,
                    co, so, k, nexp, e, m, c, w, x_scale, v_scale):
    """
    Return the largest Lyapunov exponent of the unforced model.

    Largest Lyapunov exponent (1/s, natural log) of the unforced model from the
    variational equations, renormalised once per ``period`` (Benettin et al.).
    Returns the running estimate after every period, shape (n_periods,).
    """
    h = period / steps_per_period
    s = np.empty(8)
    for q in range(4):
        s[q] = y0[q]
    # initial tangent vector in scaled coordinates
    s[4] = x_scale
    s[5] = 0.3 * v_scale
    s[6] = 0.7 * x_scale
    s[7] = -0.2 * v_scale
    k1 = np.empty(8)
    k2 = np.empty(8)
    k3 = np.empty(8)
    k4 = np.empty(8)
    tmp = np.empty(8)
    acc = 0.0
    est = np.empty(n_periods)
    t = t0
    for p in range(n_periods):
        # normalise tangent vector (scaled norm)
        nrm = math.sqrt((s[4] / x_scale) ** 2 + (s[5] / v_scale) ** 2
                        + (s[6] / x_scale) ** 2 + (s[7] / v_scale) ** 2)
        for q in range(4, 8):
            s[q] /= nrm
        for j in range(steps_per_period):
            _rhs_var(t, s, omega, theta0, co, so, k, nexp, e, m, c, w, k1)
            for q in range(8):
                tmp[q] = s[q] + 0.5 * h * k1[q]
            _rhs_var(t + 0.5 * h, tmp, omega, theta0, co, so, k, nexp, e, m, c, w, k2)
            for q in range(8):
                tmp[q] = s[q] + 0.5 * h * k2[q]
            _rhs_var(t + 0.5 * h, tmp, omega, theta0, co, so, k, nexp, e, m, c, w, k3)
            for q in range(8):
                tmp[q] = s[q] + h * k3[q]
            _rhs_var(t + h, tmp, omega, theta0, co, so, k, nexp, e, m, c, w, k4)
            for q in range(8):
                s[q] += h / 6.0 * (k1[q] + 2.0 * k2[q] + 2.0 * k3[q] + k4[q])
            t = t0 + (p * steps_per_period + j + 1) * h
        nrm = math.sqrt((s[4] / x_scale) ** 2 + (s[5] / v_scale) ** 2
                        + (s[6] / x_scale) ** 2 + (s[7] / v_scale) ** 2)
        acc += math.log(nrm)
        est[p] = acc / ((p + 1) * period)
    for q in range(4):
        y0[q] = s[q]
    return est


def contact_force(x, y, theta_c, p: ModelParams):
    """
    Return the restoring force of the contacts.

    Restoring force (Fx, Fy) of (2.6) at inner-ring position (x, y), cage angle
    ``theta_c``; pure-python convenience (scalars).
    """
    co, so = p.offsets()
    return _contact_force(float(x), float(y), math.cos(theta_c), math.sin(theta_c),
                          co, so, p.k, p.n_exp, p.clearance_m)


def potential(x, y, theta_c, p: ModelParams):
    """
    Potential of the static problem: sum k/(n+1) delta_+^(n+1) + W y.

    Each term is a convex function of (x, y) (a power >= 1 of a positive part of a
    linear function), so the potential is convex and its minimisers, the
    equilibria of (2.13), form a convex set (one point or a segment).
    """
    co, so = p.offsets()
    th = theta_c + np.arctan2(so, co)
    d = np.maximum(x * np.cos(th) + y * np.sin(th) - p.clearance_m, 0.0)
    return float(np.sum(p.k / (p.n_exp + 1.0) * d ** (p.n_exp + 1.0)) + p.load_n * y)


def warm_up():
    """Compile (or load from the numba cache) every kernel with tiny inputs."""
    co = np.cos(2 * np.pi * np.arange(8) / 8)
    so = np.sin(2 * np.pi * np.arange(8) / 8)
    y0 = np.array([0.0, 0.0, -2e-5, 0.0])
    g = np.ones(5)
    acc = np.empty((2, 2))
    st = np.empty((2, 4))
    rk4_chunk(y0, 1e-5, 2, g, 0 * g, 0 * g, 0 * g, co, so, 9e9, 1.5, 2e-5, 2.3, 572.0,
              23.0, acc, st, True)
    rk4_chunk(y0, 1e-5, 2, g, 0 * g, 0 * g, 0 * g, co, so, 9e9, 1.5, 2e-5, 2.3, 572.0,
              23.0, acc, st, False)
    sample_periods(y0, 0.0, 2, 1, 1e-4, 10.0, 0.0, co, so, 9e9, 1.5, 2e-5, 2.3, 572.0, 23.0)
    lyapunov_kernel(y0, 0.0, 2, 1, 1e-4, 10.0, 0.0, co, so, 9e9, 1.5, 2e-5, 2.3, 572.0,
                    23.0, 1e-6, 1e-3)
