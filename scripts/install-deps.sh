#!/usr/bin/env bash
# Installs every Debian 12 package burrow's build, tests and benchmarks need. Idempotent: packages
# already present are skipped, and apt-get runs only when something is missing.
#   scripts/install-deps.sh          # core build + tests + benchmarks
#   BURROW_WITH_ROS=1 scripts/install-deps.sh   # also the ROS 1 adapter's packages
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libnanoflann-dev libyaml-cpp-dev libcli11-dev libfmt-dev libspdlog-dev
  nlohmann-json3-dev libtbb-dev
  libpcl-dev libembree-dev libassimp-dev liboctomap-dev libcairo2-dev
  libgtest-dev libgmock-dev libbenchmark-dev librapidcheck-dev
  # bench_vehicle's Bullet prototype (docs/vehicle.md "Engine choice")
  libbullet-dev
  # burrow::sysid's gain search (derivative-free optimisers; the C API)
  libnlopt-dev
  # the ctest labelled slurm starts a one-node Slurm cluster on localhost (docs/scaling.md)
  slurm-wlm munge
  # the report's browser test (ctest -L browser): headless Chromium, driven from Python over
  # the DevTools pipe
  chromium python3
)
if [[ "${BURROW_WITH_ROS:-0}" == "1" ]]; then
  # ROS 1 Noetic as Debian 12 packages it.
  packages+=(ros-core-dev libroscpp-dev librosbag-dev ros-message-generation python3-rostest
    libtf2-ros-dev libsensor-msgs-dev libnav-msgs-dev libgeometry-msgs-dev
    libvisualization-msgs-dev libstd-srvs-dev libros-rosgraph-msgs-dev rosbash python3-roslaunch
    ros-std-msgs python3-rosbag
    # rostopic echo / hz on every topic: the tools and the Python message classes (genpy also
    # generates burrow_msgs' Python)
    python3-rostopic python3-genpy python3-std-msgs python3-sensor-msgs python3-geometry-msgs
    python3-nav-msgs python3-visualization-msgs python3-rosgraph-msgs python3-tf2-msgs
    # RViz, and a virtual screen to test its shipped config on (xwd + ImageMagick: screenshots)
    rviz xvfb x11-apps imagemagick
    # rosbag's headers include the ROS 2 pluginlib/class_loader Debian builds it with
    librcpputils-dev librcutils-dev libament-index-cpp-dev)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then
  SUDO="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
