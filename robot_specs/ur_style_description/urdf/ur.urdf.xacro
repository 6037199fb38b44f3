<?xml version="1.0"?>
<!-- A UR-style arm (see package.xml). As in ur_description, the robot is named by the
     `name` argument, which is read before its <xacro:arg> is declared, so it must always
     be given; `ur_type` selects the configuration folder. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="$(arg name)">
  <xacro:arg name="name" default="ur"/>
  <xacro:arg name="ur_type" default="ur5e"/>
  <xacro:arg name="prefix" default=""/>

  <xacro:include filename="$(find ur_style_description)/urdf/ur_macro.xacro"/>

  <xacro:property name="config" value="$(find ur_style_description)/config/$(arg ur_type)"/>
  <xacro:ur_robot
    prefix="$(arg prefix)"
    kinematics_parameters_file="${config}/default_kinematics.yaml"
    physical_parameters_file="${config}/physical_parameters.yaml"
    joint_limits_parameters_file="${config}/joint_limits.yaml"/>
</robot>
