# SPDX-License-Identifier: Apache-2.0
# Shared by the scripts that run the whole stack as a lab does: sdh-sim (the emulated hand),
# sdh-teleopd and the client sdh-teleop as separate processes, on TCP or on vcan. Sourced, not
# run. The sourcing script sets `me` and calls stack_init TRANSPORT SIM DAEMON CLIENT first.
# Nothing here sleeps a fixed time to let something happen: every wait is for a state, with a
# deadline.

stack_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$stack_dir/../../tools/demo/stack-links.sh"

stack_init() {
  transport=$1 sim=$2 daemon=$3 client=$4
  iface=${SDH_VCAN_INTERFACE:-vcan0}
  work=$(mktemp -d "${TMPDIR:-/tmp}/$me.XXXXXXXX") || { echo "$me: FAIL: no temp dir" >&2; exit 1; }
  pids=()
  trap stack_cleanup EXIT
  socket=$work/command.sock
  export SDH_TELEOP_SOCKET=$socket
  daemon_pid=
}
stack_cleanup() { local p; for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; rm -rf -- "$work"; }

fail() {
  echo "$me: FAIL: $*" >&2
  # The daemon's log without the clients coming and going (every status poll is one).
  for f in "$work"/*.out "$work"/*.err; do
    [ -s "$f" ] && { echo "--- $f" >&2; grep -v "client [0-9]* \(dis\)\?connected" "$f" | tail -n 25 >&2; }
  done
  [ -s "$work/telemetry.jsonl" ] && {
    echo "--- the daemon's telemetry where its state, event, refusal or faults changed (the last 30):" >&2
    "$stack_dir/telemetry-changes" "$work/telemetry.jsonl" | tail -n 30 >&2
  }
  [ -f "$work/truth.jsonl" ] && { echo "--- first dropped line of the ground truth:" >&2; grep -m 1 '"dropped":true' "$work/truth.jsonl" >&2; }
  exit 1
}

# Waits up to $1 seconds for the command in "${@:2}" to succeed.
wait_for() {
  local deadline=$((SECONDS + $1)); shift
  until "$@"; do
    ((SECONDS < deadline)) || return 1
    sleep 0.1
  done
}
status_has() {
  [ -z "$daemon_pid" ] || kill -0 "$daemon_pid" 2>/dev/null || fail "sdh-teleopd died"
  "$client" status 2>/dev/null | grep -q -- "$1"
}
log_has() { grep -q -- "$1" "$work/daemon.err" "$work/daemon.out" 2>/dev/null; }

# The truth file's clock is the emulator's physics, which may run behind the wall clock (in the
# vcan guest it does): a drop is judged by the first line saying "dropped".
last_truth_s() { tail -n 2 "$work/truth.jsonl" | sed -n 's/^{"t_s":\([0-9.]*\),.*/\1/p' | tail -n 1; }
first_drop_s() { sed -n 's/^{"t_s":\([0-9.]*\),.*"dropped":true.*/\1/p' "$work/truth.jsonl" | head -n 1; }
not_dropped() { [ -z "$(first_drop_s)" ] || fail "the object dropped at $(first_drop_s) s of physics: $1"; }

# Starts sdh-sim on the scenario $1 with the extra options "${@:2}", writing the truth file.
start_sim() {
  local scenario=$1; shift
  set_sim_transport_args "$transport" "$iface"
  "$sim" --scenario "$scenario" --tactile-boot-s 0.5 --truth "$work/truth.jsonl" "${sim_transport_args[@]}" "$@" \
    >"$work/sim.out" 2>"$work/sim.err" &
  sim_pid=$!
  pids+=("$sim_pid")
  wait_for 20 grep -q "^sdh-sim: .* on " "$work/sim.out" || fail "sdh-sim did not come up"
}

# Writes the daemon's configuration for the running sdh-sim; $1, when given, is its links'
# sections in place of the transport's.
write_daemon_config() {
  local links=${1:-}
  [ -n "$links" ] || links=$(links_config "$transport" "$iface" "$work/sim.out")
  # Test machines are shared and not real-time (the vcan guest runs the emulator's 1 kHz loop
  # late, its tactile frames a few hundred ms apart at times, and the whole guest stalls for a
  # second or two when the host is busy), so the staleness limits are far wider than a hand's
  # defaults; the faults with the defaults have their own tests in lockstep.
  cat >"$work/sdh-teleopd.toml" <<CONF
$links
[faults]
joint_link_timeout_s = 4.0
tactile_stale_s = 3.0
[params]
max_input_age_s = 3.0
[realtime]
mode = "ignore"
[socket]
path = "$socket"
group = ""
[recorder]
directory = "$work/flight"
CONF
  "$daemon" --config "$work/sdh-teleopd.toml" --check-config >/dev/null || fail "the test's configuration is refused"
}

start_daemon() {
  "$daemon" --config "$work/sdh-teleopd.toml" >>"$work/daemon.out" 2>>"$work/daemon.err" &
  daemon_pid=$!
  pids+=("$daemon_pid")
  wait_for 60 status_has "links=up,up" || fail "the daemon did not bring the hand up"
  # Its telemetry, for fail() to show what it did; the watch ends with the daemon.
  "$client" watch >>"$work/telemetry.jsonl" 2>/dev/null &
  pids+=($!)
}

# Clears as an operator would, until the faults stay cleared: a cause may take a while to go
# (after a long silence the tactile link starts its controller's bring-up again, a few seconds
# without frames), and in the vcan guest a busy host stalls the emulator now and then.
cleared_for_a_while() { "$client" clear >/dev/null 2>&1 && sleep 2 && status_has "faults=none"; }
clear_faults() { wait_for 40 cleared_for_a_while || fail "the faults did not stay cleared after $1: $("$client" status)"; }

# Closes on the object and waits for the grasp. A link fault latched meanwhile (a stalled guest)
# is cleared and the close given again, as an operator would; a fresh core takes over a grasp
# the hand already has.
grasp() {
  local attempt
  for attempt in 1 2; do
    status_has "state=grasp" || "$client" close >/dev/null || fail "close was refused: $("$client" status)"
    wait_for 30 status_has "state=grasp .*faults=none" && return 0
    status_has "faults=none" && break
    clear_faults "a fault during the close"
  done
  fail "no grasp: $("$client" status)"
}
# Turns by $2 steps of $1 (cw or ccw) and waits until they are done.
turn() {
  "$client" "$1" "$2" >/dev/null || fail "$1 $2 was refused: $("$client" status)"
  wait_for 30 status_has "state=grasp .* queued=0" || fail "the $1 steps did not finish: $("$client" status)"
}
