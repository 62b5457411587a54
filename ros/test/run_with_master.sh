#!/usr/bin/env bash
# run_with_master.sh PORT COMMAND...: starts a ROS master on 127.0.0.1:PORT with a private
# ROS_HOME, runs COMMAND against it, and stops the master whatever happens. Each integration test
# has a port of its own, so ctest -j runs them side by side.
set -u
port=$1
shift
export ROS_MASTER_URI="http://127.0.0.1:${port}"
export ROS_HOSTNAME=127.0.0.1
export ROS_IP=127.0.0.1
ROS_HOME=$(mktemp -d "${TMPDIR:-/tmp}/burrow-ros-${port}.XXXXXX")
export ROS_HOME
export ROS_LOG_DIR="${ROS_HOME}/log"
export PYTHONUNBUFFERED=1
rosmaster --core -p "${port}" >"${ROS_HOME}/master.log" 2>&1 &
master=$!
cleanup() {
  kill "${master}" 2>/dev/null
  wait "${master}" 2>/dev/null
  rm -rf "${ROS_HOME}"
}
trap cleanup EXIT
up=0
for _ in $(seq 1 150); do
  if /usr/bin/python3 -c "import sys, xmlrpc.client; sys.exit(xmlrpc.client.ServerProxy('${ROS_MASTER_URI}').getPid('/probe')[0] != 1)" 2>/dev/null; then
    up=1
    break
  fi
  if ! kill -0 "${master}" 2>/dev/null; then
    break
  fi
  sleep 0.1
done
if [[ ${up} -ne 1 ]]; then
  echo "run_with_master: the ROS master did not come up on port ${port}" >&2
  cat "${ROS_HOME}/master.log" >&2
  exit 1
fi
"$@"
rc=$?
if [[ ${rc} -ne 0 && -d "${ROS_LOG_DIR}" ]]; then
  echo "run_with_master: command failed (${rc}); node logs:" >&2
  tail -n 40 "${ROS_LOG_DIR}"/*.log 2>/dev/null >&2 || true
fi
exit ${rc}
