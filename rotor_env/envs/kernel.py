"""Lean, batched advance of many rotors for the Gymnasium environment (rotor_env.envs.rotor_sles,
rotor_env.envs.vector_env).

One environment step advances a rotor by the control interval (``n_sub`` RK4 steps of the simulator's
Δψ) with the per-blade stiffness command held, records only what the observation and the reward need,
and writes the observation row. It calls the simulator's own jitted building blocks
(:func:`rotor_env.physics.kernel.rotor_eval`, the RHS; :func:`rotor_env.physics.locks.actuator_step`, the lock
actuator; the divergence check of :mod:`rotor_env.physics.kernel`) and integrates them with the same
classical RK4 step as :func:`rotor_env.physics.kernel.rk4_advance`; nothing of the physics is copied.

What differs from ``rk4_advance`` is bookkeeping only: the first RK4 stage of a step is the RHS at the
step's start, which is exactly the recorded evaluation made at the end of the previous step (same state,
time and lock stiffness), so it is kept in ``KB[i, 0]`` and not evaluated again. One env step therefore
costs ``4·n_sub`` RHS evaluations, one of them recording (the observation at the step's end, which is
also the first sample of the next step). After a control change (the pilot, once a revolution) the
cached stage is refreshed by :func:`prime_batch`.

Samples "over the step" (the reward's stall area and peak root moment) are the outputs at the START of
each RK4 step in the interval, the same samples the simulator's revolution means use
(rotor_env.sim.simulator.SimResult), so the mean of a revolution's env-step stall terms equals the
simulator's revolution-mean ``stall_area_fraction``.

Array layout (batch index first, every array C-contiguous float64 unless named):
    Y (n, n_y) state; ACT (n, n_b, 2) actuator state; T0 (n,) episode time origin, s; NSUB (n,) int64 RK4
    steps done since the origin (time t = T0 + NSUB·dt, no drift); CMD (n, n_b) command N·m/rad;
    SC (n, S.N) per-rotor scalar parameters; QG (n, n_q) per-rotor generalised gravity force (both depend
    on the flight condition); PS the simulator's other packed parameters (shared); KB (n, 5, n_y) RK4
    stages (KB[i, 0] persists: the RHS at the current state); CBW (n, 3, n_b) stiffness scratch;
    WORK (n, N_WORK, n_el); ELB (n, n_b, n_el, EL.N), BLB (n, n_b, BL.N), ROTB (n, ROT.N): outputs at the
    current state; ACC (n, ACC_N) the step's reward samples; REV (n, ROT.N + 1) running sums of the rotor
    channels (and the sample count) for the pilot's revolution means; STATUS (n,) int64; OBS (n, n_obs)
    float32.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from ..physics.kernel import S, _check_state, rk4_stages, rotor_eval, stall_angles_fast
from ..physics.loads import BL, EL, ROT
from ..physics.locks import actuator_step

__all__ = ["ACC_STALL", "ACC_STALL_TOTAL", "ACC_STALL_NEG", "ACC_REVERSE", "ACC_PEAK0", "acc_size",
           "OBS_PER_BLADE", "OBS_HUB", "OP_N", "split_params", "advance_batch", "advance_serial", "prime_batch"]

# columns of ACC (per env): means over the step's samples, then per-blade peak |M_root|/M_allow
ACC_STALL = 0          # retreating-side stall area fraction (the reward's; rotor_env.physics.loads)
ACC_STALL_TOTAL = 1    # positive stall at every azimuth
ACC_STALL_NEG = 2      # negative stall
ACC_REVERSE = 3        # reverse flow
ACC_PEAK0 = 4          # ACC_PEAK0 + b: peak |M_root,b| / M_allow over the step's samples


def acc_size(n_blades: int) -> int:
    return ACC_PEAK0 + n_blades


# per-blade observation entries written by the kernel (the layout table is rotor_env.envs.rotor_sles's docstring)
OBS_PER_BLADE = 9
# rotor entries written by the kernel right after the blade block: hub roll, hub pitch
OBS_HUB = 2

# indices into the observation parameter vector OP (float64)
OP_M_ALLOW_INV = 0     # 1 / M_allow, 1/(N·m)
OP_C_MAX_INV = 1       # 1 / C_max, rad/(N·m)
OP_MARGIN_INV = 2      # 1 / margin scale, 1/rad
OP_BETA_INV = 3        # 1 / flap-angle scale, 1/rad
OP_OMEGA = 4           # Ω, rad/s (flap rate is scaled by Ω·β_scale)
OP_HUB_INV = 5         # 1 / hub-moment scale, 1/(N·m)
OP_BOUND = 6           # |observation| bound (clip)
OP_N_STATIONS = 7      # number of radial stations (the rest: per station element index, weight, airfoil)
OP_N = 8

def split_params(P: tuple) -> tuple[tuple, int, int]:
    """(shared part of the simulator's packed parameters, index of sc, index of qgrav).

    The per-rotor parts are ``P[0]`` (scalars: flight condition and controls) and ``P[9]`` (generalised
    gravity force, g cos α_s); everything else depends on the preset and the discretisation only.
    """
    if len(P) != 23:
        raise ValueError(f"unexpected packed-parameter layout: {len(P)} entries (rotor_env.sim.simulator changed?)")
    return tuple(P[1:9]) + tuple(P[10:]), 0, 9


@njit(cache=True, inline="always")
def _p(sc, qg, PS):
    # the simulator's packed-parameter tuple with this rotor's scalars and gravity force
    return (sc, PS[0], PS[1], PS[2], PS[3], PS[4], PS[5], PS[6], PS[7], qg, PS[8], PS[9], PS[10], PS[11],
            PS[12], PS[13], PS[14], PS[15], PS[16], PS[17], PS[18], PS[19], PS[20])


@njit(cache=True)
def _prime_one(y, t, act, P, kb, cbw, work, elb, blb, rotb):
    nb = act.shape[0]
    cb = cbw[1]
    for b in range(nb):
        cb[b] = act[b, 1]
    rotor_eval(y, t, cb, P, kb[0], True, elb, blb, rotb, work)


@njit(cache=True)   # no fast-math here: the same results in the serial and the threaded driver
def _advance_one(y, t0, nsub0, dt, n_sub, cmd, law_par, act, P, kb, cbw, work, elb, blb, rotb, acc, rev,
                 m_allow_inv):
    """Advance one rotor ``n_sub`` RK4 steps. Returns (steps done, status 0 ok / 1 non-finite / 2 bound)."""
    nb = act.shape[0]
    n = y.shape[0]
    k1 = kb[0]
    k2 = kb[1]
    k3 = kb[2]
    k4 = kb[3]
    yt = kb[4]
    cb0 = cbw[0]
    cb1 = cbw[1]
    cbm = cbw[2]
    for c in range(acc.shape[0]):
        acc[c] = 0.0
    nr = rotb.shape[0]
    for s in range(n_sub):
        # samples at the start of the RK4 step (outputs of the state the cached stage belongs to)
        acc[0] += rotb[ROT_STALL]
        acc[1] += rotb[ROT_STALL_TOTAL]
        acc[2] += rotb[ROT_STALL_NEG]
        acc[3] += rotb[ROT_REVERSE]
        for b in range(nb):
            r = abs(blb[b, BL_M_ROOT]) * m_allow_inv
            if r > acc[4 + b]:
                acc[4 + b] = r
        for c in range(nr):
            rev[c] += rotb[c]
        rev[nr] += 1.0
        t = t0 + (nsub0 + s) * dt
        for b in range(nb):
            cb0[b] = act[b, 1]
            rl, cbn = actuator_step(cmd[b], act[b, 0], act[b, 1], dt, law_par[6], law_par[7])
            act[b, 0] = rl
            act[b, 1] = cbn
            cb1[b] = cbn
            cbm[b] = 0.5 * (cb0[b] + cbn)
        # k1 = f(y, t, cb0) is cached (see the module docstring)
        rk4_stages(y, yt, t, dt, k1, k2, k3, k4, cbm, cb1, P, elb, blb, rotb, work)
        status = _check_state(yt, P)
        if status != 0:
            for c in range(4):
                acc[c] /= s + 1
            return s, status
        for m in range(n):
            y[m] = yt[m]
        # the end-of-step outputs: the observation now and the first sample (and stage) of the next step
        t_end = t0 + (nsub0 + s + 1) * dt
        rotor_eval(y, t_end, cb1, P, k1, True, elb, blb, rotb, work)
    for c in range(4):
        acc[c] /= n_sub
    return n_sub, 0


@njit(cache=True)
def _clip(v, bound):
    if not (v == v):       # NaN never reaches an observation (the divergence check stops earlier)
        return 0.0
    if v > bound:
        return bound
    if v < -bound:
        return -bound
    return v


@njit(cache=True)
def _observe_one(y, P, act, elb, blb, rotb, op, obs):
    """Per-blade block (OBS_PER_BLADE entries per blade) and the hub moments of one rotor into ``obs``."""
    sc = P[0]
    gvec = P[7]
    a_crit = P[13]
    a_crit_neg = P[14]
    nb = act.shape[0]
    nf = int(sc[S_N_F])
    nl = int(sc[S_N_L])
    nt = int(sc[S_N_T])
    nq = nf + nl + nt
    nd = nf - int(sc[S_N_QS])
    stride = 2 * nq + 1
    bound = op[OP_BOUND]
    ns = int(op[OP_N_STATIONS])
    k = 0
    for b in range(nb):
        psi = blb[b, BL_PSI]
        obs[k] = np.float32(np.sin(psi))
        obs[k + 1] = np.float32(np.cos(psi))
        for s in range(ns):
            i = int(op[OP_N + 3 * s])
            f = op[OP_N + 3 * s + 1]
            i_af = int(op[OP_N + 3 * s + 2])
            alpha = (1.0 - f) * elb[b, i, EL_ALPHA] + f * elb[b, i + 1, EL_ALPHA]
            mach = (1.0 - f) * elb[b, i, EL_MACH] + f * elb[b, i + 1, EL_MACH]
            ac, _acn = stall_angles_fast(a_crit, a_crit_neg, i_af, mach)
            obs[k + 2 + s] = np.float32(_clip((ac - alpha) * op[OP_MARGIN_INV], bound))
        j = k + 2 + ns
        o = b * stride
        betad = 0.0
        for m in range(nd):
            betad += gvec[m] * y[o + nq + m]
        obs[j] = np.float32(_clip(blb[b, BL_BETA] * op[OP_BETA_INV], bound))
        obs[j + 1] = np.float32(_clip(betad / op[OP_OMEGA] * op[OP_BETA_INV], bound))
        obs[j + 2] = np.float32(_clip(blb[b, BL_M_ROOT] * op[OP_M_ALLOW_INV], bound))
        obs[j + 3] = np.float32(_clip(act[b, 1] * op[OP_C_MAX_INV], bound))
        k = j + 4
    obs[k] = np.float32(_clip(rotb[ROT_ROLL] * op[OP_HUB_INV], bound))
    obs[k + 1] = np.float32(_clip(rotb[ROT_PITCH] * op[OP_HUB_INV], bound))


@njit(cache=True, inline="always")
def _env_step_one(i, Y, T0, NSUB, dt, n_sub, CMD, law_par, ACT, SC, QG, PS, KB, CBW, WORK, ELB, BLB, ROTB, ACC, REV,
                  STATUS, OBS, OP, m_allow_inv):
    """One env step of rotor ``i`` (the body shared by :func:`advance_batch` and :func:`advance_serial`)."""
    P = _p(SC[i], QG[i], PS)
    done, status = _advance_one(Y[i], T0[i], NSUB[i], dt, n_sub, CMD[i], law_par, ACT[i], P, KB[i], CBW[i],
                                WORK[i], ELB[i], BLB[i], ROTB[i], ACC[i], REV[i], m_allow_inv)
    NSUB[i] += done
    STATUS[i] = status
    _observe_one(Y[i], P, ACT[i], ELB[i], BLB[i], ROTB[i], OP, OBS[i])


@njit(cache=True, parallel=True)
def advance_batch(active, Y, T0, NSUB, dt, n_sub, CMD, law_par, ACT, SC, QG, PS, KB, CBW, WORK, ELB, BLB, ROTB,
                  ACC, REV, STATUS, OBS, OP, m_allow_inv):
    """Advance every rotor with ``active[i]`` one env step (``n_sub`` RK4 steps) and write its observation.

    Rotors are independent: ``prange`` spreads them over the threads with no shared writes, and each one
    runs the same compiled code whatever the batch size, so a batch of N reproduces N single rotors.
    """
    n = Y.shape[0]
    for i in prange(n):
        if active[i]:
            _env_step_one(i, Y, T0, NSUB, dt, n_sub, CMD, law_par, ACT, SC, QG, PS, KB, CBW, WORK, ELB, BLB, ROTB,
                          ACC, REV, STATUS, OBS, OP, m_allow_inv)


@njit(cache=True)
def advance_serial(active, Y, T0, NSUB, dt, n_sub, CMD, law_par, ACT, SC, QG, PS, KB, CBW, WORK, ELB, BLB, ROTB,
                   ACC, REV, STATUS, OBS, OP, m_allow_inv):
    """:func:`advance_batch` without the thread pool (one rotor: no parallel-region start-up cost)."""
    n = Y.shape[0]
    for i in range(n):
        if active[i]:
            _env_step_one(i, Y, T0, NSUB, dt, n_sub, CMD, law_par, ACT, SC, QG, PS, KB, CBW, WORK, ELB, BLB, ROTB,
                          ACC, REV, STATUS, OBS, OP, m_allow_inv)


@njit(cache=True)
def prime_batch(mask, Y, T0, NSUB, dt, ACT, SC, QG, PS, KB, CBW, WORK, ELB, BLB, ROTB, OBS, OP):
    """Refresh the cached first stage, the outputs and the observation of the rotors with ``mask[i]`` (after a
    reset or a control change)."""
    n = Y.shape[0]
    for i in range(n):
        if not mask[i]:
            continue
        P = _p(SC[i], QG[i], PS)
        _prime_one(Y[i], T0[i] + NSUB[i] * dt, ACT[i], P, KB[i], CBW[i], WORK[i], ELB[i], BLB[i], ROTB[i])
        _observe_one(Y[i], P, ACT[i], ELB[i], BLB[i], ROTB[i], OP, OBS[i])


# numba reads module-level integer constants at compile time (as rotor_env.physics.kernel does)
BL_BETA = BL.BETA
BL_M_ROOT = BL.M_ROOT
BL_PSI = BL.PSI
EL_ALPHA = EL.ALPHA
EL_MACH = EL.MACH
ROT_STALL = ROT.STALL
ROT_STALL_TOTAL = ROT.STALL_TOTAL
ROT_STALL_NEG = ROT.STALL_NEG
ROT_REVERSE = ROT.REVERSE
ROT_ROLL = ROT.ROLL
ROT_PITCH = ROT.PITCH
S_N_F = S.N_F
S_N_L = S.N_L
S_N_T = S.N_T
S_N_QS = S.N_QS
