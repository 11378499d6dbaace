// Localization nodelet: one step of the lockstep ring per odom + beacons/observed pair (SPEC
// section 5). Publishes, in this order: pose, tf map -> odom, beacons/map, then particles and
// beacons/markers every N steps, then localization/status.
#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <message_filters/subscriber.h>
#include <message_filters/time_synchronizer.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <boost/bind/bind.hpp>
#include <memory>
#include <pluginlib/class_list_macros.hpp>
#include <vector>

#include "entropy_explorer/BeaconMap.h"
#include "entropy_explorer/BeaconObservations.h"
#include "entropy_explorer/LocalizationStatus.h"
#include "entropy_explorer/core/localization/localizer.h"
#include "entropy_explorer/ros/conversions.h"
#include "entropy_explorer/ros/localization_conversions.h"
#include "entropy_explorer/ros/localization_params.h"
#include "entropy_explorer/ros/mapping_conversions.h"
#include "entropy_explorer/ros/step_stamps.h"
#include "entropy_explorer/ros/topics.h"

namespace entropy_explorer {

class LocalizationNodelet : public nodelet::Nodelet {
 private:
  using Odometry = nav_msgs::Odometry;
  using Observations = BeaconObservations;
  using Scan = sensor_msgs::LaserScan;

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    try {
      config_ = ros_params::LoadLocalizationNodeConfig(getPrivateNodeHandle());
      localizer_ = std::make_unique<localization::Localizer>(config_.localizer, config_.start);
    } catch (const std::exception& e) {
      NODELET_FATAL("%s", e.what());
      throw;
    }
    pose_pub_ =
        nh.advertise<geometry_msgs::PoseWithCovarianceStamped>("pose", ros_topics::kPerStepQueue);
    tf_pub_ = nh.advertise<tf2_msgs::TFMessage>("/tf", 100);
    map_pub_ = nh.advertise<BeaconMap>("beacons/map", ros_topics::kPerStepQueue);
    particles_pub_ = nh.advertise<geometry_msgs::PoseArray>("particles", 2);
    markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("beacons/markers", 2);
    status_pub_ =
        nh.advertise<LocalizationStatus>("localization/status", ros_topics::kPerStepQueue);

    const int q = config_.sync_queue_size;
    odom_sub_.subscribe(nh, "odom", q);
    obs_sub_.subscribe(nh, "beacons/observed", q);
    using namespace boost::placeholders;
    if (config_.localizer.mode == localization::LocalizationMode::kGroundTruth) {
      truth_sub_.subscribe(nh, "ground_truth", q);
      sync3_ = std::make_unique<Sync3>(odom_sub_, obs_sub_, truth_sub_, q);
      sync3_->registerCallback(
          boost::bind(&LocalizationNodelet::OnStep, this, _1, _2, _3, Scan::ConstPtr()));
    } else if (UsesScan()) {
      scan_sub_.subscribe(nh, "scan", q);
      sync_scan_ = std::make_unique<SyncScan>(odom_sub_, obs_sub_, scan_sub_, q);
      sync_scan_->registerCallback(
          boost::bind(&LocalizationNodelet::OnStep, this, _1, _2, Odometry::ConstPtr(), _3));
    } else {
      sync2_ = std::make_unique<Sync2>(odom_sub_, obs_sub_, q);
      sync2_->registerCallback(boost::bind(&LocalizationNodelet::OnStep, this, _1, _2,
                                           Odometry::ConstPtr(), Scan::ConstPtr()));
    }
    NODELET_INFO("localization: mode %s, sensors %s, beacon mapper %s, %d particles, start "
                 "(%.2f, %.2f)",
                 config_.mode_name.c_str(), config_.sensors_name.c_str(), MapperName().c_str(),
                 config_.localizer.slam.pf.num_particles, config_.start.x(), config_.start.y());
  }

  // The particle filter weighs with the LiDAR unless it runs FastSLAM or beacons only.
  bool UsesScan() const {
    const localization::SlamConfig& s = config_.localizer.slam;
    return config_.localizer.mode == localization::LocalizationMode::kParticleFilter &&
           s.sensors != localization::Sensors::kBeacons && s.mapper.type != "fastslam";
  }

  std::string MapperName() const {
    return config_.localizer.mode == localization::LocalizationMode::kParticleFilter
               ? config_.localizer.slam.mapper.type
               : "kalman";
  }

  void OnStep(const Odometry::ConstPtr& odom, const Observations::ConstPtr& obs,
              const Odometry::ConstPtr& truth, const Scan::ConstPtr& scan) {
    const ros::Time stamp = odom->header.stamp;
    // A re-sent step (lockstep watchdog) gets the stored answer; an older one is dropped.
    const auto drop = [&] {
      NODELET_WARN_THROTTLE(1.0,
                            "localization: dropped step at t = %.3f s older than %.3f s "
                            "(%u so far)",
                            stamp.toSec(), stamps_.last().toSec(), stamps_.old());
    };
    if (!stamps_.Admit(stamp, [this] { Republish(); }, drop)) return;
    stamps_.Answer(stamp);
    const std::uint32_t step = steps_++;

    Vec2 odom_position = Vec2::Zero(), truth_position = Vec2::Zero();
    const bool odom_ok =
        ros_conv::ParseOdometryPosition(*odom, config_.odom_frame, &odom_position) &&
        (!truth || ros_conv::AllFinite(truth->pose.pose.position.x, truth->pose.pose.position.y));
    if (truth) truth_position = ros_conv::ToEigen(truth->pose.pose.position);
    const ros_conv::ObservationCheck check =
        ros_conv::ParseObservations(*obs, config_.base_frame, &observations_, &camera_cov_);
    bool accepted = false;
    if (!odom_ok) {
      ++rejected_odometry_;
      NODELET_WARN_THROTTLE(1.0, "localization: odometry not finite or not in '%s' (%u so far)",
                            config_.odom_frame.c_str(), rejected_odometry_);
    } else if (check != ros_conv::ObservationCheck::kOk) {
      CountRejected(check);
      NODELET_WARN_THROTTLE(1.0,
                            "localization: beacons/observed rejected: %s (frame '%s', "
                            "expected '%s'); step predicts nothing, estimate kept",
                            ros_conv::ToString(check), obs->header.frame_id.c_str(),
                            config_.base_frame.c_str());
    } else {
      if (observations_.empty()) ++empty_steps_;
      // The scan must be in the base frame, which is map-aligned here (the robot does not
      // rotate); the view points into the message, alive for this call.
      mapping::ScanView scan_view;
      const mapping::ScanView* view = nullptr;
      if (scan) {
        std::string problem = ros_conv::LaserScanProblem(*scan);
        if (problem.empty() && scan->header.frame_id != config_.base_frame) {
          problem = "frame '" + scan->header.frame_id + "', expected '" + config_.base_frame + "'";
        }
        if (problem.empty()) {
          scan_view = ros_conv::ToScanView(*scan, ros_conv::LaserPose2D());
          view = &scan_view;
        } else {
          ++rejected_scans_;
          NODELET_WARN_THROTTLE(1.0,
                                "localization: scan rejected: %s; step weighs without the "
                                "LiDAR (%u so far)",
                                problem.c_str(), rejected_scans_);
        }
      }
      const localization::StepStatus status =
          localizer_->Step(odom_position, observations_, camera_cov_, truth_position, view);
      accepted = status == localization::StepStatus::kOk;
      if (!accepted) {
        ++rejected_odometry_;
        NODELET_WARN_THROTTLE(1.0, "localization: step refused: %s",
                              localization::ToString(status));
      }
    }
    if (accepted) map_to_odom_ = localizer_->Mean() - odom_position;
    Publish(stamp, step);
  }

  void CountRejected(ros_conv::ObservationCheck check) {
    switch (check) {
      case ros_conv::ObservationCheck::kWrongFrame:
        ++rejected_frame_;
        break;
      case ros_conv::ObservationCheck::kNonFinitePosition:
        ++rejected_nonfinite_;
        break;
      case ros_conv::ObservationCheck::kInvalidCovariance:
        ++rejected_covariance_;
        break;
      case ros_conv::ObservationCheck::kOk:
        break;
    }
  }

  void Publish(const ros::Time& stamp, std::uint32_t step) {
    const std::string& map = config_.map_frame;
    // The beacon map goes out first: exploration reads it when mapping/step arrives, which the
    // tf below triggers on another thread. Published after, it raced that step (and same-seed
    // runs chose different goals).
    const localization::BeaconSet beacons = localizer_->Beacons();
    map_msg_ = ros_conv::MakeBeaconMap(stamp, map, beacons);
    map_pub_.publish(map_msg_);
    pose_msg_ =
        ros_conv::MakePoseWithCovariance(stamp, map, localizer_->Mean(), localizer_->Covariance());
    pose_pub_.publish(pose_msg_);
    tf2_msgs::TFMessagePtr tf(new tf2_msgs::TFMessage);
    tf->transforms.push_back(
        ros_conv::TranslationTransform(stamp, map, config_.odom_frame, map_to_odom_));
    tf_msg_ = tf;
    tf_pub_.publish(tf_msg_);
    if (step % config_.particles_every_n_steps == 0 && particles_pub_.getNumSubscribers() > 0) {
      particles_pub_.publish(ros_conv::MakeParticleArray(stamp, map, localizer_->Particles()));
    }
    if (step % config_.markers_every_n_steps == 0 && markers_pub_.getNumSubscribers() > 0) {
      markers_pub_.publish(
          ros_conv::MakeBeaconMarkers(stamp, map, beacons, config_.markers_sigma_scale));
    }
    PublishStatus(stamp);
  }

  void Republish() {
    map_pub_.publish(map_msg_);
    pose_pub_.publish(pose_msg_);
    tf_pub_.publish(tf_msg_);
    PublishStatus(stamps_.last());
  }

  void PublishStatus(const ros::Time& stamp) {
    LocalizationStatusPtr s(new LocalizationStatus);
    s->header.stamp = stamp;
    s->header.frame_id = config_.map_frame;
    s->mode = config_.mode_name;
    s->beacon_mapper = MapperName();
    s->steps = steps_;
    s->empty_observation_steps = empty_steps_;
    s->rejected_nonfinite_observations = rejected_nonfinite_;
    s->rejected_bad_covariance = rejected_covariance_;
    s->rejected_wrong_frame = rejected_frame_;
    s->rejected_odometry = rejected_odometry_;
    s->resent_steps = stamps_.resent();
    s->old_stamps_dropped = stamps_.old();
    s->resamples = static_cast<std::uint32_t>(localizer_->stats().resamples);
    s->degenerate_corrections =
        static_cast<std::uint32_t>(localizer_->stats().degenerate_corrections);
    s->n_eff = localizer_->NEff();
    s->beacons_mapped = static_cast<std::uint32_t>(std::count_if(
        map_msg_->beacons.begin(), map_msg_->beacons.end(),
        [](const BeaconEstimate& b) { return b.confirmed; }));
    s->sensors = config_.sensors_name;
    s->tracking_state = localization::ToString(localizer_->tracking_state());
    s->injection_probability = localizer_->injection_probability();
    if (const localization::AugmentedMcl* r = localizer_->recovery()) {
      s->w_fast = r->w_fast();
      s->w_slow = r->w_slow();
    }
    const localization::SlamStats& st = localizer_->stats();
    s->lidar_steps = static_cast<std::uint32_t>(st.lidar_steps);
    s->uncertain_steps = static_cast<std::uint32_t>(st.uncertain_steps);
    s->recovering_steps = static_cast<std::uint32_t>(st.recovering_steps);
    s->injected_particles = static_cast<std::uint64_t>(st.injected_particles);
    s->particles = static_cast<std::uint32_t>(localizer_->NumParticles());
    s->rejected_scans = rejected_scans_;
    status_pub_.publish(s);
  }

  using Sync2 = message_filters::TimeSynchronizer<Odometry, Observations>;
  using Sync3 = message_filters::TimeSynchronizer<Odometry, Observations, Odometry>;
  using SyncScan = message_filters::TimeSynchronizer<Odometry, Observations, Scan>;

  ros_params::LocalizationNodeConfig config_;
  std::unique_ptr<localization::Localizer> localizer_;
  ros::Publisher pose_pub_, tf_pub_, map_pub_, particles_pub_, markers_pub_, status_pub_;
  message_filters::Subscriber<Odometry> odom_sub_, truth_sub_;
  message_filters::Subscriber<Observations> obs_sub_;
  message_filters::Subscriber<Scan> scan_sub_;
  std::unique_ptr<Sync2> sync2_;
  std::unique_ptr<Sync3> sync3_;
  std::unique_ptr<SyncScan> sync_scan_;

  ros_ring::StepStamps stamps_;
  Vec2 map_to_odom_ = Vec2::Zero();
  std::vector<Vec2> observations_;
  Mat2 camera_cov_ = Mat2::Identity();
  geometry_msgs::PoseWithCovarianceStampedConstPtr pose_msg_;
  tf2_msgs::TFMessageConstPtr tf_msg_;
  BeaconMapConstPtr map_msg_;
  std::uint32_t steps_ = 0, empty_steps_ = 0, rejected_nonfinite_ = 0, rejected_covariance_ = 0,
                rejected_frame_ = 0, rejected_odometry_ = 0, rejected_scans_ = 0;
};

}  // namespace entropy_explorer

PLUGINLIB_EXPORT_CLASS(entropy_explorer::LocalizationNodelet, nodelet::Nodelet)
