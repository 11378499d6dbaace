#include "entropy_explorer/ros/conversions.h"

namespace entropy_explorer::ros_conv {

geometry_msgs::TransformStamped TranslationTransform(const ros::Time& stamp,
                                                     const std::string& parent,
                                                     const std::string& child,
                                                     const Vec2& translation) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = stamp;
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.transform.translation.x = translation.x();
  t.transform.translation.y = translation.y();
  t.transform.translation.z = 0.0;
  t.transform.rotation.w = 1.0;
  return t;
}

nav_msgs::Odometry MakeOdometry(const ros::Time& stamp, const std::string& frame,
                                const std::string& child_frame, const Vec2& position,
                                const Vec2& velocity_mps, const Mat2& position_covariance) {
  nav_msgs::Odometry odom;
  odom.header.stamp = stamp;
  odom.header.frame_id = frame;
  odom.child_frame_id = child_frame;
  odom.pose.pose.position = ToPoint(position);
  odom.pose.pose.orientation.w = 1.0;
  odom.pose.covariance[0] = position_covariance(0, 0);
  odom.pose.covariance[1] = position_covariance(0, 1);
  odom.pose.covariance[6] = position_covariance(1, 0);
  odom.pose.covariance[7] = position_covariance(1, 1);
  odom.twist.twist.linear.x = velocity_mps.x();
  odom.twist.twist.linear.y = velocity_mps.y();
  return odom;
}

}  // namespace entropy_explorer::ros_conv
