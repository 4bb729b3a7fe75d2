# interceptor_msgs/Setpoint: generated from src/comms/idl/interceptor_msgs.idl by
# tools/idl_to_ros2 (tests/ros2/ros2_msgs_test.sh keeps the two equal); DDS type
# interceptor_msgs::msg::dds_::Setpoint_.
# rt/interceptor/sim/setpoint: an agent's command for the step, and the task it runs (the
# simulator renders the cameras that task looks through).
string uav
uint64 step
float64 stamp
uint8 mode
Vector3 v_w
float64 yaw_rate
float64 takeoff_altitude
bool extend_arm
uint8 task
uint64 vehicle_bytes  # the MAVLink bytes the agent has sent its vehicle in all (0: none)
