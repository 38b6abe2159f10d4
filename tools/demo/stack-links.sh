# SPDX-License-Identifier: Apache-2.0
# How a stack of sdh-sim and sdh-teleopd is wired, on TCP or on vcan: shared by run-stack and the
# stack tests (tests/daemon/stack-session.sh). Sourced, not run.

# sdh-sim's options for the transport $1: TCP on loopback, on ports of the kernel's choosing, or
# the CAN interface $2. Sets the array sim_transport_args.
set_sim_transport_args() {
  if [ "$1" = tcp ]; then
    sim_transport_args=(--tcp --sdh2-port 0 --tactile-port 0)
  else
    sim_transport_args=(--interface "$2")
  fi
}

# The daemon configuration's [links.joints] and [links.tactile] for the sdh-sim whose standard
# output is in $3: on TCP to the ports it printed, on CAN on the interface $2 (the tactile
# stream on CAN is this project's own extension, which the emulator serves: named, since the
# daemon's default is a real hand's serial port).
links_config() {
  if [ "$1" = tcp ]; then
    local sdh2_port tactile_port
    sdh2_port=$(sed -n 's/.*sdh2 port \([0-9]*\).*/\1/p' "$3")
    tactile_port=$(sed -n 's/.*tactile port \([0-9]*\).*/\1/p' "$3")
    printf '%s\n' '[links.joints]' 'transport = "tcp"' 'host = "127.0.0.1"' "port = $sdh2_port" \
      '[links.tactile]' 'transport = "tcp"' 'host = "127.0.0.1"' "port = $tactile_port"
  else
    printf '%s\n' '[links.joints]' "interface = \"$2\"" '[links.tactile]' 'transport = "can"' "interface = \"$2\""
  fi
}
