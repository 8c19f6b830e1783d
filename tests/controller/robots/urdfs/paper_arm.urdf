<?xml version="1.0"?>
<!-- The paper's arm (Sec. V) written as a URDF: two links of 2 m (1 kg and 0.75 kg, uniform
     rods) in the horizontal plane, and a tool, a uniform rod of 1.6 m and 1.2 kg, fixed at
     the tip of link 2 and turned by 30 degrees; the task point is the tool's tip. The same arm
     as the bundled planar2r description. Test model. -->
<robot name="paper_arm">
  <link name="base"/>
  <link name="link1">
    <inertial>
      <origin xyz="1 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.3333333333333333" iyz="0"
               izz="0.3333333333333333"/>
    </inertial>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="1 0 0" rpy="0 0 0"/>
      <mass value="0.75"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.25" iyz="0" izz="0.25"/>
    </inertial>
  </link>
  <link name="tool">
    <inertial>
      <origin xyz="0.8 0 0" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.25600000000000006" iyz="0"
               izz="0.25600000000000006"/>
    </inertial>
  </link>
  <link name="tool_tip"/>
  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="2 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="tool_mount" type="fixed">
    <parent link="link2"/>
    <child link="tool"/>
    <origin xyz="2 0 0" rpy="0 0 0.5235987755982988"/>
  </joint>
  <joint name="tool_end" type="fixed">
    <parent link="tool"/>
    <child link="tool_tip"/>
    <origin xyz="1.6 0 0" rpy="0 0 0"/>
  </joint>
</robot>
