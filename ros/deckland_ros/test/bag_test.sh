#!/usr/bin/env bash
# ros_bag: a software-in-the-loop drift-moderate landing recorded by deckland_sim_node (~bag),
# read back with `rosbag info`: every recorded topic is in the bag with messages.
#   bag_test.sh ROS_BUILD_DIR
set -euo pipefail
build=$1
export PATH=/usr/bin:/bin:$PATH
set +u  # ROS setup scripts read unset variables
# shellcheck disable=SC1091
source "$build/devel/setup.bash"
set -u
work=$(mktemp -d)
export ROS_HOME=$work
trap 'rm -rf "$work"' EXIT
# roslaunch starts its own master; the launch ends with the landing (exit_after_run).
port=$((11500 + RANDOM % 400))
if ! timeout 600 roslaunch -p "$port" deckland_ros sil.launch bag:="$work/landing.bag" \
    exit_after_run:=true >"$work/launch.log" 2>&1; then
  echo "ros_bag: the launch failed" >&2
  tail -n 40 "$work/launch.log" >&2
  exit 1
fi
grep -o 'deckland_sim_node: {.*}' "$work/launch.log" || true
info=$(rosbag info "$work/landing.bag")
echo "$info"
for topic in /uav/odometry /deckland/truth/pad /deckland/truth/uav /deckland/pad_estimate \
             /deckland_node/trajectory /deckland_node/planned_trajectory /deckland_node/status /tf; do
  if ! grep -Eq "${topic} +[0-9]+ msgs" <<<"$info"; then
    echo "ros_bag: $topic is not in the bag" >&2
    exit 1
  fi
done
echo "ros_bag: ok"
