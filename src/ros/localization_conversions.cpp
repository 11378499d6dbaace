#include "entropy_explorer/ros/localization_conversions.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>

#include "entropy_explorer/ros/conversions.h"
#include "entropy_explorer/ros/mapping_conversions.h"

namespace entropy_explorer::ros_conv {
namespace {

constexpr double kMinMarkerDiameterM = 0.02;

geometry_msgs::Quaternion YawQuaternion(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(0.5 * yaw);
  q.w = std::cos(0.5 * yaw);
  return q;
}

}  // namespace

const char* ToString(ObservationCheck check) {
  switch (check) {
    case ObservationCheck::kOk:
      return "ok";
    case ObservationCheck::kWrongFrame:
      return "wrong frame_id";
    case ObservationCheck::kNonFinitePosition:
      return "NaN or Inf position";
    case ObservationCheck::kInvalidCovariance:
      return "covariance not finite, symmetric and positive definite";
  }
  return "unknown";
}

ObservationCheck ParseObservations(const BeaconObservations& msg, const std::string& base_frame,
                                   std::vector<Vec2>* positions, Mat2* covariance) {
  if (msg.header.frame_id != base_frame) return ObservationCheck::kWrongFrame;
  for (const geometry_msgs::Point& p : msg.positions) {
    if (!AllFinite(p.x, p.y)) return ObservationCheck::kNonFinitePosition;
  }
  Mat2 cov;
  cov << msg.covariance[0], msg.covariance[1], msg.covariance[2], msg.covariance[3];
  if (!msg.positions.empty() && !localization::IsValidCovariance(cov)) {
    return ObservationCheck::kInvalidCovariance;
  }
  positions->clear();
  for (const geometry_msgs::Point& p : msg.positions) positions->push_back(ToEigen(p));
  *covariance = cov;
  return ObservationCheck::kOk;
}

bool ParseOdometryPosition(const nav_msgs::Odometry& msg, const std::string& odom_frame,
                           Vec2* position) {
  const geometry_msgs::Point& p = msg.pose.pose.position;
  if (msg.header.frame_id != odom_frame || !AllFinite(p.x, p.y)) return false;
  *position = ToEigen(p);
  return true;
}

void ToCovariance6(const Mat2& cov, boost::array<double, 36>* out) {
  out->fill(0.0);
  (*out)[0] = cov(0, 0);
  (*out)[1] = cov(0, 1);
  (*out)[6] = cov(1, 0);
  (*out)[7] = cov(1, 1);
}

geometry_msgs::PoseWithCovarianceStampedPtr MakePoseWithCovariance(const ros::Time& stamp,
                                                                   const std::string& frame,
                                                                   const Vec2& mean,
                                                                   const Mat2& cov) {
  geometry_msgs::PoseWithCovarianceStampedPtr msg(new geometry_msgs::PoseWithCovarianceStamped);
  msg->header.stamp = stamp;
  msg->header.frame_id = frame;
  msg->pose.pose.position = ToPoint(mean);
  msg->pose.pose.orientation.w = 1.0;
  ToCovariance6(cov, &msg->pose.covariance);
  return msg;
}

geometry_msgs::PoseArrayPtr MakeParticleArray(const ros::Time& stamp, const std::string& frame,
                                              const std::vector<Vec2>& particles) {
  geometry_msgs::PoseArrayPtr msg(new geometry_msgs::PoseArray);
  msg->header.stamp = stamp;
  msg->header.frame_id = frame;
  msg->poses.resize(particles.size());
  for (std::size_t i = 0; i < particles.size(); ++i) {
    msg->poses[i].position = ToPoint(particles[i]);
    msg->poses[i].orientation.w = 1.0;
  }
  return msg;
}

std::vector<Vec2> ToBeaconPositions(const BeaconMap& map) {
  std::vector<Vec2> points;
  points.reserve(map.beacons.size());
  for (const auto& b : map.beacons) {
    if (b.confirmed) points.push_back(ToEigen(b.position));
  }
  return points;
}

BeaconMapPtr MakeBeaconMap(const ros::Time& stamp, const std::string& frame,
                           const localization::BeaconSet& beacons) {
  BeaconMapPtr msg(new BeaconMap);
  msg->header.stamp = stamp;
  msg->header.frame_id = frame;
  msg->beacons.resize(beacons.size());
  for (std::size_t i = 0; i < beacons.size(); ++i) {
    const localization::BeaconEstimate& b = beacons[i];
    BeaconEstimate& out = msg->beacons[i];
    out.id = static_cast<std::uint32_t>(b.id);
    out.position = ToPoint(b.position);
    out.covariance = {b.covariance(0, 0), b.covariance(0, 1), b.covariance(1, 0),
                      b.covariance(1, 1)};
    out.observation_count = static_cast<std::uint32_t>(b.observation_count);
    out.confirmed = b.confirmed;
  }
  return msg;
}

Ellipse CovarianceEllipse(const Mat2& cov, double sigma_scale) {
  const Mat2 sym = 0.5 * (cov + cov.transpose());
  Eigen::SelfAdjointEigenSolver<Mat2> solver(sym);
  // Eigenvalues ascending: column 1 is the major axis.
  const Vec2 lambda = solver.eigenvalues().cwiseMax(0.0);
  const Vec2 major = solver.eigenvectors().col(1);
  Ellipse e;
  e.major_m = 2.0 * sigma_scale * std::sqrt(lambda(1));
  e.minor_m = 2.0 * sigma_scale * std::sqrt(lambda(0));
  double angle = std::atan2(major.y(), major.x());
  if (angle <= -M_PI / 2) angle += M_PI;
  if (angle > M_PI / 2) angle -= M_PI;
  e.angle_rad = angle;
  return e;
}

visualization_msgs::MarkerArrayPtr MakeBeaconMarkers(const ros::Time& stamp,
                                                     const std::string& frame,
                                                     const localization::BeaconSet& beacons,
                                                     double sigma_scale) {
  visualization_msgs::MarkerArrayPtr msg(new visualization_msgs::MarkerArray);
  visualization_msgs::Marker clear;
  clear.header.stamp = stamp;
  clear.header.frame_id = frame;
  clear.action = visualization_msgs::Marker::DELETEALL;
  msg->markers.push_back(clear);
  for (const localization::BeaconEstimate& b : beacons) {
    const Ellipse e = CovarianceEllipse(b.covariance, sigma_scale);
    visualization_msgs::Marker ellipse;
    ellipse.header = clear.header;
    ellipse.ns = "beacon_ellipses";
    ellipse.id = b.id;
    ellipse.type = visualization_msgs::Marker::CYLINDER;
    ellipse.action = visualization_msgs::Marker::ADD;
    ellipse.pose.position = ToPoint(b.position);
    ellipse.pose.orientation = YawQuaternion(e.angle_rad);
    ellipse.scale.x = std::max(e.major_m, kMinMarkerDiameterM);
    ellipse.scale.y = std::max(e.minor_m, kMinMarkerDiameterM);
    ellipse.scale.z = 0.01;
    // Tentative beacons grey: the filter does not weight against them yet.
    ellipse.color.r = b.confirmed ? 0.1f : 0.5f;
    ellipse.color.g = b.confirmed ? 0.4f : 0.5f;
    ellipse.color.b = b.confirmed ? 1.0f : 0.5f;
    ellipse.color.a = b.confirmed ? 0.5f : 0.3f;
    msg->markers.push_back(ellipse);

    visualization_msgs::Marker text;
    text.header = clear.header;
    text.ns = "beacon_ids";
    text.id = b.id;
    text.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
    text.action = visualization_msgs::Marker::ADD;
    text.pose.position = ToPoint(b.position + Vec2(0.0, 0.3));
    text.pose.orientation.w = 1.0;
    text.scale.z = 0.25;
    // Dark blue, like the ellipse: the map under it is drawn white where it is free.
    text.color.r = 0.05f;
    text.color.g = 0.15f;
    text.color.b = 0.5f;
    text.color.a = 1.0f;
    text.text = std::to_string(b.id) + " (" + std::to_string(b.observation_count) + ")";
    msg->markers.push_back(text);
  }
  return msg;
}

void LocalizationInputCounts::CountRejected(ObservationCheck check) {
  switch (check) {
    case ObservationCheck::kWrongFrame:
      ++rejected_frame;
      break;
    case ObservationCheck::kNonFinitePosition:
      ++rejected_nonfinite;
      break;
    case ObservationCheck::kInvalidCovariance:
      ++rejected_covariance;
      break;
    case ObservationCheck::kOk:
      break;
  }
}

LocalizationStatusPtr MakeLocalizationStatus(const ros::Time& stamp, const LocalizationNames& names,
                                             const localization::Localizer& localizer,
                                             const BeaconMap& published_map,
                                             const LocalizationInputCounts& counts) {
  LocalizationStatusPtr s(new LocalizationStatus);
  s->header.stamp = stamp;
  s->header.frame_id = names.frame;
  s->mode = names.mode;
  s->beacon_mapper = names.beacon_mapper;
  s->steps = counts.steps;
  s->empty_observation_steps = counts.empty_observation_steps;
  s->rejected_nonfinite_observations = counts.rejected_nonfinite;
  s->rejected_bad_covariance = counts.rejected_covariance;
  s->rejected_wrong_frame = counts.rejected_frame;
  s->rejected_odometry = counts.rejected_odometry;
  s->resent_steps = counts.resent_steps;
  s->old_stamps_dropped = counts.old_stamps_dropped;
  const localization::SlamStats& st = localizer.stats();
  s->resamples = static_cast<std::uint32_t>(st.resamples);
  s->degenerate_corrections = static_cast<std::uint32_t>(st.degenerate_corrections);
  s->n_eff = localizer.NEff();
  s->beacons_mapped = static_cast<std::uint32_t>(
      std::count_if(published_map.beacons.begin(), published_map.beacons.end(),
                    [](const BeaconEstimate& b) { return b.confirmed; }));
  s->sensors = names.sensors;
  s->tracking_state = localization::ToString(localizer.tracking_state());
  s->injection_probability = localizer.injection_probability();
  if (const localization::AugmentedMcl* r = localizer.recovery()) {
    s->w_fast = r->w_fast();
    s->w_slow = r->w_slow();
  }
  s->lidar_steps = static_cast<std::uint32_t>(st.lidar_steps);
  s->uncertain_steps = static_cast<std::uint32_t>(st.uncertain_steps);
  s->recovering_steps = static_cast<std::uint32_t>(st.recovering_steps);
  s->injected_particles = static_cast<std::uint64_t>(st.injected_particles);
  s->see_through_beams = static_cast<std::uint64_t>(st.see_through_beams);
  s->unseen_beacons = static_cast<std::uint64_t>(st.unseen_beacons);
  s->particles = static_cast<std::uint32_t>(localizer.NumParticles());
  s->rejected_scans = counts.rejected_scans;
  return s;
}

std::string ScanForLocalizer(const sensor_msgs::LaserScan& scan, const std::string& base_frame,
                             mapping::ScanView* view) {
  std::string problem = LaserScanProblem(scan);
  if (problem.empty() && scan.header.frame_id != base_frame) {
    problem = "frame '" + scan.header.frame_id + "', expected '" + base_frame + "'";
  }
  if (problem.empty()) *view = ToScanView(scan, LaserPose2D());
  return problem;
}

}  // namespace entropy_explorer::ros_conv
