// ros_closed_loop's checker: the landing that deckland_sim_node flew through deckland_node
// (software in the loop, lock-step on /clock) against `deckland simulate` of the same scenario
// and seed in this process. ROS time is integer nanoseconds, so the times the library sees
// through ROS differ from the in-process doubles in the last bit; the MPC's active-set
// decisions carry such differences into the landing, so the touchdowns are compared within a
// bound (~tolerance_m, the 0.05 m), not bit for bit.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_msgs/String.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <string>

#include "deckland/ros_facade/facade.hpp"

namespace {

TEST(RosClosedLoop, LandsWithinTheBoundOfTheInProcessRun) {
  ros::NodeHandle nh, pnh("~");
  std::string result;
  const ros::Subscriber sub = nh.subscribe<std_msgs::String>(
      "deckland_sim_node/result", 1,
      [&](const std_msgs::String::ConstPtr& m) { result = m->data; });
  double wait_s = 240.0;
  pnh.param("wait_s", wait_s, wait_s);
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(wait_s);
  while (ros::ok() && result.empty() && ros::WallTime::now() < deadline) {
    ros::spinOnce();
    ros::WallDuration(0.05).sleep();
  }
  ASSERT_FALSE(result.empty()) << "no result from deckland_sim_node";
  const nlohmann::json r = nlohmann::json::parse(result);

  deckland::ros_facade::Config c;
  ASSERT_TRUE(pnh.getParam("config", c.scenario_path));
  int seed = 1;
  pnh.param("seed", seed, seed);
  double tolerance_m = 0.05;
  pnh.param("tolerance_m", tolerance_m, tolerance_m);
  const deckland::ros_facade::RunSummary local =
      deckland::ros_facade::simulate_in_process(c, static_cast<std::uint64_t>(seed));

  const double ros_error = r["position_error_m"].get<double>();
  char summary[1024];
  std::snprintf(summary, sizeof summary,
                "seed %d: touchdown error %.4f m through ROS (%s), %.4f m in process (%s); "
                "input latency p50 %.0f us, p99 %.0f us over %zu messages; lock-step misses %ld",
                seed, ros_error, r["outcome"].get<std::string>().c_str(), local.position_error_m,
                local.outcome.c_str(), r["input_latency_us_p50"].get<double>(),
                r["input_latency_us_p99"].get<double>(), r["latency_samples"].get<std::size_t>(),
                r["lockstep_misses"].get<long>());
  std::printf("%s\n", summary);
  // In the test's result file too (run_rostest.sh prints it): rostest keeps no stdout.
  RecordProperty("summary", summary);
  EXPECT_TRUE(local.success) << local.outcome;
  EXPECT_TRUE(r["success"].get<bool>()) << r["outcome"];
  // A miss is a cycle that ran before every message sent for it had arrived; the lock-step
  // (deckland_msgs/LockStep) rules them out.
  EXPECT_EQ(r["lockstep_misses"].get<long>(), 0);
  EXPECT_NEAR(ros_error, local.position_error_m, tolerance_m);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "closed_loop_check");
  return RUN_ALL_TESTS();
}
