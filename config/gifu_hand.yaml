# Gifu Hand III: 16 actuated joints (thumb 4, four fingers x 3), 20 kinematic
# joints (each finger's distal joint is coupled to its middle joint).
# Loaded by hal::loadRobotConfig (hal/include/skillsynth/hal/robot_config_loader.hpp).
#
# File layout (every key is checked; an unknown key is an error, so typos fail loudly):
#   name, period_ns, rt_priority, cpu, velocity_filter_hz, max_overshoot_rad
#   safety:             supervisor thresholds (all optional, defaults in robot_config.hpp)
#   actuator_defaults:  encoder/adc/output/limits/gains/plant values shared by every actuator.
#                       Each actuator entry is merged over it key by key: an actuator states
#                       only what differs (e.g. `limits: {position_max_rad: 1.2}` replaces that
#                       one key and keeps the other default limits).
#   actuators:          the PD-controlled actuators, in the order of the hardware channels.
#   joints:             kinematic joint names: every actuator plus the coupled joints.
#   couplings:          a kinematic joint that follows an actuator, q_joint = ratio * q_actuator.
#   homing_sequence:    groups of actuators homed together, one group after the other.
#   kinematics:         owned by the host kinematics code; the HAL loader skips it.
#   daq:                the DAQ board layout for `skillsynth-rt --hal daq` (drivers/daq);
#                       here a file name, relative to this file. The HAL loader skips it.
#
# Units are SI (rad, rad/s, A, V, N m, kg m^2, s) unless the key says otherwise.
#
# NOMINAL VALUES: Oztop et al. publish the hand's structure (16 DOF, distal coupling),
# the 500 Hz PD loop, counter boards for the encoders, A/D for the motor currents and
# D/A for the motor voltages, but not the encoder resolution, gear ratios, motor
# constants, link inertias or current limits. Every such value below is NOMINAL
# (a plausible small coreless DC motor with a 1:100 gearhead) and says so; replace
# them from the Gifu Hand III datasheet before driving the real hand.

name: gifu_hand
period_ns: 2000000     # 500 Hz PD loop (Oztop et al.)
rt_priority: 80        # SCHED_FIFO
cpu: -1                # no affinity by default; set the isolated core on the RT box
velocity_filter_hz: 50.0
# Bound the bench step test checks (see the gains derivation below: the loop is
# critically damped, so any overshoot comes from sampling and filter lag).
max_overshoot_rad: 0.005

safety:
  setpoint_timeout_s: 0.2        # 6 periods of a 30 Hz stream
  overrun_fault_limit: 5
  encoder_jump_rad: 0.1          # 50 rad/s in one 2 ms cycle: impossible, so a sensor fault
  stuck_encoder_time_s: 0.2
  stuck_encoder_current_a: 0.25  # half the current limit
  position_margin_rad: 0.05
  enable_ramp_s: 0.5
  hold_damping_a_s_per_rad: 0.0  # 0 = use kd
  stall_fault_s: 0.1             # one cycle 50 periods late is a FAULT (bench runs are not RT)
  lost_frame_tolerance: 2        # a 16-bit counter board answering late twice in a row, at most
  current_filter_s: 0.01

actuator_defaults:
  # NOMINAL: 128-line quadrature encoder on the motor (512 counts/rev) through a
  # 1:100 gearhead = 51200 counts per joint revolution (123 urad per count). The
  # 16-bit counter boards wrap every 1.28 joint revolutions; the decoder unwraps.
  encoder:
    counts_per_rev: 512
    gear_ratio: 100
    sign: 1
    offset_rad: 0.0      # joint angle at counter 0 (the power-on pose); calibrate per joint
    counter_bits: 16
  # NOMINAL: 16-bit A/D, +-10 V, current sensor 0.1 A/V: +-1 A full scale
  # (twice the current limit, so saturation means a fault, not a normal peak).
  adc:
    bits: 16
    volts_min: -10.0
    volts_max: 10.0
    amps_per_volt: 0.1
    offset_a: 0.0
  # The D/A drives motor VOLTAGE through an amplifier of gain amplifier_gain_v_per_v.
  # A current command i maps to the voltage that drives i at standstill:
  # units_per_amp = R / amplifier_gain = 20 ohm / 1 V/V = 20 V/A. +-10 V is then
  # +-0.5 A at standstill, the current limit.
  output:
    units_per_amp: 20.0
    min: -10.0
    max: 10.0
  # NOMINAL joint limits (the hand's published ranges are not in the source
  # papers): flexion -10..90 deg; abduction overridden per actuator below.
  limits:
    position_min_rad: -0.17
    position_max_rad: 1.57
    velocity_max_rad_s: 6.0   # motor no-load speed at 10 V is 12.5 rad/s at the joint
    current_max_a: 0.5        # NOMINAL: small coreless motor, continuous rating class
    # Reference bound: below the 770 rad/s^2 that 0.5 A gives at standstill
    # (0.8 N m/A x 0.5 A / 5.2e-4 kg m^2, see the gains below). NOMINAL.
    acceleration_max_rad_s2: 600.0
  # PD gains, derived for the nominal plant below (same for every joint because
  # the reflected rotor inertia dominates the link inertia):
  #   N = 100, kt = ke = 8e-3 N m/A, R = 20 ohm, J_rotor = 5e-8 kg m^2
  #   J   = J_link + N^2 J_rotor = 2e-5 + 5e-4             = 5.2e-4 kg m^2
  #   K_t = N kt (torque per amp at the joint)             = 0.8 N m/A
  #   b   = N^2 kt ke / R (back-EMF, voltage drive) + b_v  = 0.032 + 0.002 = 0.034 N m s/rad
  #   closed loop: J q'' + (b + K_t kd) q' + K_t kp q = K_t kp q_des
  #   choose wn = 50 rad/s, zeta = 1 (critically damped):
  #     kp = wn^2 J / K_t          = 2500 * 5.2e-4 / 0.8          = 1.6 A/rad
  #     kd = (2 zeta wn J - b)/K_t = (0.052 - 0.034) / 0.8        = 0.022 A s/rad
  #   2 % settling time ~ 5.8 / wn = 0.12 s. Checked on the hal/mock plant (2 ms
  #   loop, encoder quantisation, 50 Hz velocity filter, 0.5 A saturation): a
  #   0.2 rad step on every joint settles to 2 % in 0.126 s (worst joint) with no
  #   overshoot; a 0.05 rad step in 0.16 s. The final error is the Coulomb dead
  #   band, coulomb / (K_t kp) = 0.8 mrad.
  gains:
    kp_a_per_rad: 1.6
    kd_a_s_per_rad: 0.022
  # NOMINAL bench plant (hal/mock): a 13 mm-class coreless DC motor.
  plant:
    torque_constant_nm_per_a: 0.008
    back_emf_v_s_per_rad: 0.008
    winding_resistance_ohm: 20.0
    rotor_inertia_kg_m2: 5.0e-8
    link_inertia_kg_m2: 2.0e-5    # overridden per actuator below
    viscous_nm_s_per_rad: 0.002
    coulomb_nm: 0.001
    amplifier_gain_v_per_v: 1.0
    adc_noise_a: 0.0005
  # Homing (docs/safety.md, Homing): the counters are incremental, so at power-up
  # the controller does not know the angles and refuses to enable until every
  # joint is homed (`skillsynth home`). Hard-stop method: at 0.5 rad/s with the
  # PD clamped to 0.15 A (below the stuck-encoder current, 0.25 A), towards the
  # lower (extension) stop; the stop is a measured current of at least 0.1 A
  # while the joint moves slower than 0.05 rad/s for 40 ms. NOMINAL: the
  # mechanical stops 0.1 rad beyond the position limits (where the bench plant
  # puts them too); replace stop_angle_rad from the hand's drawings.
  homing:
    method: hard_stop
    direction: -1
    speed_rad_s: 0.5
    current_limit_a: 0.15
    stop_current_a: 0.1
    stop_velocity_rad_s: 0.05
    stop_time_s: 0.04
    stop_angle_rad: -0.27     # position_min_rad - 0.1
    backoff_rad: 0.15         # home position -0.12 rad, inside the limits
    clearance_rad: 0.2        # first move this far off the stop side
    max_travel_rad: 2.3       # the whole range (1.74) + both stop margins + clearance
    min_travel_rad: 0.1       # a stop closer than this after the clearance move is a jam

# Hardware channel order. NOMINAL link inertias: the joint-side inertia of the
# links distal to each joint (without the coupled distal link, see couplings).
actuators:
  - name: thumb_j1
    limits: {position_min_rad: -0.17, position_max_rad: 1.57}
    plant: {link_inertia_kg_m2: 4.0e-5}
  - name: thumb_j2
    plant: {link_inertia_kg_m2: 3.0e-5}
  - name: thumb_j3
    plant: {link_inertia_kg_m2: 1.5e-5}
  - name: thumb_j4
    plant: {link_inertia_kg_m2: 5.0e-6}
  - name: index_abd
    limits: {position_min_rad: -0.35, position_max_rad: 0.35}
    homing: {direction: 1, stop_angle_rad: 0.45, max_travel_rad: 1.3}
    plant: {link_inertia_kg_m2: 3.0e-5}
  - name: index_prox
    plant: {link_inertia_kg_m2: 2.0e-5}
  - name: index_mid
    plant: {link_inertia_kg_m2: 6.0e-6}
  - name: middle_abd
    limits: {position_min_rad: -0.35, position_max_rad: 0.35}
    homing: {direction: 1, stop_angle_rad: 0.45, max_travel_rad: 1.3}
    plant: {link_inertia_kg_m2: 3.0e-5}
  - name: middle_prox
    plant: {link_inertia_kg_m2: 2.0e-5}
  - name: middle_mid
    plant: {link_inertia_kg_m2: 6.0e-6}
  - name: ring_abd
    limits: {position_min_rad: -0.35, position_max_rad: 0.35}
    homing: {direction: 1, stop_angle_rad: 0.45, max_travel_rad: 1.3}
    plant: {link_inertia_kg_m2: 3.0e-5}
  - name: ring_prox
    plant: {link_inertia_kg_m2: 2.0e-5}
  - name: ring_mid
    plant: {link_inertia_kg_m2: 6.0e-6}
  - name: little_abd
    limits: {position_min_rad: -0.35, position_max_rad: 0.35}
    homing: {direction: 1, stop_angle_rad: 0.45, max_travel_rad: 1.3}
    plant: {link_inertia_kg_m2: 3.0e-5}
  - name: little_prox
    plant: {link_inertia_kg_m2: 2.0e-5}
  - name: little_mid
    plant: {link_inertia_kg_m2: 6.0e-6}

joints:
  - thumb_j1
  - thumb_j2
  - thumb_j3
  - thumb_j4
  - index_abd
  - index_prox
  - index_mid
  - index_dist
  - middle_abd
  - middle_prox
  - middle_mid
  - middle_dist
  - ring_abd
  - ring_prox
  - ring_mid
  - ring_dist
  - little_abd
  - little_prox
  - little_mid
  - little_dist

# The distal joint of each finger is driven by the middle joint's actuator
# through a linkage. NOMINAL: ratio 1.0 and a distal link of 2e-6 kg m^2
# (about 10 g over 25 mm); the plant adds ratio^2 * inertia to the actuator.
couplings:
  - {joint: index_dist, actuator: index_mid, ratio: 1.0, link_inertia_kg_m2: 2.0e-6}
  - {joint: middle_dist, actuator: middle_mid, ratio: 1.0, link_inertia_kg_m2: 2.0e-6}
  - {joint: ring_dist, actuator: ring_mid, ratio: 1.0, link_inertia_kg_m2: 2.0e-6}
  - {joint: little_dist, actuator: little_mid, ratio: 1.0, link_inertia_kg_m2: 2.0e-6}

# One finger at a time (the thumb first), so no two fingers move at once. The
# abduction joints home towards +0.45 rad (NOMINAL: towards the thumb), index
# first: each finger then moves towards a neighbour that has already moved
# away to its own home position (+0.30 rad). A distal joint follows its middle
# joint through the linkage, so the middle joint's stop references the pair.
homing_sequence:
  - [thumb_j1, thumb_j2, thumb_j3, thumb_j4]
  - [index_abd, index_prox, index_mid]
  - [middle_abd, middle_prox, middle_mid]
  - [ring_abd, ring_prox, ring_mid]
  - [little_abd, little_prox, little_mid]

# Counter, A/D and D/A channels of every actuator on the PC's comedi boards.
daq: gifu_hand_daq.yaml

# Host kinematics (host/kinematics/kinematics_config.hpp; the HAL loader skips this key).
# Hand frame: origin at the wrist end of the palm, x towards the fingertips, y towards
# the thumb, z out of the back of the hand. Finger frame: origin on the abduction and
# proximal flexion axes, x along the straight finger, z dorsal; f_abd turns about z,
# f_prox/f_mid/f_dist flex about the turned y axis (positive curls towards the palm),
# f_dist = coupling_ratio * f_mid. Lengths m, angles rad.
# NOMINAL: Oztop et al. give the structure (thumb 4 DOF, fingers 3 DOF with the distal
# joint coupled) and the table resolution, not the dimensions. Link lengths and finger
# bases below are those of a roughly human-sized hand (Gifu Hand III is about human
# size); joint ranges are the nominal HAL limits above. Replace from the datasheet.
# CAN set-up when the hand is wired over CAN instead of the DAQ boards
# (skillsynth-rt --hal can): packed frames, four joints per frame as
# little-endian int16, so four command frames (0x210..0x213, DAC volts at
# command_scale per LSB: 10 V / 32767) and four position feedback frames
# (0x310..0x313, one encoder count per LSB: 2 pi / (512 * 100) rad) per cycle:
# worst-case 0.54 of a 1 Mbit/s bus every 2 ms. Current feedback frames would
# add four more (0.81, above max_bus_load), so on classic CAN the currents are
# not sent (current_base_id: 0) and read as 0 A. Ids NOMINAL: the hand
# controller's.
can:
  max_bus_load: 0.7
  buses:
    - {name: hand, interface: can0, bitrate: 1000000}
  packed:
    bus: hand
    command_base_id: 0x210
    feedback_base_id: 0x310
    current_base_id: 0
    command_scale: 3.0518509475997192e-4   # 10 / 32767 V per LSB
    position_scale_rad: 1.227184630308513e-4  # 2 pi / 51200
    current_scale_a: 1.0e-4
    feedback_timeout_cycles: 3

kinematics:
  model: gifu_hand
  finger:                          # shared by index, middle, ring, little (one IK table)
    links_m: [0.050, 0.030, 0.025] # NOMINAL proximal, middle, distal
    coupling_ratio: 1.0            # NOMINAL, = couplings above
    abd_range_rad: [-0.35, 0.35]   # NOMINAL, = actuator limits above
    prox_range_rad: [-0.17, 1.57]
    mid_range_rad: [-0.17, 1.57]
    table: {abduction_bins: 70, flexion_bins: 90}   # Oztop et al.: 567 000 entries
  fingers:                         # NOMINAL bases in the hand frame
    - {name: index, base: {xyz_m: [0.095, 0.028, 0.0], rpy_rad: [0, 0, 0.08]}}
    - {name: middle, base: {xyz_m: [0.100, 0.008, 0.0], rpy_rad: [0, 0, 0.0]}}
    - {name: ring, base: {xyz_m: [0.095, -0.012, 0.0], rpy_rad: [0, 0, -0.08]}}
    - {name: little, base: {xyz_m: [0.085, -0.032, 0.0], rpy_rad: [0, 0, -0.16]}}
  thumb:
    # NOMINAL: the base sits on the palm's thumb side, turned so thumb_j1 rolls the thumb
    # about an axis along the palm (opposition); thumb_j2..j4 flex in one plane.
    # Standard DH: A_i = Rz(q_i + theta_offset) Tz(d) Tx(a) Rx(alpha).
    base: {xyz_m: [0.030, 0.035, -0.010], rpy_rad: [0, 1.5707963267948966, 0]}
    joints:
      - {name: thumb_j1, d_m: 0.0, a_m: 0.0, alpha_rad: 1.5707963267948966, range_rad: [-0.17, 1.57]}
      - {name: thumb_j2, d_m: 0.0, a_m: 0.045, alpha_rad: 0.0, range_rad: [-0.17, 1.57]}
      - {name: thumb_j3, d_m: 0.0, a_m: 0.030, alpha_rad: 0.0, range_rad: [-0.17, 1.57]}
      - {name: thumb_j4, d_m: 0.0, a_m: 0.025, alpha_rad: 0.0, range_rad: [-0.17, 1.57]}

# The physics bench (host/physics, hal/mujoco; the HAL loader skips this key):
# the MJCF model of the hand and the balls is generated from this file (link
# lengths and finger bases from kinematics:, joint ranges and the motor model
# from the actuators above). Facts from a feasibility trial with MuJoCo 2.2.2
# (issue 16): finger bases flush with the palm, no initial ball overlap, joint
# armature of about 1e-3 / 7e-4 / 3e-4 kg m^2 (proximal / middle / distal) for
# a stable explicit 500 Hz PD, contact solref time constant about 0.004 s,
# friction about 1.0 on the fingers and 0.3 on the balls. Everything else is
# NOMINAL (ball sizes and masses of the study's ball set are not published:
# plausible values for a ball of that material and size).
physics:
  timestep_s: 0.001              # MuJoCo step; the 2 ms control period is 2 steps
  hand_tilt_rad: 0.26            # NOMINAL, 15 deg: palm up, fingertips down, so gravity rolls the balls towards them
  finger_radius_m: 0.008         # NOMINAL capsule radius of the finger links
  rest_flexion_rad: 0.5          # proximal and middle angle a bench run starts from (a cup, clear of the balls)
  palm: {length_m: 0.095, width_m: 0.090, centre_m: [0.055, -0.002]}  # NOMINAL; centre in the hand frame (x, y)
  armature_kg_m2: {abduction: 1.0e-3, proximal: 1.0e-3, middle: 7.0e-4, distal: 3.0e-4, thumb: 1.0e-3}  # trial
  solref_timeconst_s: 0.004      # trial
  hand_friction: 1.0             # trial
  ball_friction: 0.3             # trial
  # The study's balls (Oztop et al. used two of one kind, and swapped in a
  # wooden, a coated metal, a larger metal and a large light Styrofoam ball).
  # NOMINAL radii and masses.
  balls:
    - {name: wooden, radius_m: 0.0125, mass_kg: 0.0060}
    - {name: coated_metal, radius_m: 0.0125, mass_kg: 0.0300, friction: 0.5}
    - {name: large_metal, radius_m: 0.0150, mass_kg: 0.0500}
    - {name: styrofoam, radius_m: 0.0175, mass_kg: 0.0010, friction: 0.6}
  ball_pair: wooden              # the pair the bench starts from
  # Initial ball centres in the palm frame (x across the fingers, index side
  # positive; y towards the fingertips; z out of the palm; origin at the palm
  # centre), z measured from the ball's bottom (0 = touching the palm).
  ball_start_m: [[0.016, 0.0, 0.0005], [-0.016, 0.0, 0.0005]]
