/// @file
/// deckland_sim_node: deckland's world (sea, boat, sensors, UAV, contact) as a ROS 1 node, with
/// its on-board stack in deckland_node: software in the loop. The world publishes its sensors on
/// deckland_node's topics as they arrive on the UAV's computer and publishes /clock; at every
/// mission cycle it waits for deckland_node's status of that cycle (lock-step) and flies its
/// UAV on the plan deckland_node published (~planned_trajectory). Optionally it writes a bag
/// (~bag) with the odometry, the pad's truth and estimate, the trajectory, the status and tf,
/// and it publishes the run's result (~result, latched JSON).
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/WrenchStamped.h>
#include <nav_msgs/Path.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosgraph_msgs/Clock.h>
#include <std_msgs/Bool.h>
#include <std_msgs/String.h>
#include <std_srvs/Trigger.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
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

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)));
  return v[i];
}

geometry_msgs::TransformStamped transform(const ros::Time& t, const std::string& parent,
                                          const std::string& child, const df::Vec3& p,
                                          const df::Quat& q) {
  geometry_msgs::TransformStamped tf;
  tf.header.stamp = t;
  tf.header.frame_id = parent;
  tf.child_frame_id = child;
  tf.transform.translation = vector(p);
  tf.transform.rotation = quaternion(q);
  return tf;
}

class SimNode {
 public:
  SimNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : nh_(nh), pnh_(pnh), config_(read_config(pnh)), tb_(read_time_base(pnh)) {
    int seed = 1;
    pnh_.param("seed", seed, seed);
    seed_ = static_cast<std::uint64_t>(seed);
    host_ = std::make_unique<df::SimHost>(config_, seed_, 0.0);
    pnh_.param("status_timeout_s", timeout_s_, 10.0);
    pnh_.param<std::string>("mute_on_state", mute_state_, "");
    pnh_.param("mute_duration_s", mute_duration_s_, 2.0);
    pnh_.param<std::string>("bag", bag_path_, "");
    std::string node = "deckland_node";
    pnh_.param<std::string>("node", node, node);
    const auto hints = ros::TransportHints().tcpNoDelay();
    clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
    odom_pub_ = nh_.advertise<nav_msgs::Odometry>("uav/odometry", 100);
    fix_pub_ = nh_.advertise<sensor_msgs::NavSatFix>("usv/gnss/fix", 20);
    vel_pub_ =
        nh_.advertise<geometry_msgs::TwistWithCovarianceStamped>("usv/gnss/fix_velocity", 20);
    usv_imu_pub_ = nh_.advertise<sensor_msgs::Imu>("usv/imu", 100);
    tag_pub_ = nh_.advertise<geometry_msgs::PoseWithCovarianceStamped>("uav/apriltag/pose", 20);
    uvdar_pub_ = nh_.advertise<geometry_msgs::PoseWithCovarianceStamped>("uav/uvdar/pose", 20);
    range_pub_ = nh_.advertise<sensor_msgs::Range>("uav/range", 100);
    uav_imu_pub_ = nh_.advertise<sensor_msgs::Imu>("uav/imu", 200);
    thrust_pub_ = nh_.advertise<geometry_msgs::WrenchStamped>("uav/thrust", 200);
    armed_pub_ = nh_.advertise<std_msgs::Bool>("uav/armed", 10, true);
    lockstep_pub_ = nh_.advertise<deckland_msgs::LockStep>("sim/lockstep", 100);
    truth_uav_pub_ = pnh_.advertise<geometry_msgs::PoseStamped>("truth/uav", 10);
    truth_pad_pub_ = pnh_.advertise<geometry_msgs::PoseStamped>("truth/pad", 10);
    result_pub_ = pnh_.advertise<std_msgs::String>("result", 1, true);
    // The other side's outputs on a queue of our own, spun while we wait for a cycle.
    ros::NodeHandle q(nh_);
    q.setCallbackQueue(&queue_);
    status_sub_ = q.subscribe(node + "/status", 100, &SimNode::on_status, this, hints);
    planned_sub_ = q.subscribe(node + "/planned_trajectory", 20, &SimNode::on_planned, this, hints);
    deck_sub_ = q.subscribe(node + "/deck_prediction", 20, &SimNode::on_deck, this, hints);
    traj_sub_ = q.subscribe(node + "/trajectory", 20, &SimNode::on_trajectory, this, hints);
    start_ = nh_.serviceClient<std_srvs::Trigger>(node + "/start_landing");
    if (!bag_path_.empty()) bag_.open(bag_path_, rosbag::bagmode::Write);
  }

  /// Runs the landing; returns the result's JSON.
  std::string run() {
    connect();
    const df::RunSummary r = host_->run(
        [this](const df::CycleRequest& rq, const df::Outbox& o) { return exchange(rq, o); },
        [this](const df::Truth& t) { observe(t); });
    const double lat_p50 = quantile(latencies_us_, 0.5);
    const double lat_p99 = quantile(latencies_us_, 0.99);
    char buf[1024];
    std::snprintf(buf, sizeof buf,
                  "{\"seed\": %llu, \"success\": %s, \"outcome\": \"%s\", \"touchdown\": %s, "
                  "\"position_error_m\": %.6f, \"roll_error_deg\": %.4f, \"pitch_error_deg\": "
                  "%.4f, \"vertical_impact_mps\": %.4f, \"end_time_s\": %.3f, \"cycles\": %ld, "
                  "\"lockstep_misses\": %ld, \"messages_sent\": %ld, \"input_latency_us_p50\": "
                  "%.1f, \"input_latency_us_p99\": %.1f, \"latency_samples\": %zu}",
                  static_cast<unsigned long long>(seed_), r.success ? "true" : "false",
                  r.outcome.c_str(), r.touchdown ? "true" : "false", r.position_error_m,
                  r.roll_error_deg, r.pitch_error_deg, r.vertical_impact_mps, r.end_time_s, cycles_,
                  misses_, sent_, lat_p50, lat_p99, latencies_us_.size());
    std_msgs::String msg;
    msg.data = buf;
    result_pub_.publish(msg);
    if (bag_.isOpen()) bag_.close();
    ROS_INFO("deckland_sim_node: %s", buf);
    return msg.data;
  }

 private:
  /// Waits for deckland_node, then starts its clock one cycle before the boat's history.
  void connect() {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60.0);
    // Every input connected before the first message: roscpp drops what a publisher sends
    // before its subscriber is connected, and delays the first message of a new connection.
    const auto connected = [this] {
      for (const ros::Publisher* p :
           {&clock_pub_, &odom_pub_, &fix_pub_, &vel_pub_, &usv_imu_pub_, &tag_pub_, &uvdar_pub_,
            &range_pub_, &uav_imu_pub_, &thrust_pub_, &armed_pub_, &lockstep_pub_}) {
        if (p->getNumSubscribers() == 0) return false;
      }
      return start_.exists() && status_sub_.getNumPublishers() > 0 &&
             planned_sub_.getNumPublishers() > 0 && deck_sub_.getNumPublishers() > 0;
    };
    while (ros::ok() && !connected()) {
      if (ros::WallTime::now() > deadline)
        throw std::runtime_error("deckland_node did not come up");
      ros::WallDuration(0.1).sleep();
    }
    // The boat's history starts here; its first exchange is one mission period later, where
    // deckland_node's timer, started at this tick, first fires.
    rosgraph_msgs::Clock c;
    c.clock = stamp(tb_, host_->start_time_s());
    deckland_msgs::LockStep ls;  // nothing sent yet: a cycle at this tick need not wait
    ls.header.stamp = c.clock;
    lockstep_pub_.publish(ls);
    ros::WallDuration(0.1).sleep();
    clock_pub_.publish(c);
    ros::WallDuration(1.0).sleep();  // deckland_node starts its timer on the first clock
    queue_.clear();
  }

  df::CycleResult exchange(const df::CycleRequest& rq, const df::Outbox& o) {
    const ros::Time t = stamp(tb_, rq.t_s);
    // The landing command first: a service call overtakes messages sent before it.
    if (rq.landing_requested && !requested_) {
      std_srvs::Trigger srv;
      if (!start_.call(srv)) throw std::runtime_error("deckland_node/start_landing failed");
      requested_ = true;
    }
    const bool muted = mute_start_s_ <= rq.t_s && rq.t_s < mute_start_s_ + mute_duration_s_;
    if (!muted) publish(o);
    std_msgs::Bool armed;
    armed.data = rq.armed;
    if (rq.armed != armed_sent_ || cycles_ == 0) {
      armed_pub_.publish(armed);
      armed_sent_ = rq.armed;
      ++sent_;
    }
    // The count of every input so far, then the tick: deckland_node (~lockstep) cycles at
    // the tick only once it has them all.
    deckland_msgs::LockStep ls;
    ls.header.stamp = t;
    ls.messages_sent = sent_;
    lockstep_pub_.publish(ls);
    rosgraph_msgs::Clock c;
    c.clock = t;
    clock_pub_.publish(c);
    ++cycles_;
    wait_for(t);
    if (status_.messages_received < sent_) {
      ++misses_;
      ROS_WARN("deckland_sim_node: lock-step miss at %.3f s: deckland_node had %ld of %ld messages",
               t.toSec(), static_cast<long>(status_.messages_received), sent_);
    }
    for (double l : status_.input_latency_us) latencies_us_.push_back(l);
    if (bag_.isOpen()) bag_.write("/deckland_node/status", t, status_);
    if (!mute_state_.empty() && status_.state == mute_state_ && !std::isfinite(mute_start_s_)) {
      mute_start_s_ = rq.t_s;
      ROS_WARN("deckland_sim_node: all inputs muted for %.1f s from %s", mute_duration_s_,
               mute_state_.c_str());
    }
    return result();
  }

  void publish(const df::Outbox& o) {
    for (const auto& m : o.uav_odometry) {
      const nav_msgs::Odometry r = to_ros(tb_, m);
      odom_pub_.publish(r);
      if (bag_.isOpen()) bag_.write("/uav/odometry", r.header.stamp, r);
    }
    for (const auto& m : o.usv_gnss) fix_pub_.publish(to_ros(tb_, m));
    for (const auto& m : o.usv_gnss_velocity) vel_pub_.publish(to_ros(tb_, m));
    for (const auto& m : o.usv_imu) usv_imu_pub_.publish(to_ros(tb_, m));
    for (const auto& m : o.apriltag) tag_pub_.publish(to_ros(tb_, m));
    for (const auto& m : o.uvdar) uvdar_pub_.publish(to_ros(tb_, m));
    for (const auto& m : o.range) range_pub_.publish(to_ros(tb_, m));
    for (const auto& m : o.uav_imu) uav_imu_pub_.publish(to_ros(tb_, m));
    for (const auto& [ts, f] : o.thrust) {
      geometry_msgs::WrenchStamped w;
      w.header.stamp = stamp(tb_, ts);
      w.header.frame_id = config_.frames.uav_body;
      w.wrench.force.z = f;
      thrust_pub_.publish(w);
    }
    sent_ += static_cast<long>(o.size());
  }

  /// Spins our queue until the status of cycle t (and its plan and prediction) are in.
  void wait_for(const ros::Time& t) {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s_);
    for (;;) {
      queue_.callAvailable(ros::WallDuration(0.0005));
      if (have_status_ && status_.header.stamp == t) {
        const bool plan_in = !status_.new_plan || (have_planned_ && planned_.header.stamp == t);
        const bool deck_in =
            !status_.deck_prediction_valid || (have_deck_ && deck_.header.stamp == t);
        if (plan_in && deck_in) return;
      }
      if (!ros::ok()) throw std::runtime_error("shut down");
      if (ros::WallTime::now() > deadline) {
        throw std::runtime_error("no status from deckland_node for the cycle at " +
                                 std::to_string(t.toSec()));
      }
    }
  }

  void on_status(const deckland_msgs::LandingStatus& s) {
    status_ = s;
    have_status_ = true;
  }
  void on_planned(const deckland_msgs::PlannedTrajectory& p) {
    planned_ = p;
    have_planned_ = true;
    if (bag_.isOpen()) bag_.write("/deckland_node/planned_trajectory", p.header.stamp, p);
  }
  void on_deck(const nav_msgs::Path& p) {
    deck_ = p;
    have_deck_ = true;
    if (!bag_.isOpen() || p.poses.empty()) return;
    geometry_msgs::PoseStamped est = p.poses.front();
    est.header.stamp = p.header.stamp;
    bag_.write("/deckland/pad_estimate", p.header.stamp, est);
    tf2_msgs::TFMessage tf;
    tf.transforms.push_back(transform(p.header.stamp, config_.frames.world, config_.frames.pad,
                                      from_ros(est.pose.position), from_ros(est.pose.orientation)));
    bag_.write("/tf", p.header.stamp, tf);
  }
  void on_trajectory(const TrajectoryMsg& m) {
    if (bag_.isOpen()) bag_.write("/deckland_node/trajectory", m.header.stamp, m);
  }

  /// The status, plan and prediction of cycle t as the facade's CycleResult.
  df::CycleResult result() const {
    df::CycleResult r;
    const deckland_msgs::LandingStatus& s = status_;
    r.status = s.cycle_status;
    r.state = s.state;
    r.phase = s.phase;
    r.state_id = s.state_id;
    r.transitioned = s.transitioned;
    r.transition = {seconds(tb_, s.transition_stamp),
                    s.transition_from,
                    s.transition_to,
                    s.transition_reason,
                    s.transition_from_id,
                    s.transition_to_id,
                    s.transition_reason_id};
    r.new_plan = s.new_plan;
    if (s.new_plan) {
      r.disturbance_accel = from_ros(planned_.disturbance_accel);
      for (const auto& p : planned_.samples) {
        r.plan.push_back({seconds(tb_, p.stamp), from_ros(p.position), from_ros(p.velocity),
                          from_ros(p.acceleration), from_ros(p.euler), from_ros(p.euler_rate),
                          p.heading});
      }
    }
    r.plan_status = s.plan_status;
    r.mpc_status = s.mpc_status;
    r.plan_status_id = s.plan_status_id;
    r.mpc_status_id = s.mpc_status_id;
    r.qp_iterations = s.qp_iterations;
    r.solve_us = s.solve_us;
    r.d_to_deck_m = s.d_to_deck_m;
    r.deck_prediction_valid = s.deck_prediction_valid;
    if (s.deck_prediction_valid) {
      for (const auto& p : deck_.poses) {
        df::PadPoint pp;
        pp.t_s = seconds(tb_, p.header.stamp);
        pp.position = from_ros(p.pose.position);
        pp.euler = df::euler_from_quaternion(from_ros(p.pose.orientation));
        pp.position_cov_trace_m2 = std::nan("");
        r.deck_prediction.push_back(pp);
      }
    }
    r.touchdown = s.touchdown;
    r.touchdown_time_s = s.touchdown ? seconds(tb_, s.touchdown_stamp) : std::nan("");
    r.aborted_landings = s.aborted_landings;
    r.t_last_visual_s = r.t_last_link_s = std::nan("");
    r.plans = s.plans;
    r.plan_fallbacks = s.plan_fallbacks;
    return r;
  }

  void observe(const df::Truth& truth) {
    const ros::Time t = stamp(tb_, truth.t_s);
    geometry_msgs::PoseStamped uav, pad;
    uav.header.stamp = pad.header.stamp = t;
    uav.header.frame_id = pad.header.frame_id = config_.frames.world;
    uav.pose.position = point(truth.uav_position);
    uav.pose.orientation = quaternion(truth.uav_orientation);
    pad.pose.position = point(truth.pad_position);
    pad.pose.orientation = quaternion(truth.pad_orientation);
    truth_uav_pub_.publish(uav);
    truth_pad_pub_.publish(pad);
    if (!bag_.isOpen()) return;
    bag_.write("/deckland/truth/uav", t, uav);
    bag_.write("/deckland/truth/pad", t, pad);
    tf2_msgs::TFMessage tf;
    tf.transforms.push_back(transform(t, config_.frames.world, "deckland/truth/uav",
                                      truth.uav_position, truth.uav_orientation));
    tf.transforms.push_back(transform(t, config_.frames.world, "deckland/truth/pad",
                                      truth.pad_position, truth.pad_orientation));
    bag_.write("/tf", t, tf);
  }

  ros::NodeHandle nh_, pnh_;
  df::Config config_;
  df::TimeBase tb_;
  std::uint64_t seed_ = 1;
  std::unique_ptr<df::SimHost> host_;
  double timeout_s_ = 10.0;
  std::string mute_state_;
  double mute_duration_s_ = 2.0;
  double mute_start_s_ = std::numeric_limits<double>::quiet_NaN();
  std::string bag_path_;
  rosbag::Bag bag_;
  ros::CallbackQueue queue_;
  ros::Publisher clock_pub_, odom_pub_, fix_pub_, vel_pub_, usv_imu_pub_, tag_pub_, uvdar_pub_,
      range_pub_, uav_imu_pub_, thrust_pub_, armed_pub_, lockstep_pub_, truth_uav_pub_,
      truth_pad_pub_, result_pub_;
  ros::Subscriber status_sub_, planned_sub_, deck_sub_, traj_sub_;
  ros::ServiceClient start_;
  deckland_msgs::LandingStatus status_;
  deckland_msgs::PlannedTrajectory planned_;
  nav_msgs::Path deck_;
  bool have_status_ = false, have_planned_ = false, have_deck_ = false;
  bool requested_ = false, armed_sent_ = false;
  long cycles_ = 0, misses_ = 0, sent_ = 0;
  std::vector<double> latencies_us_;
};

}  // namespace
}  // namespace deckland_ros

int main(int argc, char** argv) {
  ros::init(argc, argv, "deckland_sim_node");
  ros::NodeHandle nh, pnh("~");
  try {
    deckland_ros::SimNode node(nh, pnh);
    node.run();
  } catch (const std::exception& e) {
    ROS_FATAL("deckland_sim_node: %s", e.what());
    std::fprintf(stderr, "deckland_sim_node: error: %s\n", e.what());  // also before rosout is up
    return 2;
  }
  bool stay = true;
  pnh.param("stay_after_run", stay, stay);
  if (stay) ros::spin();  // keep ~result latched for the tests and tools
  return 0;
}
