# interceptor_msgs/Heartbeat: generated from src/comms/idl/interceptor_msgs.idl by
# tools/idl_to_ros2 (tests/ros2/ros2_msgs_test.sh keeps the two equal); DDS type
# interceptor_msgs::msg::dds_::Heartbeat_.
# rt/interceptor/heartbeat: best effort, keep last 1, liveliness automatic with a 0.5 s lease.
# epoch: the master's (its start time, s since the Unix epoch); 0 from an agent.
string sender
float64 stamp
float64 epoch
