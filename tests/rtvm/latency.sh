# rtvm group latency: cyclictest and skillsynth-rt with the same period
# (2000 us) and SCHED_FIFO priority, one after the other, histograms sent to
# the host (rtvm.latency_report compares them with scripts/latency-compare).
# Under emulation the figures say nothing of real hardware: the run proves
# the measurement path on the PREEMPT_RT kernel.
. /rtvm/lib.sh
robot=/tmp/gifu_hand.emulation.yaml
check "emulation copy of gifu_hand.yaml" emulation_config "$SKILLSYNTH_SOURCE_DIR/config/gifu_hand.yaml" "$robot"
priority=80
duration=10
mkdir -p /tmp/lat
cyclictest -m -p $priority -i 2000 -h 10000 -D $duration -q \
  --histfile=/tmp/lat/cyclictest.1.hist >/tmp/lat/cyclictest.out 2>&1
check "cyclictest -m -p $priority -i 2000 -D $duration exits 0" test $? -eq 0
check "cyclictest histogram has samples" grep -q '^# Total: *0*[1-9]' /tmp/lat/cyclictest.1.hist
skillsynth-rt --robot "$robot" --hal mock --mock-referenced --source reference --duration $duration \
  --priority $priority --histogram /tmp/lat/skillsynth.1.hist --report /tmp/lat/skillsynth.1.json \
  >/tmp/lat/skillsynth.out 2>&1
check "skillsynth-rt --priority $priority --duration $duration exits 0 (full RT set-up)" test $? -eq 0
cat /tmp/lat/skillsynth.out
check "skillsynth-rt histogram has samples" grep -q '^# Total: *0*[1-9]' /tmp/lat/skillsynth.1.hist
grep '^# \(Min\|Avg\|Max\)' /tmp/lat/cyclictest.1.hist | sed 's/^/cyclictest    /'
grep '^# \(Min\|Avg\|Max\)' /tmp/lat/skillsynth.1.hist | sed 's/^/skillsynth-rt /'
{ uname -a; echo "nproc $(nproc)"; sed "s/^/realtime /" /sys/kernel/realtime; } >/tmp/lat/kernel.txt
# The serial console is slow under emulation: send the histograms without
# their empty 1 us bins (scripts/latency-compare reads a missing bin as 0).
for f in cyclictest.1.hist skillsynth.1.hist; do
  grep -v '^[0-9]* 0*$' "/tmp/lat/$f" >"/tmp/lat/$f.sent"
  artefact "$f" "/tmp/lat/$f.sent"
done
for f in skillsynth.1.json kernel.txt; do
  artefact "$f" "/tmp/lat/$f"
done
finish
