# rtvm group registered: the test programs other areas registered with the
# SKILLSYNTH_RTVM_TESTS property (toolchain/rtvm/README.md), each run once
# inside with vcan0 and vcan1 up and /dev/comedi0 attached to comedi_test.
. /rtvm/lib.sh
for dev in vcan0 vcan1; do
  check "$dev up" sh -c "ip link add dev $dev type vcan && ip link set $dev up"
done
check "comedi_config /dev/comedi0 comedi_test" comedi_config /dev/comedi0 comedi_test
found=0
for t in /opt/skillsynth/tests/*; do
  [ -x "$t" ] || continue
  found=$((found + 1))
  check "$(basename "$t")" "$t"
done
[ "$found" -gt 0 ] || fail "registered tests" "none in /opt/skillsynth/tests"
finish
