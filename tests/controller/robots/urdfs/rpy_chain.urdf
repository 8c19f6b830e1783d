<?xml version="1.0"?>
<!-- A chain with rpy-rotated joint origins, a tilted axis and fixed joints in between
     (a mount on the base, a bracket with its own mass on link 1). Test model. -->
<robot name="rpy_chain">
  <link name="base"/>
  <link name="mount"/>
  <link name="link1">
    <inertial>
      <origin xyz="0.1 0.02 0.05" rpy="0.3 -0.2 0.1"/>
      <mass value="2.0"/>
      <inertia ixx="0.02" ixy="0.001" ixz="0.002" iyy="0.025" iyz="-0.001" izz="0.018"/>
    </inertial>
  </link>
  <link name="bracket">
    <inertial>
      <origin xyz="0.03 0 0.01"/>
      <mass value="0.6"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.0012" iyz="0" izz="0.0009"/>
    </inertial>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="0.2 -0.01 0.03"/>
      <mass value="1.5"/>
      <inertia ixx="0.004" ixy="-0.0004" ixz="0.0003" iyy="0.03" iyz="0.0002" izz="0.029"/>
    </inertial>
  </link>
  <link name="link3">
    <inertial>
      <origin xyz="0.15 0.02 0"/>
      <mass value="0.9"/>
      <inertia ixx="0.002" ixy="0.0001" ixz="0" iyy="0.012" iyz="0" izz="0.011"/>
    </inertial>
  </link>
  <link name="tip"/>
  <joint name="mount_fix" type="fixed">
    <parent link="base"/><child link="mount"/>
    <origin xyz="0.05 -0.02 0.2" rpy="0.1 0.2 0.3"/>
  </joint>
  <joint name="q1" type="revolute">
    <parent link="mount"/><child link="link1"/>
    <origin xyz="0 0 0.1" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="50" velocity="4"/>
  </joint>
  <joint name="bracket_fix" type="fixed">
    <parent link="link1"/><child link="bracket"/>
    <origin xyz="0.2 0 0.1" rpy="0 0.4 0"/>
  </joint>
  <joint name="q2" type="revolute">
    <parent link="bracket"/><child link="link2"/>
    <origin xyz="0.3 0.05 0" rpy="0 0 0.7"/><axis xyz="0.6 0 0.8"/>
    <limit lower="-3" upper="3" effort="50" velocity="4"/>
  </joint>
  <joint name="q3" type="revolute">
    <parent link="link2"/><child link="link3"/>
    <origin xyz="0.4 0 0.02" rpy="-0.5 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="50" velocity="4"/>
  </joint>
  <joint name="tip_fix" type="fixed">
    <parent link="link3"/><child link="tip"/>
    <origin xyz="0.3 0 0.01"/>
  </joint>
</robot>
