<?xml version="1.0"?>
<!-- A small hand-written arm for so3anim's URDF tests (no real robot): a prismatic rail, a
     revolute shoulder, a fixed bracket with a rotated mount, a continuous elbow and a prismatic
     tool lift along a slanted axis, with a fixed camera branching off the upper arm. Every joint
     origin has a translation and most have a rotation, so every part of the URDF transform is
     exercised. Written for so3anim; MIT OR Apache-2.0 like the project. -->
<robot name="slider_arm">
  <link name="world"/>
  <link name="carriage"/>
  <link name="upper_arm"/>
  <link name="camera"/>
  <link name="bracket"/>
  <link name="forearm"/>
  <link name="tool"/>
  <joint name="rail" type="prismatic">
    <parent link="world"/>
    <child link="carriage"/>
    <origin xyz="0.1 0 0.2" rpy="0 0 0.3"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.8" effort="100" velocity="0.5"/>
  </joint>
  <joint name="shoulder" type="revolute">
    <parent link="carriage"/>
    <child link="upper_arm"/>
    <origin xyz="0 0 0.15" rpy="0.2 -0.1 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="50" velocity="1.0"/>
  </joint>
  <joint name="camera_mount" type="fixed">
    <parent link="upper_arm"/>
    <child link="camera"/>
    <origin xyz="0 0.1 0.3" rpy="0 0.5 0"/>
  </joint>
  <joint name="elbow_bracket" type="fixed">
    <parent link="upper_arm"/>
    <child link="bracket"/>
    <origin xyz="0.4 0 0" rpy="0 0 0.5"/>
  </joint>
  <joint name="elbow" type="continuous">
    <parent link="bracket"/>
    <child link="forearm"/>
    <origin xyz="0.05 0 0.02" rpy="0.1 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="lift" type="prismatic">
    <parent link="forearm"/>
    <child link="tool"/>
    <origin xyz="0.3 0 0" rpy="0 0.4 0"/>
    <axis xyz="0 0.6 0.8"/>
    <limit lower="0" upper="0.2" effort="10" velocity="0.1"/>
  </joint>
</robot>
