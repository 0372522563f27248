# rtvm group socketcan: SocketCAN at the kernel level: vcan0 made and brought
# up through netlink, frames sent with cansend and read back with candump.
. /rtvm/lib.sh
check "ip link add dev vcan0 type vcan" ip link add dev vcan0 type vcan
check "ip link set vcan0 up" ip link set vcan0 up
check "vcan0 is UP" sh -c 'ip link show vcan0 | grep -q "UP"'
check "AF_CAN is registered (/proc/net/can/stats)" test -e /proc/net/can/stats

candump -L -n 4 -T 10000 vcan0 >/tmp/candump.log 2>&1 &
dump=$!
sleep 1
check "cansend standard frame" cansend vcan0 123#DEADBEEF
check "cansend extended frame" cansend vcan0 1F334455#1122334455667788
check "cansend remote frame" cansend vcan0 7FF#R
check "cansend empty frame" cansend vcan0 000#
wait $dump
cat /tmp/candump.log
check "candump saw 4 frames" test "$(grep -c ' vcan0 ' /tmp/candump.log)" -eq 4
check "standard frame intact" grep -q ' vcan0 123#DEADBEEF$' /tmp/candump.log
check "extended frame intact" grep -q ' vcan0 1F334455#1122334455667788$' /tmp/candump.log
check "remote frame intact" grep -q ' vcan0 7FF#R' /tmp/candump.log
check "frames in send order" sh -c "awk '{ print \$3 }' /tmp/candump.log | tr '\n' ' ' | grep -q '^123#DEADBEEF 1F334455#1122334455667788 7FF#R[0-9]* 000# \$'"

# A burst: cangen 200 frames, candump counts them all (the kernel's vcan echo).
candump -n 200 -T 10000 vcan0 >/tmp/burst.log 2>&1 &
dump=$!
sleep 1
check "cangen 200 frames" cangen vcan0 -n 200 -g 1 -I 42A -L 8 -D i
wait $dump
check "candump received the 200 frames (got $(grep -c vcan0 /tmp/burst.log))" \
  test "$(grep -c vcan0 /tmp/burst.log)" -eq 200
artefact candump.log /tmp/candump.log
finish
