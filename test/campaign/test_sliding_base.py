# SPDX-License-Identifier: Apache-2.0
"""The estimate of a standing machine that slides: the seed's friction is low (mu_s 0.05,
mu_c 0.03), and on a slope of 0.033 rad a fast arm motion starts the whole machine sliding
downhill (the truth: 135 mm at up to 0.26 m/s). Campaign trial standard 00148, written out
here so that it does not move with the campaign file: before the estimator kept the base's
momentum when it wrote the arm tracker's rates (``kalman.write_arm_conserving``), the
modelled skid ran to 1.6 m/s, past the estimator's 2 m/s plausibility bound at the very
instant the rear edge left the ground: the monitor said STALE then, instead of a warning."""

from __future__ import annotations

from tipover_monitor.campaign.generate import Trial
from tipover_monitor.campaign.trial import run_trial
from tipover_monitor.monitor.codes import DANGER, TIPPING, WARNING

TRIAL_00148 = Trial(
    id='00148', index=148, name='gen-00059', source='generated', q4=0.7475, q5=-2.1041,
    payload=5622.4, friction=None, slope=-0.0334,
    times=(0.0, 1.2555808800091302, 1.9351962411827786, 2.614811602356427,
           2.714811602356427, 5.674350629072893, 6.353965990246541),
    boom=(0.0, 0.0, -0.555, -0.555, 0.555, 0.555, 0.0),
    stick=(0.0, 0.0, 0.521, 0.521, -0.521, -0.521, 0.0), duration=8.854,
    plant='campaign_spread', sensor_profile='realistic', seed=2066258214, limiter=False,
    reversal=True)


def test_a_sliding_machine_keeps_its_estimate_through_the_lift_off():
    row = run_trial(TRIAL_00148).row
    print(f"first lift-off {row['first_lift_s']} s, level there {row['level_at_lift']}, "
          f"lead {row['lead_s']} s")
    assert row['first_lift_s'] == row['first_lift_s']          # it lifts (not NaN)
    assert row['level_at_lift'] in (WARNING, DANGER, TIPPING)
    assert row['state_losses_before_lift'] == 0
