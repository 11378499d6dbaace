// Mapping nodelet: integrates each scan at the laser's tf pose into the occupancy grid and its
// OctoMap mirror, emits one mapping/step per step of the ring, publishes the map every few steps
// and saves it on request or when unloaded.
#include <message_filters/subscriber.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/message_filter.h>
#include <tf2_ros/transform_listener.h>

#include <memory>
#include <pluginlib/class_list_macros.hpp>
#include <string>

#include "entropy_explorer/SaveMap.h"
#include "entropy_explorer/ros/map_builder.h"
#include "entropy_explorer/ros/map_outputs.h"
#include "entropy_explorer/ros/mapping_conversions.h"
#include "entropy_explorer/ros/mapping_params.h"
#include "entropy_explorer/ros/step_ring.h"

namespace entropy_explorer {

class MappingNodelet : public nodelet::Nodelet {
 public:
  ~MappingNodelet() override {
    if (!builder_) return;
    NODELET_INFO("mapping: %u scans integrated, %u skipped, %.3f ms per integrated scan",
                 integrated_, skipped_, integrated_ ? integrate_ms_ / integrated_ : 0.0);
    if (config_.save_on_shutdown) Save(config_.save_prefix);
  }

 private:
  using Scan = sensor_msgs::LaserScan;

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    try {
      config_ = ros_params::LoadMappingNodeConfig(getPrivateNodeHandle());
      builder_ = std::make_unique<ros_mapping::MapBuilder>(ros_params::ToMapBuilderConfig(config_));
    } catch (const std::exception& e) {
      NODELET_FATAL("%s", e.what());
      throw;
    }
    outputs_ = std::make_unique<ros_mapping::MapOutputs>(nh, config_);

    tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
    // tf on this nodelet's own queue, not a listener thread: the simulator publishes a step's
    // tf before its scan, so the scan finds its transform, and tf2_ros::MessageFilter's race
    // (a transform arriving while add() registers its request loses the scan) cannot happen.
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh, false);
    filter_ = std::make_unique<tf2_ros::MessageFilter<Scan>>(
        scan_sub_, *tf_buffer_, config_.fixed_frame, config_.scan_queue_size, nh);
    filter_->setTargetFrames(config_.TfTargetFrames());
    filter_->registerCallback(&MappingNodelet::OnScan, this);
    filter_->registerFailureCallback(
        [this](const Scan::ConstPtr& scan, tf2_ros::FilterFailureReason reason) {
          OnScanDropped(scan, reason);
        });
    scan_sub_.subscribe(nh, "scan", config_.scan_queue_size);
    // Advertised last: a listener that sees mapping/step knows the scans are subscribed.
    outputs_->AdvertiseStep(nh);
    save_srv_ = getPrivateNodeHandle().advertiseService("save_map", &MappingNodelet::OnSave, this);
    NODELET_INFO("mapping: %s, pose %s <- %s, laser mounted on %s",
                 builder_->HasGrid() ? "grid bounded by the world / bounds" : "grid grows to fit",
                 config_.fixed_frame.c_str(), config_.base_frame.c_str(),
                 config_.MountFrame().c_str());
  }

  void OnScan(const Scan::ConstPtr& scan) {
    const ros::Time stamp = scan->header.stamp;
    // A re-sent step (lockstep watchdog) gets the same answer again, not a new computation.
    if (!ring_.Admit(
            stamp, [] {}, [this] { Skipped("scan older than the last one"); }))
      return;
    const std::string problem =
        ros_mapping::IntegrateScan(*scan, *tf_buffer_, config_, builder_.get(), &integrate_ms_);
    if (problem.empty()) {
      ++integrated_;
    } else {
      Skipped(problem);
    }
    EndStep(stamp);
  }

  void OnScanDropped(const Scan::ConstPtr& scan, tf2_ros::FilterFailureReason reason) {
    Skipped(reason == tf2_ros::filter_failure_reasons::EmptyFrameID
                ? "empty frame_id"
                : "no transform to " + config_.fixed_frame + " at the scan's stamp");
    // The ring still gets its step when the scan was the step's only one.
    if (ring_.Classify(scan->header.stamp) == ros_ring::StepArrival::kNew) {
      EndStep(scan->header.stamp);
    }
  }

  void Skipped(const std::string& why) {
    ++skipped_;
    NODELET_WARN_THROTTLE(2.0, "mapping: scan skipped: %s (%u skipped so far)", why.c_str(),
                          skipped_);
  }

  void EndStep(const ros::Time& stamp) {
    outputs_->Publish(stamp, steps_++, builder_.get(), integrated_, skipped_, &ring_);
    ring_.Answer(stamp);
  }

  bool OnSave(SaveMap::Request& req, SaveMap::Response& res) {
    res.success =
        Save(req.prefix.empty() ? config_.save_prefix : req.prefix, &res.message, &res.files);
    return true;
  }

  bool Save(const std::string& prefix, std::string* message = nullptr,
            std::vector<std::string>* files = nullptr) {
    std::string error = "no prefix given and ~save_prefix is not set";
    std::vector<std::string> written;
    const bool ok = !prefix.empty() && builder_->Save(prefix, &written, &error);
    const std::string text = ok ? "saved " + written[0] + ", " + written[1] + ", " + written[2]
                                : "map not saved: " + error;
    if (files != nullptr) *files = written;
    if (ok) {
      NODELET_INFO("mapping: %s (%u scans integrated, %u skipped, %.3f ms per integrated scan)",
                   text.c_str(), integrated_, skipped_,
                   integrated_ ? integrate_ms_ / integrated_ : 0.0);
    } else {
      NODELET_ERROR("mapping: %s", text.c_str());
    }
    if (message != nullptr) *message = text;
    return ok;
  }

  ros_params::MappingNodeConfig config_;
  std::unique_ptr<ros_mapping::MapBuilder> builder_;
  std::unique_ptr<ros_mapping::MapOutputs> outputs_;
  ros::ServiceServer save_srv_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  message_filters::Subscriber<Scan> scan_sub_;
  std::unique_ptr<tf2_ros::MessageFilter<Scan>> filter_;
  ros_ring::StepRing ring_;
  unsigned steps_ = 0;
  unsigned integrated_ = 0;
  unsigned skipped_ = 0;
  double integrate_ms_ = 0.0;
};

}  // namespace entropy_explorer

PLUGINLIB_EXPORT_CLASS(entropy_explorer::MappingNodelet, nodelet::Nodelet)
