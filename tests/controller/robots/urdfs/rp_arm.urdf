<?xml version="1.0"?>
<!-- A planar revolute-prismatic arm under gravity: a base turning about z and a carriage
     sliding along the arm (a prismatic joint). Test model. -->
<robot name="rp_arm">
  <link name="base"/>
  <link name="arm">
    <inertial>
      <origin xyz="0.3 0.01 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.004" ixy="0.0002" ixz="0" iyy="0.08" iyz="0" izz="0.079"/>
    </inertial>
  </link>
  <link name="carriage">
    <inertial>
      <origin xyz="0.05 0 0.02"/>
      <mass value="1.1"/>
      <inertia ixx="0.002" ixy="0" ixz="0.0001" iyy="0.003" iyz="0" izz="0.0025"/>
    </inertial>
  </link>
  <link name="end"/>
  <joint name="turn" type="revolute">
    <parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.2"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="50" velocity="4"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="arm"/><child link="carriage"/>
    <origin xyz="0.2 0 0.05"/><axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="50" velocity="1"/>
  </joint>
  <joint name="end_fix" type="fixed">
    <parent link="carriage"/><child link="end"/>
    <origin xyz="0.1 0.03 0"/>
  </joint>
</robot>
