# SPDX-License-Identifier: Apache-2.0
"""The predictor's and the warning's settings: one schema each, read by the nodes (as ROS
parameters), by ``bag_analyze`` and the campaign runner (from a params file) and by the tests.

Every value carries its unit, range, description and whether a node can change it at run time
(``read_only``: structural values such as the rollout step or the rates); see
:mod:`tipover_monitor.settings.schema`.
"""

from __future__ import annotations

from dataclasses import dataclass

from tipover_monitor.monitor.estimator_config import EstimatorConfig
from tipover_monitor.monitor.gate import PlausibilityConfig
from tipover_monitor.monitor.joint_mapping import JointMapping
from tipover_monitor.monitor.limit_search import LimitSearchConfig
from tipover_monitor.monitor.limits import LimitConfig
from tipover_monitor.monitor.risk import RiskConfig
from tipover_monitor.settings.schema import Settings, section, setting

FRICTION_SETS = ('nominal', 'high', 'medium', 'low')


@dataclass(frozen=True)
class PredictorConfig(Settings):
    """The predictor: estimate from the measurements, rollouts ahead, what-ifs."""

    rate: float = setting(25.0, unit='Hz', lo=1.0, hi=100.0, read_only=True,
                          description='Prediction rate',
                          source='>= 20 Hz with margin (a 20 Hz timer counts 19-21 a second)')
    min_period: float = setting(0.02, unit='s', lo=0.0, hi=1.0,
                                description='Shortest interval between predictions triggered by '
                                'new commands')
    horizon: float = setting(3.0, unit='s', lo=0.5, hi=10.0, read_only=True,
                             description='Prediction horizon')
    dt: float = setting(3e-3, unit='s', lo=5e-4, hi=5e-3, read_only=True,
                        description='Rollout step',
                        source='within 0.5 % of the wheel load / 1 ms lift-off of the 1 ms run')
    sample_period: float = setting(0.05, unit='s', lo=0.005, hi=0.5, read_only=True,
                                   description='Sample period of the published arrays')
    machine: str = setting('', unit='', read_only=True,
                           description='Machine file of the model (empty: the built-in 215B)')
    friction: str = setting('nominal', unit='', choices=FRICTION_SETS, read_only=True,
                            description='Friction set of the model')
    payload_prior: float = setting(3000.0, unit='kg', lo=0.0, hi=20000.0, read_only=True,
                                   description='Payload seed of the estimator')
    payload_rebuild_threshold: float = setting(
        100.0, unit='kg', lo=1.0, hi=5000.0,
        description='Rebuild the model when the payload estimate moves by more than this')
    slope_rebuild_threshold: float = setting(
        0.005, unit='rad', lo=1e-4, hi=0.1,
        description='Rebuild the model when the slope estimate moves by more than this')
    input_timeout: float = setting(0.2, unit='s', lo=0.01, hi=10.0,
                                   description='A required stream silent, or the state older '
                                   'than this -> STATUS_STALE_INPUT')
    future_tolerance: float = setting(0.05, unit='s', lo=0.0, hi=1.0,
                                      description='Samples stamped further ahead of the '
                                      'predictor clock than this are rejected')
    command_timeout: float = setting(0.25, unit='s', lo=0.01, hi=5.0,
                                     description='A valve command older than this is taken as '
                                     'zero, as the plant does')
    what_if_margin: float = setting(0.35, unit='1', lo=0.0, hi=1.0,
                                    description='Run the limit search when the nominal (or '
                                    'stop) min margin is below this, or an edge unloads')
    stop_rollout: bool = setting(True, unit='', description='Also roll out an immediate stop '
                                 '(zero command) and report the worse')
    base_frame: str = setting('base_link', unit='', description='Frame id of the predictions')
    estimator: EstimatorConfig = section(EstimatorConfig, prefix='estimator.')
    joints: JointMapping = section(JointMapping, prefix='joints.')
    plausibility: PlausibilityConfig = section(PlausibilityConfig, prefix='plausibility.')
    limit_search: LimitSearchConfig = section(LimitSearchConfig, prefix='limit_search.')

    def check(self) -> None:
        if self.sample_period < self.dt:
            raise ValueError('sample_period must be >= dt')
        if self.horizon < 10 * self.dt:
            raise ValueError('horizon must be at least 10 rollout steps')


@dataclass(frozen=True)
class WarningConfig(Settings):
    """The warning: predictions -> risk level (hysteresis + hold) and directional limits."""

    rate: float = setting(20.0, unit='Hz', lo=1.0, hi=200.0, read_only=True,
                          description='Fixed publish rate (plus one output per prediction)')
    stale_timeout: float = setting(0.3, unit='s', lo=0.05, hi=10.0,
                                   description='No prediction for this long -> STALE')
    base_frame: str = setting('base_link', unit='', description='Frame id of the outputs')
    risk: RiskConfig = section(RiskConfig)
    limits: LimitConfig = section(LimitConfig)
