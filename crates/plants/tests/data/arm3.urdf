<?xml version="1.0"?>
<!-- The 3-DOF arm of the ship-mounted manipulator (dissertation Sec 2.5.1): q3 about the mount's
     third axis, q1 about the first axis of that triad, q2 about link 1's first axis at L1 = 0.25
     along its third axis; homogeneous solid cylinders of radius length/5 (m1 = 6, m2 = 4), payload
     m_e = 5 at the tip, L2 = 0.2 along link 2's third axis. Link 1's inertia is written in a frame
     rolled by pi/2 (cylinder axis along that frame's y) to exercise the inertial rpy. -->
<robot name="arm3">
  <link name="base_link"/>
  <link name="triad_a"/>
  <link name="link1">
    <inertial>
      <origin xyz="0 0 0.125" rpy="1.5707963267948966 0 0"/>
      <mass value="6"/>
      <inertia ixx="0.035" ixy="0" ixz="0" iyy="0.0075" iyz="0" izz="0.035"/>
    </inertial>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.014933333333333333" ixy="0" ixz="0" iyy="0.014933333333333333" iyz="0" izz="0.0032"/>
    </inertial>
  </link>
  <link name="tip_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="q3" type="continuous">
    <parent link="base_link"/>
    <child link="triad_a"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="q1" type="revolute">
    <parent link="triad_a"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.2" upper="3.2" effort="100" velocity="10"/>
  </joint>
  <joint name="q2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0.25" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.2" upper="3.2" effort="100" velocity="10"/>
  </joint>
  <joint name="tip" type="fixed">
    <parent link="link2"/>
    <child link="tip_link"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
  </joint>
</robot>
