cmake_minimum_required(VERSION 3.16)
project(can_to_ros)

find_package(catkin REQUIRED COMPONENTS message_generation std_msgs)

add_message_files(FILES
  CanFrame.msg VehicleState.msg CruiseState.msg LeadVehicle.msg
  RadarTrack.msg RadarTracks.msg AccelCommand.msg)
generate_messages(DEPENDENCIES std_msgs)

catkin_package(
  INCLUDE_DIRS include
  CATKIN_DEPENDS message_runtime std_msgs)

# SocketCAN source/sink and the ACC_CONTROL sender keep their targets in their own file.
include(cmake/vehicle_io.cmake OPTIONAL)
