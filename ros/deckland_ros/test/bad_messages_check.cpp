// ros_bad_messages' checker: while deckland_sim_node flies a landing through deckland_node, it
// plays a fixed sequence of bad messages onto deckland_node's inputs (a NaN pose, a wrong
// frame_id, a stamp from the future, a stamp 10 s old, a zero covariance) and checks that
// each is refused with its own verdict, counted, and that the node goes on. The simulator
// mutes every input for 2 s on entering Descent: the mission's fallback must start within that
// time (Descent -> Tracking).
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <std_msgs/String.h>

#include <map>
#include <string>

#include "deckland_msgs/LandingStatus.h"

namespace {

struct Watch {
  deckland_msgs::LandingStatus last;
  bool have = false;
  bool descent_seen = false;
  ros::Time descent_entered;
  std::string fallback_reason, fallback_to;
  ros::Time fallback_at;
  std::string result;
  std::map<std::string, long> counts() const {
    std::map<std::string, long> m;
    for (std::size_t i = 0; i < last.verdict_names.size(); ++i) {
      m[last.verdict_names[i]] = last.verdict_counts[i];
    }
    return m;
  }
};

nav_msgs::Odometry good_odometry(const ros::Time& t) {
  nav_msgs::Odometry o;
  o.header.stamp = t;
  o.header.frame_id = "deckland/world";
  o.child_frame_id = "deckland/uav";
  o.pose.pose.position.z = 30.0;  // valid-looking, but every one below is spoiled
  o.pose.pose.orientation.w = 1.0;
  for (int i = 0; i < 6; ++i) {
    o.pose.covariance[static_cast<std::size_t>(7 * i)] = 1e-2;
    o.twist.covariance[static_cast<std::size_t>(7 * i)] = 1e-2;
  }
  return o;
}

bool spin_until(const std::function<bool()>& done, double wall_s) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(wall_s);
  while (ros::ok() && !done() && ros::WallTime::now() < deadline) {
    ros::spinOnce();
    ros::WallDuration(0.002).sleep();
  }
  return done();
}

TEST(RosBadMessages, EachIsRefusedCountedAndTheFallbackStarts) {
  ros::NodeHandle nh;
  Watch w;
  const ros::Subscriber status = nh.subscribe<deckland_msgs::LandingStatus>(
      "deckland_node/status", 100, [&](const deckland_msgs::LandingStatus::ConstPtr& s) {
        w.last = *s;
        w.have = true;
        if (s->state == "descent" && !w.descent_seen) {
          w.descent_seen = true;
          w.descent_entered = s->header.stamp;
        }
        if (s->transitioned && s->transition_from == "descent" && w.fallback_reason.empty() &&
            s->transition_to != "flare") {
          w.fallback_reason = s->transition_reason;
          w.fallback_to = s->transition_to;
          w.fallback_at = s->header.stamp;
        }
      });
  const ros::Subscriber result = nh.subscribe<std_msgs::String>(
      "deckland_sim_node/result", 1,
      [&](const std_msgs::String::ConstPtr& m) { w.result = m->data; });
  ros::Publisher odom = nh.advertise<nav_msgs::Odometry>("uav/odometry", 10);
  ros::Publisher tag =
      nh.advertise<geometry_msgs::PoseWithCovarianceStamped>("uav/apriltag/pose", 10);

  // The mission is under way (past the boat's history) and our publishers are connected.
  ASSERT_TRUE(spin_until(
      [&] {
        return w.have && w.last.landing_requested && odom.getNumSubscribers() > 0 &&
               tag.getNumSubscribers() > 0;
      },
      120.0));
  std::map<std::string, long> before = w.counts();
  const long received_before = w.last.messages_received;

  const ros::Time now = w.last.header.stamp;
  std::vector<nav_msgs::Odometry> bad;
  nav_msgs::Odometry m = good_odometry(now);
  m.pose.pose.position.x = std::nan("");
  bad.push_back(m);  // non_finite
  m = good_odometry(now);
  m.header.frame_id = "map";
  bad.push_back(m);  // wrong_frame
  m = good_odometry(now + ros::Duration(5.0));
  bad.push_back(m);  // from_future
  m = good_odometry(now - ros::Duration(10.0));
  bad.push_back(m);  // too_old
  m = good_odometry(now);
  m.pose.covariance.fill(0.0);
  bad.push_back(m);  // bad_covariance
  for (const auto& b : bad) odom.publish(b);
  geometry_msgs::PoseWithCovarianceStamped t;
  t.header.stamp = now;
  t.header.frame_id = "deckland/camera";
  t.pose.pose.position.z = 3.0;
  t.pose.pose.orientation.w = 1.0;
  tag.publish(t);  // bad_covariance: all zero

  // Wait until the node has counted six refusals more (or time out), then check each verdict.
  const auto refused = [&](const std::map<std::string, long>& counts) {
    long n = 0;
    for (const char* k :
         {"non_finite", "wrong_frame", "from_future", "too_old", "bad_covariance"}) {
      const auto it = counts.find(k);
      if (it != counts.end()) n += it->second;
    }
    return n;
  };
  const long refused_before = refused(before);
  spin_until([&] { return refused(w.counts()) >= refused_before + 6; }, 30.0);
  EXPECT_GE(w.last.messages_received, received_before + 6);
  std::map<std::string, long> after = w.counts();
  EXPECT_EQ(after["non_finite"] - before["non_finite"], 1);
  EXPECT_EQ(after["wrong_frame"] - before["wrong_frame"], 1);
  EXPECT_EQ(after["from_future"] - before["from_future"], 1);
  EXPECT_EQ(after["too_old"] - before["too_old"], 1);
  EXPECT_EQ(after["bad_covariance"] - before["bad_covariance"], 2);

  // Every input lost for 2 s in Descent: the fallback (Descent -> Tracking) within that time.
  ASSERT_TRUE(spin_until([&] { return !w.fallback_reason.empty() || !w.result.empty(); }, 240.0));
  ASSERT_TRUE(w.descent_seen);
  // Descent's fallback (Fig. 3) is Tracking: on the visual timeout, or earlier when the
  // prediction runs away from the last odometry (pad_too_far); both are Descent guards.
  EXPECT_EQ(w.fallback_to, "tracking");
  EXPECT_TRUE(w.fallback_reason == "measurement_timeout" || w.fallback_reason == "pad_too_far")
      << w.fallback_reason;
  EXPECT_LE((w.fallback_at - w.descent_entered).toSec(), 2.0);
  // The node goes on: the landing runs to its end and the node still cycles.
  ASSERT_TRUE(spin_until([&] { return !w.result.empty(); }, 240.0));
  char summary[1024];
  std::snprintf(
      summary, sizeof summary,
      "bad messages: refused %ld non_finite, %ld wrong_frame, %ld from_future, %ld too_old, "
      "%ld bad_covariance; fallback to %s (%s) %.2f s after entering descent",
      after["non_finite"], after["wrong_frame"], after["from_future"], after["too_old"],
      after["bad_covariance"], w.fallback_to.c_str(), w.fallback_reason.c_str(),
      (w.fallback_at - w.descent_entered).toSec());
  std::printf("%s\n", summary);
  // In the test's result file too (run_rostest.sh prints it): rostest keeps no stdout.
  RecordProperty("summary", summary);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "bad_messages_check");
  return RUN_ALL_TESTS();
}
