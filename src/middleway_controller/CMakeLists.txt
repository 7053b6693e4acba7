cmake_minimum_required(VERSION 3.16)
project(middleway_controller)

find_package(catkin REQUIRED COMPONENTS message_generation std_msgs)

add_message_files(FILES MiddlewayState.msg)
generate_messages(DEPENDENCIES std_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs)
