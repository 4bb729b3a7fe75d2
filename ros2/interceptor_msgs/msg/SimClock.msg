# interceptor_msgs/SimClock: generated from src/comms/idl/interceptor_msgs.idl by
# tools/idl_to_ros2 (tests/ros2/ros2_msgs_test.sh keeps the two equal); DDS type
# interceptor_msgs::msg::dds_::SimClock_.
# rt/interceptor/sim/clock: the simulated time, every control tick; done when the mission ends.
uint64 step
float64 t
bool done
