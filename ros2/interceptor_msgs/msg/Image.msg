# interceptor_msgs/Image: generated from src/comms/idl/interceptor_msgs.idl by
# tools/idl_to_ros2 (tests/ros2/ros2_msgs_test.sh keeps the two equal); DDS type
# interceptor_msgs::msg::dds_::Image_.
# rt/<uav>/sim/image: a rendered frame for an agent's own perception (camera mode).
string uav
string camera
uint64 step
float64 t_capture
float64 fx
float64 fy
float64 cx
float64 cy
Vector3 p_wc
float64[9] r_wc
int32 width
int32 height
uint8[] bgr
