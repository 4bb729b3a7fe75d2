#!/usr/bin/env bash
# ros2/interceptor_msgs against our IDL, both ways:
#   1. the committed .msg files are what tools/idl_to_ros2 writes from src/comms/idl/interceptor_msgs.idl;
#   2. ROS 2's own adapter (rosidl_adapter, Debian's rosidl-tools) translates them back to IDL,
#      and every struct has our members, types and order: the DDS types a ROS 2 graph builds from
#      the package are the ones the fleet speaks.
# Usage: ros2_msgs_test.sh IDL_TO_ROS2 SOURCE_DIR WORK_DIR. Exit 77 (skipped) without rosidl.
set -euo pipefail
tool=$1 src=$2 work=$3
idl=$src/src/comms/idl/interceptor_msgs.idl
pkg=$src/ros2/interceptor_msgs
rm -rf "$work" && mkdir -p "$work"

"$tool" msg "$idl" "$work/generated"
if ! diff -r "$work/generated" "$pkg/msg"; then
  echo "ros2/interceptor_msgs/msg is not what the IDL gives: run $tool msg $idl $pkg/msg" >&2
  exit 1
fi

if ! command -v rosidl > /dev/null; then
  echo "rosidl (Debian's rosidl-tools) is missing: scripts/install-deps.sh --test installs it" >&2
  exit 77
fi
(cd "$pkg" && rosidl translate -o "$work/rosidl" --to idl interceptor_msgs msg/*.msg > "$work/translate.log" 2>&1) ||
  { cat "$work/translate.log" >&2; exit 1; }
"$tool" check "$idl" "$work/rosidl"
