// middleway_controller/ClockProbe: answers each ~ping with this process's ROS time, for
// lockstep replays from another process (test/test_pipeline_equals_nodelets.py).
//
// A replay that publishes /clock and then an input cannot know when the manager has taken the
// new /clock in (it arrives on its own connection and is handled on roscpp's internal thread),
// nor, across topics, whether an earlier input has been read before a later one: each topic is
// its own connection. The pong says both: its stamp is ros::Time::now() here, and a ping written
// after an input is read after it (one poll thread reads every connection of the process), so
// once the pong is back every input written before the ping is in its reader's queue.
//
// Subscribes ~ping (std_msgs/Header: seq, the request's number); publishes ~pong (std_msgs/
// Header: the same seq, stamp = ros::Time::now() when the ping was handled).
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <std_msgs/Header.h>

namespace middleway_controller {

class ClockProbe : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    pong_ = pnh.advertise<std_msgs::Header>("pong", 100);
    ping_ = pnh.subscribe("ping", 100, &ClockProbe::onPing, this, ros::TransportHints().tcpNoDelay());
  }
  void onPing(const std_msgs::Header::ConstPtr& ping) {
    auto pong = boost::make_shared<std_msgs::Header>();
    pong->seq = ping->seq;
    pong->stamp = ros::Time::now();
    pong_.publish(pong);
  }
  ros::Publisher pong_;
  ros::Subscriber ping_;
};

}  // namespace middleway_controller

PLUGINLIB_EXPORT_CLASS(middleway_controller::ClockProbe, nodelet::Nodelet)
