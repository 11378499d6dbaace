#!/usr/bin/python3
"""Trails of the true, estimated and odometry robots for RViz (an off-ring listener).

Publishes, in the map frame:
- viz/trail/ground_truth, viz/trail/pose, viz/trail/odom (nav_msgs/Path): where each robot has
  been, a pose every `spacing_m` of travel, republished every `publish_every_n` messages;
- viz/odom_in_map (nav_msgs/Odometry): the naive odometry drawn in the map frame. RViz would
  draw `odom` through tf map -> odom, i.e. corrected by localization (= the estimate); the
  odometry frame starts at the known start pose, so odom and map coincide at t = 0 and the raw
  odometry pose is a map pose.
A stamp older than the last one (simulator/reset) clears the trails.

rosrun entropy_explorer viz_trails.py [_spacing_m:=0.1] [_publish_every_n:=10] [_max_poses:=20000]
"""
import rospy
from geometry_msgs.msg import PoseStamped, PoseWithCovarianceStamped
from nav_msgs.msg import Odometry, Path


class Trail:
    def __init__(self, name, spacing_m, publish_every_n, max_poses):
        self.pub = rospy.Publisher("viz/trail/" + name, Path, queue_size=2, latch=True)
        self.spacing_sq = spacing_m * spacing_m
        self.publish_every_n = publish_every_n
        self.max_poses = max_poses
        self.path = Path()
        self.path.header.frame_id = "map"
        self.last_stamp = None
        self.count = 0

    def add(self, stamp, pose):
        if self.last_stamp is not None and stamp < self.last_stamp:
            self.path.poses = []
        self.last_stamp = stamp
        p = pose.position
        if self.path.poses:
            q = self.path.poses[-1].pose.position
            moved = (p.x - q.x) ** 2 + (p.y - q.y) ** 2 >= self.spacing_sq
        else:
            moved = True
        if moved:
            s = PoseStamped()
            s.header.stamp = stamp
            s.header.frame_id = "map"
            s.pose = pose
            self.path.poses.append(s)
            if len(self.path.poses) > self.max_poses:
                del self.path.poses[: len(self.path.poses) - self.max_poses]
        self.count += 1
        if self.count % self.publish_every_n == 0 or len(self.path.poses) == 1:
            self.path.header.stamp = stamp
            self.pub.publish(self.path)


def main():
    rospy.init_node("viz_trails")
    spacing = float(rospy.get_param("~spacing_m", 0.1))
    every = int(rospy.get_param("~publish_every_n", 10))
    max_poses = int(rospy.get_param("~max_poses", 20000))
    if spacing < 0 or every < 1 or max_poses < 2:
        raise ValueError("viz_trails: need spacing_m >= 0, publish_every_n >= 1, max_poses >= 2; "
                         "got %r, %r, %r" % (spacing, every, max_poses))
    trails = {n: Trail(n, spacing, every, max_poses) for n in ("ground_truth", "pose", "odom")}
    odom_pub = rospy.Publisher("viz/odom_in_map", Odometry, queue_size=10)

    def on_truth(msg):
        trails["ground_truth"].add(msg.header.stamp, msg.pose.pose)

    def on_pose(msg):
        trails["pose"].add(msg.header.stamp, msg.pose.pose)

    def on_odom(msg):
        trails["odom"].add(msg.header.stamp, msg.pose.pose)
        relay = Odometry()
        relay.header.stamp = msg.header.stamp
        relay.header.frame_id = "map"
        relay.child_frame_id = msg.child_frame_id
        relay.pose = msg.pose
        relay.twist = msg.twist
        odom_pub.publish(relay)

    # Large queues: this listener must never make the lockstep ring wait.
    rospy.Subscriber("ground_truth", Odometry, on_truth, queue_size=1000)
    rospy.Subscriber("pose", PoseWithCovarianceStamped, on_pose, queue_size=1000)
    rospy.Subscriber("odom", Odometry, on_odom, queue_size=1000)
    rospy.spin()


if __name__ == "__main__":
    main()
