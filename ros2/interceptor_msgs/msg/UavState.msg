# interceptor_msgs/UavState: generated from src/comms/idl/interceptor_msgs.idl by
# tools/idl_to_ros2 (tests/ros2/ros2_msgs_test.sh keeps the two equal); DDS type
# interceptor_msgs::msg::dds_::UavState_.
# rt/interceptor/uav_state: best effort, keep last 1.
string uav
float64 stamp
Vector3 p_w
Vector3 v_w
float64 yaw
int32 priority
bool airborne
