# interceptor_msgs/Detections: generated from src/comms/idl/interceptor_msgs.idl by
# tools/idl_to_ros2 (tests/ros2/ros2_msgs_test.sh keeps the two equal); DDS type
# interceptor_msgs::msg::dds_::Detections_.
string camera
float64 t_capture
float64 fx
float64 fy
float64 cx
float64 cy
int32 width
int32 height
Vector3 p_wc
float64[9] r_wc  # camera pose: position and rotation (row-major)
Detection[] items
