# rtvm group can_controller: the CAN backend for real, over the kernel's
# SocketCAN: skillsynth-drive-sim emulates the UR5's six CiA 402 drives on
# vcan0/vcan1 in one process, skillsynth-rt --hal can drives them from another
# (NMT, SDO set-up, SYNC + RPDO/TPDO every cycle, heartbeats), then one drive
# goes silent and the controller must end in FAULT naming it, outputs safe.
. /rtvm/lib.sh
robot=/tmp/ur5.emulation.yaml
check "emulation copy of ur5.yaml" emulation_config "$SKILLSYNTH_SOURCE_DIR/config/ur5.yaml" "$robot"
# Under software emulation a process can sleep for a hundred milliseconds: the
# drives' and the backend's timeouts are raised too (the copy is for this VM
# only; the bench tests keep the description's values).
sed -i -e 's/^\( *consumer_heartbeat_s:\) *[0-9.]*/\1 2.0/' \
  -e 's/^\( *feedback_timeout_cycles:\) *[0-9]*/\1 50/' \
  -e 's/^\( *sdo_timeout_s:\) *[0-9.]*/\1 1.0/' \
  -e 's/^\( *state_timeout_s:\) *[0-9.]*/\1 5.0/' \
  -e '/^ *lost_frame_tolerance:/d' \
  -e 's/^\( *\)stall_fault_s: 5.0/&\
\1lost_frame_tolerance: 100/' "$robot"
# The emulated drives answer a SYNC late now and then (the emulated CPU
# stalls), so a TPDO1's position can be several SYNCs newer than the stamp the
# backend gives it (the last SYNC: on a real bus a drive answers within the
# cycle); the velocity estimate and the step per cycle then spike. The copy
# raises the velocity and encoder-jump limits (the sine below moves at
# 0.31 rad/s); the fault matrix tests the limits.
sed -i -e 's/^\( *velocity_max_rad_s:\) *[0-9.]*/\1 30.0/' \
  -e 's/^\( *encoder_jump_rad:\) *[0-9.]*/\1 1.0/' "$robot"
check "emulation timeouts in the copy" sh -c "grep -q 'feedback_timeout_cycles: 50' $robot && \
  grep -q 'lost_frame_tolerance: 100' $robot"
for i in 0 1; do
  check "vcan$i up" sh -c "ip link add dev vcan$i type vcan && ip link set vcan$i up"
done

# Real drives are hardware of their own: where the image has chrt, the
# emulator runs above the controller's RT priority (80) so that it answers
# each SYNC first; busybox-static's build has no chrt, and the raised
# velocity limit above covers the late answers.
sim_prefix=
if chrt -f 90 true 2>/dev/null; then sim_prefix="chrt -f 90"; fi
echo "drive emulator: ${sim_prefix:-SCHED_OTHER (no chrt in the image)}"

candump -L -T 60000 vcan0 >/tmp/candump.log 2>&1 &
dump=$!

# 1. Six drives, 4 s of a sine on every joint.
$sim_prefix skillsynth-drive-sim --robot "$robot" --bus vcan0 vcan1 --duration 30 --json >/tmp/sim.json \
  2>/tmp/sim.err &
sim=$!
sleep 1
skillsynth-rt --robot "$robot" --hal can --can-iface vcan0 vcan1 --source reference \
  --reference sine --sine-amplitude-rad 0.1 --auto-enable --duration 4 --allow-non-rt \
  --report /tmp/can-rt.json >/tmp/can-rt.out 2>&1
rc=$?
cat /tmp/can-rt.out
check "skillsynth-rt --hal can over vcan0/vcan1 exits 0 (got $rc)" test "$rc" -eq 0
check "ran ENABLED to the end (state $(json_string /tmp/can-rt.json safety_state))" \
  test "$(json_string /tmp/can-rt.json safety_state)" = ENABLED
check "no fault ($(json_string /tmp/can-rt.json fault))" test "$(json_string /tmp/can-rt.json fault)" = none
# Under emulation a cycle often overruns; the periods it skipped are counted.
cycles=$(json_number /tmp/can-rt.json cycles)
skipped=$(json_number /tmp/can-rt.json skipped_periods)
check "every period ran or was counted skipped ($cycles + $skipped of 2000)" \
  sh -c "[ $((${cycles:-0} + ${skipped:-0})) -ge 1950 ] && [ ${cycles:-0} -ge 200 ]"
samples=$(json_number /tmp/can-rt.json tracking_samples)
check "tracked the sine ($samples samples)" sh -c "[ ${samples:-0} -ge 500 ]"
check "outputs safe after the run" grep -q '"final_outputs_safe": true' /tmp/can-rt.json
kill -INT $sim
wait $sim
artefact can_rt_report.json /tmp/can-rt.json
artefact drive_sim.json /tmp/sim.json

# 2. A dead drive: the elbow (node 3 on vcan0) stops sending its TPDO1 8 s
# after the emulator started (the drives' set-up and enable take a few seconds
# under emulation; then the enable ramp); the backend must fault it within
# feedback_timeout_cycles and the controller end in FAULT naming joint 2.
$sim_prefix skillsynth-drive-sim --robot "$robot" --bus vcan0 vcan1 --duration 30 --drop-tpdo elbow@8 \
  >/tmp/sim2.out 2>&1 &
sim=$!
sleep 1
skillsynth-rt --robot "$robot" --hal can --can-iface vcan0 vcan1 --source reference \
  --reference sine --sine-amplitude-rad 0.1 --auto-enable --duration 12 --allow-non-rt \
  --report /tmp/can-dead.json >/tmp/can-dead.out 2>&1
rc=$?
cat /tmp/can-dead.out
kill -INT $sim 2>/dev/null
wait $sim
check "dead drive: skillsynth-rt reports the fault (exit $rc)" test "$rc" -ne 0
check "dead drive: FAULT (state $(json_string /tmp/can-dead.json safety_state))" \
  test "$(json_string /tmp/can-dead.json safety_state)" = FAULT
fault=$(json_string /tmp/can-dead.json fault)
check "dead drive: fault is the missing feedback (got $fault)" \
  sh -c "[ '$fault' = lost_frames ] || [ '$fault' = hal_error ]"
check "dead drive: the elbow is named (fault_joint $(json_number /tmp/can-dead.json fault_joint))" \
  test "$(json_number /tmp/can-dead.json fault_joint)" = 2
check "dead drive: outputs safe after the run" grep -q '"final_outputs_safe": true' /tmp/can-dead.json
artefact can_dead_drive.json /tmp/can-dead.json

kill -INT $dump 2>/dev/null
wait $dump
check "candump saw SYNC frames (080) on vcan0" grep -q ' vcan0 080#' /tmp/candump.log
check "candump saw the elbow's TPDO1 (183)" grep -q ' vcan0 183#' /tmp/candump.log
# The whole log is megabytes, and artefacts travel base64 over the emulated
# serial console: its start (NMT, SDO set-up, the first cycles) and its end
# (the dead drive) only.
echo "candump: $(wc -l </tmp/candump.log) frames on vcan0"
{ head -n 3000 /tmp/candump.log; echo "# ..."; tail -n 2000 /tmp/candump.log; } | gzip -c >/tmp/candump.log.gz
artefact candump.head_tail.log.gz /tmp/candump.log.gz
finish
