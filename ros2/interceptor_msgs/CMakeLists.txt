# A ROS 2 interface package (colcon build inside a ROS 2 workspace; not part of interceptor's
# own build). Its messages are generated from src/comms/idl/interceptor_msgs.idl by
# tools/idl_to_ros2 and checked against it by tests/ros2/ros2_msgs_test.sh.
cmake_minimum_required(VERSION 3.8)
project(interceptor_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)

file(GLOB interceptor_msgs_files RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS msg/*.msg)
rosidl_generate_interfaces(${PROJECT_NAME} ${interceptor_msgs_files})

ament_export_dependencies(rosidl_default_runtime)
ament_package()
