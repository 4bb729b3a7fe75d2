# interceptor_msgs/VehicleFeed: generated from src/comms/idl/interceptor_msgs.idl by
# tools/idl_to_ros2 (tests/ros2/ros2_msgs_test.sh keeps the two equal); DDS type
# interceptor_msgs::msg::dds_::VehicleFeed_.
# rt/<uav>/sim/feed: one UAV's state and this tick's oracle percepts.
string uav
uint64 step
float64 t
Vector3 p_w
Vector3 v_w
float64[9] r_wb
Vector3 w_b
float64 yaw
bool armed
bool airborne
bool arm_extended
bool limit_switch
bool dead
Detections[] percepts
int32 images  # camera mode: frames for this step on rt/<uav>/sim/image
uint64 vehicle_bytes  # --vehicles mavlink-*: the MAVLink bytes this UAV's autopilot has sent in all
bool link_ok  # false: the state is the last before the vehicle's link was cut (a fault)
