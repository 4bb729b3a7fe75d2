# interceptor_msgs/Vector3: generated from src/comms/idl/interceptor_msgs.idl by
# tools/idl_to_ros2 (tests/ros2/ros2_msgs_test.sh keeps the two equal); DDS type
# interceptor_msgs::msg::dds_::Vector3_.
float64 x
float64 y
float64 z
