# rtvm group comedi: Comedi for real: comedi (comedi_num_legacy_minors=4) and
# comedi_test loaded by init, comedi_config attaches comedi_test to
# /dev/comedi0, comedilib sees its 8 A/D and 8 D/A channels of 16 bits and
# the D/A -> A/D loopback.
. /rtvm/lib.sh
for n in 0 1 2 3; do
  check "legacy minor /dev/comedi$n exists" test -c /dev/comedi$n
done
check "comedi_config /dev/comedi0 comedi_test" comedi_config /dev/comedi0 comedi_test
check "comedi_board_info /dev/comedi0" comedi_board_info /dev/comedi0
rtvm_comedi_probe /dev/comedi0 >/tmp/probe.txt 2>&1
rc=$?
cat /tmp/probe.txt
check "rtvm_comedi_probe exits 0 (every loopback matched)" test "$rc" -eq 0
value() { sed -n "s/^$1=//p" /tmp/probe.txt; }
check "driver comedi_test" test "$(value driver)" = comedi_test
check "8 A/D channels" test "$(value ai_channels)" = 8
check "8 D/A channels" test "$(value ao_channels)" = 8
check "A/D 16 bits (maxdata 65535)" test "$(value ai_maxdata)" = 65535
check "D/A 16 bits (maxdata 65535)" test "$(value ao_maxdata)" = 65535
check "A/D range 0 is -10..10 V" test "$(value ai_range0_min_v) $(value ai_range0_max_v)" = "-10 10"
check "loopback 8/8" test "$(value loopback_matched)" = 8/8
check "comedi_config -r /dev/comedi0 (detach)" comedi_config -r /dev/comedi0
check "after detach comedilib cannot probe /dev/comedi0" sh -c '! rtvm_comedi_probe /dev/comedi0'
finish
