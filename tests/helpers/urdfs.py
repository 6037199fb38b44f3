"""Small URDF texts that several test modules write (and tests/describe/test_urdf_reader.py
reads with both readers), kept in one place."""

from __future__ import annotations

TWO_LINK_URDF = """<robot name="two">
  <link name="base"/>
  <link name="upper"><inertial><mass value="{m1}"/>
    <inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="hand"/>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="wrist" type="continuous"><parent link="upper"/><child link="hand"/>
    <origin xyz="0.5 0 0"/><axis xyz="0 0 1"/></joint>
</robot>
"""
"""Two joints, the upper link of mass ``{m1}`` (``.format(m1=...)``), the hand massless."""

INSPECT_URDF = """<robot name="r">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="side"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="prismatic"><parent link="l1"/><child link="l2"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="s" type="fixed"><parent link="base"/><child link="side"/></joint>
</robot>
"""
"""A revolute and a prismatic joint on a chain and a fixed side link."""

ONE_JOINT_URDF = """<robot name="r"><link name="base"/><link name="l1"/>
<joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
<limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>
"""
"""One revolute joint: the smallest description a spec can name."""
