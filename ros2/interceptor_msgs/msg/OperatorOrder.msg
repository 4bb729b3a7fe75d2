# interceptor_msgs/OperatorOrder: generated from src/comms/idl/interceptor_msgs.idl by
# tools/idl_to_ros2 (tests/ros2/ros2_msgs_test.sh keeps the two equal); DDS type
# interceptor_msgs::msg::dds_::OperatorOrder_.
# rt/interceptor/operator/order: an operator's order to the master (order 1: land every vehicle
# now); reliable, volatile (an order is for the master running now), keep last 8.
string sender
uint8 order
float64 stamp
