# interceptor_msgs/Detection: generated from src/comms/idl/interceptor_msgs.idl by
# tools/idl_to_ros2 (tests/ros2/ros2_msgs_test.sh keeps the two equal); DDS type
# interceptor_msgs::msg::dds_::Detection_.
uint8 cls
int32 track_id
float64 cx
float64 cy
float64 bw
float64 bh
float64 radius_px
float64 range
Vector3 los_c
float64 confidence
uint8 phase
