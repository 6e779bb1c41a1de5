<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>lc_mpc</name>
  <version>0.1.0</version>
  <description>Model-predictive longitudinal control during the lane change (thesis ch. 5).</description>
  <maintainer email="maintainers@lc-highway.invalid">lc_highway maintainers</maintainer>
  <license>Apache-2.0</license>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>lc_common</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <!-- daqp and osqp: PyPI only (pip install daqp==0.11.0 osqp==1.1.3), no rosdep keys -->
  <test_depend>python3-pytest</test_depend>
  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
