# interceptor_msgs/TargetEstimate: generated from src/comms/idl/interceptor_msgs.idl by
# tools/idl_to_ros2 (tests/ros2/ros2_msgs_test.sh keeps the two equal); DDS type
# interceptor_msgs::msg::dds_::TargetEstimate_.
# rt/interceptor/target_estimate: reliable, keep last 1.
string sender
float64 stamp
Vector3 p_w
Vector3 v_w
bool path_valid
int32 shape
Vector3 center_w
float64 length
float64 width
float64 yaw
float64 pitch
float64 roll
float64 path_s
