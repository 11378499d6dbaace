// Listens to `metrics` while the simulator drives the round-trip route (no localization), asks
// the metrics nodelet for a results snapshot mid-run, then waits for the final results JSON
// that the nodelet writes when the simulator ends the run at max_sim_time.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "entropy_explorer/Metrics.h"
#include "entropy_explorer/SimulatorStatus.h"

namespace {

// JSON is YAML 1.2 flow style: yaml-cpp reads it (null -> a Null node).
YAML::Node ReadJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) return YAML::Node();
  std::stringstream text;
  text << in.rdbuf();
  try {
    return YAML::Load(text.str());
  } catch (const YAML::Exception&) {
    return YAML::Node();
  }
}

TEST(Metrics, PerStepMessagesSnapshotAndFinalResults) {
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  std::string results;
  int final_steps = 0;
  ASSERT_TRUE(pnh.getParam("results", results));
  ASSERT_TRUE(pnh.getParam("final_steps", final_steps));
  std::remove(results.c_str());

  int received = 0, bad = 0;
  std::uint64_t last_step = 0;
  double max_odometry_error = 0.0;
  bool snapshot_ok = false;
  std::string snapshot_message;  // the JSON written, or why not
  ros::ServiceClient write = nh.serviceClient<std_srvs::Trigger>("metrics/write_results");
  auto metrics_sub = nh.subscribe<entropy_explorer::Metrics>(
      "metrics", 5000, [&](const entropy_explorer::Metrics::ConstPtr& m) {
        ++received;
        last_step = m->step;
        // No localization: no SLAM error; odometry error finite, no collisions on the route.
        if (!std::isnan(m->localization_error_m) || !std::isfinite(m->odometry_error_m) ||
            m->collisions != 0 || m->beacons_true != 9 || m->beacons_mapped != 0 ||
            !std::isfinite(m->cross_track_error_m) || !std::isnan(m->coverage)) {
          ++bad;
        }
        max_odometry_error = std::max(max_odometry_error, m->odometry_error_m);
        if (m->step == 20 && !snapshot_ok) {
          std_srvs::Trigger call;
          snapshot_ok = write.call(call) && call.response.success;
          snapshot_message = call.response.message;
        }
      });
  // Counted by the simulator's min_status_subscribers, so step 0 waits for this checker.
  // Connected to `metrics` before the simulator/status subscription below lets step 0 go.
  const ros::WallTime connect_deadline = ros::WallTime::now() + ros::WallDuration(30.0);
  while (metrics_sub.getNumPublishers() == 0 && ros::WallTime::now() < connect_deadline) {
    ros::WallDuration(0.01).sleep();
  }
  ASSERT_GT(metrics_sub.getNumPublishers(), 0u) << "metrics nodelet not publishing";
  int statuses = 0;
  auto status_sub = nh.subscribe<entropy_explorer::SimulatorStatus>(
      "simulator/status", 5000,
      [&](const entropy_explorer::SimulatorStatus::ConstPtr&) { ++statuses; });

  const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(90.0);
  YAML::Node final_results;
  while (ros::ok() && ros::WallTime::now() < give_up) {
    ros::spinOnce();
    const YAML::Node r = ReadJson(results);
    if (r && r["stop_reason"] && !r["stop_reason"].IsNull()) {
      final_results = r;
      break;
    }
    ros::WallDuration(0.002).sleep();
  }

  EXPECT_GT(statuses, 200);
  EXPECT_GT(received, 200);
  EXPECT_EQ(bad, 0);
  EXPECT_GT(max_odometry_error, 0.0);
  EXPECT_TRUE(snapshot_ok) << snapshot_message;

  ASSERT_TRUE(final_results) << "no final results at " << results;
  EXPECT_EQ(final_results["stop_reason"].as<std::string>(), "max_sim_time");
  EXPECT_EQ(final_results["steps"].as<int>(), final_steps);
  EXPECT_EQ(final_results["seed"].as<int>(), 5);
  EXPECT_EQ(final_results["world"].as<std::string>(), "round_trip");
  EXPECT_DOUBLE_EQ(final_results["sim_time_s"].as<double>(), 30.0);
  EXPECT_TRUE(final_results["localization_error_m"].IsNull());
  const YAML::Node odom = final_results["odometry_error_m"];
  ASSERT_TRUE(odom.IsMap());
  EXPECT_EQ(odom["samples"].as<int>(), final_steps);
  const double mean = odom["mean"].as<double>();
  EXPECT_TRUE(std::isfinite(mean) && mean > 0.0) << mean;
  EXPECT_GE(odom["max"].as<double>(), mean);
  EXPECT_GE(odom["rmse"].as<double>(), mean);
  EXPECT_TRUE(odom["first_20_steps"]["mean"].IsScalar());
  EXPECT_TRUE(odom["after_20_steps"]["std"].IsScalar());
  EXPECT_EQ(final_results["collisions"].as<int>(), 0);
  EXPECT_GT(final_results["path_length_m"].as<double>(), 5.0);
  EXPECT_TRUE(final_results["coverage"].IsNull());  // no mapping in this launch
  EXPECT_TRUE(final_results["time_to_coverage_s"]["0.9"].IsNull());
  EXPECT_TRUE(final_results["normalized_entropy"]["start"].IsNull());
  EXPECT_EQ(final_results["beacons"]["true"].as<int>(), 9);
  EXPECT_EQ(final_results["beacons"]["missed"].as<int>(), 9);
  EXPECT_TRUE(final_results["beacons"]["mse_m2"].IsNull());
  EXPECT_EQ(final_results["cross_track_error_m"]["samples"].as<int>(), final_steps);
  EXPECT_LT(final_results["cross_track_error_m"]["mean"].as<double>(), 1.0);
  EXPECT_EQ(final_results["config"]["controller"].as<std::string>(), "route_follower");
  EXPECT_EQ(final_results["config"]["localization"].as<std::string>(), "none");
  EXPECT_TRUE(final_results["wall_time_s"].IsScalar());

  // The snapshot was taken at step >= 20, before the end, without a stop reason.
  if (snapshot_ok) {
    const YAML::Node snapshot = YAML::Load(snapshot_message);
    EXPECT_TRUE(snapshot["stop_reason"].IsNull());
    EXPECT_GE(snapshot["steps"].as<int>(), 20);
    EXPECT_LT(snapshot["steps"].as<int>(), final_steps);
    EXPECT_TRUE(snapshot["localization_error_m"].IsNull());
  }
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "metrics_checker");
  return RUN_ALL_TESTS();
}
