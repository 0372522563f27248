# rtvm group dds: skillsynth-rt (--hal mock, --source dds) and skillsynth
# status/command/play over loopback Cyclone DDS (config/dds/loopback.xml,
# CYCLONEDDS_URI set by init), inside the PREEMPT_RT box.
. /rtvm/lib.sh
robot=/tmp/gifu_hand.emulation.yaml
check "emulation copy of gifu_hand.yaml" emulation_config "$SKILLSYNTH_SOURCE_DIR/config/gifu_hand.yaml" "$robot"
domain=7
check "lo is UP" sh -c 'ip link show lo | grep -q UP'
check "CYCLONEDDS_URI names an existing file" test -f "${CYCLONEDDS_URI#file://}"

skillsynth-rt --robot "$robot" --hal mock --mock-referenced --source dds --domain $domain --duration 60 \
  --report /tmp/dds-rt.json >/tmp/dds-rt.out 2>&1 &
rt=$!
skillsynth status --domain $domain --timeout 30 --json >/tmp/status0.json 2>/tmp/status0.err
check "skillsynth status finds the controller" test "$(json_string /tmp/status0.json robot)" = gifu_hand
check "skillsynth command enable is acknowledged" skillsynth command enable --robot gifu_hand --domain $domain

# A 3 s, 30 Hz recording: every actuator moves smoothly from 0.1 to 0.15 rad
# (smoothstep 3x^2 - 2x^3; busybox awk has no sin()).
names=$(sed -n '/^actuators:/,/^[a-z]/s/^  - name: *\([a-z0-9_]*\).*/\1/p' "$robot")
awk -v names="$names" 'BEGIN {
  n = split(names, j, " "); printf "t"; for (i = 1; i <= n; i++) printf ",%s_rad", j[i]; print ""
  for (k = 0; k <= 90; k++) { t = k / 30; x = k / 90; q = 0.1 + 0.05 * (3 * x * x - 2 * x * x * x)
    printf "%.6f", t; for (i = 1; i <= n; i++) printf ",%.6f", q; print "" } }' >/tmp/ramp.csv
check "recording has 16 joints" test "$(head -1 /tmp/ramp.csv | tr ',' '\n' | grep -c _rad)" -eq 16
check "recording has 91 rows of 17 columns" \
  test "$(awk -F, 'NR > 1 && NF == 17' /tmp/ramp.csv | wc -l)" -eq 91
skillsynth play /tmp/ramp.csv --domain $domain --json >/tmp/play.json 2>/tmp/play.err
rc=$?
cat /tmp/play.err /tmp/play.json
check "skillsynth play exits 0" test "$rc" -eq 0
sent=$(json_number /tmp/play.json setpoints_sent)
check "play sent the 91 samples (got $sent)" test "${sent:-0}" -ge 91
skillsynth status --domain $domain --json >/tmp/status1.json 2>&1
cat /tmp/status1.json
# Setpoints are best-effort, KEEP_LAST 1 (proto/README.md): a newer sample
# replaces one the comms thread has not taken yet, which happens whenever the
# emulated CPU stalls. Most arrive; more than were sent would be a bug.
received=$(json_number /tmp/status1.json setpoints_received)
check "controller received most of them (setpoints_received $received of 91)" \
  sh -c "[ ${received:-0} -ge 60 ] && [ ${received:-0} -le 92 ]"
applied=$(json_number /tmp/status1.json setpoints_applied)
check "controller applied them (setpoints_applied $applied)" test "${applied:-0}" -ge 1
check "no setpoint rejected" test "$(json_number /tmp/status1.json setpoints_rejected)" = 0
state=$(json_string /tmp/status1.json state)
# After play's last (HOLD) setpoint the supervisor holds or, once the stream's
# owner is gone, disables; FAULT or ESTOP would be a failure of the run.
check "controller not in FAULT or ESTOP after play (got $state)" \
  sh -c "[ '$state' = HOLD ] || [ '$state' = ENABLED ] || [ '$state' = DISABLED ]"
kill -INT $rt
wait $rt
rc=$?
cat /tmp/dds-rt.out
check "skillsynth-rt ends 0 on SIGINT" test "$rc" -eq 0
check "report: rt_ok true (RT set-up with DDS threads)" grep -q '"rt_ok": true' /tmp/dds-rt.json
check "report: the setpoints received, as status said" \
  test "$(json_number /tmp/dds-rt.json setpoints_sent)" -ge "${received:-1}"
check "report: RT thread minor page faults 0" test "$(json_number /tmp/dds-rt.json rt_thread_minor_faults)" = 0
artefact dds_report.json /tmp/dds-rt.json
finish
