<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>interceptor_msgs</name>
  <version>0.1.0</version>
  <description>
    The DDS types of interceptor's fleet (the Bus between the agents and the master, and the
    simulator's lockstep link), as a ROS 2 interface package: a ROS 2 graph on the fleet's domain
    echoes its topics with these. Generated from src/comms/idl/interceptor_msgs.idl.
  </description>
  <maintainer email="interceptor@example.org">interceptor</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
