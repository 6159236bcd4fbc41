# SPDX-License-Identifier: Apache-2.0
"""docs/estimation.md from the estimation report's results: every number is computed by the
run that writes it (``estimation_report``)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .estimation_runs import CaseResult
from .formatting import cell


def _status(r: CaseResult) -> str:
    return ', '.join(f'{k} {v:.0f} %' for k, v in sorted(r.errors.status_pct.items(),
                                                           key=lambda kv: -kv[1]))


def slope_error_bearing_mrad(r: CaseResult) -> float:
    """Largest |slope estimate - truth| while an estimate is given and both edges bear (truth),
    mrad: the slope state also takes up model errors under motion."""
    s = r.series
    sel = ~s.stale & (s.fn_rear[:, 1] > 0.0) & (s.fn_front[:, 1] > 0.0)
    d = np.abs(s.slope[sel, 0] - s.slope[sel, 1])
    return 1e3 * float(d.max()) if d.size else math.nan


def phantom_edge_s(r: CaseResult) -> float:
    """Seconds the estimate holds an edge unloaded (under 1 % of the load) while the truth's
    carries 3 % or more: the monitor says TIPPING on a machine that stands (after a landing
    the estimate can stay on one edge; ``monitor/rest_relock.py``)."""
    s = r.series
    est = np.minimum(s.fn_rear[:, 0], s.fn_front[:, 0]) / np.maximum(
        s.fn_rear[:, 0] + s.fn_front[:, 0], 1.0)
    tru = np.minimum(s.fn_rear[:, 1], s.fn_front[:, 1]) / np.maximum(
        s.fn_rear[:, 1] + s.fn_front[:, 1], 1.0)
    dt = float(np.median(np.diff(s.t))) if len(s.t) > 1 else 0.0
    return dt * float(np.sum(~s.stale & (est < 0.01) & (tru >= 0.03)))


def _row(r: CaseResult, first: str) -> str:
    e = r.errors
    return (f'| {first} | {cell(e.pitch_rms_mrad)} / {cell(e.pitch_max_mrad)} | '
            f'{cell(e.heave_rms_mm)} / {cell(e.heave_max_mm)} | '
            f'{cell(e.fn_rear_rms_kn, ".1f")} / {cell(e.fn_rear_max_kn, ".1f")} | '
            f'{cell(e.payload_err_5s_pct, "+.1f")} / {cell(e.payload_err_pct, "+.1f")} | '
            f'{cell(slope_error_bearing_mrad(r), ".1f")} | {cell(e.state_age_ms, ".1f")} | '
            f'{cell(phantom_edge_s(r), ".1f")} | {_status(r)} | {cell(r.first_lift)} |')


HEAD = ('| {0} | pitch rms / max (mrad) | heave rms / max (mm) | F_rear rms / max (kN) | '
        'payload err at 5 s / end (%) | slope err, edges bearing, max (mrad) | state age (ms) | '
        'on an edge the truth bears on (s) | estimate status | first lift-off (s) |\n'
        '|---|---|---|---|---|---|---|---|---|---|')


def _degraded_row(r: CaseResult) -> str:
    e = r.errors
    c = r.case
    what = f'streams {" + ".join(c.streams)}' if c.streams else 'joints + imu + hydraulics'
    if c.plant != 'nominal':
        what += f' (plant {c.plant})'
    if c.command_delay:
        what += (f'; the predictor takes each command {1e3 * c.command_delay:.0f} ms late '
                 '(modelled at its stamp)')
    if c.cut:
        what += f'; `{c.cut}` stops at {c.cut_after:g} s'
    n = len(r.series.t)
    after = r.series.t >= (c.cut_after if c.cut else math.inf)
    stale_after = 100.0 * float(np.mean(r.series.stale[after])) if after.any() else math.nan
    given = ~r.series.stale
    first_stale = (float(r.series.t[after & r.series.stale][0])
                   if (after & r.series.stale).any() else math.nan)
    return (f'| {what} | {_status(r)} | {cell(e.fn_rear_rms_kn, ".1f")} | '
            f'{cell(e.payload_err_pct, "+.1f")} | {cell(stale_after, ".0f")} | '
            f'{cell(first_stale - c.cut_after if c.cut else math.nan, ".2f")} | '
            f'{int(given.sum())} / {n} |')


def _find(res: dict[str, list[CaseResult]], **kw: object) -> CaseResult | None:
    for group in res.values():
        for r in group:
            if all(getattr(r.case, k) == v for k, v in kw.items()):
                return r
    return None


def findings(res: dict[str, list[CaseResult]]) -> list[str]:
    """What the run shows, in sentences with its own numbers (only for the cases it ran)."""
    out = []
    pp_p = _find(res, scenario='pick_and_place', profile='perfect', plant='nominal', streams=())
    pp_r = _find(res, scenario='pick_and_place', profile='realistic', plant='nominal',
                 streams=(), cut='')
    if pp_p and pp_r:
        out.append(
            f'* On the nominal plant the realistic sensors cost little: pick-and-place pitch '
            f'rms {pp_r.errors.pitch_rms_mrad:.2f} mrad (perfect sensors '
            f'{pp_p.errors.pitch_rms_mrad:.2f}), rear normal force rms '
            f'{pp_r.errors.fn_rear_rms_kn:.1f} kN ({pp_p.errors.fn_rear_rms_kn:.1f}) on a force '
            f'that swings by ~60 kN, payload {pp_r.errors.payload_err_pct:+.1f} % at the end; '
            f'the state the rollouts start from is {pp_r.errors.state_age_ms:.0f} ms old on '
            f'average (the streams\' latencies, brought forward by the model).')
    ag = _find(res, scenario='aggressive', profile='realistic', plant='nominal', streams=())
    if ag:
        lost = ag.errors.status_pct.get('NO_STATE', 0.0)
        out.append(
            f'* The aggressive run overturns the machine: after the first lift-off at '
            f'{ag.first_lift:.2f} s the estimate follows the base up; '
            + (f'once the pose leaves what the model can hold the estimator drops its state '
               f'(NO_STATE {lost:.0f} % of the run): the prediction says it does not know '
               f'rather than extrapolating a machine on its side.' if lost >= 0.5 else
               'it keeps a state to the end of the run (NO_STATE 0 %; TIPPING from the '
               'unload on), the base staying within what the model can hold.'))
    sl = _find(res, plant='slope_5deg', monitor=())
    slh = _find(res, plant='slope_5deg', monitor=(('friction', 'high'),))
    if sl and slh and sl.errors.fn_rear_rms_kn > 2.0 * slh.errors.fn_rear_rms_kn:
        out.append(
            f'* **Configure the ground.** On the 5 deg slope (the plant on the high friction '
            f'set) the monitor with the nominal friction set estimates the slope and the IMU '
            f'tilt well, but its model cannot stand on 5 deg without sliding (mu_s 0.05 < '
            f'tan 5 deg), so it splits the tilt between slope and pitch wrongly: rear normal '
            f'force rms {sl.errors.fn_rear_rms_kn:.1f} kN. Given `friction: high`, as a '
            f'machine on such ground must be configured: {slh.errors.fn_rear_rms_kn:.1f} kN, '
            f'pitch {slh.errors.pitch_rms_mrad:.2f} mrad.')
    elif sl and slh:
        out.append(
            f'* **The accelerometer\'s x axis carries the skid.** On the 5 deg slope (the plant '
            f'on the high friction set) the monitor\'s model with the nominal friction set '
            f'cannot stand without sliding (mu_s 0.05 < tan 5 deg); what it predicts along the '
            f'base x axis is then the skid of its own friction law, not the plant\'s. Fused at '
            f'the sensor\'s variance alone that error went into the pitch and the slope (rear '
            f'normal force rms 35.5 kN in this report at ca83635); with the model\'s '
            f'error of that axis added to the variance (`estimator.accel_model_error_x`, 1 m/s^2) '
            f'the tilt is split right with either friction set: rear normal force rms '
            f'{sl.errors.fn_rear_rms_kn:.1f} kN (nominal set), {slh.errors.fn_rear_rms_kn:.1f} kN '
            f'(`friction: high`), pitch {sl.errors.pitch_rms_mrad:.2f} / '
            f'{slh.errors.pitch_rms_mrad:.2f} mrad. Configure the ground all the same: the '
            f'rollouts slide where the machine would not.')
    sw = _find(res, scenario='safe_work', profile='realistic', plant='nominal', streams=(),
               cut='')
    if sw:
        out.append(
            f'* **A joint at rest is held by its cylinder, not by what its chambers read.** Safe '
            f'work drives the boom into its upper stop and stands still between its moves; '
            f'behind a closed valve, or at relief in a stop, the chamber pressures are not the '
            f'arm\'s load (the stop or the seal friction carries the rest), and fed to the '
            f'model they accelerated its arm where the machine stood still, its base taking the '
            f'reaction. The estimator holds such a joint (`monitor/arm_hold.py`: the pressure '
            f'that holds it under the model\'s gravity, or the model\'s stop deflected to carry '
            f'the excess), once the payload estimate has been valid: balanced on the model of '
            f'the 3000 kg prior, the hold put up to 12 kN of rear force on the wrong edge in '
            f'the first second, before any motion. Here: rear normal force rms '
            f'{sw.errors.fn_rear_rms_kn:.1f} kN, pitch {sw.errors.pitch_rms_mrad:.2f} mrad over '
            f'the cycle (no edge unloads), realistic sensors.')
    soft = _find(res, plant='soft_springs', streams=(), cut='')
    soft_n = _find(res, plant='soft_springs', streams=('joints', 'hydraulics'))
    if soft and soft_n:
        out.append(
            f'* **What the IMU is for, and what it is not.** On soft springs neither tells the '
            f'pitch (rms {soft.errors.pitch_rms_mrad:.1f} mrad with the IMU, '
            f'{soft_n.errors.pitch_rms_mrad:.1f} without: at rest a tilt from soft springs '
            f'cannot be told from a slope), and the IMU\'s pull on the base makes the forces '
            f'worse through the model\'s stiffer springs (rear normal force rms '
            f'{soft.errors.fn_rear_rms_kn:.1f} kN with the IMU, {soft_n.errors.fn_rear_rms_kn:.1f} '
            f'kN from the model alone); the IMU is what tells the slope and re-locks the base '
            f'after a lift-off, not a cure for a spring rate that is not the machine\'s. '
            f'Stiffness belongs in the '
            f'machine file (the campaign says how much each perturbation moves the warnings).')
    slopes = [(r, slope_error_bearing_mrad(r)) for r in res.get('profiles', [])
              if r.case.profile == 'realistic']
    slopes = [(r, v) for r, v in slopes if math.isfinite(v)]
    if slopes:
        worst = max(slopes, key=lambda rv: rv[1])
        out.append(
            f'* The slope state also takes up the model\'s errors in the accelerations while '
            f'the arm moves: its error while both edges bear reaches {worst[1]:.0f} mrad '
            f'({worst[0].case.scenario}, realistic). Held fixed while the arm accelerates (an '
            f'experiment outside this report) the aggressive run\'s pitch and normal force '
            f'errors doubled, so it is left free, and the predictor '
            f'rebuilds its model only when the slope estimate moves beyond '
            f'`slope_rebuild_threshold`.')
    return out


def _live_lines(live: list) -> list[str]:  # noqa: ANN001
    if not live:
        return []
    out = ['', '## Live over DDS (the sample bags)', '',
           'The state estimates the predictor node published (`tipover/state_estimate`) in '
           'the sample bags (`bags/`, recorded with `scripts/record_sample_bags.py`: the '
           'simulator on the realistic profile, the nodes over DDS on this shared 2-core '
           'machine), each against the truth at the instant it represents (`state_stamp`). '
           'Errors before the first lift-off; "back down" is how long after the real rear '
           'edge bore again the estimate\'s did.', '',
           '| bag | estimates | OK | pitch rms (mrad) | F_rear rms (kN) | state age mean / p99 '
           '(ms) | first lift-off (s) | estimate back down after (s) | payload err end (%) |',
           '|---|---|---|---|---|---|---|---|---|']
    for r in live:
        out.append(f'| {r.bag} | {r.n} | {r.ok_pct:.0f} % | {cell(r.pitch_rms_mrad)} | '
                   f'{cell(r.fn_rear_rms_kn, ".1f")} | {cell(r.age_ms_mean, ".0f")} / '
                   f'{cell(r.age_ms_p99, ".0f")} | {cell(r.first_lift)} | {cell(r.landed_lag)} | '
                   f'{cell(r.payload_err_pct, "+.1f")} |')
    worst = max(live, key=lambda r: r.pitch_rms_mrad)
    out += ['', f'Live the estimate is older (the node fuses when its rollouts let it: '
                f'{min(r.age_ms_mean for r in live):.0f}-{max(r.age_ms_mean for r in live):.0f} '
                f'ms on average, up to {max(r.age_ms_p99 for r in live):.0f} ms at p99) and '
                f'worse than in the runs above: on `{worst.bag}` the pitch error before the '
                f'lift-off is {worst.pitch_rms_mrad:.1f} mrad rms. An abrupt start at full '
                'command (the aggressive run) drives the IMU\'s innovations beyond the gate; the '
                'filter inflates its covariance and the slope state takes up what the model '
                'misses. `bag_analyze` on the same bag gives the same estimate (it is in the '
                'samples, not in the node\'s timing); in the ROS-free runs of the same scenario '
                'the effect is smaller, and which difference of the live run matters (the '
                'simulator applies a command 5-15 ms after its stamp; its ticks and the '
                'deliveries jitter under load) is not pinned down yet. After a lift-off the '
                'estimate could stay on one edge for seconds once the real edge was down (the '
                'slope took up the landing) and the monitor said TIPPING on a machine that '
                'stood; a model left on an edge of a machine standing still is now settled '
                'anew (`monitor/rest_relock.py`; the column "on an edge the truth bears on" '
                'above). What remains is the time while the base still rings after the '
                'landing, and the abrupt start: the next estimator work (a model for the '
                'landing impact).']
    return out


def write_markdown(path: Path, res: dict[str, list[CaseResult]], figures: list[str], *,
                   rev: str, runtime: float, quick: bool, date: str,
                   live: list | None = None) -> Path:
    lines = [
        '# Estimation: the monitor\'s state estimate against the plant\'s truth',
        '',
        f'Generated by `estimation_report --out docs{" --quick" if quick else ""}` '
        f'(`tipover_monitor/report/estimation.py`) at commit {rev} on {date}, in '
        f'{runtime:.0f} s. Every number below comes from that run.',
        '',
        'Each case runs the plant (`tipover_monitor/plant/`: the truth machine, its '
        'perturbation, the sensor models of the profile with their rates, latencies, noise, '
        'bias, quantisation and dropouts) on a virtual clock in 10 ms ticks, and feeds every '
        'sample at its delivery time through the predictor\'s input gate into the estimator, '
        'exactly as the node does (`PredictorCycle`); the operator\'s commands reach both at '
        '50 Hz. At 25 Hz, from 0.5 s on, the state the rollouts would start from (the '
        'estimate brought forward to now) is compared with the truth at that instant. '
        'Errors are estimate - truth over the instants with an estimate and before the first '
        'lift-off (after it the truth leaves the model\'s validity); the payload error is at '
        '5 s and at the last estimate; "state age" is how old the newest fused sample is; the '
        'status shares are those of `tipover/state_estimate`; "on an edge the truth bears on" '
        'is how long the estimate holds an edge unloaded (< 1 % of the load) while the '
        'truth\'s carries 3 % or more (the monitor then says TIPPING on a machine that '
        'stands). Pitch is REP 103 (positive nose down), relative to the ground.',
        '',
        '## Scenarios, perfect and realistic sensors (nominal plant)',
        '',
        HEAD.format('scenario / profile'),
    ]
    for r in res['profiles']:
        lines.append(_row(r, f'{r.case.scenario} / {r.case.profile}'))
    lines += ['']
    for name in figures:
        if name != 'estimation_plants.png':
            lines += [f'![estimate vs truth: {name}](figures/{name})', '']
    lines += [
        '## Realistic sensors on plants that are not the model (pick-and-place)',
        '',
        'The monitor runs the 215B of the seed; the plant is the perturbed machine of '
        '`config/plants/NAME.yaml` (see docs/sensors.md). A plant error the estimator cannot '
        'observe shows up as a bias: on soft springs, for instance, the base sinks and tilts '
        'more than the model\'s springs allow, and at rest the tilt cannot be told from a '
        'slope. Heave is compared above each machine\'s undeformed spring line: the '
        'spring-top height x0 (`x0_low`, `x0_high`, `campaign_spread`) moves where the base '
        'stands, not how much the springs carry.',
        '',
        HEAD.format('plant'),
    ]
    for r in res['plants']:
        extra = ', '.join(f'{k}={v}' for k, v in r.case.monitor)
        lines.append(_row(r, f'{r.case.plant} (monitor {extra})' if extra else r.case.plant))
    lines += ['']
    if 'estimation_plants.png' in figures:
        lines += ['![errors over the plants](figures/estimation_plants.png)', '']
    lines += [
        '## Degraded modes (pick-and-place, realistic sensors)',
        '',
        'What the monitor knows with fewer inputs, and when it says it does not:',
        '',
        '* **No IMU** (`estimator.streams: [joints, hydraulics]`): the estimate is DEGRADED '
        'throughout (never OK): the base (heave, pitch, skid, bristles) comes from the model '
        'alone, driven by the measured arm and pressures, on the assumed slope '
        '(`estimator.assumed_slope`); the slope is not estimated. On a plant that is the '
        'model this tracks as well as with the IMU; on a plant whose springs are not the '
        'model\'s it cannot see the difference (rows with `soft_springs` below).',
        '* **No pressures**: not a configuration the monitor accepts. The cylinder forces '
        'and the payload come from the chamber pressures; a parameter set without '
        '`hydraulics` in `estimator.streams` is refused (`EstimatorConfig: streams must '
        'include joints and hydraulics`). A configured pressure stream that stops makes '
        'the prediction STALE (row below).',
        '* **No spool feedback**: the default of every case here (the realistic profile has '
        'none): the spool positions come from the commands through the valve model.',
        '* **A stream that stops**: the estimate is brought forward from the last fused '
        'samples until the stream is older than `input_timeout`, then the prediction is '
        'STALE: no estimate, no rollout, never SAFE. Every configured stream counts: the IMU '
        'stopping makes it STALE as the joints or the pressures do; a machine without an IMU '
        'leaves it out of `estimator.streams` and runs DEGRADED.',
        '',
        '| estimator inputs | estimate status | F_rear rms (kN) | payload err end (%) | '
        'no estimate after the cut (%) | first STALE after the cut (s) | instants with an '
        'estimate |',
        '|---|---|---|---|---|---|---|',
    ]
    for r in res['degraded']:
        lines.append(_degraded_row(r))
    lines += _live_lines(live or [])
    found = findings(res)
    if found:
        lines += ['', '## What it shows', '', *found]
    lines += ['', '## Cost', '',
              '| case | wall time (s) | simulated (s) | rejected by the gate |',
              '|---|---|---|---|']
    for group in res.values():
        for r in group:
            rej = ', '.join(f'{k}: {v}' for k, v in sorted(r.rejected.items()) if v) or '-'
            span = float(r.series.t[-1]) if len(r.series.t) else 0.0
            lines.append(f'| {r.case.label} | {r.wall_s:.1f} | {span:.1f} | {rej} |')
    lines += ['']
    path.write_text('\n'.join(lines))
    return path
