#!/usr/bin/env bash
# check_launch_files.sh PKG_PARENT LAUNCH_DIR: every launch file parses and its nodes resolve to
# executables of the burrow_ros package in the build tree, with the optional nodes switched on
# too (the hybrid stack, the terrain node, the mapper, the mobility services).
set -euo pipefail
export ROS_PACKAGE_PATH="$1:${ROS_PACKAGE_PATH:-/usr/share}"
export ROS_HOME=$(mktemp -d)
trap 'rm -rf "${ROS_HOME}"' EXIT

# check FILE EXPECTED_NODE... -- ARGS...: the file parses with ARGS, every node it names
# resolves, and each EXPECTED_NODE is among them.
check() {
  local f=$1
  shift
  local expected=()
  while [[ $# -gt 0 && $1 != "--" ]]; do
    expected+=("$1")
    shift
  done
  [[ $# -gt 0 ]] && shift
  echo "== ${f} $*"
  local nodes
  nodes=$(roslaunch --nodes "${f}" "$@")
  echo "${nodes}"
  for n in ${nodes}; do
    roslaunch --args "${n}" "${f}" "$@" >/dev/null
  done
  for e in "${expected[@]}"; do
    if ! grep -qx "${e}" <<<"${nodes}"; then
      echo "check_launch_files: ${f} $* does not launch ${e}" >&2
      exit 1
    fi
  done
}

for f in "$2"/*.launch; do
  check "${f}"
done
launch=$2
check "${launch}/sim.launch" /mobility_services /local_mapper -- mapper:=true mobility:=true
check "${launch}/sim.launch" /mid_level_planner /terrain -- hybrid:=true terrain:=true \
  mobility:=true 'goal:=[11.0, 0.0, 0.3]'
check "${launch}/vehicle.launch" /mid_level_planner /terrain /local_mapper -- hybrid:=true \
  terrain:=true mapper:=true
check "${launch}/vehicle.launch" /mid_level_planner /controller /mission -- hybrid:=true \
  controller:=true explore:=true
check "${launch}/vehicle.launch" /mobility_services /controller -- controller:=true
# The exploration mission needs the mid-level planner, which consumes its goals.
if roslaunch --nodes "${launch}/vehicle.launch" explore:=true | grep -qx /mission; then
  echo "check_launch_files: vehicle.launch explore:=true without hybrid launches mission_node" >&2
  exit 1
fi
# A hybrid graph never runs the stand-alone mobility services beside the embedded ones.
for f in sim.launch vehicle.launch; do
  if roslaunch --nodes "${launch}/${f}" hybrid:=true mobility:=true | grep -qx /mobility_services; then
    echo "check_launch_files: ${f} hybrid:=true also launches mobility_services" >&2
    exit 1
  fi
done
# The hybrid local planner's setpoint goes to the relay, not straight to the controller.
args=$(roslaunch --args /local_planner "${launch}/vehicle.launch" hybrid:=true)
if ! grep -q "position_target:=planner_target" <<<"${args}"; then
  echo "check_launch_files: hybrid local planner not remapped to planner_target: ${args}" >&2
  exit 1
fi
