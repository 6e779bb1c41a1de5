<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>lc_record</name>
  <version>0.1.0</version>
  <description>What a run leaves: the rosbag2/MCAP bag and its recorder node, summary.json, lane-change records, report.png, stream comparison.</description>
  <maintainer email="maintainers@lc-highway.invalid">lc_highway maintainers</maintainer>
  <license>Apache-2.0</license>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>lc_common</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <test_depend>python3-pytest</test_depend>
  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
