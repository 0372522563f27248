# Helpers for the scripts that run inside the RT virtual machine (busybox sh).
# Source it: . /rtvm/lib.sh   then call check/artefact, and end with `finish`.

rtvm_failures=0
rtvm_checks=0

# check NAME COMMAND...: runs COMMAND, prints "PASS NAME" or "FAIL NAME" with
# the command's output, counts the failures.
check() {
  name=$1
  shift
  rtvm_checks=$((rtvm_checks + 1))
  if out=$("$@" 2>&1); then
    echo "PASS $name"
    [ -z "$out" ] || echo "$out" | sed 's/^/    /'
  else
    rc=$?
    echo "FAIL $name (exit $rc): $*"
    [ -z "$out" ] || echo "$out" | sed 's/^/    /'
    rtvm_failures=$((rtvm_failures + 1))
  fi
}

# fail NAME MESSAGE: records a failed check that was decided by the script.
fail() {
  rtvm_checks=$((rtvm_checks + 1))
  rtvm_failures=$((rtvm_failures + 1))
  echo "FAIL $1: $2"
}

# json_number FILE KEY: the first numeric value of "KEY" in a JSON file (one
# line or pretty-printed; keys used with it are unique in their file).
json_number() {
  grep -o "\"$2\": *-\{0,1\}[0-9][0-9.e+-]*" "$1" | head -1 | sed 's/.*: *//'
}

# json_string FILE KEY: the first string value of "KEY" in a JSON file.
json_string() {
  grep -o "\"$2\": *\"[^\"]*\"" "$1" | head -1 | sed 's/.*: *"//; s/"$//'
}

# artefact NAME FILE: sends FILE to the host (base64 between marker lines on
# the serial console); toolchain/rtvm/run writes it to its artefact folder.
artefact() {
  if [ ! -f "$2" ]; then
    fail "artefact $1" "$2 does not exist"
    return
  fi
  echo "@@RTVM-ARTEFACT-BEGIN $1"
  base64 "$2"
  echo "@@RTVM-ARTEFACT-END $1"
}

# finish: prints the tally and exits 0 when every check passed, 1 otherwise.
finish() {
  echo "rtvm: $((rtvm_checks - rtvm_failures))/$rtvm_checks checks passed"
  [ "$rtvm_checks" -gt 0 ] || { echo "rtvm: no check ran"; exit 1; }
  [ "$rtvm_failures" -eq 0 ]
  exit $?
}

# emulation_config ROBOT.yaml OUT.yaml: the robot description for runs under
# emulation. A TCG virtual CPU on a loaded host stalls for up to hundreds of
# milliseconds; the consecutive-overrun fault, the stall fault and the
# setpoint watchdog would trip on the host's load, not on the code. The copy
# raises those three limits only (stall_fault_s is added when the description
# leaves it at its default); overruns and stalls are still counted and reported.
emulation_config() {
  sed -e 's/^\( *overrun_fault_limit:\) *[0-9]*/\1 1000000/' \
    -e 's/^\( *setpoint_timeout_s:\) *[0-9.]*/\1 5.0/' \
    -e '/^ *stall_fault_s:/d' "$1" >"$2.tmp" &&
    sed -e 's/^\( *\)overrun_fault_limit: 1000000.*/&\
\1stall_fault_s: 5.0/' "$2.tmp" >"$2" && rm -f "$2.tmp"
  grep -q 'overrun_fault_limit: 1000000' "$2" && grep -q 'setpoint_timeout_s: 5.0' "$2" &&
    grep -q 'stall_fault_s: 5.0' "$2"
}
