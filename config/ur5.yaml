# Universal Robots UR5: 6 actuated joints on CANopen CiA 402 drives.
# Loaded by hal::loadRobotConfig; the layout (actuator_defaults merged key by key
# under each actuator, unknown keys rejected, kinematics: left to the host
# kinematics code) is described at the top of config/gifu_hand.yaml.
#
# Published (UR5 technical specifications): joint ranges +-360 deg on every joint,
# maximum joint speed 180 deg/s (3.14 rad/s).
# NOMINAL (not published by Universal Robots; replace from the drive and motor data
# before use): encoder resolution, gear ratio (a 1:101 harmonic drive is assumed),
# motor constants, rated currents, inertias and the PD gains derived from them.
#
# Drive units: the output is CiA 402 "target torque" (object 0x6071) in per mille
# of rated torque, so units_per_amp = 1000 / rated current. The measured current
# is the drive's "current actual value" (0x6078, int16 per mille of rated current);
# the CAN driver presents it as a 16-bit offset-binary code (raw + 32768), so the
# adc section maps code 0..65535 to -32768..32767 per mille ("volts" here are per
# mille units) and amps_per_volt = rated current / 1000.

name: ur5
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

# Base, shoulder and elbow (the large joint size); the wrists override below.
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
    position_min_rad: -6.283185307179586   # +-360 deg (UR5 spec)
    position_max_rad: 6.283185307179586
    velocity_max_rad_s: 3.14               # 180 deg/s (UR5 spec)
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
  - name: shoulder_pan
  - name: shoulder_lift
    gains: {kp_a_per_rad: 30.7, kd_a_s_per_rad: 6.1}   # J = 3.1: same wn and zeta
    plant: {link_inertia_kg_m2: 3.0}
  - name: elbow
    gains: {kp_a_per_rad: 10.9, kd_a_s_per_rad: 2.2}   # J = 1.1: same wn and zeta
    plant: {link_inertia_kg_m2: 1.0}
  # Wrists, NOMINAL smaller joint size: rated 2.5 A, kt 0.05 N m/A, J_rotor 2e-6.
  # J = 0.05 + 10201 * 2e-6 = 0.07 kg m^2, K_t = 5.05 N m/A, wn = 20 rad/s, zeta = 1:
  # kp = 5.5 A/rad, kd = 0.55 A s/rad.
  - name: wrist_1
    adc: {amps_per_volt: 0.0025}
    output: {units_per_amp: 400.0}
    limits: {current_max_a: 5.0}
    gains: {kp_a_per_rad: 5.5, kd_a_s_per_rad: 0.55}
    plant: &wrist_plant
      torque_constant_nm_per_a: 0.05
      back_emf_v_s_per_rad: 0.05
      winding_resistance_ohm: 50.0     # virtual, see actuator_defaults.plant
      rotor_inertia_kg_m2: 2.0e-6
      link_inertia_kg_m2: 0.05
      viscous_nm_s_per_rad: 0.05
      coulomb_nm: 0.05
      amplifier_gain_v_per_v: 0.125    # 50 / 400
  - name: wrist_2
    adc: {amps_per_volt: 0.0025}
    output: {units_per_amp: 400.0}
    limits: {current_max_a: 5.0}
    gains: {kp_a_per_rad: 5.5, kd_a_s_per_rad: 0.55}
    plant: *wrist_plant
  - name: wrist_3
    adc: {amps_per_volt: 0.0025}
    output: {units_per_amp: 400.0}
    limits: {current_max_a: 5.0}
    gains: {kp_a_per_rad: 5.5, kd_a_s_per_rad: 0.55}
    plant: *wrist_plant

joints: [shoulder_pan, shoulder_lift, elbow, wrist_1, wrist_2, wrist_3]

# CAN set-up (drivers/can): six CiA 402 drives in cyclic synchronous torque
# mode (6060h = 10), the base/shoulder/elbow on one bus and the wrists on a
# second, because all six on one 1 Mbit/s bus need a worst-case 0.725 of it
# every 2 ms cycle (SYNC + 6 RPDO1 + 6 TPDO1 with worst-case bit stuffing),
# above max_bus_load; split, each bus carries 0.378. Node ids NOMINAL: set them
# to the drives' configured ids. Targets: 6071h target torque in per mille of
# rated torque (the output section above); feedback: 6064h position actual in
# encoder counts (encoder section), 6078h current actual in per mille.
can:
  max_bus_load: 0.7
  buses:
    - {name: arm_a, interface: can0, bitrate: 1000000}
    - {name: arm_b, interface: can1, bitrate: 1000000}
  cia402:
    mode: torque
    controller_node_id: 127       # the controller's heartbeat (0x77F)
    controller_heartbeat_s: 0.02  # sent by the RT loop every 10 cycles
    consumer_heartbeat_s: 0.05    # 1016h: a drive without it for 50 ms faults and stops
    drive_heartbeat_s: 0.1        # 1017h of every drive
    feedback_timeout_cycles: 3    # TPDO1 missing 3 cycles (6 ms) => HAL fault
    sdo_timeout_s: 0.1
    state_timeout_s: 0.5
    drives:
      - {actuator: shoulder_pan, node_id: 1, bus: arm_a}
      - {actuator: shoulder_lift, node_id: 2, bus: arm_a}
      - {actuator: elbow, node_id: 3, bus: arm_a}
      - {actuator: wrist_1, node_id: 4, bus: arm_b}
      - {actuator: wrist_2, node_id: 5, bus: arm_b}
      - {actuator: wrist_3, node_id: 6, bus: arm_b}

kinematics:
  model: ur   # closed-form IK (host/kinematics/ur_ik.hpp); numerical IK works too
  source: "Universal Robots' published DH table: 'DH parameters for calculations of kinematics and dynamics', https://www.universal-robots.com/articles/ur/application-installation/dh-parameters-for-calculations-of-kinematics-and-dynamics/"
  # Standard DH: A_i = Rz(q_i + theta_offset) Tz(d) Tx(a) Rx(alpha); base = robot base frame
  # (UR's DH base, not the URDF base_link, which is turned by pi about z), tool = flange.
  # Joint ranges: +-2 pi on every joint (UR data sheets: +-360 deg).
  base: {xyz_m: [0, 0, 0], rpy_rad: [0, 0, 0]}
  tool: {xyz_m: [0, 0, 0], rpy_rad: [0, 0, 0]}
  joints:
    - {name: shoulder_pan, d_m: 0.089159, a_m: 0, alpha_rad: 1.5707963267948966, range_rad: [-6.283185307179586, 6.283185307179586]}
    - {name: shoulder_lift, d_m: 0, a_m: -0.425, alpha_rad: 0.0, range_rad: [-6.283185307179586, 6.283185307179586]}
    - {name: elbow, d_m: 0, a_m: -0.39225, alpha_rad: 0.0, range_rad: [-6.283185307179586, 6.283185307179586]}
    - {name: wrist_1, d_m: 0.10915, a_m: 0, alpha_rad: 1.5707963267948966, range_rad: [-6.283185307179586, 6.283185307179586]}
    - {name: wrist_2, d_m: 0.09465, a_m: 0, alpha_rad: -1.5707963267948966, range_rad: [-6.283185307179586, 6.283185307179586]}
    - {name: wrist_3, d_m: 0.0823, a_m: 0, alpha_rad: 0.0, range_rad: [-6.283185307179586, 6.283185307179586]}
  # Self-collision capsules for the embodiment mapping (host/learn/capsule_model.hpp).
  # NOMINAL: segments between the DH frame origins (which drop UR's sideways
  # shoulder and elbow offsets), trimmed near the joints they share with a
  # neighbour; radii approximate, not taken from a drawing.
  collision:
    source: "NOMINAL: DH-origin segments of the published DH table; radii approximate"
    min_frame_gap: 2
    capsules:
      - {name: base, frame: 0, from_m: [0, 0, 0], to_m: [0, 0, 0.03], radius_m: 0.075}
      - {name: upper_arm, frame: 2, from_m: [0.08, 0, 0], to_m: [0.31, 0, 0], radius_m: 0.055}
      - {name: forearm, frame: 3, from_m: [0.07, 0, 0], to_m: [0.32, 0, 0], radius_m: 0.045}
      - {name: wrist_1, frame: 3, from_m: [0, 0, 0.03], to_m: [0, 0, 0.10915], radius_m: 0.04}
      - {name: wrist_2, frame: 4, from_m: [0, 0, 0.03], to_m: [0, 0, 0.09465], radius_m: 0.04}
      - {name: wrist_3, frame: 5, from_m: [0, 0, 0.02], to_m: [0, 0, 0.0823], radius_m: 0.04}
