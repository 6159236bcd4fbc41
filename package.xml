<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<!-- SPDX-License-Identifier: Apache-2.0 -->
<package format="3">
  <name>tipover_monitor</name>
  <version>0.1.0</version>
  <description>Predictive tip-over monitor for hydraulic mobile manipulators: runs the machine's dynamic model ahead in time from the valve commands and warns, with per-direction command limits, before a support edge lifts off.</description>
  <maintainer email="engineering@tipover-monitor.example.com">tipover_monitor engineering</maintainer>
  <license>Apache-2.0</license>

  <!-- Every key is a rosdep key (ROS Jazzy); test/test_packaging.py checks that each module the
       package, its launch file and its tests import is declared here, and nothing more. -->

  <!-- ROS 2: the nodes and tools -->
  <exec_depend>rclpy</exec_depend>
  <exec_depend>tipover_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <!-- the launch file (launch/monitor.launch.py) and `ros2 launch` -->
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>ros2launch</exec_depend>

  <!-- Python: model core, bag tools, reports, operator display -->
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-numba</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-aiohttp</exec_depend>
  <!-- tipover_campaign's engine (dask.distributed; Debian/Ubuntu python3-distributed) -->
  <exec_depend>python3-distributed</exec_depend>
  <!-- no Debian/Ubuntu package: rosdep installs it with pip -->
  <exec_depend>python3-rosbags-pip</exec_depend>

  <!-- Tests. The operator display's browser tests also need Playwright (pip) and chromium;
       Playwright has no rosdep key, so they are not declared: without them those tests skip. -->
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-pytest-timeout</test_depend>
  <test_depend>python3-hypothesis</test_depend>
  <test_depend>python3-sympy</test_depend>
  <test_depend>python3-lxml</test_depend>
  <test_depend>python3-catkin-pkg</test_depend>
  <test_depend>python3-colcon-common-extensions</test_depend>
  <test_depend>pinocchio</test_depend>
  <test_depend>builtin_interfaces</test_depend>
  <test_depend>domain_coordinator</test_depend>
  <!-- the independent MCAP reader (pip; pulls in mcap) -->
  <test_depend>mcap-ros2-support</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
