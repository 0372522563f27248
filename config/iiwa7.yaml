# KUKA LBR iiwa 7 R800: kinematic description (kinematics:, host side) and HAL description.
# The HAL sections follow config/ur5.yaml (same layout, see the top of config/gifu_hand.yaml).
#
# Published: KUKA LBR iiwa 7 R800 specification: axis ranges A1..A7 +-170, +-120, +-170, +-120, +-170, +-120, +-175 deg; speeds 98, 98, 100, 130, 140, 180, 180 deg/s; DH in kinematics: below.
# NOMINAL (not published; copied from config/ur5.yaml, replace from the drive and
# motor data before use): encoder resolution, gear ratio, motor constants, rated
# currents, inertias and the PD gains derived from them.

name: iiwa7
period_ns: 2000000
rt_priority: 80
cpu: -1
velocity_filter_hz: 50.0
max_overshoot_rad: 0.01

safety:
  setpoint_timeout_s: 0.2
  overrun_fault_limit: 5
  encoder_jump_rad: 0.05       # 25 rad/s in one cycle: 8x the speed limit
  stuck_encoder_time_s: 0.2
  stuck_encoder_current_a: 0.0 # 0 = half the current limit
  position_margin_rad: 0.05
  enable_ramp_s: 1.0
  hold_damping_a_s_per_rad: 0.0

# Every axis uses these NOMINAL drive values (the UR5's large joint); limits per axis below.
actuator_defaults:
  # NOMINAL: 14-bit motor-side position (16384 counts/rev) through 1:101; the
  # drive reports a 32-bit position actual value (0x6064).
  encoder:
    counts_per_rev: 16384
    gear_ratio: 101
    sign: 1
    offset_rad: 0.0
    counter_bits: 32
  adc:
    bits: 16
    volts_min: -32768
    volts_max: 32767
    amps_per_volt: 0.005   # NOMINAL rated current 5 A: 1 per mille = 5 mA
    offset_a: 0.0
  output:
    units_per_amp: 200.0   # 1000 / 5 A rated
    min: -2000.0           # NOMINAL peak: twice the rated torque
    max: 2000.0
  limits:
    position_min_rad: -2.0944   # overridden per axis below
    position_max_rad: 2.0944
    velocity_max_rad_s: 1.5   # overridden per axis below
    current_max_a: 10.0                    # NOMINAL: 2 x rated
  # PD gains, NOMINAL, from the nominal plant. The drives close a current loop,
  # so the back-EMF is not part of the joint dynamics and the design is
  #   J = J_link + N^2 J_rotor = 2.0 + 10201 * 1e-5 = 2.1 kg m^2
  #   K_t = N kt = 101 * 0.1 = 10.1 N m/A
  #   wn = 10 rad/s, zeta = 1: kp = wn^2 J / K_t = 20.8 A/rad, kd = 2 wn J / K_t = 4.2 A s/rad
  #   (2 % settling ~ 0.6 s; on hal/mock, with friction and the extra damping of
  #   the plant below, a 0.2 rad step settles in 0.83 s without overshoot).
  gains:
    kp_a_per_rad: 20.8
    kd_a_s_per_rad: 4.2
  # NOMINAL bench plant (hal/mock). The mock drives motor volts = amplifier gain *
  # output through the winding resistance. A torque-mode drive closes a current
  # loop, which makes it a high-impedance source: the plant models it with a
  # virtual series resistance of 50 ohm (the winding itself is ~0.5 ohm), so the
  # back-EMF damping N^2 kt ke / R = 10201 * 0.01 / 50 = 2 N m s/rad stays small
  # against the PD's K_t kd = 42 N m s/rad, as with the real drive. The amplifier
  # gain R / units_per_amp = 50 / 200 makes an output command the current it
  # names at standstill (2000 per mille -> 500 V / 50 ohm = 10 A).
  plant:
    torque_constant_nm_per_a: 0.1
    back_emf_v_s_per_rad: 0.1
    winding_resistance_ohm: 50.0
    rotor_inertia_kg_m2: 1.0e-5
    link_inertia_kg_m2: 2.0
    viscous_nm_s_per_rad: 0.5
    coulomb_nm: 0.2
    amplifier_gain_v_per_v: 0.25
    adc_noise_a: 0.01


actuators:
  - name: a1
    limits: {position_min_rad: -2.9671, position_max_rad: 2.9671, velocity_max_rad_s: 1.7104}   # +-170 deg, 98 deg/s
  - name: a2
    limits: {position_min_rad: -2.0944, position_max_rad: 2.0944, velocity_max_rad_s: 1.7104}   # +-120 deg, 98 deg/s
  - name: a3
    limits: {position_min_rad: -2.9671, position_max_rad: 2.9671, velocity_max_rad_s: 1.7453}   # +-170 deg, 100 deg/s
  - name: a4
    limits: {position_min_rad: -2.0944, position_max_rad: 2.0944, velocity_max_rad_s: 2.2689}   # +-120 deg, 130 deg/s
  - name: a5
    limits: {position_min_rad: -2.9671, position_max_rad: 2.9671, velocity_max_rad_s: 2.4435}   # +-170 deg, 140 deg/s
  - name: a6
    limits: {position_min_rad: -2.0944, position_max_rad: 2.0944, velocity_max_rad_s: 3.1416}   # +-120 deg, 180 deg/s
  - name: a7
    limits: {position_min_rad: -3.0543, position_max_rad: 3.0543, velocity_max_rad_s: 3.1416}   # +-175 deg, 180 deg/s

joints: [a1, a2, a3, a4, a5, a6, a7]

kinematics:
  model: chain   # Levenberg-Marquardt IK with limits and restarts (host/kinematics/chain_ik.hpp)
  source: "KUKA Roboter GmbH, 'LBR iiwa 7 R800, LBR iiwa 14 R820 Specifications' (axis distances 340/400/400/126 mm, axis ranges A1..A7 +-170, +-120, +-170, +-120, +-170, +-120, +-175 deg)"
  # Standard DH placing the axes of the specification's dimension drawing: joints 1, 3, 5, 7
  # roll about the arm, 2, 4, 6 pitch; q = 0 is the arm straight up; tool = flange.
  base: {xyz_m: [0, 0, 0], rpy_rad: [0, 0, 0]}
  tool: {xyz_m: [0, 0, 0], rpy_rad: [0, 0, 0]}
  joints:
    - {name: a1, d_m: 0.34, a_m: 0.0, alpha_rad: -1.5707963267948966, range_rad: [-2.9670597284, 2.9670597284]}
    - {name: a2, d_m: 0, a_m: 0.0, alpha_rad: 1.5707963267948966, range_rad: [-2.0943951024, 2.0943951024]}
    - {name: a3, d_m: 0.4, a_m: 0.0, alpha_rad: 1.5707963267948966, range_rad: [-2.9670597284, 2.9670597284]}
    - {name: a4, d_m: 0, a_m: 0.0, alpha_rad: -1.5707963267948966, range_rad: [-2.0943951024, 2.0943951024]}
    - {name: a5, d_m: 0.4, a_m: 0.0, alpha_rad: -1.5707963267948966, range_rad: [-2.9670597284, 2.9670597284]}
    - {name: a6, d_m: 0, a_m: 0.0, alpha_rad: 1.5707963267948966, range_rad: [-2.0943951024, 2.0943951024]}
    - {name: a7, d_m: 0.126, a_m: 0.0, alpha_rad: 0.0, range_rad: [-3.0543261910, 3.0543261910]}
  # Embodiment mapping (host/learn/embodiment_target.hpp): the IK of a path's
  # first pose starts from the arm bent forward with the flange pointing down
  # (A2 0.6, A4 -1.4, A6 0.9), and the tool points down turned by pi about y:
  # with (pi, 0, 0) the flange would need A7 near pi, 0.17 rad from its limit,
  # and every sideways move would run into it.
  embodiment:
    seed_rad: [0, 0.6, 0, -1.4, 0, 0.9, 0]
    tool_rotvec_rad: [0, 3.141592653589793, 0]
  # Self-collision capsules for the embodiment mapping (host/learn/capsule_model.hpp).
  # NOMINAL: the column, upper arm (joint 2 to 4), forearm (joint 4 to 6) and
  # flange along the DH z axes, trimmed near the joints, radii approximate.
  collision:
    source: "NOMINAL: segments along the specification's axis distances; radii approximate"
    min_frame_gap: 2
    capsules:
      - {name: base, frame: 0, from_m: [0, 0, 0], to_m: [0, 0, 0.22], radius_m: 0.08}
      - {name: upper_arm, frame: 2, from_m: [0, 0, 0.11], to_m: [0, 0, 0.3], radius_m: 0.065}
      - {name: forearm, frame: 4, from_m: [0, 0, 0.11], to_m: [0, 0, 0.3], radius_m: 0.06}
      - {name: flange, frame: 6, from_m: [0, 0, 0.03], to_m: [0, 0, 0.126], radius_m: 0.045}
