<?xml version="1.0"?>
<!-- The arm as one macro: links from the physical parameters, joints from the standard
     DH table. Joint i turns about z of its link frame; its origin is
     Tx(a[i-1]) Rx(alpha[i-1]) Tz(d[i]) (joint 1: Tz(d[1])), and tool0 is DH frame 6. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="inc/ur_common.xacro"/>

  <xacro:macro name="ur_robot"
      params="prefix kinematics_parameters_file physical_parameters_file joint_limits_parameters_file">
    <xacro:property name="dh" value="${xacro.load_yaml(kinematics_parameters_file)['dh']}"/>
    <xacro:property name="physical" value="${xacro.load_yaml(physical_parameters_file)}"/>
    <xacro:property name="limits"
        value="${xacro.load_yaml(joint_limits_parameters_file)['joint_limits']}"/>
    <xacro:property name="links" value="${physical['links']}"/>

    <link name="${prefix}base_link">
      <xacro:cylinder_inertial mass="${physical['base']['mass']}"
          com="${physical['base']['com']}" radius="${physical['base']['radius']}"
          length="${physical['base']['length']}" a="0" alpha="0"/>
    </link>
    <xacro:ur_link name="${prefix}shoulder_link" row="${dh[0]}" body="${links[0]}"/>
    <xacro:ur_link name="${prefix}upper_arm_link" row="${dh[1]}" body="${links[1]}"/>
    <xacro:ur_link name="${prefix}forearm_link" row="${dh[2]}" body="${links[2]}"/>
    <xacro:ur_link name="${prefix}wrist_1_link" row="${dh[3]}" body="${links[3]}"/>
    <xacro:ur_link name="${prefix}wrist_2_link" row="${dh[4]}" body="${links[4]}"/>
    <xacro:ur_link name="${prefix}wrist_3_link" row="${dh[5]}" body="${links[5]}"/>
    <link name="${prefix}tool0"/>

    <xacro:ur_joint name="${prefix}shoulder_pan_joint" parent="${prefix}base_link"
        child="${prefix}shoulder_link" a="0" alpha="0" d="${dh[0]['d']}"
        limit="${limits['shoulder_pan']}"/>
    <xacro:ur_joint name="${prefix}shoulder_lift_joint" parent="${prefix}shoulder_link"
        child="${prefix}upper_arm_link" a="${dh[0]['a']}" alpha="${dh[0]['alpha']}"
        d="${dh[1]['d']}" limit="${limits['shoulder_lift']}"/>
    <xacro:ur_joint name="${prefix}elbow_joint" parent="${prefix}upper_arm_link"
        child="${prefix}forearm_link" a="${dh[1]['a']}" alpha="${dh[1]['alpha']}"
        d="${dh[2]['d']}" limit="${limits['elbow']}"/>
    <xacro:ur_joint name="${prefix}wrist_1_joint" parent="${prefix}forearm_link"
        child="${prefix}wrist_1_link" a="${dh[2]['a']}" alpha="${dh[2]['alpha']}"
        d="${dh[3]['d']}" limit="${limits['wrist_1']}"/>
    <xacro:ur_joint name="${prefix}wrist_2_joint" parent="${prefix}wrist_1_link"
        child="${prefix}wrist_2_link" a="${dh[3]['a']}" alpha="${dh[3]['alpha']}"
        d="${dh[4]['d']}" limit="${limits['wrist_2']}"/>
    <xacro:ur_joint name="${prefix}wrist_3_joint" parent="${prefix}wrist_2_link"
        child="${prefix}wrist_3_link" a="${dh[4]['a']}" alpha="${dh[4]['alpha']}"
        d="${dh[5]['d']}" limit="${limits['wrist_3']}"/>
    <joint name="${prefix}flange" type="fixed">
      <parent link="${prefix}wrist_3_link"/>
      <child link="${prefix}tool0"/>
      <origin xyz="${dh[5]['a']} 0 0" rpy="${dh[5]['alpha']} 0 0"/>
    </joint>
  </xacro:macro>
</robot>
