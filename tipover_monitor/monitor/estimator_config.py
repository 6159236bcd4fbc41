# SPDX-License-Identifier: Apache-2.0
"""Settings of the state estimator (``monitor/estimator.py``): which streams the machine has,
where its IMU sits, and the noise model of the filter."""

from __future__ import annotations

from dataclasses import dataclass

from tipover_monitor.monitor.samples import HYDRAULICS, IMU, JOINTS, ODOM
from tipover_monitor.settings.schema import STRS, Settings, setting

STREAM_NAMES = (JOINTS, IMU, HYDRAULICS, ODOM)


@dataclass(frozen=True)
class EstimatorConfig(Settings):
    streams: tuple[str, ...] = setting(
        (JOINTS, IMU, HYDRAULICS), unit='', kind=STRS, choices=STREAM_NAMES, min_len=2,
        read_only=True,
        description='Input streams this machine has; each one listed is required (stale -> '
        'STALE). joints and hydraulics always; without imu the base comes from the model alone '
        '(DEGRADED); odom where a machine has RTK/odometry')
    imu_position: tuple[float, ...] = setting(
        (0.5, 1.2), unit='m', lo=-5.0, hi=5.0, min_len=2, max_len=2, read_only=True,
        description='IMU mounting point (x forward, z up) in the base frame, relative to the '
        'pitch pivot G; set it to the machine\'s mounting',
        source='the simulator\'s realistic and perfect profiles (config/sensors): on the upper '
        'frame near the cab')
    use_imu_orientation: bool = setting(True, unit='', read_only=True,
                                        description='Also fuse the IMU\'s own orientation '
                                        'output where it provides one')
    gyro_noise: float = setting(0.005, unit='rad/s', lo=1e-6, hi=1.0, lo_open=True,
                                description='Gyro noise (std per sample) when the message gives '
                                'no covariance', source='MEMS IMU class, e.g. 0.3 deg/s rms')
    accel_noise: float = setting(0.05, unit='m/s^2', lo=1e-5, hi=10.0,
                                 description='Accelerometer noise (std per sample) when the '
                                 'message gives no covariance')
    accel_model_error_x: float = setting(
        1.0, unit='m/s^2', lo=0.0, hi=10.0,
        description='What the model misses of the specific force along the base x axis (std), '
        'added to the sensor\'s variance: the skid\'s acceleration along the ground, driven by a '
        'friction law the monitor knows only roughly, lands in this axis with the tilt',
        source='harness, realistic sensors, margin now against the truth before any lift-off '
        '(2026-12-17): with the sensor variance alone, rms 0.35 on pick-and-place on a 5 deg '
        'slope, 0.27 on the aggressive run on random plants; with 1.0 m/s^2 0.03 and 0.05')
    accel_model_error_z: float = setting(
        0.2, unit='m/s^2', lo=0.0, hi=10.0,
        description='The same along the base z axis (heave: springs and damping of a machine '
        'the monitor knows to +-20-30 %)',
        source='the same study: 0.05-1.0 differ little; 0.2 best on safe work')
    gyro_model_error: float = setting(
        0.0, unit='rad/s', lo=0.0, hi=1.0,
        description='What the model misses of the pitch rate (std), added to the sensor\'s '
        'variance')
    hold_rate: float = setting(
        0.02, unit='rad/s', lo=0.0, hi=0.5,
        description='A joint the arm tracker holds within this rate while its valve is closed '
        'is held by its cylinder: its loaded chamber takes the pressure that holds it, not the '
        'measured one (monitor/arm_hold.py); 0 turns this off',
        source='the rest-relock watch\'s arm rate (monitor/rest_relock.py REST_ARM_RATE); safe '
        'work 00003 with the limiter (2026-12-17): the boom at rest in its stop')
    hold_stop_zone: float = setting(
        0.006, unit='rad', lo=0.0, hi=0.05,
        description='A joint at rest (hold_rate) tracked within this of an end stop, its '
        'pressures pushing into the stop, is held there with its valve open too',
        source='3.5 std of the realistic profile\'s residual angle offset (1.7 mrad, '
        'config/sensors/realistic.yaml); safe work 00003: the boom at relief in its stop, '
        'tracked 2.2 mrad short of the model\'s')
    orientation_noise: float = setting(0.01, unit='rad', lo=1e-5, hi=1.0,
                                       description='Orientation noise (std) when the message '
                                       'gives no covariance')
    joint_noise: float = setting(0.002, unit='rad', lo=1e-6, hi=0.5,
                                 description='Joint angle noise (std per sample)',
                                 source='industrial inclinometer/encoder, ~0.1 deg')
    joint_rate_noise: float = setting(0.05, unit='rad/s', lo=1e-5, hi=10.0,
                                      description='Noise of a controller-differentiated joint '
                                      'rate (std per sample)')
    jerk_psd: float = setting(400.0, unit='rad^2/s^5', lo=1e-3, hi=1e6,
                              description='Joint jerk density of the arm tracker (how fast the '
                              'arm may change its acceleration)')
    base_accel_psd: float = setting(0.002, unit='m^2/s^3', lo=1e-8, hi=1e3,
                                    description='Process noise on the base accelerations: how '
                                    'far the plant may differ from the model')
    slope_psd: float = setting(1e-5, unit='rad^2/s', lo=0.0, hi=1.0,
                               description='Random walk of the ground slope (the machine may '
                               'drive onto another incline)')
    gyro_bias_psd: float = setting(1e-7, unit='rad^2/s^3', lo=0.0, hi=1.0,
                                   description='Random walk of the gyro bias')
    initial_slope_std: float = setting(0.15, unit='rad', lo=0.0, hi=1.0,
                                       description='Prior std of the ground slope')
    assumed_slope: float = setting(0.0, unit='rad', lo=-0.3, hi=0.3, read_only=True,
                                   description='Ground slope (seed convention: + rising to the '
                                   'front) taken when the machine has no IMU')
    gate_nis: float = setting(40.0, unit='1', lo=1.0, hi=1e6,
                              description='IMU updates with a normalized innovation above this '
                              'are outliers (skipped, counted)')
    inflated_step_heave: float = setting(
        5e-3, unit='m', lo=0.0, hi=1.0,
        description='An inflated IMU update (past gate_nis) that would step the heave by more '
        'than this in one sample while both edges bear is left out as a spike (0: no limit)',
        source='whole standard and stress campaigns, 2026-12-17: state losses before a lift-off '
        '54 -> 6 and 32 -> 3 against no limit, detection and leads unchanged (docs/campaigns.md)')
    inflated_step_pitch: float = setting(
        5e-3, unit='rad', lo=0.0, hi=1.0,
        description='The same for the base pitch (0: no limit)')
    model_step: float = setting(2e-3, unit='s', lo=2e-4, hi=5e-3, read_only=True,
                                description='Longest model step between samples')
    payload_time_constant: float = setting(3.0, unit='s', lo=0.1, hi=60.0, read_only=True,
                                           description='Forgetting time of the payload '
                                           'least squares')

    def check(self) -> None:
        if JOINTS not in self.streams or HYDRAULICS not in self.streams:
            raise ValueError('streams must include joints and hydraulics')
        if len(set(self.streams)) != len(self.streams):
            raise ValueError('streams listed twice')
