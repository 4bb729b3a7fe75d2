# interceptor_msgs/TaskAssignment: generated from src/comms/idl/interceptor_msgs.idl by
# tools/idl_to_ros2 (tests/ros2/ros2_msgs_test.sh keeps the two equal); DDS type
# interceptor_msgs::msg::dds_::TaskAssignment_.
# rt/interceptor/task_assignment: reliable, transient local (a restarted agent hears its task).
# epoch: the sending master's, as its heartbeat's; seq: within the UAV's numbering.
string uav
int32 seq
uint8 task
Vector3 point_w
string reason
float64 stamp
float64 epoch
