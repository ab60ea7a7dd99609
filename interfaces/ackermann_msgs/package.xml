<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<!-- Stand-in for ros-jazzy-ackermann-msgs, built from source in development/CI
     (no wheel exists). The vehicle uses the real Debian package instead. -->
<package format="3">
  <name>ackermann_msgs</name>
  <version>2.0.2</version>
  <description>ROS messages for vehicles using Ackermann steering (same fields as upstream).</description>
  <maintainer email="dev@example.invalid">uge_mpc_ros developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>

  <depend>std_msgs</depend>

  <exec_depend>rosidl_default_runtime</exec_depend>

  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
