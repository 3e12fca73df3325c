/// @file
/// deckland_node: the on-board landing stack (onboard::FaaPilot, or NePilot when the
/// scenario's method is mpc-ne) as a ROS 1 node. A thin adapter: it copies messages into the
/// facade (deckland/ros_facade/facade.hpp), cycles it on a timer at the mission rate on the
/// node's clock (so /use_sim_time works), and publishes what the cycle gives. README "Flying
/// deckland on a UAV" has the topic table.
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/WrenchStamped.h>
#include <nav_msgs/Path.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/transform_broadcaster.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "deckland/ros_facade/facade.hpp"
#include "deckland_msgs/LandingStatus.h"
#include "deckland_msgs/LockStep.h"
#include "deckland_msgs/PlannedTrajectory.h"
#include "node_params.hpp"
#include "ros_convert.hpp"
#include "trajectory_msg.hpp"

namespace deckland_ros {
namespace {

using Clock = std::chrono::steady_clock;

class DecklandNode {
 public:
  DecklandNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : nh_(nh), pnh_(pnh), tb_(read_time_base(pnh)), stack_(read_config(pnh)), updater_(nh, pnh) {
    pnh_.param("auto_start", landing_requested_, false);
    pnh_.param("assume_armed", armed_, false);
    pnh_.param("lockstep", lockstep_, false);
    pnh_.param("lockstep_timeout_s", lockstep_timeout_s_, 5.0);
    // Lock-step: the inputs wait on a queue of their own, which each cycle drains until it has
    // every message the simulator sent for it (on_timer). Otherwise they are handled as they
    // arrive, on the global queue.
    ros::NodeHandle in(nh_);
    if (lockstep_) in.setCallbackQueue(&inputs_);
    const auto hints = ros::TransportHints().tcpNoDelay();
    subs_.push_back(in.subscribe("sim/lockstep", 100, &DecklandNode::on_lockstep, this, hints));
    subs_.push_back(in.subscribe("uav/odometry", 100, &DecklandNode::on_odometry, this, hints));
    subs_.push_back(in.subscribe("usv/gnss/fix", 20, &DecklandNode::on_fix, this, hints));
    subs_.push_back(
        in.subscribe("usv/gnss/fix_velocity", 20, &DecklandNode::on_fix_velocity, this, hints));
    subs_.push_back(in.subscribe("usv/imu", 100, &DecklandNode::on_usv_imu, this, hints));
    subs_.push_back(in.subscribe("uav/apriltag/pose", 20, &DecklandNode::on_tag, this, hints));
    subs_.push_back(in.subscribe("uav/uvdar/pose", 20, &DecklandNode::on_uvdar, this, hints));
    subs_.push_back(in.subscribe("uav/range", 100, &DecklandNode::on_range, this, hints));
    subs_.push_back(in.subscribe("uav/imu", 200, &DecklandNode::on_uav_imu, this, hints));
    subs_.push_back(in.subscribe("uav/thrust", 200, &DecklandNode::on_thrust, this, hints));
    subs_.push_back(in.subscribe("uav/armed", 10, &DecklandNode::on_armed, this, hints));
    trajectory_pub_ = pnh_.advertise<TrajectoryMsg>("trajectory", 10);
    planned_pub_ = pnh_.advertise<deckland_msgs::PlannedTrajectory>("planned_trajectory", 10);
    path_pub_ = pnh_.advertise<nav_msgs::Path>("planned_path", 10);
    deck_pub_ = pnh_.advertise<nav_msgs::Path>("deck_prediction", 10);
    status_pub_ = pnh_.advertise<deckland_msgs::LandingStatus>("status", 50);
    start_srv_ = pnh_.advertiseService("start_landing", &DecklandNode::on_start, this);
    abort_srv_ = pnh_.advertiseService("abort", &DecklandNode::on_abort, this);
    updater_.setHardwareID("deckland " + stack_.method());
    updater_.add("landing", this, &DecklandNode::diagnose);
    // On sim time the timer starts at the first /clock, so that its ticks fall on the
    // simulator's cycles (20 ms after it, exactly, in nanoseconds).
    ros::Time::waitForValid();
    timer_ =
        nh_.createTimer(ros::Duration(1.0 / stack_.cycle_rate_hz()), &DecklandNode::on_timer, this);
    ROS_INFO("deckland_node: %s at %.0f Hz from %s", stack_.method().c_str(),
             stack_.cycle_rate_hz(), pnh_.param<std::string>("config", "").c_str());
  }

 private:
  double now() const { return seconds(tb_, ros::Time::now()); }

  /// Counts a message and warns (throttled per topic and verdict) unless it was accepted.
  void note(const char* topic, df::Verdict v) {
    ++received_;
    // Messages that no plan follows (Idle, or a stack that cannot plan) are not a latency.
    if (arrivals_.size() > 20000) arrivals_.clear();
    arrivals_.push_back(Clock::now());
    if (v == df::Verdict::kAccepted || v == df::Verdict::kUnused) return;
    ROS_WARN_THROTTLE(1.0, "deckland_node: %s: message refused (%s)", topic, df::to_string(v));
  }
  void on_odometry(const nav_msgs::Odometry& m) {
    note("uav/odometry", stack_.add_uav_odometry(from_ros(tb_, m), now()));
  }
  void on_fix(const sensor_msgs::NavSatFix& m) {
    note("usv/gnss/fix", stack_.add_usv_gnss(from_ros(tb_, m), now()));
  }
  void on_fix_velocity(const geometry_msgs::TwistWithCovarianceStamped& m) {
    note("usv/gnss/fix_velocity", stack_.add_usv_gnss_velocity(from_ros(tb_, m), now()));
  }
  void on_usv_imu(const sensor_msgs::Imu& m) {
    note("usv/imu", stack_.add_usv_imu(from_ros(tb_, m), now()));
  }
  void on_tag(const geometry_msgs::PoseWithCovarianceStamped& m) {
    note("uav/apriltag/pose", stack_.add_apriltag(from_ros(tb_, m), now()));
  }
  void on_uvdar(const geometry_msgs::PoseWithCovarianceStamped& m) {
    note("uav/uvdar/pose", stack_.add_uvdar(from_ros(tb_, m), now()));
  }
  void on_range(const sensor_msgs::Range& m) {
    note("uav/range", stack_.add_range(from_ros(tb_, m), now()));
  }
  void on_uav_imu(const sensor_msgs::Imu& m) {
    note("uav/imu", stack_.add_uav_imu(from_ros(tb_, m), now()));
  }
  void on_thrust(const geometry_msgs::WrenchStamped& m) {
    note("uav/thrust", stack_.add_thrust(seconds(tb_, m.header.stamp), m.wrench.force.z, now()));
  }
  void on_armed(const std_msgs::Bool& m) {
    armed_ = m.data;
    ++received_;
  }
  void on_lockstep(const deckland_msgs::LockStep& m) { lockstep_msg_ = m; }

  /// Lock-step: handles the inputs until the simulator's count for tick t is in.
  void drain_inputs(const ros::Time& t) {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(lockstep_timeout_s_);
    for (;;) {
      inputs_.callAvailable(ros::WallDuration(0.0002));
      if (lockstep_msg_.header.stamp == t && received_ >= lockstep_msg_.messages_sent) return;
      if (lockstep_msg_.header.stamp > t) return;  // the simulator is past this tick
      if (!ros::ok()) return;
      if (ros::WallTime::now() > deadline) {
        ++lockstep_timeouts_;
        ROS_WARN_THROTTLE(1.0,
                          "deckland_node: lock-step: the inputs of %.3f s did not arrive (last "
                          "count %ld at %.3f s, %ld received)",
                          t.toSec(), static_cast<long>(lockstep_msg_.messages_sent),
                          lockstep_msg_.header.stamp.toSec(), received_);
        return;
      }
    }
  }
  bool on_start(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    landing_requested_ = true;
    res.success = true;
    res.message = "landing requested";
    return true;
  }
  bool on_abort(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    landing_requested_ = false;  // the state machine cancels the landing (-> Idle)
    res.success = true;
    res.message = "landing cancelled";
    return true;
  }

  void on_timer(const ros::TimerEvent&) {
    const ros::Time t_ros = ros::Time::now();
    if (lockstep_) drain_inputs(t_ros);
    const auto wall0 = Clock::now();
    const df::CycleResult& r = stack_.cycle(seconds(tb_, t_ros), landing_requested_, armed_);
    const double cycle_us = std::chrono::duration<double, std::micro>(Clock::now() - wall0).count();
    last_ = r;
    // Inputs of a stack that does not plan (Idle before the landing, Landed) wait for no
    // trajectory: they are not a latency.
    if (!r.new_plan && r.plan_status == "not_planning") arrivals_.clear();
    if (r.new_plan) publish_plan(r);
    if (!r.deck_prediction.empty()) publish_deck(t_ros, r);
    publish_status(t_ros, r, cycle_us);
    updater_.update();
  }

  void publish_plan(const df::CycleResult& r) {
    const std::string& world = stack_.frames().world;
    TrajectoryMsg traj;
    traj.header.stamp = stamp(tb_, r.plan.front().t_s);
    traj.header.frame_id = world;
    traj.use_heading = true;
    traj.fly_now = true;
    traj.loop = false;
    traj.dt = r.plan.size() > 1 ? r.plan[1].t_s - r.plan[0].t_s : 0.1;
    deckland_msgs::PlannedTrajectory planned;
    planned.header = traj.header;
    planned.disturbance_accel = vector(r.disturbance_accel);
    nav_msgs::Path path;
    path.header = traj.header;
    for (const df::PlanPoint& p : r.plan) {
      decltype(traj.points)::value_type ref;
      ref.position = point(p.position);
      ref.heading = p.heading;
      traj.points.push_back(ref);
      deckland_msgs::PlanSample s;
      s.stamp = stamp(tb_, p.t_s);
      s.position = vector(p.position);
      s.velocity = vector(p.velocity);
      s.acceleration = vector(p.acceleration);
      s.euler = vector(p.euler);
      s.euler_rate = vector(p.euler_rate);
      s.heading = p.heading;
      planned.samples.push_back(s);
      geometry_msgs::PoseStamped pose;
      pose.header.stamp = s.stamp;
      pose.header.frame_id = world;
      pose.pose.position = point(p.position);
      pose.pose.orientation = quaternion(df::quaternion_from_euler(p.euler));
      path.poses.push_back(pose);
    }
    planned_pub_.publish(planned);
    path_pub_.publish(path);
    trajectory_pub_.publish(traj);
    // The input-to-trajectory latency: from each message's arrival (wall clock) to this plan.
    const auto now = Clock::now();
    for (const auto& a : arrivals_) {
      latencies_us_.push_back(std::chrono::duration<double, std::micro>(now - a).count());
    }
    arrivals_.clear();
  }

  void publish_deck(const ros::Time& t, const df::CycleResult& r) {
    nav_msgs::Path path;
    path.header.stamp = t;
    path.header.frame_id = stack_.frames().world;
    for (const df::PadPoint& p : r.deck_prediction) {
      geometry_msgs::PoseStamped pose;
      pose.header.stamp = stamp(tb_, p.t_s);
      pose.header.frame_id = stack_.frames().world;
      pose.pose.position = point(p.position);
      pose.pose.orientation = quaternion(df::quaternion_from_euler(p.euler));
      path.poses.push_back(pose);
    }
    deck_pub_.publish(path);
    geometry_msgs::TransformStamped tf;
    tf.header.stamp = t;
    tf.header.frame_id = stack_.frames().world;
    tf.child_frame_id = stack_.frames().pad;
    tf.transform.translation = vector(r.deck_prediction.front().position);
    tf.transform.rotation = path.poses.front().pose.orientation;
    tf_.sendTransform(tf);
  }

  void publish_status(const ros::Time& t, const df::CycleResult& r, double cycle_us) {
    deckland_msgs::LandingStatus s;
    s.header.stamp = t;
    s.header.frame_id = stack_.frames().world;
    s.method = stack_.method();
    s.cycle_status = r.status;
    s.state = r.state;
    s.phase = r.phase;
    s.state_id = static_cast<std::uint8_t>(r.state_id);
    s.landing_requested = landing_requested_;
    s.transitioned = r.transitioned;
    if (r.transitioned) {
      s.transition_from = r.transition.from;
      s.transition_to = r.transition.to;
      s.transition_reason = r.transition.reason;
      s.transition_stamp = stamp(tb_, r.transition.t_s);
      s.transition_from_id = static_cast<std::uint8_t>(r.transition.from_id);
      s.transition_to_id = static_cast<std::uint8_t>(r.transition.to_id);
      s.transition_reason_id = static_cast<std::uint8_t>(r.transition.reason_id);
    }
    s.deck_prediction_valid = r.deck_prediction_valid;
    s.touchdown = r.touchdown;
    s.touchdown_stamp = stamp(tb_, r.touchdown_time_s);
    s.aborted_landings = r.aborted_landings;
    s.new_plan = r.new_plan;
    s.plan_status = r.plan_status;
    s.mpc_status = r.mpc_status;
    s.plan_status_id = static_cast<std::uint8_t>(r.plan_status_id);
    s.mpc_status_id = static_cast<std::uint8_t>(r.mpc_status_id);
    s.qp_iterations = r.qp_iterations;
    s.solve_us = r.solve_us;
    s.cycle_us = cycle_us;
    s.d_to_deck_m = r.d_to_deck_m;
    s.plans = r.plans;
    s.plan_fallbacks = r.plan_fallbacks;
    s.messages_received = received_;
    const auto counts = stack_.verdict_counts();
    for (int v = 0; v < df::kVerdictCount; ++v) {
      s.verdict_names.push_back(df::to_string(static_cast<df::Verdict>(v)));
      s.verdict_counts.push_back(counts[static_cast<std::size_t>(v)]);
    }
    s.input_latency_us = latencies_us_;
    latencies_us_.clear();
    status_pub_.publish(s);
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& d) {
    const auto counts = stack_.verdict_counts();
    long refused = 0;
    for (int v = 0; v < df::kVerdictCount; ++v) {
      const auto verdict = static_cast<df::Verdict>(v);
      if (verdict != df::Verdict::kAccepted && verdict != df::Verdict::kUnused) {
        refused += counts[static_cast<std::size_t>(v)];
      }
      d.add(std::string("messages ") + df::to_string(verdict), counts[static_cast<std::size_t>(v)]);
    }
    d.add("state", last_.state);
    if (lockstep_) d.add("lock-step timeouts", lockstep_timeouts_);
    d.add("plan status", last_.plan_status);
    if (last_.status != "ok") {
      d.summary(diagnostic_msgs::DiagnosticStatus::WARN, "cycle: " + last_.status);
    } else if (last_.plan_status == "fallback") {
      d.summary(diagnostic_msgs::DiagnosticStatus::WARN, "planner fell back");
    } else {
      d.summaryf(diagnostic_msgs::DiagnosticStatus::OK, "%s, %ld messages refused",
                 last_.state.c_str(), refused);
    }
  }

  ros::NodeHandle nh_, pnh_;
  df::TimeBase tb_;
  df::Stack stack_;
  diagnostic_updater::Updater updater_;
  std::vector<ros::Subscriber> subs_;
  ros::Publisher trajectory_pub_, planned_pub_, path_pub_, deck_pub_, status_pub_;
  ros::ServiceServer start_srv_, abort_srv_;
  ros::Timer timer_;
  tf2_ros::TransformBroadcaster tf_;
  ros::CallbackQueue inputs_;
  bool lockstep_ = false;
  double lockstep_timeout_s_ = 5.0;
  deckland_msgs::LockStep lockstep_msg_;
  long lockstep_timeouts_ = 0;
  bool landing_requested_ = false;
  bool armed_ = false;
  long received_ = 0;
  std::vector<Clock::time_point> arrivals_;
  std::vector<double> latencies_us_;
  df::CycleResult last_;
};

}  // namespace
}  // namespace deckland_ros

int main(int argc, char** argv) {
  ros::init(argc, argv, "deckland_node");
  try {
    deckland_ros::DecklandNode node{ros::NodeHandle(), ros::NodeHandle("~")};
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("deckland_node: %s", e.what());
    std::fprintf(stderr, "deckland_node: error: %s\n", e.what());  // also before rosout is up
    return 2;
  }
  return 0;
}
