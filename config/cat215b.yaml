# SPDX-License-Identifier: Apache-2.0
#
# Caterpillar 215B excavator-based log loader, planar (swing locked) model.
#
# Every leaf is {value, unit, source} or {value, unit, assumed}: `source` cites where the value
# comes from; `assumed` gives the reasoning for a value the seed paper does not state.
# "seed" = Abo-Shanab & Sepehri, Robotica (2004), shared/seed/000_77223669d8de0a37.txt.
# Frames are the seed's (Table I / Fig. 5): frame 0 has x0 up, z0 forward; link CoGs are given
# in the link's own DH frame (frame i sits at the distal end of link i).
# Loading validates every key (tipover_monitor/model/machine_file.py): a missing, unknown,
# non-numeric, NaN or physically impossible value is rejected with its key named.
schema: tipover_monitor/machine/1
name: Caterpillar 215B log loader (seed paper), planar, swing locked

gravity: {value: 9.81, unit: m/s^2, source: 'seed eq. 7 / standard gravity, 2 sig. figures as in the seed era'}

kinematics:
  a3: {value: 1.5, unit: m, source: 'seed §3: a3 = 1.5 m (Table I row 3a, A3)'}
  d3: {value: 1.5, unit: m, source: 'seed §3: d3 = 1.5 m (Table I row 3)'}
  a4: {value: 5.2, unit: m, source: 'seed §3: a4 = 5.2 m (boom)'}
  a5: {value: 1.8, unit: m, source: 'seed §3: a5 = 1.8 m (stick, pivot to grapple)'}
  bf: {value: 2.5, unit: m, source: 'seed §3: bf = 2.5 m (pitch pivot G to front edge B)'}
  br: {value: 2.5, unit: m, source: 'seed §3: br = 2.5 m (pitch pivot G to rear edge A)'}
  x0:
    value: 1.0
    unit: m
    assumed: >-
      undeformed suspension length (seed eq. 9-10) = height of the pivot G above the ground
      with unloaded springs. Not given in the seed; 1.0 m puts the boom foot 2.5 m above the
      ground, typical of a wheeled 20 t handler. Only eq. 17's friction lever arms and the
      ZMP height depend on it.

links:
  base:
    mass: {value: 12000.0, unit: kg, source: 'seed Table II'}
    inertia: {value: 90523.0, unit: kg m^2, source: 'seed Table II (about the CoG, lateral axis)'}
    com: {value: [-2.0, -0.6, 0.0], unit: m, source: 'seed Table II, frame {x3 y3 z3}'}
  boom:
    mass: {value: 1830.0, unit: kg, source: 'seed Table II'}
    inertia: {value: 15500.0, unit: kg m^2, source: 'seed Table II (about the CoG, lateral axis)'}
    com: {value: [-2.9, 0.2, 0.0], unit: m, source: 'seed Table II, frame {x4 y4 z4}'}
  stick:
    mass: {value: 688.0, unit: kg, source: 'seed Table II'}
    inertia: {value: 610.0, unit: kg m^2, source: 'seed Table II (about the CoG, lateral axis)'}
    com: {value: [-0.9, 0.1, 0.0], unit: m, source: 'seed Table II, frame {x5 y5 z5}'}

payload:
  mass: {value: 5000.0, unit: kg, source: 'seed §3: the end-effector carries a 5000 kg load'}
  com:
    value: [0.0, 0.0, 0.0]
    unit: m
    assumed: 'point mass at the grapple = origin of frame 5 (seed: "at the end-effector")'

suspension:
  k_rear: {value: 3.5e6, unit: N/m, source: 'seed §3: k1 = k2 = 35e5 N/m'}
  k_front: {value: 3.5e6, unit: N/m, source: 'seed §3: k1 = k2 = 35e5 N/m'}
  c_rear: {value: 1.5e5, unit: N s/m, source: 'seed §3: B1 = B2 = 15e4 N s/m'}
  c_front: {value: 1.5e5, unit: N s/m, source: 'seed §3: B1 = B2 = 15e4 N s/m'}

friction:
  # LuGre tyre-ground friction, seed eq. 1-3 and 11-16; same values at both wheels as in the seed.
  sigma0: {value: 40.0, unit: 1/m, source: 'seed §3 (Canudas de Wit & Tsiotras 1999)'}
  sigma1: {value: 4.9487, unit: s/m, source: 'seed §3'}
  sigma2: {value: 0.0018, unit: s/m, source: 'seed §3'}
  v_s: {value: 12.5, unit: m/s, source: 'seed §3 Stribeck velocity'}
  alpha: {value: 0.5, unit: '1', source: 'seed eq. 15-16 exponent 0.5'}
  set: nominal
  sets:
    nominal:
      mu_s: {value: 0.05, unit: '1', source: 'seed §3: mu_s = 0.05'}
      mu_c: {value: 0.03, unit: '1', source: 'seed §3: mu_c = 0.03'}
    high:
      mu_s: {value: 0.9, unit: '1', source: 'seed Fig. 12 caption, high friction'}
      mu_c: {value: 0.5, unit: '1', source: 'seed Fig. 12 caption, high friction (mu_d)'}
    medium:
      mu_s:
        value: 0.05
        unit: '1'
        assumed: >-
          seed Fig. 12 caption prints medium mu_s = 0.005 with mu_d = 0.03, i.e. mu_s < mu_c,
          which no LuGre/Stribeck curve allows; a typo for the nominal 0.05 of §3, used here
      mu_c: {value: 0.03, unit: '1', source: 'seed Fig. 12 caption, medium friction (mu_d)'}
    low:
      mu_s: {value: 0.02, unit: '1', source: 'seed Fig. 12 caption, low friction'}
      mu_c: {value: 0.012, unit: '1', source: 'seed Fig. 12 caption, low friction (mu_d)'}

hydraulics:
  # The seed defers its hydraulics to its ref. [1]; this circuit is a Cat 320-class load-sensing
  # system (two 200 L/min pumps, flow sharing), values from public 20 t excavator data sheets.
  bulk_modulus:
    value: 1.2e9
    unit: Pa
    assumed: 'effective oil + hose bulk modulus; mineral oil 1.4-1.6 GPa, hoses and air lower it'
  p_tank: {value: 3.0e5, unit: Pa, assumed: 'return-line back pressure, 3 bar typical'}
  p_relief: {value: 3.43e7, unit: Pa, source: 'Cat 320 spec sheet: implement relief 34.3 MPa'}
  dp_load_sense:
    value: 2.0e6
    unit: Pa
    assumed: 'load-sensing margin 20 bar, typical of LS pumps (18-25 bar)'
  q_pump:
    value: 6.667e-3
    unit: m^3/s
    source: 'Cat 320 class: 2 x ~200 L/min main pumps (400 L/min total)'
  relief_gain:
    value: 3.3e-9
    unit: m^3/(s Pa)
    assumed: 'line relief passes 200 L/min at 1 MPa above its setting'
  makeup_gain:
    value: 3.3e-9
    unit: m^3/(s Pa)
    assumed: 'anti-cavitation check valve, same conductance as the relief, opens below p_tank'
  leak_gain:
    value: 1.0e-13
    unit: m^3/(s Pa)
    assumed: 'piston seal leakage, 0.006 L/min at 1 MPa: a few tens of um/s drift under load'
  laminar_dp:
    value: 1.0e5
    unit: Pa
    assumed: 'orifice-flow regularisation width (laminar region near zero pressure drop)'
  spool_time_constant:
    value: 0.06
    unit: s
    assumed: 'pilot-operated main spool, first-order lag 40-80 ms'
  spool_deadband:
    value: 0.05
    unit: '1'
    assumed: 'spool overlap, 5 % of travel'
  command_timeout:
    value: 0.25
    unit: s
    assumed: 'a valve command older than this is treated as zero (spring-centred spool)'
  boom:
    count: {value: 2, unit: '1', source: 'Cat 320: two boom cylinders'}
    command_sign: {value: 1, unit: '1', assumed: 'valve boom > 0 extends the cylinder: boom up'}
    bore: {value: 0.120, unit: m, source: 'Cat 320 boom cylinder bore 120 mm'}
    rod: {value: 0.085, unit: m, source: 'Cat 320 boom cylinder rod 85 mm'}
    stroke:
      value: 1.35
      unit: m
      source: 'Cat 320 boom stroke ~1.29-1.44 m; 1.35 m over the mounting below'
    closed_length:
      value: 1.80
      unit: m
      assumed: 'pin-to-pin retracted length; with the pins below: boom q4 in [-0.30, 0.94] rad'
    pin_parent:
      value: [0.30, -1.20]
      unit: m
      assumed: 'base-side pin, frame 3 (x forward, y up) relative to the boom foot'
    pin_child:
      value: [2.30, -0.35]
      unit: m
      assumed: 'boom-side pin in the boom frame (x along the boom) relative to the boom foot'
    dead_volume: {value: 1.5e-3, unit: m^3, assumed: 'hose + end-of-stroke volume per chamber'}
    viscous: {value: 2.0e4, unit: N s/m, assumed: 'seal + oil viscous friction per cylinder set'}
    coulomb: {value: 4.0e3, unit: N, assumed: 'seal breakaway ~2 % of max force'}
    max_flow:
      value: 6.667e-3
      unit: m^3/s
      assumed: 'full spool demand 400 L/min (both pumps, boom confluence) at the LS margin'
    stop_stiffness: {value: 2.0e8, unit: N/m, assumed: 'steel end stop, cushioned'}
    stop_damping: {value: 2.0e6, unit: N s/m, assumed: 'end-of-stroke cushion'}
  stick:
    count: {value: 1, unit: '1', source: 'Cat 320: one stick cylinder'}
    command_sign: {value: -1, unit: '1', assumed: 'valve stick > 0 retracts the cylinder: stick out'}
    bore: {value: 0.140, unit: m, source: 'Cat 320 stick cylinder bore 140 mm'}
    rod: {value: 0.100, unit: m, source: 'Cat 320 stick cylinder rod 100 mm'}
    stroke:
      value: 1.00
      unit: m
      assumed: 'the 1.8 m stick of the seed allows ~1 m over the mounting below (320: 1.6 m)'
    closed_length:
      value: 2.55
      unit: m
      assumed: 'pin-to-pin retracted; with the pins below: stick q5 in [-2.67, -0.52] rad'
    pin_parent:
      value: [-2.90, 0.60]
      unit: m
      assumed: 'boom-side pin, boom frame relative to the stick pivot (boom tip), on top'
    pin_child:
      value: [-0.55, 0.25]
      unit: m
      assumed: 'stick-tail pin, stick frame (x to the grapple) relative to the stick pivot'
    dead_volume: {value: 1.2e-3, unit: m^3, assumed: 'hose + end-of-stroke volume per chamber'}
    viscous: {value: 1.5e4, unit: N s/m, assumed: 'seal + oil viscous friction'}
    coulomb: {value: 3.0e3, unit: N, assumed: 'seal breakaway ~2 % of max force'}
    max_flow:
      value: 6.667e-3
      unit: m^3/s
      assumed: 'full spool demand 400 L/min (both pumps, stick confluence) at the LS margin'
    stop_stiffness: {value: 2.0e8, unit: N/m, assumed: 'steel end stop, cushioned'}
    stop_damping: {value: 2.0e6, unit: N s/m, assumed: 'end-of-stroke cushion'}
