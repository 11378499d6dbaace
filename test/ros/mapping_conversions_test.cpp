// LaserScan -> ScanView (odd layouts, REP 117 ranges, rotated and offset lasers through tf),
// core grid -> nav_msgs/OccupancyGrid, occupied-cell markers. No ROS master needed.
#include "entropy_explorer/ros/mapping_conversions.h"

#include <gtest/gtest.h>
#include <tf2/buffer_core.h>

#include <cmath>
#include <limits>

#include "entropy_explorer/core/mapping/occupancy_grid.h"

namespace entropy_explorer {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

sensor_msgs::LaserScan MakeScan(float angle_min, float increment, std::vector<float> ranges) {
  sensor_msgs::LaserScan s;
  s.header.frame_id = "laser";
  s.angle_min = angle_min;
  s.angle_increment = increment;
  s.angle_max = angle_min + increment * (ranges.size() - 1);
  s.range_min = 0.1f;
  s.range_max = 5.0f;
  s.ranges = std::move(ranges);
  return s;
}

geometry_msgs::Transform Transform(double x, double y, double yaw, double roll = 0.0) {
  // q = yaw about z, then roll about x (fixed <- laser = Rz(yaw) * Rx(roll)).
  const double cy = std::cos(yaw / 2), sy = std::sin(yaw / 2);
  const double cr = std::cos(roll / 2), sr = std::sin(roll / 2);
  geometry_msgs::Transform t;
  t.translation.x = x;
  t.translation.y = y;
  t.rotation.w = cy * cr;
  t.rotation.x = cy * sr;
  t.rotation.y = sy * sr;
  t.rotation.z = sy * cr;
  return t;
}

geometry_msgs::TransformStamped Stamped(const std::string& parent, const std::string& child,
                                        double t_s, const geometry_msgs::Transform& t) {
  geometry_msgs::TransformStamped s;
  s.header.frame_id = parent;
  s.header.stamp = ros::Time(t_s);
  s.child_frame_id = child;
  s.transform = t;
  return s;
}

mapping::OccupancyGrid OpenGrid() {
  return mapping::OccupancyGrid(
      mapping::OccupancyGrid::GridForBounds(Vec2(-10, -10), Vec2(10, 10), 0.0));
}

TEST(LaserScanProblem, AcceptsGoodScansWithNonFiniteRanges) {
  EXPECT_EQ(ros_conv::LaserScanProblem(MakeScan(-1.0f, 0.5f, {kNaN, kInf, -kInf, 0.01f, 1.0f})),
            "");
  // One beam needs no increment.
  EXPECT_EQ(ros_conv::LaserScanProblem(MakeScan(0.3f, 0.0f, {1.0f})), "");
}

TEST(LaserScanProblem, NamesEveryBadField) {
  sensor_msgs::LaserScan s = MakeScan(0.0f, 0.1f, {1.0f, 2.0f});
  s.header.frame_id.clear();
  EXPECT_EQ(ros_conv::LaserScanProblem(s), "empty frame_id");
  EXPECT_EQ(ros_conv::LaserScanProblem(MakeScan(0.0f, 0.1f, {})), "no beams");
  EXPECT_EQ(ros_conv::LaserScanProblem(MakeScan(kNaN, 0.1f, {1.0f})),
            "non-finite angle_min or angle_increment");
  EXPECT_EQ(ros_conv::LaserScanProblem(MakeScan(0.0f, kInf, {1.0f})),
            "non-finite angle_min or angle_increment");
  EXPECT_EQ(ros_conv::LaserScanProblem(MakeScan(0.0f, 0.0f, {1.0f, 2.0f})),
            "angle_increment is 0 with 2 beams");
  s = MakeScan(0.0f, 0.1f, {1.0f});
  s.range_min = 5.0f;
  EXPECT_EQ(ros_conv::LaserScanProblem(s), "range_min >= range_max");
  s.range_min = -1.0f;
  EXPECT_EQ(ros_conv::LaserScanProblem(s), "range_min / range_max not finite and >= 0");
  s.range_min = 0.1f;
  s.range_max = kNaN;
  EXPECT_EQ(ros_conv::LaserScanProblem(s), "range_min / range_max not finite and >= 0");
}

TEST(ToLaserPose2D, TranslationYawAndUpsideDown) {
  auto p = ros_conv::ToLaserPose2D(Transform(1.0, 2.0, M_PI / 2));
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->origin.x(), 1.0, 1e-12);
  EXPECT_NEAR(p->origin.y(), 2.0, 1e-12);
  EXPECT_NEAR(p->yaw_rad, M_PI / 2, 1e-12);
  EXPECT_EQ(p->handedness, 1);
  p = ros_conv::ToLaserPose2D(Transform(0.0, 0.0, 0.3, M_PI));
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->yaw_rad, 0.3, 1e-12);
  EXPECT_EQ(p->handedness, -1);
}

TEST(ToLaserPose2D, RejectsNonFiniteAndZeroRotation) {
  geometry_msgs::Transform t = Transform(0, 0, 0);
  t.translation.x = std::nan("");
  EXPECT_FALSE(ros_conv::ToLaserPose2D(t));
  t = Transform(0, 0, 0);
  t.rotation.w = 0.0;
  EXPECT_FALSE(ros_conv::ToLaserPose2D(t));
}

TEST(ToScanView, OddLayoutClockwiseBeamsFromARotatedLaser) {
  // 3 beams turning clockwise from +0.2 rad, laser yawed by 1.0 rad: map angles 1.2, 0.9, 0.6.
  const sensor_msgs::LaserScan scan = MakeScan(0.2f, -0.3f, {1.0f, 2.0f, 3.0f});
  const ros_conv::LaserPose2D pose{Vec2(0.5, -0.5), 1.0, 1};
  const mapping::ScanView v = ros_conv::ToScanView(scan, pose);
  EXPECT_EQ(v.count, 3);
  EXPECT_EQ(v.ranges, scan.ranges.data());
  EXPECT_NEAR(v.angle_min_rad, 1.0 + 0.2, 1e-6);
  EXPECT_NEAR(v.angle_increment_rad, -0.3, 1e-6);
  EXPECT_EQ(v.origin, Vec2(0.5, -0.5));
  EXPECT_FLOAT_EQ(v.range_min_m, 0.1f);
  EXPECT_FLOAT_EQ(v.range_max_m, 5.0f);
  // Upside down, beam angles mirror: yaw - angle.
  const mapping::ScanView f =
      ros_conv::ToScanView(scan, ros_conv::LaserPose2D{Vec2::Zero(), 1.0, -1});
  EXPECT_NEAR(f.angle_min_rad, 1.0 - 0.2, 1e-6);
  EXPECT_NEAR(f.angle_increment_rad, 0.3, 1e-6);
  // max_range caps range_max, never raises it.
  EXPECT_DOUBLE_EQ(ros_conv::ToScanView(scan, pose, 2.5).range_max_m, 2.5);
  EXPECT_FLOAT_EQ(ros_conv::ToScanView(scan, pose, 50.0).range_max_m, 5.0f);
}

TEST(ToScanView, RotatedLaserHitsWhereItPoints) {
  // A laser at (2, 2) yawed +90 deg: its beam at angle 0 points along map +y and returns at
  // 1.0 m, so the hit is the cell of (2.05, 3.05) - not (3.05, 2.05) as for an unrotated one.
  mapping::OccupancyGrid grid = OpenGrid();
  const sensor_msgs::LaserScan scan = MakeScan(0.0f, 0.0f, {1.0f});
  const ros_conv::LaserPose2D pose{Vec2(2.05, 2.05), M_PI / 2, 1};
  ASSERT_EQ(grid.IntegrateScan(ros_conv::ToScanView(scan, pose)).status, mapping::ScanStatus::kOk);
  const GridInfo& info = grid.info();
  EXPECT_GT(grid.Probability(info.WorldToCell(Vec2(2.05, 3.05))), 0.5);
  EXPECT_LT(grid.Probability(info.WorldToCell(Vec2(2.05, 2.55))), 0.5);
  EXPECT_EQ(grid.LogOdds(info.WorldToCell(Vec2(3.05, 2.05))), 0.0f);
  // Upside down with yaw 0, the beam at +90 deg in the laser frame points along map -y.
  mapping::OccupancyGrid flipped = OpenGrid();
  const sensor_msgs::LaserScan up = MakeScan(M_PI / 2, 0.0f, {1.0f});
  ASSERT_EQ(flipped.IntegrateScan(ros_conv::ToScanView(up, {Vec2(2.05, 2.05), 0.0, -1})).status,
            mapping::ScanStatus::kOk);
  EXPECT_GT(flipped.Probability(info.WorldToCell(Vec2(2.05, 1.05))), 0.5);
  EXPECT_EQ(flipped.LogOdds(info.WorldToCell(Vec2(2.05, 3.05))), 0.0f);
}

TEST(ToScanView, Rep117RangesThroughTheGrid) {
  mapping::OccupancyGrid grid = OpenGrid();
  const sensor_msgs::LaserScan scan = MakeScan(-1.0f, 0.5f, {kNaN, kInf, -kInf, 0.05f, 1.0f, 7.0f});
  const mapping::ScanIntegrationStats s =
      grid.IntegrateScan(ros_conv::ToScanView(scan, {Vec2(0.05, 0.05), 0.0, 1}));
  EXPECT_EQ(s.rays_skipped, 3);    // NaN, -Inf, below range_min
  EXPECT_EQ(s.rays_no_return, 2);  // +Inf and beyond range_max
  EXPECT_EQ(s.rays_hit, 1);
}

TEST(LookupLaserPose, InterpolatesTheBaseAndAppliesTheStaticMount) {
  tf2::BufferCore tf;
  tf.setTransform(Stamped("map", "base_link", 1.0, Transform(1.0, 1.0, 0.0)), "test");
  tf.setTransform(Stamped("map", "base_link", 2.0, Transform(2.0, 1.0, 0.0)), "test");
  tf.setTransform(Stamped("base_link", "laser", 0.0, Transform(0.5, 0.0, M_PI / 2)), "test", true);
  const auto r =
      ros_conv::LookupLaserPose(tf, "map", "base_link", "base_link", "laser", ros::Time(1.5));
  ASSERT_TRUE(r.pose) << r.detail;
  EXPECT_NEAR(r.pose->origin.x(), 2.0, 1e-9);
  EXPECT_NEAR(r.pose->origin.y(), 1.0, 1e-9);
  EXPECT_NEAR(r.pose->yaw_rad, M_PI / 2, 1e-9);
  EXPECT_EQ(r.pose->handedness, 1);

  const auto early =
      ros_conv::LookupLaserPose(tf, "map", "base_link", "base_link", "laser", ros::Time(0.5));
  EXPECT_FALSE(early.pose);
  EXPECT_EQ(early.reason, "no pose at the scan's stamp (tf extrapolation)");
  const auto unknown =
      ros_conv::LookupLaserPose(tf, "map", "base_link", "base_link", "nowhere", ros::Time(1.5));
  EXPECT_FALSE(unknown.pose);
  EXPECT_EQ(unknown.reason, "frame unknown to tf");
}

TEST(LookupLaserPose, GroundTruthBaseWithTheLaserMountedOnAnotherFrame) {
  // The simulator's tree: map -> odom -> base_link (odometry) and map -> base_link_truth. The
  // scan is in base_link; with base_frame base_link_truth and mount base_link the pose is the
  // true one, whatever odometry says.
  tf2::BufferCore tf;
  tf.setTransform(Stamped("map", "odom", 1.0, Transform(0, 0, 0)), "test");
  tf.setTransform(Stamped("odom", "base_link", 1.0, Transform(3.0, 3.0, 0)), "test");
  tf.setTransform(Stamped("map", "base_link_truth", 1.0, Transform(5.0, 4.0, 0)), "test");
  const auto truth = ros_conv::LookupLaserPose(tf, "map", "base_link_truth", "base_link",
                                               "base_link", ros::Time(1.0));
  ASSERT_TRUE(truth.pose) << truth.detail;
  EXPECT_NEAR(truth.pose->origin.x(), 5.0, 1e-12);
  EXPECT_NEAR(truth.pose->origin.y(), 4.0, 1e-12);
  const auto odom =
      ros_conv::LookupLaserPose(tf, "map", "base_link", "base_link", "base_link", ros::Time(1.0));
  ASSERT_TRUE(odom.pose);
  EXPECT_NEAR(odom.pose->origin.x(), 3.0, 1e-12);
}

TEST(LookupLaserPose, DisconnectedTrees) {
  tf2::BufferCore tf;
  tf.setTransform(Stamped("map", "base_link", 1.0, Transform(0, 0, 0)), "test");
  tf.setTransform(Stamped("other", "laser", 1.0, Transform(0, 0, 0)), "test");
  const auto r =
      ros_conv::LookupLaserPose(tf, "map", "base_link", "base_link", "laser", ros::Time(1.0));
  EXPECT_FALSE(r.pose);
  EXPECT_EQ(r.reason, "frames not connected in tf") << r.detail;
}

TEST(ToOccupancyGridMsg, GeometryValuesAndUnknown) {
  GridInfo info;
  info.width = 4;
  info.height = 3;
  info.resolution_m = 0.5;
  info.origin = Vec2(-1.0, 2.0);
  mapping::OccupancyGrid grid(info);
  grid.SetLogOdds(Cell(1, 2), 10.0f);
  grid.SetLogOdds(Cell(0, 0), -10.0f);
  grid.SetLogOdds(Cell(3, 1), 0.85f);
  nav_msgs::OccupancyGrid msg;
  ros_conv::ToOccupancyGridMsg(grid, "map", ros::Time(7.0), &msg);
  EXPECT_EQ(msg.header.frame_id, "map");
  EXPECT_EQ(msg.header.stamp, ros::Time(7.0));
  EXPECT_EQ(msg.info.width, 4u);
  EXPECT_EQ(msg.info.height, 3u);
  EXPECT_FLOAT_EQ(msg.info.resolution, 0.5f);
  EXPECT_EQ(msg.info.origin.position.x, -1.0);
  EXPECT_EQ(msg.info.origin.position.y, 2.0);
  EXPECT_EQ(msg.info.origin.orientation.w, 1.0);
  ASSERT_EQ(msg.data.size(), 12u);
  EXPECT_EQ(msg.data[2 * 4 + 1], 100);
  EXPECT_EQ(msg.data[0], 0);
  // P = 1 - 1 / (1 + e^0.85) = 0.7006 -> 70.
  EXPECT_EQ(msg.data[1 * 4 + 3], 70);
  int unknown = 0;
  for (int8_t v : msg.data) unknown += v == -1;
  EXPECT_EQ(unknown, 9);

  nav_msgs::OccupancyGrid entropy;
  ros_conv::ToEntropyGridMsg(grid, "map", ros::Time(7.0), &entropy);
  EXPECT_EQ(entropy.info.width, 4u);
  EXPECT_EQ(entropy.info.origin.position.y, 2.0);
  ASSERT_EQ(entropy.data.size(), 12u);
  EXPECT_EQ(entropy.data[5], 100);        // unknown: H = ln 2
  EXPECT_EQ(entropy.data[2 * 4 + 1], 0);  // L = 10: H / ln 2 = 0.0007
  // P = 0.7006: H / ln 2 = 0.880 -> 88.
  EXPECT_EQ(entropy.data[1 * 4 + 3], 88);
}

TEST(MakeOccupiedCellMarkers, CubeListOrDelete) {
  ros_conv::OccupiedMarkerStyle style;
  style.colour.b = 1.0f;
  style.colour.a = 1.0f;
  const auto empty = ros_conv::MakeOccupiedCellMarkers({}, 0.1, "map", ros::Time(1.0), style);
  ASSERT_EQ(empty.markers.size(), 1u);
  EXPECT_EQ(empty.markers[0].action, visualization_msgs::Marker::DELETE);

  const auto m = ros_conv::MakeOccupiedCellMarkers({Vec2(1.05, 2.05), Vec2(-0.05, 0.15)}, 0.1,
                                                   "map", ros::Time(1.0), style);
  ASSERT_EQ(m.markers.size(), 1u);
  const auto& cubes = m.markers[0];
  EXPECT_EQ(cubes.type, visualization_msgs::Marker::CUBE_LIST);
  EXPECT_EQ(cubes.action, visualization_msgs::Marker::ADD);
  EXPECT_EQ(cubes.header.frame_id, "map");
  EXPECT_DOUBLE_EQ(cubes.scale.x, 0.1);
  ASSERT_EQ(cubes.points.size(), 2u);
  EXPECT_DOUBLE_EQ(cubes.points[0].x, 1.05);
  EXPECT_DOUBLE_EQ(cubes.points[1].y, 0.15);
  EXPECT_DOUBLE_EQ(cubes.points[1].z, 0.05);
  EXPECT_TRUE(cubes.colors.empty());
  EXPECT_FLOAT_EQ(cubes.color.b, 1.0f);

  style.height_colour = true;
  const auto coloured = ros_conv::MakeOccupiedCellMarkers({Vec2(0, 0), Vec2(1, 1)}, 0.1, "map",
                                                          ros::Time(1.0), style);
  EXPECT_EQ(coloured.markers[0].colors.size(), 2u);
}

TEST(HeightColour, HueWheelCorners) {
  const auto red = ros_conv::HeightColour(0.0);
  EXPECT_FLOAT_EQ(red.r, 1.0f);
  EXPECT_FLOAT_EQ(red.g, 0.0f);
  EXPECT_FLOAT_EQ(red.b, 0.0f);
  const auto green = ros_conv::HeightColour(2.0 / 6.0);
  EXPECT_FLOAT_EQ(green.g, 1.0f);
  EXPECT_NEAR(green.r, 0.0f, 1e-6);
  const auto blue = ros_conv::HeightColour(4.0 / 6.0);
  EXPECT_FLOAT_EQ(blue.b, 1.0f);
  EXPECT_NEAR(blue.g, 0.0f, 1e-6);
  EXPECT_NEAR(ros_conv::HeightColour(1.25).g, ros_conv::HeightColour(0.25).g, 1e-6);
}

}  // namespace
}  // namespace entropy_explorer
