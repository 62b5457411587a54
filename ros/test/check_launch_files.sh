#!/usr/bin/env bash
# check_launch_files.sh PKG_PARENT LAUNCH_DIR: every launch file parses and its nodes resolve to
# executables of the burrow_ros package in the build tree.
set -euo pipefail
export ROS_PACKAGE_PATH="$1:${ROS_PACKAGE_PATH:-/usr/share}"
export ROS_HOME=$(mktemp -d)
trap 'rm -rf "${ROS_HOME}"' EXIT
for f in "$2"/*.launch; do
  echo "== ${f}"
  roslaunch --nodes "${f}"
  for n in $(roslaunch --nodes "${f}"); do
    roslaunch --args "${n}" "${f}" >/dev/null
  done
done
# The optional nodes of the full-stack file too.
roslaunch --nodes "$2/sim.launch" mapper:=true mobility:=true
for n in $(roslaunch --nodes "$2/sim.launch" mapper:=true mobility:=true); do
  roslaunch --args "${n}" "$2/sim.launch" mapper:=true mobility:=true >/dev/null
done
