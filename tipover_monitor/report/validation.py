# SPDX-License-Identifier: Apache-2.0
"""Regenerate ``docs/validation.md`` and its figures from the model.

Usage::

    python -m tipover_monitor.report.validation [--out docs] [--quick]

Stages (each prints progress lines and one status line):

1. vertical mode of the linearised full model (seed: ~3.5 Hz, ~0.47);
2. profile selection: the pick-and-place command level / duration sweep behind
   ``config/scenarios/pick_and_place.yaml`` (the file the simulator and demo use too);
3. the pick-and-place runs: LuGre with both ground models, the no-skid model, the friction sets;
4. fast vs reference integrator;
5. figures in the spirit of the seed's Figs. 6-12;
6. sensitivity of lift-off to payload, friction and suspension stiffness;
7. static (ISO 10567) and dynamic load charts over reach and height;
8. the claims table and the markdown.

Every number in the markdown is computed by this run. ``--quick`` uses tiny grids and skips
the reference integrator (for the test); the committed report is the full run.
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass, replace
import datetime as _dt
import math
from pathlib import Path
import subprocess
import sys
import time
from typing import Any

import numpy as np
import yaml

from tipover_monitor.model import load_machine
from tipover_monitor.model import packing as K
from tipover_monitor.model.equilibrium import rest_state
from tipover_monitor.model.hydraulics import cylinder_length
from tipover_monitor.model.linearize import heave_mode
from tipover_monitor.model.load_chart import HYDRAULIC_FRACTION, TIPPING_FRACTION, rated_load
from tipover_monitor.model.scenario import load_scenario
from tipover_monitor.model.simulate import simulate
from tipover_monitor.model.valve_profile import ValveProfile

SCENARIO = 'pick_and_place'
SEED_SKID_MM = 75.0
SEED_FREQ_HZ = 3.5
SEED_ZETA = 0.47
SEED_SLIDE_T = 9.0
REPO = Path(__file__).resolve().parents[2]


@dataclass(frozen=True)
class Settings:
    """Grid sizes and switches: FULL for the committed report, QUICK for the test."""

    name: str
    sweep_levels: tuple[float, ...]      # profile-selection command level factors
    sweep_ends: tuple[float, ...]        # profile-selection segment end times (s)
    payloads: tuple[float, ...]          # sensitivity, kg
    mu_s: tuple[float, ...]              # sensitivity, mu_c = MU_RATIO * mu_s
    k_factors: tuple[float, ...]         # sensitivity, suspension stiffness factor
    chart_reach: tuple[float, ...]       # m, grapple forward of G
    chart_height: tuple[float, ...]      # m, grapple above the ground
    chart_tol: float                     # kg, bisection tolerance
    speed_cmds: tuple[float, ...]        # capacity-vs-command curve at the dump pose
    reference: bool


MU_RATIO = 0.6  # mu_c / mu_s of the nominal (0.03 / 0.05) and low (0.012 / 0.02) sets

FULL = Settings(
    name='full',
    sweep_levels=(0.667, 0.833, 1.0, 1.167, 1.333),
    sweep_ends=(3.5, 4.5, 5.5),
    payloads=(0.0, 1000.0, 2000.0, 3000.0, 3500.0, 4000.0, 4500.0, 4750.0, 5000.0, 5250.0,
              5500.0, 6000.0),
    mu_s=(0.003, 0.005, 0.01, 0.02, 0.035, 0.05, 0.1, 0.2, 0.5, 0.9),
    k_factors=(0.5, 0.7, 1.0, 1.4, 2.0),
    chart_reach=(5.0, 5.5, 6.0, 6.5, 7.0, 7.5, 8.0),
    chart_height=(0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0),
    chart_tol=25.0,
    speed_cmds=(0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 1.0),
    reference=True,
)
QUICK = Settings(
    name='quick',
    sweep_levels=(0.833, 1.0),
    sweep_ends=(4.5,),
    payloads=(3000.0, 5000.0),
    mu_s=(0.02, 0.05, 0.9),
    k_factors=(0.7, 1.0),
    chart_reach=(6.0, 7.0),
    chart_height=(1.5, 3.0),
    chart_tol=400.0,
    speed_cmds=(0.3, 0.7),
    reference=False,
)

# dynamic load chart: a motion of fixed spool command from the pose, then a spool stop
MOTION_T0 = 0.2      # s, command starts
MOTION_HOLD = 0.8    # s, from the start of the ramp-in to the end of the ramp-out
MOTION_RAMP = 0.15   # s, joystick ramp in and out (the stop)
MOTION_AFTER = 2.0   # s simulated after the stop
MOTIONS = (('stick-out', 0.0, 0.3), ('stick-out', 0.0, 0.7), ('boom-down', -0.5, 0.0))


class Log:
    """Progress lines and one status line per stage on stdout."""

    def __init__(self) -> None:
        self.t0 = time.perf_counter()
        self.stage_t = self.t0
        self.n = 0
        self.total = 8

    def stage(self, title: str) -> None:
        self.n += 1
        self.stage_t = time.perf_counter()
        print(f'[{self.n}/{self.total}] {title} ...', flush=True)

    def info(self, msg: str) -> None:
        print(f'      {msg}', flush=True)

    def done(self, msg: str) -> None:
        dt = time.perf_counter() - self.stage_t
        print(f'  ok  [{self.n}/{self.total}] {msg} ({dt:.1f} s)', flush=True)

    @property
    def elapsed(self) -> float:
        return time.perf_counter() - self.t0


# ---------------------------------------------------------------------------------------------
# helpers
# ---------------------------------------------------------------------------------------------
def with_payload(m, mass: float):
    return m.with_params(payload=replace(m.params.payload, mass=float(mass)))


def with_mu(m, mu_s: float, mu_c: float):
    return m.with_params(friction=replace(m.params.friction, mu_s=mu_s, mu_c=mu_c))


def with_k(m, factor: float):
    s = m.params.suspension
    return m.with_params(suspension=replace(s, k_rear=s.k_rear * factor,
                                            k_front=s.k_front * factor))


def run(m, q4: float, q5: float, profile: ValveProfile, t_end: float, **kw):
    return simulate(m, rest_state(m, q4, q5), profile, t_end, **kw)


def command_start(profile: ValveProfile) -> float:
    nz = np.flatnonzero(np.any(profile.values != 0.0, axis=1))
    return float(profile.times[max(nz[0] - 1, 0)]) if nz.size else math.nan


def command_end(profile: ValveProfile) -> float:
    nz = np.flatnonzero(np.any(profile.values != 0.0, axis=1))
    return float(profile.times[min(nz[-1] + 1, len(profile.times) - 1)]) if nz.size else math.nan


def b_forward(m, q: np.ndarray) -> np.ndarray:
    """Forward (z0) coordinate of the front edge B for each sample."""
    return np.array([m.edge_points(qi)[1, 2] for qi in q])


def summarize(m, r) -> dict[str, Any]:
    """The numbers the report quotes from one run."""
    dts = float(r.t[1] - r.t[0]) if len(r.t) > 1 else 0.0
    la = r.measure('lift_rear')
    lb = r.measure('lift_front')
    lifted = la > 0.0
    q1 = r.q[:, 0]
    idx = np.flatnonzero(lifted)
    t_down = float(r.t[idx[-1]] + dts) if idx.size else math.nan
    bx = b_forward(m, r.q)
    out = dict(
        status=r.status, lift_edge=r.lift_edge, t_first_lift=r.t_first_lift,
        max_lift_rear=float(np.nanmax(la)), max_lift_front=float(np.nanmax(lb)),
        lift_duration=float(lifted.sum() * dts), t_set_down=t_down,
        down_at_end=bool(la[-1] < 0.0),
        skid=float(q1[-1] - q1[0]), skid_b=float(bx[-1] - bx[0]),
        skid_path=float(np.sum(np.abs(np.diff(q1)))),
        min_pitch=float(np.nanmin(r.q[:, 2])), max_pitch=float(np.nanmax(r.q[:, 2])),
        pitch0=float(r.q[0, 2]), min_margin=r.min_margin, t_end=r.t_end,
        min_fn_rear=float(np.nanmin(r.normal_forces[:, 0])),
        max_abs_ff=float(np.nanmax(np.abs(r.friction_forces))),
    )
    return out


def skid_windows(r, profile: ValveProfile, t_down: float) -> tuple[float, float, float, float]:
    """Share of the skid path |dq1| in the arm-start window and around the set-down on A."""
    t = r.t
    dq = np.abs(np.diff(r.q[:, 0]))
    tm = 0.5 * (t[1:] + t[:-1])
    total = dq.sum()
    ts = command_start(profile)
    w_start = (ts, ts + 1.5)
    w_down = (t_down - 0.2, t_down + 0.8) if math.isfinite(t_down) else (math.inf, math.inf)
    f_start = dq[(tm >= w_start[0]) & (tm < w_start[1])].sum() / total if total > 0 else 0.0
    f_down = dq[(tm >= w_down[0]) & (tm < w_down[1])].sum() / total if total > 0 else 0.0
    return float(f_start), float(f_down), w_start[1], w_down[1]


def fmt(v: float, nd: int = 1, unit: str = '') -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return '—'
    s = f'{v:.{nd}f}'
    return f'{s} {unit}'.rstrip() if unit else s


def mm(v: float, nd: int = 1) -> str:
    return fmt(1e3 * v, nd, 'mm')


def git_rev() -> str:
    try:
        rev = subprocess.run(['git', 'rev-parse', '--short', 'HEAD'], cwd=REPO,
                             capture_output=True, text=True, timeout=10).stdout.strip()
        dirty = subprocess.run(['git', 'status', '--porcelain', '--untracked-files=no'],
                               cwd=REPO, capture_output=True, text=True, timeout=10).stdout
        return f'{rev}{" + uncommitted changes" if dirty.strip() else ""}' if rev else 'unknown'
    except (OSError, subprocess.SubprocessError):
        return 'unknown'


# ---------------------------------------------------------------------------------------------
# stages
# ---------------------------------------------------------------------------------------------
def stage_modes(log: Log, scen) -> dict[str, Any]:
    log.stage('vertical mode of the linearised full model')
    out = {}
    for payload in (0.0, scen.payload):
        m = load_machine(payload=payload)
        f, z = heave_mode(m, rest_state(m, scen.q4, scen.q5))
        k = m.params.suspension.k_rear + m.params.suspension.k_front
        c = m.params.suspension.c_rear + m.params.suspension.c_front
        mt = m.total_mass
        out[payload] = dict(f=f, zeta=z, mass=mt, f_rigid=math.sqrt(k / mt) / (2 * math.pi),
                            zeta_rigid=c / (2 * math.sqrt(k * mt)))
        log.info(f'payload {payload:6.0f} kg (machine {mt:.0f} kg): {f:.3f} Hz, zeta {z:.3f}')
    log.done(f'vertical mode {out[0.0]["f"]:.2f} Hz / {out[0.0]["zeta"]:.3f} without payload')
    return out


def scenario_segments(scen) -> tuple[list[tuple[float, float, float, float]], float]:
    doc = yaml.safe_load(Path(scen.source).read_text(encoding='utf-8'))
    segs = [(float(s['t0']), float(s['t1']), float(s['boom']), float(s['stick']))
            for s in doc['segments']]
    return segs, float(doc.get('ramp', 0.3))


def classify(s: dict[str, Any]) -> str:
    if s['status'] == 'overturned':
        return 'overturns'
    if not math.isfinite(s['t_first_lift']):
        return 'both edges stay down'
    if s['lift_edge'] == 'rear' and s['down_at_end']:
        return 'rear lifts and sets down'
    return f'{s["lift_edge"]} edge lifted at the end'


def stage_profile_sweep(log: Log, cfg: Settings, scen) -> dict[str, Any]:
    log.stage(f'profile selection sweep ({len(cfg.sweep_levels)} levels x '
              f'{len(cfg.sweep_ends)} durations)')
    segs, ramp = scenario_segments(scen)
    if len(segs) != 1:
        raise RuntimeError('the profile sweep expects a single-segment pick-and-place file')
    t0, t1, ub, us = segs[0]
    m = load_machine(payload=scen.payload, friction=scen.friction)
    rows = []
    for lev in cfg.sweep_levels:
        for end in cfg.sweep_ends:
            prof = ValveProfile.from_segments([(t0, end, ub * lev, us * lev)], ramp=ramp)
            r = run(m, scen.q4, scen.q5, prof, scen.duration)
            s = summarize(m, r)
            s.update(level=lev, boom=ub * lev, stick=us * lev, t1=end,
                     chosen=bool(abs(lev - 1.0) < 1e-9 and abs(end - t1) < 1e-9),
                     outcome=classify(s), q4_end=float(r.q[-1, 3]), q5_end=float(r.q[-1, 4]))
            rows.append(s)
            log.info(f'boom {ub * lev:+.2f} stick {us * lev:+.2f} until {end:.1f} s: '
                     f'{s["outcome"]}, max rear lift {mm(s["max_lift_rear"])}')
    log.done(f'{len(rows)} candidate profiles classified')
    return dict(rows=rows, t0=t0, t1=t1, boom=ub, stick=us, ramp=ramp)


def stage_pick_and_place(log: Log, scen) -> dict[str, Any]:
    log.stage('pick-and-place: ground models and friction sets')
    runs: dict[str, Any] = {}
    cases = [('lugre_vw', 'virtual_work', scen.friction or 'nominal'),
             ('lugre_eq17', 'eq17', scen.friction or 'nominal'),
             ('no_skid', 'no_skid', scen.friction or 'nominal')]
    for fr in ('high', 'medium', 'low'):
        for gm in ('virtual_work', 'eq17'):
            cases.append((f'{fr}_{gm}', gm, fr))
    for key, gm, fr in cases:
        m = load_machine(payload=scen.payload, friction=fr, ground_model=gm)
        r = run(m, scen.q4, scen.q5, scen.profile, scen.duration)
        s = summarize(m, r)
        runs[key] = dict(m=m, r=r, s=s, ground=gm, friction=fr,
                         mu=(m.params.friction.mu_s, m.params.friction.mu_c))
        log.info(f'{key:22s} {s["status"]:10s} max rear lift {mm(s["max_lift_rear"])}, '
                 f'skid {mm(s["skid"])}')
    nom = runs['lugre_vw']
    fs, fd, ws, wd = skid_windows(nom['r'], scen.profile, nom['s']['t_set_down'])
    nom['s'].update(skid_frac_start=fs, skid_frac_down=fd)
    low = runs['low_virtual_work']
    rl = low['r']
    v = np.abs(rl.qd[:, 0])
    low['s']['t_max_skid_speed'] = float(rl.t[np.argmax(v)])
    low['s']['max_skid_speed'] = float(v.max())
    i_after = np.searchsorted(rl.t, command_end(scen.profile))
    low['s']['skid_after_stop'] = float(rl.q[-1, 0] - rl.q[i_after, 0])
    log.done(f'nominal: rear lift {mm(nom["s"]["max_lift_rear"])} for '
             f'{nom["s"]["lift_duration"]:.2f} s, skid {mm(nom["s"]["skid"])}')
    return runs


def stage_integrators(log: Log, cfg: Settings, scen, runs) -> dict[str, Any] | None:
    log.stage('fast vs reference integrator')
    if not cfg.reference:
        log.done('skipped in --quick')
        return None
    m = runs['lugre_vw']['m']
    fast = runs['lugre_vw']['r']
    ref = run(m, scen.q4, scen.q5, scen.profile, scen.duration, method='reference')
    n = min(len(fast.t), len(ref.t))
    wheel = m.total_mass * m.params.gravity / 2
    dfn = float(np.nanmax(np.abs(fast.normal_forces[:n] - ref.normal_forces[:n])) / wheel)
    dlift = abs(fast.t_first_lift - ref.t_first_lift)
    dq3 = float(np.nanmax(np.abs(fast.q[:n, 2] - ref.q[:n, 2])))
    dq1 = float(np.nanmax(np.abs(fast.q[:n, 0] - ref.q[:n, 0])))
    out = dict(dfn=dfn, dlift=dlift, dq3=dq3, dq1=dq1, nfev=ref.extra.get('nfev'),
               ref_lift=ref.t_first_lift)
    log.done(f'normal forces within {100 * dfn:.2f} % of the static wheel load, '
             f'lift-off {1e3 * dlift:.0f} ms apart')
    return out


# ---------------------------------------------------------------------------------------------
# figures
# ---------------------------------------------------------------------------------------------
def _plt():
    import matplotlib

    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    plt.rcParams.update({'font.size': 10, 'axes.grid': True, 'grid.alpha': 0.35,
                         'figure.dpi': 110, 'savefig.dpi': 110, 'legend.fontsize': 9})
    return plt


def _shade_lift(ax, s) -> None:
    if math.isfinite(s['t_first_lift']):
        ax.axvspan(s['t_first_lift'], s['t_set_down'], color='tab:red', alpha=0.10, lw=0)


def stage_figures(log: Log, figdir: Path, scen, runs) -> list[str]:
    log.stage('figures in the spirit of the seed\'s Figs. 6-12')
    plt = _plt()
    figdir.mkdir(parents=True, exist_ok=True)
    files = []
    nom = runs['lugre_vw']
    m, r, s = nom['m'], nom['r'], nom['s']
    t = r.t
    shade_note = 'shaded: rear edge A lifted'

    def save(fig, name):
        fig.tight_layout()
        fig.savefig(figdir / name)
        plt.close(fig)
        files.append(name)
        log.info(f'wrote figures/{name}')

    # Fig. 6: arm joints + commands + grapple path
    fig, ax = plt.subplots(1, 3, figsize=(13, 3.8))
    ax[0].plot(t, r.q[:, 3], label='boom q4')
    ax[0].plot(t, r.q[:, 4], label='stick q5')
    ax[0].set(xlabel='t (s)', ylabel='joint angle (rad)', title='arm joints')
    ax[0].legend()
    cmd = r.commands
    ax[1].plot(t, cmd[:, 0], label='boom valve')
    ax[1].plot(t, cmd[:, 1], label='stick valve')
    ax[1].set(xlabel='t (s)', ylabel='spool command (-)', title='valve commands (scenario file)')
    ax[1].legend()
    gp = np.array([m.grapple_point(qi) for qi in r.q])
    ax[2].plot(gp[:, 2], gp[:, 0], 'k-', lw=1, label='grapple path')
    t_show = np.linspace(command_start(scen.profile), command_end(scen.profile), 5)
    for i in np.searchsorted(t, t_show).clip(0, len(t) - 1):
        fr = m.frames(r.q[i])
        pts = np.array([fr[3, :3, 3], fr[4, :3, 3], fr[5, :3, 3]])
        ax[2].plot(pts[:, 2], pts[:, 0], 'o-', color=plt.cm.viridis(t[i] / t_show[-1]), lw=2,
                   ms=3)
        ax[2].annotate(f'{t[i]:.1f} s', (pts[-1, 2], pts[-1, 0]), fontsize=8,
                       xytext=(4, -2), textcoords='offset points')
    e = m.edge_points(r.q[0])
    ax[2].plot([e[0, 2], e[1, 2]], [e[0, 0], e[1, 0]], 's-', color='0.4', lw=3, label='base A-B')
    ax[2].axhline(0.0, color='0.3', lw=1)
    ax[2].set(xlabel='forward (m)', ylabel='up (m)', title='arm poses (5000 kg at the grapple)',
              aspect='equal')
    ax[2].legend(loc='lower left')
    save(fig, 'fig06_arm_motion.png')

    # Fig. 7: base skid, heave, pitch about G
    fig, ax = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    ax[0].plot(t, 1e3 * (r.q[:, 0] - r.q[0, 0]))
    ax[0].set(ylabel='skid q1 (mm)', title='motion of the base about the pivot G')
    ax[1].plot(t, 1e3 * (r.q[:, 1] - r.q[0, 1]))
    ax[1].set(ylabel='heave q2 - q2(0) (mm)')
    ax[2].plot(t, 1e3 * r.q[:, 2])
    ax[2].set(ylabel='pitch q3 (mrad)\n(+ raises front B)', xlabel='t (s)')
    for a in ax:
        _shade_lift(a, s)
    ax[0].text(0.99, 0.85, shade_note, transform=ax[0].transAxes, fontsize=8, color='tab:red',
               ha='right')
    save(fig, 'fig07_base_motion.png')

    # Fig. 8: edges against the undeformed spring line
    x0 = m.params.kinematics.x0
    eh = r.edge_heights
    fig, ax = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
    for a, col, name, loc in ((ax[0], 1, 'front edge B', 'center right'),
                              (ax[1], 0, 'rear edge A', 'lower right')):
        a.plot(t, eh[:, col], label=name)
        a.axhline(x0, ls=':', color='k', label=f'undeformed spring x0 = {x0:.2f} m')
        a.set(ylabel='height (m)')
        a.legend(loc=loc)
        _shade_lift(a, s)
    ax[0].set(title='vertical motion of the base edges (above the dotted line = lifted)')
    ax[1].set(xlabel='t (s)')
    save(fig, 'fig08_edges.png')

    # Fig. 9: skid of B and base rotation
    bx = b_forward(m, r.q)
    fig, ax = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
    ax[0].plot(t, 1e3 * (bx - bx[0]))
    ax[0].set(ylabel='skid of B (mm)\n(+ forward)', title='skid of the front edge B and base '
              'rotation')
    ax[1].plot(t, 1e3 * r.q[:, 2])
    ax[1].set(ylabel='pitch q3 (mrad)', xlabel='t (s)')
    ts = command_start(scen.profile)
    for a in ax:
        _shade_lift(a, s)
        a.axvline(ts, color='tab:green', ls='--', lw=1)
    ax[0].text(ts + 0.05, 0.5 * 1e3 * (bx[-1] - bx[0]), 'arm starts', color='tab:green',
               fontsize=8)
    ax[0].text(0.99, 0.9, shade_note, transform=ax[0].transAxes, fontsize=8, color='tab:red',
               ha='right')
    save(fig, 'fig09_skid_B_rotation.png')

    # Fig. 10: friction (and normal) forces at both wheels
    fig, ax = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
    ax[0].plot(t, 1e-3 * r.friction_forces[:, 1], label='front (B)')
    ax[0].plot(t, 1e-3 * r.friction_forces[:, 0], label='rear (A)')
    ax[0].set(ylabel='LuGre F^f (kN)\n(sign of the slip)', title='friction forces at the wheels')
    ax[0].legend()
    ax[1].plot(t, 1e-3 * r.normal_forces[:, 1], label='front (B)')
    ax[1].plot(t, 1e-3 * r.normal_forces[:, 0], label='rear (A)')
    ax[1].set(ylabel='normal force F^n (kN)', xlabel='t (s)')
    ax[1].legend()
    for a in ax:
        _shade_lift(a, s)
    save(fig, 'fig10_friction_forces.png')

    # Fig. 11: LuGre vs the simplified no-skid model
    fig, ax = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
    for key, lab, st in (('lugre_vw', 'LuGre, virtual work (default)', '-'),
                         ('lugre_eq17', 'LuGre, eq. 17 lever arms', '--'),
                         ('no_skid', 'no-skid (seed ref. 2)', ':')):
        rr = runs[key]['r']
        ax[0].plot(rr.t, 1e3 * rr.q[:, 2], st, label=lab, lw=1.6)
        ax[1].plot(rr.t, 1e3 * rr.measure('lift_rear'), st, label=lab, lw=1.6)
    ax[0].set(ylabel='pitch q3 (mrad)', title='base rotation: LuGre vs the no-skid model')
    ax[0].legend()
    ax[1].axhline(0.0, color='k', ls=':', lw=1)
    ax[1].set(ylabel='rear edge lift (mm)\n(> 0: off the ground)', xlabel='t (s)')
    save(fig, 'fig11_lugre_vs_noskid.png')

    # Fig. 12: friction sweep
    fig, ax = plt.subplots(3, 1, figsize=(8, 7.5), sharex=True)
    for fr, col in (('high', 'tab:blue'), ('medium', 'tab:orange'), ('low', 'tab:red')):
        rr = runs[f'{fr}_virtual_work']
        mu_s, mu_c = rr['mu']
        lab = f'{fr}: mu_s {mu_s:g}, mu_c {mu_c:g}'
        q = rr['r'].q
        ax[0].plot(rr['r'].t, 1e3 * (q[:, 0] - q[0, 0]), color=col, label=lab)
        ax[1].plot(rr['r'].t, 1e3 * q[:, 2], color=col, label=lab)
        ax[2].plot(rr['r'].t, 1e3 * rr['r'].measure('lift_rear'), color=col, label=lab)
    ax[0].set(ylabel='skid q1 (mm)', title='friction sweep (LuGre, virtual work; medium = '
              'nominal)')
    ax[0].legend()
    ax[1].set(ylabel='pitch q3 (mrad)')
    ax[2].axhline(0.0, color='k', ls=':', lw=1)
    ax[2].set(ylabel='rear edge lift (mm)', xlabel='t (s)')
    save(fig, 'fig12_friction_sweep.png')
    log.done(f'{len(files)} seed-style figures')
    return files


# ---------------------------------------------------------------------------------------------
# sensitivity
# ---------------------------------------------------------------------------------------------
def stage_sensitivity(log: Log, cfg: Settings, figdir: Path, scen) -> dict[str, Any]:
    n = len(cfg.payloads) + 2 * len(cfg.mu_s) + len(cfg.k_factors)
    log.stage(f'sensitivity of lift-off to payload, friction, stiffness ({n} runs)')
    out: dict[str, list] = {'payload': [], 'mu': [], 'k': []}
    base = load_machine(payload=scen.payload, friction=scen.friction)

    def one(m, q4=scen.q4, q5=scen.q5):
        try:
            r = run(m, q4, q5, scen.profile, scen.duration)
        except ValueError:  # tips statically
            return dict(status='static tip', max_lift_rear=math.nan, lift_duration=math.nan,
                        t_first_lift=math.nan, skid=math.nan, min_margin=0.0)
        return summarize(m, r)

    for p in cfg.payloads:
        s = one(with_payload(base, p))
        s['x'] = p
        out['payload'].append(s)
    log.info('payload: ' + ', '.join(f'{s["x"]:.0f} kg {s["status"]}' for s in out['payload']))
    for gm in ('virtual_work', 'eq17'):
        b = load_machine(payload=scen.payload, ground_model=gm)
        for mu in cfg.mu_s:
            s = one(with_mu(b, mu, MU_RATIO * mu))
            s['x'] = mu
            s['ground'] = gm
            out['mu'].append(s)
    log.info('friction: ' + ', '.join(f'{s["x"]:g}:{mm(s["max_lift_rear"])}'
                                      for s in out['mu'] if s['ground'] == 'virtual_work'))
    for kf in cfg.k_factors:
        mk = with_k(base, kf)
        s = one(mk)
        s['x'] = kf
        f0, z0 = heave_mode(with_payload(mk, 0.0), rest_state(with_payload(mk, 0.0), scen.q4,
                                                                scen.q5))
        s['f0'], s['zeta0'] = f0, z0
        out['k'].append(s)
    log.info('stiffness: ' + ', '.join(f'x{s["x"]:g}:{mm(s["max_lift_rear"])}' for s in out['k']))

    plt = _plt()
    fig, ax = plt.subplots(2, 3, figsize=(13, 6.5), sharey='row')

    def panel(col, rows, xlabel, logx=False, label=None, style='o-'):
        x = np.array([s['x'] for s in rows])
        y = np.array([1e3 * s['max_lift_rear'] for s in rows])
        d = np.array([s['lift_duration'] for s in rows])
        over = np.array([s['status'] != 'ok' for s in rows])
        l0, = ax[0, col].plot(x[~over], y[~over], style, label=label)
        ax[1, col].plot(x[~over], d[~over], style, color=l0.get_color(), label=label)
        for a in ax[:, col]:
            for xi in x[over]:
                a.axvline(xi, color='tab:red', ls='--', lw=1)
            a.set_xscale('log' if logx else 'linear')
        if over.any():
            ax[0, col].text(x[over][0], 0.0, ' overturns', color='tab:red', fontsize=8,
                            rotation=90, va='bottom')
        ax[1, col].set_xlabel(xlabel)

    panel(0, out['payload'], 'payload (kg)')
    panel(1, [s for s in out['mu'] if s['ground'] == 'virtual_work'],
          f'mu_s (mu_c = {MU_RATIO} mu_s), log scale', logx=True, label='virtual work')
    panel(1, [s for s in out['mu'] if s['ground'] == 'eq17'],
          f'mu_s (mu_c = {MU_RATIO} mu_s), log scale', logx=True, label='eq. 17', style='s--')
    panel(2, out['k'], 'suspension stiffness factor (x 3.5e6 N/m)')
    ax[0, 1].legend()
    for a in ax[0]:
        a.axhline(0.0, color='k', lw=0.8, ls=':')
    ax[0, 0].set_ylabel('max rear edge lift (mm)\n(< 0: edge stays down)')
    ax[1, 0].set_ylabel('rear edge lifted for (s)')
    ax[0, 0].set_title('payload (nominal friction)')
    ax[0, 1].set_title('friction level (5000 kg)')
    ax[0, 2].set_title('suspension stiffness (5000 kg)')
    fig.suptitle('pick-and-place: sensitivity of the rear-edge lift-off', y=1.0)
    fig.tight_layout()
    fig.savefig(figdir / 'fig13_sensitivity.png')
    plt.close(fig)
    log.info('wrote figures/fig13_sensitivity.png')
    log.done('sensitivity sweeps')
    return out


# ---------------------------------------------------------------------------------------------
# load charts
# ---------------------------------------------------------------------------------------------
def motion_profile(u_boom: float, u_stick: float) -> tuple[ValveProfile, float]:
    prof = ValveProfile.from_segments([(MOTION_T0, MOTION_T0 + MOTION_HOLD, u_boom, u_stick)],
                                      ramp=MOTION_RAMP)
    return prof, MOTION_T0 + MOTION_HOLD + MOTION_AFTER


def static_springs_limit(m, q4: float, q5: float, hi: float, tol: float) -> float:
    """Largest payload the pose holds at rest on the compliant suspension (bisection)."""
    def stands(p):
        try:
            rest_state(with_payload(m, p), q4, q5)
            return True
        except ValueError:
            return False

    if not stands(0.0):
        return 0.0
    lo = 0.0
    while stands(hi):
        lo, hi = hi, 2 * hi
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if stands(mid) else (lo, mid)
    return lo


def keeps_down(m, q4: float, q5: float, mass: float, prof: ValveProfile, t_end: float) -> bool:
    mm_ = with_payload(m, mass)
    try:
        x0 = rest_state(mm_, q4, q5)
    except ValueError:
        return False
    r = simulate(mm_, x0, prof, t_end, sample_dt=0.02)
    return r.status == 'ok' and not math.isfinite(r.t_first_lift)


def dynamic_capacity(m, q4, q5, prof, t_end, hi, tol) -> tuple[float, int]:
    """Largest payload (kg) with no lift-off of either edge during the motion and the stop."""
    n = 0
    if not keeps_down(m, q4, q5, 0.0, prof, t_end):
        return 0.0, 1
    lo = 0.0
    n += 1
    if keeps_down(m, q4, q5, hi, prof, t_end):
        return hi, n + 1
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        n += 1
        lo, hi = (mid, hi) if keeps_down(m, q4, q5, mid, prof, t_end) else (lo, mid)
    return lo, n


def motion_stats(m, q4, q5, mass, prof, t_end) -> dict[str, Any]:
    """Peak joint rate and grapple speed of the motion, and whether a cylinder hit its stop."""
    mm_ = with_payload(m, mass)
    r = simulate(mm_, rest_state(mm_, q4, q5), prof, t_end, sample_dt=0.01)
    gp = np.array([mm_.grapple_point(qi) for qi in r.q])
    v = np.linalg.norm(np.diff(gp[:, [0, 2]], axis=0), axis=1) / np.diff(r.t)
    h = m.params.hydraulics
    hit = False
    for k, cyl in ((0, h.boom), (1, h.stick)):
        y = r.cylinder_lengths[:, k] - cyl.closed_length
        hit |= bool(np.nanmin(y) < 0.01 or np.nanmax(y) > cyl.stroke - 0.01)
    return dict(qd4=float(np.nanmax(np.abs(r.qd[:, 3]))), qd5=float(np.nanmax(np.abs(r.qd[:, 4]))),
                v_grapple=float(np.nanmax(v)), stop=hit,
                p_min=float(np.nanmin(r.pressures)), dq4=float(r.q[-1, 3] - r.q[0, 3]),
                dq5=float(r.q[-1, 4] - r.q[0, 4]))


def motion_name(mo) -> str:
    name, ub, us = mo
    return f'{name} u={abs(ub) if ub else abs(us):g}'


def joint_range(m, joint: int, seed: float, margin: float = 0.05) -> tuple[float, float]:
    """Contiguous joint range around ``seed`` in which the cylinder stays within its stroke."""
    off = K.CYL_BOOM if joint == 3 else K.CYL_STICK
    cyl = m.params.hydraulics.boom if joint == 3 else m.params.hydraulics.stick
    th = np.arange(-math.pi, math.pi, 1e-3)
    y = np.array([cylinder_length(t, m.P, off)[0] for t in th]) - cyl.closed_length
    ok = (y >= 0.0) & (y <= cyl.stroke)
    lo = hi = int(np.searchsorted(th, seed))
    while lo > 0 and ok[lo - 1]:
        lo -= 1
    while hi < len(th) - 1 and ok[hi + 1]:
        hi += 1
    return float(th[lo] + margin), float(th[hi] - margin)


def arm_ik(m, reach: float, height: float, lim4, lim5) -> tuple[float, float] | None:
    """(q4, q5) putting the grapple at (reach, height) on the level rigid base, or None."""
    from scipy.optimize import least_squares

    x0 = m.params.kinematics.x0
    lb, ub = [lim4[0], lim5[0]], [lim4[1], lim5[1]]

    def f(q):
        return m.grapple_point(np.array([0.0, x0, 0.0, q[0], q[1]]))[[2, 0]] - [reach, height]

    for g4 in np.linspace(lb[0], ub[0], 4)[1:-1]:
        for g5 in np.linspace(lb[1], ub[1], 4)[1:-1]:
            r = least_squares(f, [g4, g5], bounds=(lb, ub))
            if np.linalg.norm(r.fun) < 1e-6:
                return float(r.x[0]), float(r.x[1])
    return None


def stage_load_chart(log: Log, cfg: Settings, figdir: Path, scen) -> dict[str, Any]:
    ncell = len(cfg.chart_reach) * len(cfg.chart_height)
    log.stage(f'static and dynamic load charts ({ncell} reach x height cells x {len(MOTIONS)} '
              'motions)')
    m = load_machine(payload=0.0, friction=scen.friction)
    lim4 = joint_range(m, 3, scen.q4)
    lim5 = joint_range(m, 4, scen.q5)
    log.info(f'joint ranges (cylinder strokes, {0.05:g} rad inside the stops): boom '
             f'[{lim4[0]:.2f}, {lim4[1]:.2f}], stick [{lim5[0]:.2f}, {lim5[1]:.2f}] rad')
    poses = []
    n_sims = 0
    for height in cfg.chart_height:
        for reach in cfg.chart_reach:
            sol = arm_ik(m, reach, height, lim4, lim5)
            if sol is None:
                continue
            q4, q5 = sol
            rl = rated_load(m, q4, q5)
            hyd = rl.hydraulic
            hi0 = rl.tipping if math.isfinite(rl.tipping) else 2.0e4
            springs = static_springs_limit(m, q4, q5, hi0, cfg.chart_tol / 4)
            upper = min(springs, hyd)
            dyn = {}
            for mo in MOTIONS:
                prof, t_end = motion_profile(mo[1], mo[2])
                cap, n = dynamic_capacity(m, q4, q5, prof, t_end, upper, cfg.chart_tol)
                n_sims += n
                st = motion_stats(m, q4, q5, 0.5 * cap if cap > 0 else 0.0, prof, t_end)
                dyn[motion_name(mo)] = dict(cap=cap, **st)
            poses.append(dict(q4=q4, q5=q5, reach=rl.reach, height=rl.height,
                              tipping=rl.tipping, hydraulic=hyd, rated=rl.rated,
                              limited_by=rl.limited_by, springs=springs, upper=upper, dyn=dyn))
            log.info(f'reach {reach:3.1f} m height {height:3.1f} m (q4 {q4:+.2f}, q5 {q5:+.2f}): '
                     f'rated {rl.rated:6.0f} kg, static on springs {springs:6.0f} kg, dynamic ' +
                     ', '.join(f'{k} {v["cap"]:.0f}' for k, v in dyn.items()))
    # capacity vs command at the pick-and-place dumping pose
    nomr = run(load_machine(payload=scen.payload, friction=scen.friction), scen.q4, scen.q5,
               scen.profile, scen.duration)
    dq4, dq5 = float(nomr.q[-1, 3]), float(nomr.q[-1, 4])
    rl_d = rated_load(m, dq4, dq5)
    springs_d = static_springs_limit(m, dq4, dq5, rl_d.tipping, cfg.chart_tol / 4)
    upper_d = min(springs_d, rl_d.hydraulic)
    curve = {}
    for name, sign_b, sign_s in (('stick-in', 0.0, -1.0), ('stick-out', 0.0, 1.0),
                                 ('boom-down', -1.0, 0.0), ('boom-up', 1.0, 0.0)):
        pts = []
        for u in cfg.speed_cmds:
            prof, t_end = motion_profile(sign_b * u, sign_s * u)
            cap, n = dynamic_capacity(m, dq4, dq5, prof, t_end, upper_d, cfg.chart_tol)
            n_sims += n
            st = motion_stats(m, dq4, dq5, 0.5 * cap if cap > 0 else 0.0, prof, t_end)
            pts.append(dict(u=u, cap=cap, **st))
        curve[name] = pts
        log.info(f'dump pose {name}: ' + ', '.join(f'u {p["u"]:g}: {p["cap"]:.0f} kg'
                                                   for p in pts))
    out = dict(poses=poses, dump=dict(q4=dq4, q5=dq5, rated=rl_d.rated, tipping=rl_d.tipping,
                                      springs=springs_d, hydraulic=rl_d.hydraulic,
                                      reach=rl_d.reach, height=rl_d.height, curve=curve),
               n_sims=n_sims, reach=cfg.chart_reach, height=cfg.chart_height, lim4=lim4,
               lim5=lim5)
    _plot_load_chart(figdir, out, m)
    log.info('wrote figures/fig14_load_chart.png, figures/fig15_capacity_vs_command.png')
    log.done(f'load charts ({n_sims} bisection simulations)')
    return out


def _plot_load_chart(figdir: Path, out: dict[str, Any], m) -> None:
    plt = _plt()
    poses = out['poses']
    rs = np.array(out['reach'], float)
    hs = np.array(out['height'], float)
    dr = float(np.diff(rs).mean()) if len(rs) > 1 else 1.0
    dh = float(np.diff(hs).mean()) if len(hs) > 1 else 1.0
    r_edges = np.concatenate([rs - dr / 2, [rs[-1] + dr / 2]])
    h_edges = np.concatenate([hs - dh / 2, [hs[-1] + dh / 2]])
    names = list(poses[0]['dyn']) if poses else []

    def grid(values, flags=None):
        z = np.full((len(hs), len(rs)), np.nan)
        f = np.zeros_like(z, dtype=bool)
        for p, v, fl in zip(poses, values, flags or [False] * len(poses), strict=True):
            i = int(np.argmin(np.abs(hs - p['height'])))
            j = int(np.argmin(np.abs(rs - p['reach'])))
            z[i, j] = v
            f[i, j] = fl
        return z, f

    panels = [('ISO 10567 rated load\n(static, rigid level base)',
               grid([p['rated'] for p in poses])),
              ('static tipping load\n(on the suspension, 100 %)',
               grid([p['springs'] for p in poses]))]
    for nm in names:
        panels.append((f'dynamic: {nm}, then stop\n(largest payload without lift-off)',
                       grid([p['dyn'][nm]['cap'] for p in poses],
                            [p['dyn'][nm]['stop'] for p in poses])))
    vmax = max(np.nanmax(z) for _, (z, _) in panels)
    fig, axs = plt.subplots(2, 3, figsize=(16, 10.5), squeeze=False, layout='constrained')
    mesh = None
    for a, (title, (z, f)) in zip(axs.flat, panels, strict=False):
        mesh = a.pcolormesh(r_edges, h_edges, z / 1e3, cmap='viridis', vmin=0, vmax=vmax / 1e3,
                            edgecolors='k', linewidth=0.4)
        for i in range(len(hs)):
            for j in range(len(rs)):
                if np.isfinite(z[i, j]):
                    a.text(rs[j], hs[i], f'{z[i, j] / 1e3:.1f}{"*" if f[i, j] else ""}',
                           ha='center', va='center', fontsize=9,
                           color='w' if z[i, j] < 0.6 * vmax else 'k')
        a.set(title=title, xlabel='grapple reach forward of G (m)',
              ylabel='grapple height above ground (m)')
        a.set_xticks(rs)
        a.set_yticks(hs)
        a.grid(False)
        fig.colorbar(mesh, ax=a, shrink=0.9).set_label('payload (t)')
    # last panel: worst dynamic capacity relative to the ISO rated load
    a = axs.flat[len(panels)] if len(panels) < axs.size else None
    if a is not None and names:
        worst = [min(p['dyn'][n]['cap'] for n in names) / p['rated'] for p in poses]
        z, _ = grid(worst)
        mesh2 = a.pcolormesh(r_edges, h_edges, 100 * z, cmap='RdYlGn', vmin=0, vmax=200,
                             edgecolors='k', linewidth=0.4)
        for i in range(len(hs)):
            for j in range(len(rs)):
                if np.isfinite(z[i, j]):
                    a.text(rs[j], hs[i], f'{100 * z[i, j]:.0f}%', ha='center', va='center',
                           fontsize=9)
        a.set(title='worst dynamic / ISO rated load\n(< 100 %: the rated load lifts an edge)',
              xlabel='grapple reach forward of G (m)',
              ylabel='grapple height above ground (m)')
        a.set_xticks(rs)
        a.set_yticks(hs)
        a.grid(False)
        fig.colorbar(mesh2, ax=a, shrink=0.9).set_label('%')
    for a in list(axs.flat)[len(panels) + 1:]:
        a.axis('off')
    fig.suptitle('static vs dynamic load chart, numbers in t (* = a cylinder reached its end '
                 'stop during the motion; blank = out of reach)', fontsize=12)
    fig.savefig(figdir / 'fig14_load_chart.png')
    plt.close(fig)

    d = out['dump']
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.2))
    for name, pts in d['curve'].items():
        u = [p['u'] for p in pts]
        ax[0].plot(u, [p['cap'] / 1e3 for p in pts], 'o-', label=name)
        ax[1].plot([p['v_grapple'] for p in pts], [p['cap'] / 1e3 for p in pts], 'o-',
                   label=name)
    for a in ax:
        a.axhline(d['rated'] / 1e3, color='k', ls='--', lw=1, label='ISO rated (static)')
        a.axhline(d['springs'] / 1e3, color='0.5', ls=':', lw=1.2,
                  label='static tipping on the suspension')
        a.set_ylabel('largest payload without lift-off (t)')
        a.set_ylim(0, None)
    ax[0].set(xlabel='spool command (-)', title=f'capacity vs command at the dumping pose '
              f'(q4 {d["q4"]:.2f}, q5 {d["q5"]:.2f} rad)')
    ax[1].set(xlabel='peak grapple speed (m/s)', title=f'the same vs grapple speed (reach '
              f'{d["reach"]:.1f} m, height {d["height"]:.1f} m)')
    ax[0].legend(loc='lower left')
    fig.tight_layout()
    fig.savefig(figdir / 'fig15_capacity_vs_command.png')
    plt.close(fig)


# ---------------------------------------------------------------------------------------------
# claims and markdown
# ---------------------------------------------------------------------------------------------
def build_claims(modes, runs, sens, integ) -> list[tuple[str, str, str, str, str]]:
    nom = runs['lugre_vw']['s']
    e17 = runs['lugre_eq17']['s']
    ns = runs['no_skid']['s']
    rows = []
    # 1 natural frequency
    m0 = modes[0.0]
    m5 = modes[max(modes)]
    ok = abs(m0['f'] - SEED_FREQ_HZ) < 0.1 and abs(m0['zeta'] - SEED_ZETA) < 0.03
    rows.append((
        'Vertical natural frequency ≈ 3.5 Hz, damping ratio ≈ 0.47 (§3)',
        f'{m0["f"]:.2f} Hz, ζ {m0["zeta"]:.3f} without payload ({m0["mass"]:.0f} kg); '
        f'{m5["f"]:.2f} Hz, ζ {m5["zeta"]:.3f} with {max(modes):.0f} kg',
        'holds (unloaded)' if ok else 'differs',
        f'Linearised full model (oil columns included), arm tucked. The rigid-body estimate '
        f'√(2k/m)/2π is {m0["f_rigid"]:.2f} Hz / ζ {m0["zeta_rigid"]:.3f} unloaded and '
        f'{m5["f_rigid"]:.2f} Hz / ζ {m5["zeta_rigid"]:.3f} with the payload: the seed\'s '
        'numbers are those of the machine without payload; with it the oil columns partly '
        'decouple the load, so the mode drops less than the rigid estimate.'))
    # 2 rear lifts and returns
    ok = (nom['lift_edge'] == 'rear' and nom['status'] == 'ok' and nom['down_at_end'])
    rows.append((
        'The rear edge A lifts for a period of time and returns without overturning (Fig. 8)',
        f'A lifts at {nom["t_first_lift"]:.2f} s, max {mm(nom["max_lift_rear"])}, for '
        f'{nom["lift_duration"]:.2f} s; status {nom["status"]}',
        'holds' if ok else 'does not hold',
        'By construction of the command profile (the seed does not give it; stage 2 shows '
        'which levels lift and which overturn). The lift height and duration depend on it.'))
    # 3 front does not lift
    ok = nom['max_lift_front'] < 0.0
    rows.append((
        'The front edge B does not lift (Fig. 8)',
        f'B stays ≥ {mm(-nom["max_lift_front"])} below the undeformed spring line',
        'holds' if ok else 'does not hold', 'The load moves forward, B is the loaded edge.'))
    # 4 skid ~75 mm
    rel = abs(abs(nom['skid']) - SEED_SKID_MM / 1e3) / (SEED_SKID_MM / 1e3)
    ok = rel < 0.25
    rows.append((
        'The whole task moved the base ≈ 75 mm (Fig. 9)',
        f'{mm(nom["skid"])} (q1, at G); B: {mm(nom["skid_b"])}; path ∑ abs(Δq1) '
        f'{mm(nom["skid_path"])}',
        ('holds in magnitude' if ok else 'differs') + f' ({100 * rel:.0f} % off)',
        'Negative = backward (q1 points forward, z0 of Table I). The seed gives no direction in '
        'its text. Backward is what momentum requires here: the arm and load accelerate '
        'forward when the motion starts, the ground can supply at most μ_s F^n '
        f'(≈ {runs["lugre_vw"]["mu"][0]:g} × the weight) forward, and the rest of the reaction '
        'pushes the base back. The magnitude depends on the unknown command profile.'))
    # 5 skid occasions
    fs, fd = nom['skid_frac_start'], nom['skid_frac_down']
    if fs + fd > 0.8 and fs > 0.1 and fd > 0.1:
        verdict = 'holds'
    elif fs + fd > 0.8:
        verdict = 'partly'
    else:
        verdict = 'does not hold'
    rows.append((
        'The base skids mainly when the arm starts and when it rocks back onto A (Fig. 9)',
        f'{100 * fs:.0f} % of the skid path in the 1.5 s after the arm starts, '
        f'{100 * fd:.0f} % around the set-down on A',
        verdict,
        'The start of the motion dominates; the set-down on A moves the base by only a '
        'fraction of a millimetre here, because our rear edge lifts only '
        f'{mm(nom["max_lift_rear"], 0)} and lands on a damped suspension that carries little '
        'friction force while unloaded.' if verdict != 'holds' else
        'Both occasions are visible in Fig. 9.'))
    # 6 no-skid underestimates stability
    worse_ns = ns['max_lift_rear'] > nom['max_lift_rear']
    worse_ns17 = ns['max_lift_rear'] > e17['max_lift_rear']
    verdict = ('holds' if worse_ns and worse_ns17 else
               'does not hold' if not worse_ns and not worse_ns17 else 'depends on eq. 17')
    rows.append((
        'The simplified no-skid model underestimates the stability (Fig. 11)',
        f'max rear lift: no-skid {mm(ns["max_lift_rear"])}, LuGre {mm(nom["max_lift_rear"])} '
        f'(virtual work) / {mm(e17["max_lift_rear"])} (eq. 17); min pitch '
        f'{1e3 * ns["min_pitch"]:.1f} / {1e3 * nom["min_pitch"]:.1f} / '
        f'{1e3 * e17["min_pitch"]:.1f} mrad',
        verdict,
        'Here the no-skid model lifts the rear edge *less* than the LuGre model, i.e. it '
        'overestimates the stability. In the no-skid model the horizontal ground reaction is '
        'a constraint on q1 (at the pivot height, no pitch moment); with LuGre the friction '
        'acts at the tyre patches on the ground, ~1 m below the pivot, and its moment about G '
        'rocks the base (eq. 17 has the same lever arms and lifts about as much). '
        'The seed\'s no-skid result comes from its ref. 2 model, whose ground reaction we can '
        'only reconstruct.' if verdict != 'holds' else
        'The no-skid model lifts more: it predicts less stability than LuGre.'))
    # 7 friction: first helps, then hurts
    vw = [s for s in sens['mu'] if s['ground'] == 'virtual_work' and s['status'] == 'ok']
    vw.sort(key=lambda s: s['x'])
    lifts = np.array([s['max_lift_rear'] for s in vw])
    mus = np.array([s['x'] for s in vw])
    hi_s = runs['high_virtual_work']['s']
    me_s = runs['medium_virtual_work']['s']
    lo_s = runs['low_virtual_work']['s']
    if len(lifts) >= 3:
        imin = int(np.argmin(lifts))
        reversal = 0 < imin and lifts[0] > lifts[imin] + 1e-3
    else:
        imin, reversal = 0, False
    rows.append((
        'Reducing friction improves stability up to a limit, below which the machine skids '
        'and becomes less stable (Fig. 12)',
        f'max rear lift high {mm(hi_s["max_lift_rear"])}, medium (= nominal) '
        f'{mm(me_s["max_lift_rear"])}, low {mm(lo_s["max_lift_rear"])}; skid '
        f'{mm(hi_s["skid"])} / {mm(me_s["skid"])} / {mm(lo_s["skid"])}; sweep '
        f'μ_s {mus.min():g}-{mus.max():g}: lift from {mm(lifts[-1])} to {mm(lifts[0])}'
        if len(lifts) else 'sweep not run',
        'holds' if reversal else 'partly: no reversal',
        (f'Lower friction lowers the lift-off down to μ_s = {mus[imin]:g}, below it the lift '
         'grows again.') if reversal else
        ('Lower friction lets the base slide back instead of transmitting the arm\'s '
         'horizontal reaction, and the lift keeps falling down to the lowest friction tried '
         f'(μ_s = {mus.min():g}); no limit below which it gets worse appears for this '
         'profile, although the skid grows to '
         f'{mm(min(s["skid"] for s in vw), 0)}. Between high and nominal the lift barely '
         f'changes ({mm(hi_s["max_lift_rear"])} vs {mm(me_s["max_lift_rear"])}).'
         if len(lifts) else '')))
    # 8 ~9 s slide
    rows.append((
        'At t ≈ 9 s the low-friction machine starts to slide significantly (Fig. 12)',
        f'low friction: fastest skid at {lo_s["t_max_skid_speed"]:.2f} s '
        f'({lo_s["max_skid_speed"] * 1e3:.0f} mm/s); skid after the valves close '
        f'{mm(lo_s["skid_after_stop"])}',
        'not reproduced',
        'The timing belongs to the seed\'s (unknown) command profile, which evidently lasts '
        'beyond 9 s; our valves close at '
        f'{command_end(load_scenario(SCENARIO).profile):.1f} s and the low-friction base '
        'slides while the arm accelerates, not late in the task.'))
    # 9 eq17 vs virtual work (design question)
    rows.append((
        '(design) eq. 17 as printed vs the virtual-work ground forces',
        f'max rear lift {mm(e17["max_lift_rear"])} vs {mm(nom["max_lift_rear"])}, lifted '
        f'{e17["lift_duration"]:.2f} vs {nom["lift_duration"]:.2f} s, first lift '
        f'{e17["t_first_lift"]:.3f} vs {nom["t_first_lift"]:.3f} s, skid {mm(e17["skid"])} vs '
        f'{mm(nom["skid"])}, min pitch {1e3 * e17["min_pitch"]:.1f} vs '
        f'{1e3 * nom["min_pitch"]:.1f} mrad',
        'agree closely' if abs(e17['max_lift_rear'] / nom['max_lift_rear'] - 1.0) < 0.1
        else 'differ',
        'eq. 17 takes the edge heights q2 -/+ b sin q3 as the friction lever arms about G; '
        'the default virtual-work forces act at the tyre patches, lever x0 cos q3 +/- b sin q3: '
        'nearly the same moment, so the two agree closely; the difference is that eq. 17 pairs '
        'its lever with the edge\'s slip velocity (eq. 13), which is not power-consistent. '
        'Friction at the spring tops instead (ground model virtual_work_edge) about halves '
        'the lift: the friction moment about G is what rocks the base.'))
    if integ is not None:
        rows.append((
            '(numerics) fast fixed-step integrator vs the Radau reference',
            f'normal forces within {100 * integ["dfn"]:.2f} % of the static wheel load, '
            f'first lift-off {1e3 * integ["dlift"]:.0f} ms apart, pitch within '
            f'{1e6 * integ["dq3"]:.1f} µrad, skid within {mm(integ["dq1"], 2)}',
            'consistent', 'Radau rtol 1e-8 (see docs/model.md).'))
    return rows


def write_markdown(out: Path, cfg: Settings, info, modes, sweep, runs, integ, figs, sens,
                   chart, claims) -> Path:
    L: list[str] = []
    w = L.append
    w('# Validation report: the seed\'s results in this model, and past them')
    w('')
    w(f'Generated by `{info["command"]}` on {info["date"]} (git {info["rev"]}, '
      f'{cfg.name} run, {info["runtime"]:.0f} s on this machine). Every number below comes '
      'from that run; do not edit by hand, re-run the command.')
    w('')
    w('Seed: Abo-Shanab & Sepehri, *Dynamic modeling of tip-over stability of mobile '
      'manipulators considering the friction effects*, Robotica 2004. Model: '
      '`tipover_monitor/model/` (see `docs/model.md`), default ground model `virtual_work`, '
      'fast integrator at 1 ms.')
    w('')
    w('## The pick-and-place task')
    w('')
    sc = info['scenario']
    w(f'Scenario file `config/scenarios/{SCENARIO}.yaml` (the same file the simulator and the '
      f'demo play): start pose q4 = {sc.q4:g}, q5 = {sc.q5:g} rad (grapple close to the '
      f'base), payload {sc.payload:.0f} kg, friction `{sc.friction}`, one segment from '
      f'{sweep["t0"]:g} s to {sweep["t1"]:g} s with boom {sweep["boom"]:+g} (down) and stick '
      f'{sweep["stick"]:+g} (out), {sweep["ramp"]:g} s ramps in and out, {sc.duration:g} s '
      'simulated. The seed gives no command profile, only "starts from a position close to '
      'the base carrying a 5000 kg load ... extends the end-effector to a possible dumping '
      'position far from the base" and a rear edge that lifts for a while and returns. The '
      'profile was chosen from this sweep of command level and duration (same ramps), as the '
      'one whose rear edge lifts and sets down again without overturning and that ends far '
      'from the base, with a lift of the order the seed\'s Fig. 8 suggests (tens of mm, '
      'under a second) rather than a near-overturn:')
    w('')
    w('| boom | stick | until | outcome | max rear lift | lifted for | skid | end pose q4, q5 |')
    w('|---|---|---|---|---|---|---|---|')
    for s in sweep['rows']:
        tag = ' **(scenario file)**' if s['chosen'] else ''
        w(f'| {s["boom"]:+.2f} | {s["stick"]:+.2f} | {s["t1"]:.1f} s | {s["outcome"]}{tag} | '
          f'{mm(s["max_lift_rear"]) if s["status"] == "ok" else "—"} | '
          f'{s["lift_duration"]:.2f} s | {mm(s["skid"])} | '
          f'{s["q4_end"]:.2f}, {s["q5_end"]:.2f} |')
    w('')
    ret = [r_ for r_ in sweep['rows'] if r_['outcome'] == 'rear lifts and sets down']
    w(f'{len(ret)} of {len(sweep["rows"])} candidates lift the rear edge and set it down; '
      f'{sum(r_["outcome"] == "overturns" for r_ in sweep["rows"])} overturn. The command level '
      'mainly sets the skid (the arm\'s horizontal acceleration at the start), the duration '
      'sets how far out the arm ends and so the lift.')
    w('')
    dump = chart['dump']
    w(f'At the dumping pose (q4 {dump["q4"]:.2f}, q5 {dump["q5"]:.2f} rad, reach '
      f'{dump["reach"]:.1f} m) the ISO 10567 rated load is {dump["rated"]:.0f} kg and the static '
      f'tipping load {dump["tipping"]:.0f} kg (rigid level base), {dump["springs"]:.0f} kg on '
      f'the suspension: the seed\'s {sc.payload:.0f} kg is above the rated load there, which is '
      'why the rear edge lifts at all.')
    w('')
    w('## Claims of the seed against this model')
    w('')
    w('| # | seed claim | this model | verdict | note |')
    w('|---|---|---|---|---|')
    for i, (c, v, verdict, note) in enumerate(((r[0], r[1], r[2], r[3]) for r in claims), 1):
        cells = [x.replace('|', '\\|') for x in (c, v, verdict, note)]
        w(f'| {i} | {cells[0]} | {cells[1]} | **{cells[2]}** | {cells[3]} |')
    w('')
    w('### Pick-and-place in each ground model and friction set')
    w('')
    w('| run | ground model | μ_s / μ_c | status | first lift | max rear lift | lifted for '
      '| max front lift | skid q1 | skid B | min pitch | max abs(F^f) |')
    w('|---|---|---|---|---|---|---|---|---|---|---|---|')
    for key, rr in runs.items():
        s = rr['s']
        w(f'| {key} | {rr["ground"]} | {rr["mu"][0]:g} / {rr["mu"][1]:g} | {s["status"]} | '
          f'{fmt(s["t_first_lift"], 3, "s")} | {mm(s["max_lift_rear"])} | '
          f'{s["lift_duration"]:.2f} s | {mm(s["max_lift_front"])} | {mm(s["skid"])} | '
          f'{mm(s["skid_b"])} | {1e3 * s["min_pitch"]:.1f} mrad | '
          f'{s["max_abs_ff"] / 1e3:.1f} kN |')
    w('')
    w('"medium" is the nominal set: the seed\'s Fig. 12 caption prints μ_s = 0.005 with '
      'μ_d = 0.03 (μ_s < μ_c, which no Stribeck curve allows), a typo for the 0.05 of §3. '
      'Negative lift = the edge is still below the undeformed spring line (in contact); '
      'negative skid = backward; pitch < 0 = nose (B) down.')
    w('')
    w('## Figures in the spirit of the seed\'s Figs. 6-12')
    w('')
    captions = {
        'fig06_arm_motion.png': 'Fig. 6: arm joints, the valve commands of the scenario file, '
                                'and the arm poses along the task.',
        'fig07_base_motion.png': 'Fig. 7: skid, heave and pitch of the base about the pivot G.',
        'fig08_edges.png': 'Fig. 8: heights of the front (B) and rear (A) edges against the '
                           'undeformed spring line (dotted); above it the tyre is off the '
                           'ground.',
        'fig09_skid_B_rotation.png': 'Fig. 9: skid of the front edge B and the base rotation.',
        'fig10_friction_forces.png': 'Fig. 10: LuGre friction forces (top) and normal forces '
                                     '(bottom) at both wheels; the rear friction vanishes '
                                     'while A is off the ground.',
        'fig11_lugre_vs_noskid.png': 'Fig. 11: LuGre (both ground-force variants) vs the '
                                     'no-skid model.',
        'fig12_friction_sweep.png': 'Fig. 12: friction sweep, high / medium (= nominal) / low.',
    }
    for f in figs:
        w(f'![{captions.get(f, f)}](figures/{f})')
        w('')
        w(f'*{captions.get(f, f)}*')
        w('')
    w('## Beyond the seed: sensitivity of the lift-off')
    w('')
    w('The pick-and-place profile with one parameter changed at a time (the others nominal, '
      f'{sc.payload:.0f} kg, virtual-work ground forces unless stated). Friction: μ_c = '
      f'{MU_RATIO} μ_s, as in the nominal and low sets. Stiffness: both wheels, damping '
      'unchanged.')
    w('')
    w('![sensitivity](figures/fig13_sensitivity.png)')
    w('')
    w('| parameter | value | status | first lift | max rear lift | lifted for | skid | min '
      'margin |')
    w('|---|---|---|---|---|---|---|---|')
    for kind, label, f in (('payload', 'payload', lambda x: f'{x:.0f} kg'),
                           ('mu', 'μ_s', lambda x: f'{x:g}'),
                           ('k', 'k factor', lambda x: f'x {x:g}')):
        for s in sens[kind]:
            lab = label + (f' ({s["ground"]})' if kind == 'mu' else '')
            extra = (f' ({s["f0"]:.2f} Hz unloaded)' if kind == 'k' else '')
            w(f'| {lab} | {f(s["x"])}{extra} | {s["status"]} | {fmt(s["t_first_lift"], 2, "s")} '
              f'| {mm(s["max_lift_rear"])} | {fmt(s["lift_duration"], 2, "s")} | '
              f'{mm(s["skid"])} | {fmt(s["min_margin"], 3)} |')
    w('')
    pl = [s for s in sens['payload'] if s['status'] == 'ok']
    nolift = [s['x'] for s in pl if not math.isfinite(s['t_first_lift'])]
    over = [s['x'] for s in sens['payload'] if s['status'] != 'ok']
    w('Payload: ' + (f'no lift-off up to {max(nolift):.0f} kg; ' if nolift else '') +
      (f'overturns from {min(over):.0f} kg.' if over else 'no overturn in the range tried.'))
    w('')
    w('## Beyond the seed: static vs dynamic load chart')
    w('')
    w(f'Static: ISO 10567 rated load = min({100 * TIPPING_FRACTION:.0f} % of the static tipping '
      f'load, {100 * HYDRAULIC_FRACTION:.0f} % of the hydraulic holding capacity), rigid level '
      'base (`load_chart.rated_load`); also the 100 % static tipping load on the compliant '
      'suspension (largest payload for which `rest_state` stands). Dynamic: the largest '
      'payload for which neither edge lifts off while the arm makes a motion of fixed spool '
      f'command from the pose — ramp in over {MOTION_RAMP:g} s, hold, ramp out over '
      f'{MOTION_RAMP:g} s ({MOTION_HOLD:g} s in all), i.e. a spool stop — and '
      f'{MOTION_AFTER:g} s after it; found by bisection on the payload (tolerance '
      f'{cfg.chart_tol:g} kg) between 0 and min(static tipping on the suspension, hydraulic '
      'capacity). Nominal friction, no payload swing (the load is rigid at the grapple). The '
      'dynamic numbers are 100 % values (no ISO safety factor): compare them with the '
      'static tipping load to see what the motion costs, and with the rated load to see '
      'whether the ISO 75 % factor covers it.')
    w('')
    w('![load chart](figures/fig14_load_chart.png)')
    w('')
    names = list(chart['poses'][0]['dyn'])
    w('| q4, q5 (rad) | reach, height (m) | rated (ISO) | static tipping rigid / suspension '
      '| ' + ' | '.join(f'dynamic {n}' for n in names) + ' |')
    w('|---|---|---|---|' + '---|' * len(names))
    for p in chart['poses']:
        cells = []
        for n in names:
            d = p['dyn'][n]
            frac = d['cap'] / p['springs'] if p['springs'] > 0 else math.nan
            cells.append(f'{d["cap"]:.0f} kg ({100 * frac:.0f} %){" *" if d["stop"] else ""}')
        hyd = ' (hydraulic)' if p['limited_by'] == 'hydraulic' else ''
        w(f'| {p["q4"]:.2f}, {p["q5"]:.2f} | {p["reach"]:.1f}, {p["height"]:.1f} | '
          f'{p["rated"]:.0f} kg{hyd} | {p["tipping"]:.0f} / {p["springs"]:.0f} kg | ' +
          ' | '.join(cells) + ' |')
    w('')
    w('Percentages: dynamic capacity / static tipping load on the suspension. * = a cylinder '
      'reached its end stop during the motion (a harder stop than the spool\'s).')
    w('')
    allr = []
    for n in names:
        fr = [p['dyn'][n]['cap'] / p['springs'] for p in chart['poses'] if p['springs'] > 0]
        rr = [p['dyn'][n]['cap'] / p['rated'] for p in chart['poses'] if p['rated'] > 0]
        sp = [p['dyn'][n]['v_grapple'] for p in chart['poses']]
        allr.append((n, min(fr), float(np.median(fr)), max(fr), min(rr), float(np.median(sp))))
    w('| motion | dynamic / static tipping (min, median, max) | dynamic / ISO rated (min) | '
      'median peak grapple speed |')
    w('|---|---|---|---|')
    for n, a, b, c, d, v in allr:
        w(f'| {n} | {100 * a:.0f} %, {100 * b:.0f} %, {100 * c:.0f} % | {100 * d:.0f} % | '
          f'{v:.2f} m/s |')
    w('')
    w(f'Capacity against the spool command at the pick-and-place dumping pose (reach '
      f'{dump["reach"]:.1f} m):')
    w('')
    w('![capacity vs command](figures/fig15_capacity_vs_command.png)')
    w('')
    w('| motion | ' + ' | '.join(f'u = {p["u"]:g}' for p in dump['curve']['stick-out']) + ' |')
    w('|---|' + '---|' * len(dump['curve']['stick-out']))
    for name, pts in dump['curve'].items():
        w(f'| {name} | ' + ' | '.join(f'{p["cap"]:.0f} kg ({p["v_grapple"]:.2f} m/s)'
                                      f'{" *" if p["stop"] else ""}' for p in pts) + ' |')
    w('')
    w(f'Static references at that pose: rated {dump["rated"]:.0f} kg, static tipping '
      f'{dump["tipping"]:.0f} kg (rigid) / {dump["springs"]:.0f} kg (suspension), hydraulic '
      f'{dump["hydraulic"]:.0f} kg. Speeds in brackets: peak grapple speed of that motion at '
      'half the found capacity.')
    w('')
    w('## Model issues seen while building this report')
    w('')
    for issue in info['issues']:
        w(f'* {issue}')
    w('')
    w('## Regenerate')
    w('')
    w('```')
    w('python -m tipover_monitor.report.validation --out docs      # full, this file')
    w('python -m tipover_monitor.report.validation --out /tmp/x --quick   # tiny grids, '
      'no reference integrator (the test)')
    w('```')
    w('')
    w('Stage times: ' + ', '.join(f'{k} {v:.1f} s' for k, v in info['stage_times'].items())
      + '.')
    w('')
    path = out / 'validation.md'
    path.write_text('\n'.join(L), encoding='utf-8')
    return path


def model_issues(runs, sens, chart) -> list[str]:
    nom = runs['lugre_vw']['s']
    e17 = runs['lugre_eq17']['s']
    ratio = e17['max_lift_rear'] / nom['max_lift_rear'] if nom['max_lift_rear'] > 0 else math.nan
    out = [
        'Friction line of action (fixed after the first version of this report). The first '
        'default applied the tyre friction at the edge points A and B (the spring tops, on the '
        'line through the pivot G, ≈ x0 = 1 m above the ground): almost no moment about G, and '
        'half the rear lift of eq. 17. The default `virtual_work` now puts the contact at the '
        'tyre patch x0 below each edge and uses that point\'s velocity as the LuGre slip '
        'velocity: ground lever and power consistency together. It and eq. 17 now differ by '
        f'{ratio:.2f}x in rear lift ({mm(e17["max_lift_rear"])} vs '
        f'{mm(nom["max_lift_rear"])}); the old variant remains as `virtual_work_edge`.',
        'The no-skid model reports its horizontal constraint force in the friction slots but '
        'applies it along q1 (at the pivot height): it carries no pitch moment, so the '
        'LuGre-vs-no-skid comparison mixes "can it slide" with "where does the horizontal '
        'force act".',
    ]
    cur = chart['dump']['curve']
    if 'stick-in' in cur and 'stick-out' in cur:
        si, so = cur['stick-in'][0], cur['stick-out'][0]
        out.append(
            f'Overrunning stick-in. At the dumping pose with spool command {si["u"]:g} the stick '
            f'runs in at {si["qd5"]:.2f} rad/s against {so["qd5"]:.2f} rad/s out for the same '
            'command: gravity drives it, the meter-out orifice (rod side, at load pressure) '
            'sets the speed, not the pump. The head chamber then falls to '
            f'{si["p_min"] / 1e6:.2f} MPa (lowest chamber pressure of that run), below the '
            'tank pressure; the make-up valve and, at -0.09 MPa gauge, the cavitation floor '
            '(added after the first version of this report) hold it there. '
            'That is why stick-in has the lowest dynamic capacity at small '
            'commands in Fig. 15. A stick regeneration / load-holding valve, as real machines '
            'have, would slow it (not modelled).')
    return out


# ---------------------------------------------------------------------------------------------
def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog='validation_report', description=__doc__.split('\n')[0])
    ap.add_argument('--out', default='docs', help='output directory (validation.md, figures/)')
    ap.add_argument('--quick', action='store_true', help='tiny grids, no reference integrator')
    args = ap.parse_args(argv)
    cfg = QUICK if args.quick else FULL
    out = Path(args.out)
    figdir = out / 'figures'
    figdir.mkdir(parents=True, exist_ok=True)
    log = Log()
    times: dict[str, float] = {}
    print(f'validation report ({cfg.name}) -> {out}/validation.md', flush=True)

    def timed(key, fn, *a):
        t = time.perf_counter()
        res = fn(*a)
        times[key] = time.perf_counter() - t
        return res

    scen = load_scenario(SCENARIO)
    modes = timed('modes', stage_modes, log, scen)
    sweep = timed('profile sweep', stage_profile_sweep, log, cfg, scen)
    runs = timed('pick-and-place', stage_pick_and_place, log, scen)
    integ = timed('integrators', stage_integrators, log, cfg, scen, runs)
    figs = timed('figures', stage_figures, log, figdir, scen, runs)
    sens = timed('sensitivity', stage_sensitivity, log, cfg, figdir, scen)
    chart = timed('load charts', stage_load_chart, log, cfg, figdir, scen)
    log.stage('claims table and markdown')
    claims = build_claims(modes, runs, sens, integ)
    cmd = 'python -m tipover_monitor.report.validation --out docs' + (' --quick' if args.quick
                                                                       else '')
    info = dict(command=cmd, date=_dt.datetime.now(_dt.UTC).strftime('%Y-%m-%d %H:%M UTC'),
                rev=git_rev(), runtime=log.elapsed, scenario=scen, stage_times=times,
                issues=model_issues(runs, sens, chart))
    path = write_markdown(out, cfg, info, modes, sweep, runs, integ, figs, sens, chart, claims)
    for c in claims:
        log.info(f'{c[2]:>20s}: {c[0][:70]}')
    log.done(f'wrote {path} ({len(claims)} claims)')
    print(f'validation report done in {log.elapsed:.1f} s', flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
