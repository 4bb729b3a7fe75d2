#!/usr/bin/env bash
# The distributed mode on one host: the simulator, the master and one agent per UAV as separate
# processes over Cyclone DDS on loopback. Usage: scripts/distributed-demo.sh OUT_DIR [args for every process]
# (e.g. --seed 4 --domain 7; a scenario file through SCENARIO=FILE; PERCEPTION=camera to send
# the agents frames instead of detections; VEHICLES=mavlink-px4 or mavlink-ardupilot to fly every
# vehicle through an emulated autopilot over MAVLink 2 on UDP, from MAVLINK_PORT (14540) up, signed
# when KEYS=DIR holds a <uav>.key per vehicle; VEHICLES=px4-dds for an emulated PX4 on its DDS
# topics, vehicle i as PX4 instance i; CAMERAS=gstreamer, with PERCEPTION=camera, to stream each
# camera through GStreamer to the agent's VideoCapture, from CAMERA_PORT (5600) up;
# MANIPULATORS=pty for each arm and basket behind an emulated controller on a pseudo-terminal,
# driven by the agent over the serial protocol). The run folder is OUT_DIR/run; each process's
# output OUT_DIR/*.log.
set -euo pipefail
out=${1:?usage: $0 OUT_DIR [args]}
shift
here=$(cd "$(dirname "$0")/.." && pwd)
bin=${INTERCEPTOR_BIN:-$here/build/bin/interceptor}
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$here/config/dds/cyclonedds-loopback.xml}
mkdir -p "$out"
uavs=$("$bin" config show ${SCENARIO:-} | sed -n 's/^ *- *{id: *\([A-Za-z0-9_]*\).*/\1/p')
[ -n "${SCENARIO:-}" ] && set -- --scenario "$SCENARIO" "$@"
vehicles=${VEHICLES:-native}
port=${MAVLINK_PORT:-14540}
sim_vehicle_args=(--vehicles "$vehicles")
[[ "$vehicles" == mavlink-* ]] && sim_vehicle_args+=(--mavlink-port "$port")
[ -n "${KEYS:-}" ] && sim_vehicle_args+=(--vehicle-keys "$KEYS")
cameras=${CAMERAS:-dds}
manipulators=${MANIPULATORS:-sim}
sim_args=(--serve --perception "${PERCEPTION:-oracle}" "${sim_vehicle_args[@]}" --cameras "$cameras"
  --camera-port "${CAMERA_PORT:-5600}" --manipulators "$manipulators" --out "$out/run")
pids=()
"$bin" master "$@" > "$out/master.log" 2>&1 & pids+=($!)
# With streamed cameras or emulated controllers the simulator comes first: it says in
# run/devices/<uav>.args where each agent's devices are.
sim_pid=
if [ "$cameras" != dds ] || [ "$manipulators" != sim ]; then
  rm -rf "$out/run/devices"
  "$bin" sim "${sim_args[@]}" "$@" 2> "$out/sim.log" & sim_pid=$!
  for u in $uavs; do
    for _ in $(seq 600); do [ -s "$out/run/devices/$u.args" ] && break; sleep 0.1; done
    [ -s "$out/run/devices/$u.args" ] || { echo "the simulator wrote no $out/run/devices/$u.args" >&2; exit 1; }
  done
fi
i=0
for u in $uavs; do
  agent_vehicle_args=()
  if [ "$vehicles" = px4-dds ]; then  # PX4 instance i: namespace px4_i, none for the first
    agent_vehicle_args=(--vehicle px4:dds)
    [ "$i" -gt 0 ] && agent_vehicle_args=(--vehicle "px4:dds:px4_$i")
  elif [ "$vehicles" != native ]; then
    agent_vehicle_args=(--vehicle "mavlink:udpin://127.0.0.1:$((port + i))")
    [ -n "${KEYS:-}" ] && agent_vehicle_args+=(--vehicle-key "$KEYS/$u.key")
  fi
  device_args=()
  [ -n "$sim_pid" ] && mapfile -t device_args < "$out/run/devices/$u.args"
  "$bin" agent --uav "$u" --perception "${PERCEPTION:-oracle}" "${agent_vehicle_args[@]}" "${device_args[@]}" "$@" \
    > "$out/$u.log" 2>&1 &
  pids+=($!)
  i=$((i + 1))
done
if [ -n "$sim_pid" ]; then
  wait "$sim_pid"
else
  "$bin" sim "${sim_args[@]}" "$@" 2> "$out/sim.log"
fi
for p in "${pids[@]}"; do wait "$p" || echo "process $p exited with $?" >&2; done
