#include "entropy_explorer/ros/metrics_conversions.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "entropy_explorer/ros/metrics_params.h"

namespace entropy_explorer::ros_conv {
namespace {

TEST(MetricsConversionsTest, StepMetricsToMessageKeepsNaN) {
  metrics::StepMetrics m;
  m.step = 42;
  m.odometry_error_m = 0.25;
  m.beacons.true_count = 9;
  m.beacons.mapped_count = 2;
  m.beacons.missed = 7;
  m.beacons.spurious = 1;
  m.beacons.mse_m2 = 0.04;
  m.collisions = 3;
  const MetricsPtr msg = ToMetricsMsg(m, ros::Time(5.2));
  EXPECT_EQ(msg->header.stamp, ros::Time(5.2));
  EXPECT_EQ(msg->step, 42u);
  EXPECT_DOUBLE_EQ(msg->odometry_error_m, 0.25);
  EXPECT_TRUE(std::isnan(msg->localization_error_m));  // not available stays NaN
  EXPECT_TRUE(std::isnan(msg->coverage));
  EXPECT_EQ(msg->beacons_true, 9u);
  EXPECT_EQ(msg->beacons_mapped, 2u);
  EXPECT_EQ(msg->beacons_missed, 7u);
  EXPECT_EQ(msg->beacons_spurious, 1u);
  EXPECT_DOUBLE_EQ(msg->beacon_mse_m2, 0.04);
  EXPECT_EQ(msg->collisions, 3u);
}

TEST(MetricsConversionsTest, GridInfoPathAndBeacons) {
  nav_msgs::MapMetaData info;
  info.width = 12;
  info.height = 7;
  info.resolution = 0.5f;
  info.origin.position.x = -1.0;
  info.origin.position.y = 2.0;
  const GridInfo g = ToGridInfo(info);
  EXPECT_EQ(g.width, 12);
  EXPECT_EQ(g.height, 7);
  EXPECT_DOUBLE_EQ(g.resolution_m, 0.5);
  EXPECT_EQ(g.origin, Vec2(-1.0, 2.0));

  nav_msgs::Path path;
  path.poses.resize(2);
  path.poses[1].pose.position.x = 3.0;
  path.poses[1].pose.position.y = 4.0;
  const std::vector<Vec2> line = ToPolyline(path);
  ASSERT_EQ(line.size(), 2u);
  EXPECT_EQ(line[1], Vec2(3.0, 4.0));

  BeaconMap map;
  map.beacons.resize(2);
  map.beacons[0].position.x = 1.5;
  map.beacons[0].confirmed = true;
  map.beacons[1].position.x = 4.0;  // tentative: not a mapped beacon for the metrics
  map.beacons[1].confirmed = false;
  ASSERT_EQ(ToBeaconPositions(map).size(), 1u);
  EXPECT_EQ(ToBeaconPositions(map).front(), Vec2(1.5, 0.0));
}

TEST(MetricsConversionsTest, MessageStampedAtItsStepOnTheClock) {
  metrics::StepMetrics m;
  m.step = 38;
  const MetricsPtr msg = ToMetricsMsg(m, ros_msgs::StepClock(1.0, 0.1));
  EXPECT_EQ(msg->header.stamp, ros::Time(4, 800000000));  // 1 s + 38 * 0.1 s, exactly
  EXPECT_EQ(msg->step, 38u);
}

// Every part sets only the fields its message reports.
int SetFields(const metrics::StepRecord& r) {
  return r.true_position.has_value() + r.odom_position.has_value() +
         r.estimated_position.has_value() + r.path_length_m.has_value() + r.collisions.has_value() +
         r.normalized_entropy.has_value() + r.coverage.has_value() + r.mapped_beacons.has_value() +
         r.plan.has_value() + r.planning_time_ms.has_value() + r.stop_reason.has_value() +
         r.reachable_frontier_cells.has_value() + r.goals_blacklisted.has_value();
}

TEST(MetricsConversionsTest, PartsOfTheRingMessages) {
  nav_msgs::Odometry odom;
  odom.pose.pose.position.x = 1.5;
  odom.pose.pose.position.y = -2.0;
  EXPECT_EQ(*TruePositionPart(odom).true_position, Vec2(1.5, -2.0));
  EXPECT_EQ(SetFields(TruePositionPart(odom)), 1);
  EXPECT_EQ(*OdometryPart(odom).odom_position, Vec2(1.5, -2.0));
  EXPECT_EQ(SetFields(OdometryPart(odom)), 1);

  geometry_msgs::PoseWithCovarianceStamped pose;
  pose.pose.pose.position.x = 0.25;
  EXPECT_EQ(*EstimatePart(pose).estimated_position, Vec2(0.25, 0.0));
  EXPECT_EQ(SetFields(EstimatePart(pose)), 1);

  SimulatorStatus status;
  status.collisions = 2;
  status.path_length_m = 12.5;
  const metrics::StepRecord sim = SimulatorPart(status);
  EXPECT_EQ(*sim.collisions, 2u);
  EXPECT_DOUBLE_EQ(*sim.path_length_m, 12.5);
  EXPECT_EQ(SetFields(sim), 2);

  BeaconMap beacons;
  beacons.beacons.resize(2);
  beacons.beacons[0].confirmed = true;
  beacons.beacons[0].position.x = 3.0;
  EXPECT_EQ(*BeaconMapPart(beacons).mapped_beacons, std::vector<Vec2>{Vec2(3.0, 0.0)});
  EXPECT_EQ(SetFields(BeaconMapPart(beacons)), 1);

  MapStep step;
  step.normalized_entropy = 0.75;
  EXPECT_DOUBLE_EQ(*EntropyPart(step).normalized_entropy, 0.75);
  EXPECT_EQ(SetFields(EntropyPart(step)), 1);

  nav_msgs::Path no_plan;
  EXPECT_TRUE(PlanPart(no_plan).plan->empty());  // an empty plan is "none", still reported
  EXPECT_EQ(SetFields(PlanPart(no_plan)), 1);

  PlannerStatus planner;
  planner.last_planning_time_ms = 4.5;
  EXPECT_DOUBLE_EQ(*PlanningTimePart(planner).planning_time_ms, 4.5);
  EXPECT_EQ(SetFields(PlanningTimePart(planner)), 1);
}

TEST(MetricsConversionsTest, ExplorationPartReportsOnlyWhatIsKnown) {
  ExplorationStatus running;
  running.goals_blacklisted = 3;
  running.reachable_frontier_cells = -1;  // not computed at this cycle
  const metrics::StepRecord part = ExplorationPart(running);
  EXPECT_EQ(*part.goals_blacklisted, 3u);
  EXPECT_FALSE(part.reachable_frontier_cells);
  EXPECT_FALSE(part.stop_reason);
  EXPECT_EQ(SetFields(part), 1);

  ExplorationStatus stopped;
  stopped.reachable_frontier_cells = 0;
  stopped.stop_reason = "no_candidates";
  const metrics::StepRecord stop = ExplorationPart(stopped);
  EXPECT_EQ(*stop.reachable_frontier_cells, 0);
  EXPECT_EQ(*stop.stop_reason, "no_candidates");
  EXPECT_EQ(SetFields(stop), 3);
}

TEST(MetricsParamsTest, ValidateNamesEveryBadField) {
  ros_params::MetricsNodeConfig c;
  c.world_file = "w.yaml";
  EXPECT_TRUE(c.Validate().empty());
  c.world_file.clear();
  c.session.robot_radius_m = -1.0;
  c.session.dt_s = 0.0;
  c.start_time_s = std::numeric_limits<double>::quiet_NaN();
  c.session.publish_every_n_steps = 0;
  c.queue_size = 0;
  c.session.run.beacon_association_radius_m = -1.0;
  const ValidationErrors e = c.Validate();
  ASSERT_EQ(e.size(), 7u);
  std::string all;
  for (const std::string& s : e) all += s + "\n";
  for (const char* field : {"world_file", "robot_radius_m", "dt_s", "start_time_s",
                            "publish_every_n_steps", "queue_size", "beacon_association_radius_m"}) {
    EXPECT_NE(all.find(field), std::string::npos) << field << " not named in:\n" << all;
  }
}

}  // namespace
}  // namespace entropy_explorer::ros_conv
