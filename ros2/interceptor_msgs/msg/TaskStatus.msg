# interceptor_msgs/TaskStatus: generated from src/comms/idl/interceptor_msgs.idl by
# tools/idl_to_ros2 (tests/ros2/ros2_msgs_test.sh keeps the two equal); DDS type
# interceptor_msgs::msg::dds_::TaskStatus_.
# rt/interceptor/task_status: reliable, transient local (a restarted master hears every agent).
string uav
uint8 task
int32 assignment_seq
string event
int32 count
float64 stamp
string detail
Vector3 point_w
bool grabbed
bool path_known
bool balloons_done
bool ball_gone
