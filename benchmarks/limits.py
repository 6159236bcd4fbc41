# SPDX-License-Identifier: Apache-2.0
"""The command limits in the closed loop (issue 12): ``python benchmarks/limits.py``.

For each scenario, the ROS-free closed-loop harness (``tipover_monitor/harness``) runs it
without and with the limiter, and prints per run: max rear / front edge lift (truth, above the
undeformed spring line), upright, motion delivered (share of the operator's valve opening that
reached the plant), first lift-off, first WARNING, lead, the rear normal force's oscillation
amplitude about its 1 s moving average from the limited run's first intervention on (the same
window for both runs; up to an overturn), and the predictor cycle's compute time (p50 / p99 /
max of the thread's CPU time, the limit search included: what one core spends, whatever
else this shared machine runs) and the run's speed (simulated s per wall s).

Then the cost of one predictor cycle with the limit search alone: states recorded from the
aggressive run with the limiter, ``compute()`` timed on them with the ensemble on and off.

With ``--bounds``, what any limiter could deliver on each scenario
(``tipover_monitor/harness/delivery_bound.py``: the largest uniform share of the operator's
command, and the best single cut by an oracle that knows the future), against issue 12's
5 mm lift bound and against the limiter's own admissibility (margin >= ``safe_margin``, on the
scenario's payload and on the ensemble's heavier one), beside the limiter's motion delivered.

No assertions: it measures and prints. ``--json PATH`` also writes every number; ``--no-pin``
does not pin the process to one CPU (by default it runs on the last CPU it may use).
"""

from __future__ import annotations

import argparse
import json
import math
import os
from pathlib import Path
import time
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DEFAULT = ['aggressive', 'pick_and_place', *sorted(
    str(p) for p in (ROOT / 'test' / 'filter' / 'scenarios').glob('*.yaml'))]


def _fmt(v: float | None, fmt: str, width: int) -> str:
    if v is None or not math.isfinite(v):
        return '-'.rjust(width)
    return format(v, fmt).rjust(width)


def run_pair(scen: str) -> dict[str, Any]:
    from tipover_monitor.harness.loop import run_closed_loop

    free = run_closed_loop(scen, limiter=False)
    lim = run_closed_loop(scen, limiter=True)
    t_cut = lim.first_intervention()
    t_from = t_cut if math.isfinite(t_cut) else lim.t_start
    out: dict[str, Any] = {}
    for name, r in (('off', free), ('on', lim)):
        row = r.summary()
        sim = float(r.t[-1]) if r.t.size else 0.0
        row.update({
            'min_true_margin': r.min_margin,
            'fn_oscillation_kN': r.fn_oscillation(t_from) / 1e3,
            'compute_p50_ms': float(np.percentile(r.compute_cpu_s, 50)) * 1e3,
            'compute_p99_ms': r.compute_p99(cpu=True) * 1e3,
            'compute_max_ms': float(r.compute_cpu_s.max()) * 1e3,
            'compute_wall_p99_ms': r.compute_p99() * 1e3,
            'cycles': int(r.compute_s.size), 'real_time_factor': sim / r.wall_s})
        out[name] = row
    out['window_from_s'] = t_from - lim.t_start
    return out


def print_rows(scen: str, res: dict[str, Any]) -> None:
    for name in ('off', 'on'):
        r = res[name]
        md = r['motion_delivered']
        print(f'{Path(scen).stem[:22]:22s} {name:>3s} '
              f'{_fmt(r["max_rear_lift_mm"], ".1f", 8)} {_fmt(r["max_front_lift_mm"], ".1f", 8)}'
              f' {"yes" if r["upright"] else "NO":>4s} '
              f'{_fmt(None if md is None else 100 * md, ".0f", 5)} % '
              f'{_fmt(r["first_lift_s"], ".2f", 6)} {_fmt(r["first_warning_s"], ".2f", 6)} '
              f'{_fmt(r["warning_lead_s"], ".2f", 6)} {_fmt(r["min_true_margin"], ".2f", 6)} '
              f'{_fmt(r["fn_oscillation_kN"], ".1f", 6)} '
              f'{_fmt(r["compute_p50_ms"], ".1f", 6)} {_fmt(r["compute_p99_ms"], ".1f", 6)} '
              f'{_fmt(r["compute_max_ms"], ".1f", 6)} {_fmt(r["real_time_factor"], ".1f", 5)}')


def cycle_cost(n_states: int) -> dict[str, Any]:
    """compute() on states of the aggressive run with the limiter, ensemble on and off."""
    from dataclasses import replace

    from tipover_monitor.harness.loop import ClosedLoop
    from tipover_monitor.monitor.outcomes import RolloutJob
    from tipover_monitor.monitor.predictor_cycle import compute

    loop = ClosedLoop('aggressive', limiter=True)
    jobs: list[Any] = []
    plan = loop.cycle.plan

    def keep(now: float) -> Any:
        job = plan(now)
        if isinstance(job, RolloutJob):
            jobs.append(job)
        return job

    loop.cycle.plan = keep  # type: ignore[method-assign]
    loop.run()
    jobs = [j for j in jobs if np.any(np.abs(j.u) > 1e-3)][:n_states]
    out: dict[str, Any] = {'states': len(jobs)}
    cfg0 = loop.pcfg
    for name, spread, spread_min in (('ensemble', cfg0.limit_search.payload_spread,
                                      cfg0.limit_search.payload_spread_min),
                                     ('model alone', 0.0, 0.0)):
        cfg = replace(cfg0, limit_search=replace(cfg0.limit_search, payload_spread=spread,
                                                 payload_spread_min=spread_min))
        times, cpu, searched = [], [], 0
        preds: dict[tuple[float, float], Any] = {}
        for job in jobs:
            key = (job.model_payload, job.model_slope)
            if key not in preds:
                preds[key] = loop.cycle._make(*key)
            pred = preds[key]
            compute(pred, job, cfg)           # warm (ensemble models built)
            t0, c0 = time.perf_counter(), time.thread_time()
            o = compute(pred, job, cfg)
            times.append(time.perf_counter() - t0)
            cpu.append(time.thread_time() - c0)
            searched += bool(o.what_ifs)
        a, c = np.array(times) * 1e3, np.array(cpu) * 1e3
        out[name] = {'p50_ms': float(np.percentile(c, 50)), 'p99_ms': float(np.percentile(c, 99)),
                     'max_ms': float(c.max()), 'wall_p99_ms': float(np.percentile(a, 99)),
                     'searched': searched}
    return out


def bounds(scen: str, delivered: float | None) -> dict[str, Any]:
    """The delivery references of one scenario (module docstring) and the limiter's figure."""
    from tipover_monitor.harness.delivery_bound import Criterion, delivery_bound
    from tipover_monitor.model.scenario import load_scenario
    from tipover_monitor.monitor.limit_search import LimitSearchConfig

    cfg = LimitSearchConfig()
    sc = load_scenario(scen)
    pay = float(sc.payload or 0.0)
    heavy = math.ceil(max(pay * (1 + cfg.payload_spread), pay + cfg.payload_spread_min)
                      / cfg.payload_step) * cfg.payload_step
    out: dict[str, Any] = {'limiter': delivered, 'heavy_payload_kg': heavy}
    for key, crit, p in (('lift_5mm', Criterion(), None),
                         ('margin', Criterion(min_margin=cfg.safe_margin), None),
                         ('margin_heavy', Criterion(min_margin=cfg.safe_margin), heavy)):
        b = delivery_bound(sc, crit, payload=p)
        out[key] = {'uniform': b.s_uniform, 'cut': b.s_cut, 'cut_at_s': b.cut_at_s,
                    'cut_rate': b.cut_rate}
    return out


def print_bounds(name: str, b: dict[str, Any]) -> None:
    def pc(v: float | None) -> str:
        return _fmt(None if v is None else 100 * v, '.0f', 5) + ' %'

    print(f'{name[:22]:22s} {pc(b["limiter"])}  ' + '  '.join(
        f'{pc(b[k]["uniform"])} {pc(b[k]["cut"])}' for k in ('lift_5mm', 'margin',
                                                               'margin_heavy'))
        + f'  ({b["heavy_payload_kg"]:.0f} kg)')


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--scenario', nargs='+', default=DEFAULT,
                    help='scenario names or files (default: the built-in aggressive and '
                    'pick_and_place, and test/filter/scenarios/*.yaml)')
    ap.add_argument('--states', type=int, default=120, help='states for the cycle cost')
    ap.add_argument('--json', type=Path, default=None, help='also write the numbers here')
    ap.add_argument('--plot', type=Path, default=None,
                    help='also draw the closed loop of the aggressive run (normal forces, '
                    'commands, limits over time, without and with the limiter) into this PNG')
    ap.add_argument('--no-pin', action='store_true', help='do not pin to one CPU')
    ap.add_argument('--bounds', action='store_true',
                    help='also measure what any limiter could deliver on each scenario (a '
                    'few minutes)')
    args = ap.parse_args(argv)
    if not args.no_pin and hasattr(os, 'sched_setaffinity'):
        cpu = max(os.sched_getaffinity(0))
        os.sched_setaffinity(0, {cpu})
        print(f'pinned to CPU {cpu}')
    print('\nscenario               lim  rear mm front mm  up  moved  lift  warn   lead '
          '  margin osc kN  p50ms  p99ms  maxms  x RT')
    results: dict[str, Any] = {}
    for scen in args.scenario:
        res = run_pair(scen)
        results[Path(scen).stem] = res
        print_rows(scen, res)
    print('(lift: truth above the undeformed spring line; moved: motion delivered; lift/warn: '
          's from the profile start; margin: true min load-transfer margin; osc: rear normal '
          'force about its 1 s mean from the first intervention; p50/p99/max: CPU ms of a '
          'predictor cycle incl. the limit search; x RT: closed loop, simulated s per wall s)')
    if args.bounds:
        print('\nmotion delivered: the limiter, and what any limiter could deliver (uniform '
              'share / oracle cut)\nscenario                limiter     lift <= 5 mm     '
              '  margin >= safe   same, heavier payload')
        for scen in args.scenario:
            name = Path(scen).stem
            b = bounds(scen, results[name]['on']['motion_delivered'])
            results[name]['bounds'] = b
            print_bounds(name, b)
    cost = cycle_cost(args.states)
    print(f'\npredictor cycle on {cost["states"]} moving states of the aggressive run:')
    for name in ('ensemble', 'model alone'):
        c = cost[name]
        print(f'  {name:12s} CPU p50 {c["p50_ms"]:6.1f} ms  p99 {c["p99_ms"]:6.1f} ms  max '
              f'{c["max_ms"]:6.1f} ms  (wall p99 {c["wall_p99_ms"]:6.1f} ms; {c["searched"]} '
              f'with the limit search)  target p99 <= 50 ms: '
              f'{"PASS" if c["p99_ms"] <= 50.0 else "MISS"}')
    if args.json:
        args.json.write_text(json.dumps({'runs': results, 'cycle_cost': cost}, indent=1))
    if args.plot:
        plot('aggressive', args.plot)
        print(f'figure: {args.plot}')
    return 0


def plot(scen: str, path: Path) -> None:
    """Normal forces, operator vs applied commands and the limits over time, both runs."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    from tipover_monitor.harness.loop import run_closed_loop

    runs = [run_closed_loop(scen, limiter=False), run_closed_loop(scen, limiter=True)]
    fig, ax = plt.subplots(4, 1, figsize=(10, 11), sharex=True)
    for r, style in zip(runs, ('--', '-'), strict=True):
        t = r.t - r.t_start
        name = 'limiter' if r.limiter else 'no limiter'
        ax[0].plot(t, r.fn_rear / 1e3, style, label=f'rear, {name}')
        ax[0].plot(t, r.fn_front / 1e3, style, label=f'front, {name}', alpha=0.6)
        ax[1].plot(t, 1e3 * r.lift_rear, style, label=name)
    lim = runs[1]
    t = lim.t - lim.t_start
    for a, (name, col) in enumerate((('boom', 'C0'), ('stick', 'C1'))):
        ax[2].plot(t, lim.u_operator[:, a], ':', color=col, label=f'{name} operator')
        ax[2].plot(t, lim.u_applied[:, a], '-', color=col, label=f'{name} applied')
        tr = lim.risk_t - lim.t_start
        ax[3].step(tr, lim.limits[:, 2 * a], where='post', color=col, label=f'{name} min')
        ax[3].step(tr, lim.limits[:, 2 * a + 1], where='post', color=col, ls='--',
                   label=f'{name} max')
    ax[0].set_ylabel('normal force (kN)')
    ax[1].set_ylabel('rear edge lift (mm)')
    ax[1].axhline(0, color='k', lw=0.5)
    ax[2].set_ylabel('valve command (with limiter)')
    ax[3].set_ylabel('published limits')
    ax[3].set_xlabel(f'time from the start of {scen} (s)')
    for a in ax:
        a.legend(fontsize=7, ncol=2)
        a.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)


if __name__ == '__main__':
    raise SystemExit(main())
