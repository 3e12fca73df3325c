#!/usr/bin/env bash
# Runs a rostest of deckland_ros against the workspace the deckland build made (ctest ros_*).
#   run_rostest.sh ROS_BUILD_DIR TEST_FILE [--seeds N ...]
# With --seeds, the test runs once per seed (seed:=N). Debian's python3 comes first on PATH:
# ROS 1's tools need its catkin_pkg and rospkg.
set -euo pipefail
build=$1
test_file=$2
shift 2
seeds=()
if [ "${1:-}" = "--seeds" ]; then
  shift
  seeds=("$@")
fi
export PATH=/usr/bin:/bin:$PATH
# shellcheck disable=SC1091
set +u  # ROS setup scripts read unset variables
source "$build/devel/setup.bash"
set -u
ROS_HOME=$(mktemp -d)
export ROS_HOME
trap 'rm -rf "$ROS_HOME"' EXIT
# Without --text rostest's exit status is the tests' (with it, it is not); the checkers'
# lines with the measured numbers are printed from the results afterwards.
status=0
if [ ${#seeds[@]} -eq 0 ]; then
  rostest deckland_ros "$test_file" || status=1
else
  for s in "${seeds[@]}"; do
    rostest deckland_ros "$test_file" "seed:=$s" || status=1
  done
fi
grep -rhoE 'name="summary" value="[^"]*"' "$ROS_HOME/test_results" 2>/dev/null |
  sed 's/^name="summary" value="//; s/"$//' || true
exit $status
