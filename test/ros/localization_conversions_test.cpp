// Conversions and configuration of the localization nodelet (no ROS master needed).
#include "entropy_explorer/ros/localization_conversions.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "entropy_explorer/ros/localization_params.h"

namespace entropy_explorer::ros_conv {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

BeaconObservations GoodMessage() {
  BeaconObservations msg;
  msg.header.frame_id = "base_link";
  geometry_msgs::Point a, b;
  a.x = 1.0;
  a.y = -2.0;
  b.x = 0.5;
  b.y = 3.0;
  msg.positions = {a, b};
  msg.covariance = {0.01, 0.0, 0.0, 0.01};
  return msg;
}

// The outputs must keep these sentinels when a message is rejected.
struct Outputs {
  std::vector<Vec2> positions{Vec2(9.0, 9.0)};
  Mat2 cov = 7.0 * Mat2::Identity();
  void ExpectUntouched() const {
    ASSERT_EQ(positions.size(), 1u);
    EXPECT_EQ(positions[0], Vec2(9.0, 9.0));
    EXPECT_EQ(cov, 7.0 * Mat2::Identity());
  }
};

TEST(ParseObservationsTest, AcceptsAValidMessage) {
  Outputs out;
  ASSERT_EQ(ParseObservations(GoodMessage(), "base_link", &out.positions, &out.cov),
            ObservationCheck::kOk);
  ASSERT_EQ(out.positions.size(), 2u);
  EXPECT_EQ(out.positions[0], Vec2(1.0, -2.0));
  EXPECT_EQ(out.positions[1], Vec2(0.5, 3.0));
  EXPECT_EQ(out.cov, 0.01 * Mat2::Identity());
}

TEST(ParseObservationsTest, AnEmptyListIsNothingInViewWhateverItsCovariance) {
  BeaconObservations msg = GoodMessage();
  msg.positions.clear();
  msg.covariance = {0.0, 0.0, 0.0, 0.0};
  Outputs out;
  EXPECT_EQ(ParseObservations(msg, "base_link", &out.positions, &out.cov), ObservationCheck::kOk);
  EXPECT_TRUE(out.positions.empty());
}

TEST(ParseObservationsTest, NaNOrInfPositionsAreRejectedWithoutTouchingTheOutputs) {
  for (double bad : {kNaN, kInf, -kInf}) {
    for (int axis = 0; axis < 2; ++axis) {
      BeaconObservations msg = GoodMessage();
      (axis == 0 ? msg.positions[1].x : msg.positions[1].y) = bad;
      Outputs out;
      EXPECT_EQ(ParseObservations(msg, "base_link", &out.positions, &out.cov),
                ObservationCheck::kNonFinitePosition)
          << bad << " on axis " << axis;
      out.ExpectUntouched();
    }
  }
}

TEST(ParseObservationsTest, CovarianceMustBeFiniteSymmetricAndPositiveDefinite) {
  const std::vector<boost::array<double, 4>> bad = {
      {kNaN, 0.0, 0.0, 0.01},    // not finite
      {0.01, 0.0, 0.0, kInf},    // not finite
      {0.01, 0.005, 0.0, 0.01},  // not symmetric
      {0.01, 0.02, 0.02, 0.01},  // symmetric, determinant < 0
      {0.0, 0.0, 0.0, 0.0},      // singular
      {-0.01, 0.0, 0.0, -0.01},  // negative definite
  };
  for (const auto& c : bad) {
    BeaconObservations msg = GoodMessage();
    msg.covariance = c;
    Outputs out;
    EXPECT_EQ(ParseObservations(msg, "base_link", &out.positions, &out.cov),
              ObservationCheck::kInvalidCovariance)
        << c[0] << " " << c[1] << " " << c[2] << " " << c[3];
    out.ExpectUntouched();
  }
}

TEST(ParseObservationsTest, WrongOrEmptyFrameIsRejected) {
  for (const std::string frame : {"map", "odom", "", "base_link_truth"}) {
    BeaconObservations msg = GoodMessage();
    msg.header.frame_id = frame;
    Outputs out;
    EXPECT_EQ(ParseObservations(msg, "base_link", &out.positions, &out.cov),
              ObservationCheck::kWrongFrame)
        << "'" << frame << "'";
    out.ExpectUntouched();
  }
}

TEST(ParseOdometryPositionTest, NeedsTheOdomFrameAndFinitePosition) {
  nav_msgs::Odometry msg;
  msg.header.frame_id = "odom";
  msg.pose.pose.position.x = 1.5;
  msg.pose.pose.position.y = -0.5;
  Vec2 p(7.0, 7.0);
  ASSERT_TRUE(ParseOdometryPosition(msg, "odom", &p));
  EXPECT_EQ(p, Vec2(1.5, -0.5));
  p = Vec2(7.0, 7.0);
  EXPECT_FALSE(ParseOdometryPosition(msg, "map", &p));
  msg.pose.pose.position.y = kNaN;
  EXPECT_FALSE(ParseOdometryPosition(msg, "odom", &p));
  EXPECT_EQ(p, Vec2(7.0, 7.0));
}

TEST(PoseConversionTest, CovarianceGoesToTheXYBlockOfTheSixBySixLayout) {
  Mat2 cov;
  cov << 0.04, 0.01, 0.01, 0.09;
  const auto msg = MakePoseWithCovariance(ros::Time(2.5), "map", Vec2(1.0, 2.0), cov);
  EXPECT_EQ(msg->header.frame_id, "map");
  EXPECT_EQ(msg->header.stamp, ros::Time(2.5));
  EXPECT_EQ(msg->pose.pose.position.x, 1.0);
  EXPECT_EQ(msg->pose.pose.position.y, 2.0);
  EXPECT_EQ(msg->pose.pose.orientation.w, 1.0);
  for (int i = 0; i < 36; ++i) {
    const double expected = i == 0 ? 0.04 : i == 1 || i == 6 ? 0.01 : i == 7 ? 0.09 : 0.0;
    EXPECT_EQ(msg->pose.covariance[i], expected) << "index " << i;
  }
}

TEST(BeaconMapConversionTest, CopiesIdPositionCovarianceAndCount) {
  localization::BeaconEstimate b;
  b.id = 4;
  b.position = Vec2(3.0, -1.0);
  b.covariance << 0.02, 0.005, 0.005, 0.03;
  b.observation_count = 17;
  const auto msg = MakeBeaconMap(ros::Time(1.0), "map", {b});
  ASSERT_EQ(msg->beacons.size(), 1u);
  EXPECT_EQ(msg->beacons[0].id, 4u);
  EXPECT_EQ(msg->beacons[0].position.x, 3.0);
  EXPECT_EQ(msg->beacons[0].position.y, -1.0);
  EXPECT_EQ(msg->beacons[0].covariance[0], 0.02);
  EXPECT_EQ(msg->beacons[0].covariance[1], 0.005);
  EXPECT_EQ(msg->beacons[0].covariance[2], 0.005);
  EXPECT_EQ(msg->beacons[0].covariance[3], 0.03);
  EXPECT_EQ(msg->beacons[0].observation_count, 17u);
  EXPECT_TRUE(msg->beacons[0].confirmed);
  b.confirmed = false;
  EXPECT_FALSE(MakeBeaconMap(ros::Time(1.0), "map", {b})->beacons[0].confirmed);
}

TEST(CovarianceEllipseTest, AxisAlignedCovariance) {
  Mat2 cov;
  cov << 4.0, 0.0, 0.0, 1.0;  // sigma_x = 2, sigma_y = 1
  const Ellipse e = CovarianceEllipse(cov, 2.0);
  EXPECT_NEAR(e.major_m, 2.0 * 2.0 * 2.0, 1e-12);  // diameter = 2 k sigma
  EXPECT_NEAR(e.minor_m, 2.0 * 2.0 * 1.0, 1e-12);
  EXPECT_NEAR(e.angle_rad, 0.0, 1e-12);
}

TEST(CovarianceEllipseTest, RotatedCovarianceRecoversTheAxesAndAngle) {
  for (double angle : {M_PI / 6, -M_PI / 3, M_PI / 2}) {
    Eigen::Matrix2d r;
    r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
    const Mat2 cov = r * Eigen::Vector2d(9.0, 0.25).asDiagonal() * r.transpose();
    const Ellipse e = CovarianceEllipse(cov, 3.0);
    EXPECT_NEAR(e.major_m, 2.0 * 3.0 * 3.0, 1e-9) << angle;
    EXPECT_NEAR(e.minor_m, 2.0 * 3.0 * 0.5, 1e-9) << angle;
    EXPECT_NEAR(e.angle_rad, angle, 1e-9) << angle;
  }
}

TEST(BeaconMarkersTest, DeleteAllThenOneEllipseAndOneLabelPerBeacon) {
  localization::BeaconEstimate a, b;
  a.id = 0;
  a.position = Vec2(1.0, 1.0);
  a.covariance << 0.01, 0.0, 0.0, 0.0025;  // sigma 0.1 along x, 0.05 along y
  a.observation_count = 3;
  b.id = 5;
  b.position = Vec2(-2.0, 4.0);
  b.covariance = 1e-8 * Mat2::Identity();  // tiny: drawn at the minimum size
  const auto msg = MakeBeaconMarkers(ros::Time(3.0), "map", {a, b}, 2.0);
  ASSERT_EQ(msg->markers.size(), 5u);
  EXPECT_EQ(msg->markers[0].action, visualization_msgs::Marker::DELETEALL);
  const visualization_msgs::Marker& ea = msg->markers[1];
  EXPECT_EQ(ea.ns, "beacon_ellipses");
  EXPECT_EQ(ea.id, 0);
  EXPECT_EQ(ea.type, visualization_msgs::Marker::CYLINDER);
  EXPECT_EQ(ea.header.frame_id, "map");
  EXPECT_NEAR(ea.scale.x, 0.4, 1e-12);
  EXPECT_NEAR(ea.scale.y, 0.2, 1e-12);
  EXPECT_NEAR(ea.pose.orientation.z, 0.0, 1e-12);  // major axis along x
  EXPECT_NEAR(ea.pose.orientation.w, 1.0, 1e-12);
  EXPECT_EQ(ea.pose.position.x, 1.0);
  const visualization_msgs::Marker& ta = msg->markers[2];
  EXPECT_EQ(ta.ns, "beacon_ids");
  EXPECT_EQ(ta.type, visualization_msgs::Marker::TEXT_VIEW_FACING);
  EXPECT_EQ(ta.text, "0 (3)");
  const visualization_msgs::Marker& eb = msg->markers[3];
  EXPECT_EQ(eb.id, 5);
  EXPECT_NEAR(eb.scale.x, 0.02, 1e-12);
  EXPECT_NEAR(eb.scale.y, 0.02, 1e-12);
}

TEST(BeaconMarkersTest, RotatedEllipseYawQuaternion) {
  localization::BeaconEstimate a;
  const double angle = M_PI / 4;
  Eigen::Matrix2d r;
  r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  a.covariance = r * Eigen::Vector2d(0.04, 0.01).asDiagonal() * r.transpose();
  const auto msg = MakeBeaconMarkers(ros::Time(1.0), "map", {a}, 2.0);
  const visualization_msgs::Marker& e = msg->markers[1];
  EXPECT_NEAR(e.scale.x, 0.8, 1e-9);
  EXPECT_NEAR(e.scale.y, 0.4, 1e-9);
  EXPECT_NEAR(e.pose.orientation.z, std::sin(angle / 2), 1e-9);
  EXPECT_NEAR(e.pose.orientation.w, std::cos(angle / 2), 1e-9);
}

}  // namespace
}  // namespace entropy_explorer::ros_conv

namespace entropy_explorer::ros_params {
namespace {

bool HasMessageContaining(const ValidationErrors& errors, const std::string& part) {
  for (const std::string& e : errors) {
    if (e.find(part) != std::string::npos) return true;
  }
  return false;
}

LocalizationNodeConfig ValidConfig() {
  LocalizationNodeConfig c;
  c.has_start = true;
  c.start = Vec2(2.5, 3.0);
  return c;
}

TEST(LocalizationNodeConfigTest, DefaultsWithAStartAreValid) {
  EXPECT_TRUE(ValidConfig().Validate().empty());
}

TEST(LocalizationNodeConfigTest, UnknownNamesListTheAllowedValues) {
  LocalizationNodeConfig c = ValidConfig();
  c.mode_name = "amcl";
  c.resample_name = "sometimes";
  c.beacon_mapper_name = "ekf";
  const ValidationErrors e = c.Validate();
  EXPECT_TRUE(
      HasMessageContaining(e, "'mode' must be one of pf, odometry, ground_truth; got 'amcl'"));
  EXPECT_TRUE(HasMessageContaining(e, "'resample' must be one of adaptive, always"));
  EXPECT_TRUE(HasMessageContaining(
      e, "parameter 'beacon_mapper' must be one of kalman, particle, hybrid, fastslam; got 'ekf'"));
}

TEST(LocalizationNodeConfigTest, EveryMapperNameIsValidAndNamesTheMapper) {
  for (const std::string name : {"kalman", "particle", "hybrid", "fastslam"}) {
    LocalizationNodeConfig c = ValidConfig();
    c.beacon_mapper_name = name;
    EXPECT_TRUE(c.Validate().empty()) << name;
    c.localizer.slam.mapper.type = *localization::ParseBeaconMapperType(name);
    EXPECT_EQ(c.MapperName(), name);
    EXPECT_TRUE(c.UsesScan()) << name;  // FastSLAM weighs with the LiDAR too
    c.localizer.slam.sensors = localization::Sensors::kBeacons;
    EXPECT_FALSE(c.UsesScan()) << name;
    c.localizer.slam.sensors = localization::Sensors::kBoth;
    c.localizer.mode = localization::LocalizationMode::kOdometry;
    EXPECT_EQ(c.MapperName(), "kalman") << name;
    EXPECT_FALSE(c.UsesScan()) << name;
  }
  LocalizationNodeConfig c = ValidConfig();
  c.beacon_mapper_name = "";
  EXPECT_TRUE(HasMessageContaining(c.Validate(), "parameter 'beacon_mapper' must be one of"));
}

TEST(LocalizationNodeConfigTest, EveryInvalidNumberIsReportedTogether) {
  LocalizationNodeConfig c = ValidConfig();
  c.localizer.slam.pf.num_particles = 0;
  c.localizer.slam.pf.process_noise_std_m = -0.01;
  c.localizer.slam.pf.init_std_m = -1.0;
  c.localizer.slam.pf.association_radius_m = 0.0;
  c.localizer.slam.mapper.association_radius_m = -1.0;
  c.particles_every_n_steps = 0;
  c.markers_every_n_steps = -3;
  c.markers_sigma_scale = 0.0;
  c.sync_queue_size = 0;
  c.localizer.slam.lidar.obstacle_hits = -2;
  c.localizer.slam.lidar.frontier_radius_m = -0.5;
  c.localizer.slam.recovery.expected_beacon_range_m = -9.5;
  c.localizer.slam.recovery.expected_beacon_misses = -5;
  const ValidationErrors e = c.Validate();
  EXPECT_TRUE(HasMessageContaining(e, "num_particles = 0"));
  EXPECT_TRUE(HasMessageContaining(e, "process_noise_std_m = -0.01"));
  EXPECT_TRUE(HasMessageContaining(e, "init_std_m = -1"));
  EXPECT_TRUE(HasMessageContaining(e, "particle_filter.association_radius_m = 0"));
  EXPECT_TRUE(HasMessageContaining(e, "beacon_mapper.association_radius_m = -1"));
  EXPECT_TRUE(HasMessageContaining(e, "particles_every_n_steps"));
  EXPECT_TRUE(HasMessageContaining(e, "markers_every_n_steps"));
  EXPECT_TRUE(HasMessageContaining(e, "markers_sigma_scale"));
  EXPECT_TRUE(HasMessageContaining(e, "sync_queue_size"));
  EXPECT_TRUE(HasMessageContaining(e, "obstacle_hits = -2"));
  EXPECT_TRUE(HasMessageContaining(e, "frontier_radius_m = -0.5"));
  EXPECT_TRUE(HasMessageContaining(e, "recovery.expected_beacon_range_m = -9.5"));
  EXPECT_TRUE(HasMessageContaining(e, "recovery.expected_beacon_misses = -5"));
  EXPECT_EQ(e.size(), 13u);
}

TEST(LocalizationNodeConfigTest, AnUnknownStartIsAnError) {
  LocalizationNodeConfig c;
  EXPECT_TRUE(HasMessageContaining(c.Validate(), "set 'world_file'"));
}

}  // namespace
}  // namespace entropy_explorer::ros_params
