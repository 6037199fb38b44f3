<?xml version="1.0"?>
<!-- A two-arm robot on a rotating torso: each arm has three revolute joints and a
     two-finger gripper whose second finger mimics the first. One model covers both
     hands and the fingers (frames in robot_specs/dual_arm.toml). -->
<robot name="dual_arm">
  <link name="world"/>
  <link name="torso">
    <inertial><origin xyz="0 0 0.3"/><mass value="8.0"/>
      <inertia ixx="0.3" iyy="0.3" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="waist" type="revolute">
    <parent link="world"/><child link="torso"/><origin xyz="0 0 0.8"/><axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="80" velocity="1.5"/>
  </joint>

  <link name="left_shoulder">
    <inertial><origin xyz="0.12 0 0"/><mass value="2.0"/>
      <inertia ixx="0.004" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="left_upper_arm">
    <inertial><origin xyz="0.14 0 0"/><mass value="1.6"/>
      <inertia ixx="0.003" iyy="0.015" izz="0.015" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="left_forearm">
    <inertial><origin xyz="0.12 0 0"/><mass value="1.2"/>
      <inertia ixx="0.002" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="left_hand"/>
  <link name="left_finger_a">
    <inertial><origin xyz="0.03 0 0"/><mass value="0.15"/>
      <inertia ixx="0.0001" iyy="0.0001" izz="0.0001" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="left_finger_b">
    <inertial><origin xyz="0.03 0 0"/><mass value="0.15"/>
      <inertia ixx="0.0001" iyy="0.0001" izz="0.0001" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="left_shoulder_pitch" type="revolute">
    <parent link="torso"/><child link="left_shoulder"/><origin xyz="0 0.25 0.45"/>
    <axis xyz="0 1 0"/><limit lower="-2.5" upper="2.5" effort="40" velocity="2"/>
  </joint>
  <joint name="left_shoulder_roll" type="revolute">
    <parent link="left_shoulder"/><child link="left_upper_arm"/><origin xyz="0.28 0 0"/>
    <axis xyz="1 0 0"/><limit lower="-2.5" upper="2.5" effort="30" velocity="2"/>
  </joint>
  <joint name="left_elbow" type="revolute">
    <parent link="left_upper_arm"/><child link="left_forearm"/><origin xyz="0.28 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-2.5" upper="2.5" effort="20" velocity="2"/>
  </joint>
  <joint name="left_wrist" type="fixed">
    <parent link="left_forearm"/><child link="left_hand"/><origin xyz="0.24 0 0"/>
  </joint>
  <joint name="left_finger_a_joint" type="prismatic">
    <parent link="left_hand"/><child link="left_finger_a"/><origin xyz="0.02 0.01 0"/>
    <axis xyz="0 1 0"/><limit lower="0" upper="0.04" effort="10" velocity="0.1"/>
  </joint>
  <joint name="left_finger_b_joint" type="prismatic">
    <parent link="left_hand"/><child link="left_finger_b"/><origin xyz="0.02 -0.01 0"/>
    <axis xyz="0 -1 0"/><limit lower="0" upper="0.04" effort="10" velocity="0.1"/>
    <mimic joint="left_finger_a_joint" multiplier="1" offset="0"/>
  </joint>

  <link name="right_shoulder">
    <inertial><origin xyz="0.12 0 0"/><mass value="2.0"/>
      <inertia ixx="0.004" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="right_upper_arm">
    <inertial><origin xyz="0.14 0 0"/><mass value="1.6"/>
      <inertia ixx="0.003" iyy="0.015" izz="0.015" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="right_forearm">
    <inertial><origin xyz="0.12 0 0"/><mass value="1.2"/>
      <inertia ixx="0.002" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="right_hand"/>
  <link name="right_finger_a">
    <inertial><origin xyz="0.03 0 0"/><mass value="0.15"/>
      <inertia ixx="0.0001" iyy="0.0001" izz="0.0001" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="right_finger_b">
    <inertial><origin xyz="0.03 0 0"/><mass value="0.15"/>
      <inertia ixx="0.0001" iyy="0.0001" izz="0.0001" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="right_shoulder_pitch" type="revolute">
    <parent link="torso"/><child link="right_shoulder"/><origin xyz="0 -0.25 0.45"/>
    <axis xyz="0 1 0"/><limit lower="-2.5" upper="2.5" effort="40" velocity="2"/>
  </joint>
  <joint name="right_shoulder_roll" type="revolute">
    <parent link="right_shoulder"/><child link="right_upper_arm"/><origin xyz="0.28 0 0"/>
    <axis xyz="1 0 0"/><limit lower="-2.5" upper="2.5" effort="30" velocity="2"/>
  </joint>
  <joint name="right_elbow" type="revolute">
    <parent link="right_upper_arm"/><child link="right_forearm"/><origin xyz="0.28 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-2.5" upper="2.5" effort="20" velocity="2"/>
  </joint>
  <joint name="right_wrist" type="fixed">
    <parent link="right_forearm"/><child link="right_hand"/><origin xyz="0.24 0 0"/>
  </joint>
  <joint name="right_finger_a_joint" type="prismatic">
    <parent link="right_hand"/><child link="right_finger_a"/><origin xyz="0.02 0.01 0"/>
    <axis xyz="0 1 0"/><limit lower="0" upper="0.04" effort="10" velocity="0.1"/>
  </joint>
  <joint name="right_finger_b_joint" type="prismatic">
    <parent link="right_hand"/><child link="right_finger_b"/><origin xyz="0.02 -0.01 0"/>
    <axis xyz="0 -1 0"/><limit lower="0" upper="0.04" effort="10" velocity="0.1"/>
    <mimic joint="right_finger_a_joint" multiplier="1" offset="0"/>
  </joint>
</robot>
