# Gifu Hand III: where each actuator's signals are on the PC's DAQ boards.
# Included from gifu_hand.yaml (`daq: gifu_hand_daq.yaml`); read by
# drivers/daq (daq_config_loader.hpp) for `skillsynth-rt --hal daq`.
# Format and start-up checks: drivers/daq/README.md.
#
# NOMINAL LAYOUT: Oztop et al. say only that the encoders are read through
# counter boards, the motor currents through A/D and the motor voltages go out
# through D/A. The boards, subdevice indices and channel order below are a
# plausible layout (one 16-channel counter board, one 16-channel differential
# A/D board, one 16-channel D/A board with a digital port); replace them with
# the real PC's (`comedi_board_info /dev/comediN` lists subdevices and ranges).
# At start-up every subdevice type, channel, range and width named here is
# checked against the boards and against the robot description (A/D range and
# bits = actuator_defaults.adc, D/A range covers output.min..max, counter width
# = encoder.counter_bits); a mismatch stops start-up naming device, subdevice
# and channel.

devices:
  - {name: counters, path: /dev/comedi0}
  - {name: analog_in, path: /dev/comedi1}
  - {name: analog_out, path: /dev/comedi2}

# Quadrature X4 encoder counters (INSN_CONFIG_SET_COUNTER_MODE with the NI
# general-purpose-counter bits; see the README for boards with other drivers).
counters:
  device: counters
  subdevice: 0
  mode: quadrature_x4
  channels:
    - {joint: thumb_j1, channel: 0}
    - {joint: thumb_j2, channel: 1}
    - {joint: thumb_j3, channel: 2}
    - {joint: thumb_j4, channel: 3}
    - {joint: index_abd, channel: 4}
    - {joint: index_prox, channel: 5}
    - {joint: index_mid, channel: 6}
    - {joint: middle_abd, channel: 7}
    - {joint: middle_prox, channel: 8}
    - {joint: middle_mid, channel: 9}
    - {joint: ring_abd, channel: 10}
    - {joint: ring_prox, channel: 11}
    - {joint: ring_mid, channel: 12}
    - {joint: little_abd, channel: 13}
    - {joint: little_prox, channel: 14}
    - {joint: little_mid, channel: 15}

# Motor currents: the current sensors' outputs, wired differentially.
# range 0 must read -10..+10 V (actuator_defaults.adc).
adc:
  device: analog_in
  subdevice: 0
  range: 0
  aref: differential
  channels:
    - {joint: thumb_j1, channel: 0}
    - {joint: thumb_j2, channel: 1}
    - {joint: thumb_j3, channel: 2}
    - {joint: thumb_j4, channel: 3}
    - {joint: index_abd, channel: 4}
    - {joint: index_prox, channel: 5}
    - {joint: index_mid, channel: 6}
    - {joint: middle_abd, channel: 7}
    - {joint: middle_prox, channel: 8}
    - {joint: middle_mid, channel: 9}
    - {joint: ring_abd, channel: 10}
    - {joint: ring_prox, channel: 11}
    - {joint: ring_mid, channel: 12}
    - {joint: little_abd, channel: 13}
    - {joint: little_prox, channel: 14}
    - {joint: little_mid, channel: 15}

# Motor voltages to the amplifiers. safe_v is written at start, on stop, on
# every fault and from the fatal-signal handler.
dac:
  device: analog_out
  subdevice: 1
  range: 0
  aref: ground
  safe_v: 0.0
  channels:
    - {joint: thumb_j1, channel: 0}
    - {joint: thumb_j2, channel: 1}
    - {joint: thumb_j3, channel: 2}
    - {joint: thumb_j4, channel: 3}
    - {joint: index_abd, channel: 4}
    - {joint: index_prox, channel: 5}
    - {joint: index_mid, channel: 6}
    - {joint: middle_abd, channel: 7}
    - {joint: middle_prox, channel: 8}
    - {joint: middle_mid, channel: 9}
    - {joint: ring_abd, channel: 10}
    - {joint: ring_prox, channel: 11}
    - {joint: ring_mid, channel: 12}
    - {joint: little_abd, channel: 13}
    - {joint: little_prox, channel: 14}
    - {joint: little_mid, channel: 15}

# Watchdog line toggled every cycle: an external relay (retriggerable
# monostable) keeps the amplifiers enabled only while it keeps toggling.
# Wiring in drivers/daq/README.md. Remove this key only on a bench without
# motors: start-up then warns that a crash leaves the last voltage on them.
watchdog:
  device: analog_out
  subdevice: 2
  channel: 0
