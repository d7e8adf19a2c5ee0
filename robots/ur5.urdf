<?xml version="1.0"?>
<!--
  Universal Robots UR5 (CB3), written for robotune from published values (issue 12).

  Kinematics and link masses: Universal Robots, "DH Parameters for calculations of
  kinematics and dynamics" (standard DH):
    d = [0.089159, 0, 0, 0.10915, 0.09465, 0.0823] m, a = [0, -0.425, -0.39225, 0, 0, 0] m,
    alpha = [pi/2, 0, 0, pi/2, -pi/2, 0], masses 3.7, 8.393, 2.275, 1.219, 1.219, 0.1879 kg.
  Effort limits 150, 150, 150, 28, 28, 28 N m (same source, via ../shared/spec/robots.md);
  velocity limits pi rad/s (180 deg/s, the UR5 CB3 data sheet); position limits +-2 pi.

  ASSUMPTION (Universal Robots publish no UR5 inertia tensors): the centres of mass and the
  inertia tensors about them are the UR5e's, from the same DH page and from Universal
  Robots' ROS 2 description (config/ur5e/physical_parameters.yaml, BSD-3), and the tensor
  components are taken as expressed in the DH link frames. That is where they are: the ROS
  description puts each tensor in an inertial frame turned from its ROS link frame by
  roll = pi/2, 0, 0, pi/2, -pi/2, 0 (links 1-6), and composed with its joint origins each of
  those frames has the axes of DH frame i (and the long links' small moment lies along the
  link, the DH x axis). robots/ur5.yaml is the same robot as a DH table; a test checks that
  both files give the same frames, limits and dynamics.

  Frames: URDF link i is DH frame i-1 turned by q_i about its z axis; DH frame i is link i
  placed at Tz(d_i) Tx(a_i) Rx(alpha_i), which becomes joint i+1's origin
  (xyz = "a_i 0 d_i", rpy = "alpha_i 0 0"). Each inertial sits in DH frame i inside link i:
  its origin is that transform applied to the DH centre of mass, with rpy = alpha_i so that
  the tensor keeps its DH-frame components. tool0 is DH frame 6 (the flange).
  No motor or friction data: they come from the problem file.
-->
<robot name="ur5">
  <link name="base_link"/>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28318530717959" upper="6.28318530717959" effort="150" velocity="3.14159265358979"/>
  </joint>
  <link name="shoulder_link">
    <inertial>
      <origin xyz="0 -0.00193 0.063549" rpy="1.5707963267949 0 0"/>
      <mass value="3.7"/>
      <inertia ixx="0.0070021" ixy="7.3e-07" ixz="-1.053e-05" iyy="0.00648091" iyz="0.00049994" izz="0.00657286"/>
    </inertial>
  </link>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0 0.089159" rpy="1.5707963267949 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28318530717959" upper="6.28318530717959" effort="150" velocity="3.14159265358979"/>
  </joint>
  <link name="upper_arm_link">
    <inertial>
      <origin xyz="-0.2125 0 0.11336" rpy="0 0 0"/>
      <mass value="8.393"/>
      <inertia ixx="0.01505885" ixy="-5.4e-05" ixz="5.63e-06" iyy="0.33388086" iyz="-1.81e-06" izz="0.33247207"/>
    </inertial>
  </link>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28318530717959" upper="6.28318530717959" effort="150" velocity="3.14159265358979"/>
  </joint>
  <link name="forearm_link">
    <inertial>
      <origin xyz="-0.24225 0 0.0265" rpy="0 0 0"/>
      <mass value="2.275"/>
      <inertia ixx="0.00399632" ixy="-1.365e-05" ixz="0.00137272" iyy="0.07879254" iyz="-6.6e-06" izz="0.0784851"/>
    </inertial>
  </link>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="-0.39225 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28318530717959" upper="6.28318530717959" effort="28" velocity="3.14159265358979"/>
  </joint>
  <link name="wrist_1_link">
    <inertial>
      <origin xyz="0 -0.01634 0.10735" rpy="1.5707963267949 0 0"/>
      <mass value="1.219"/>
      <inertia ixx="0.00165491" ixy="-2.82e-06" ixz="-4.38e-06" iyy="0.00135962" iyz="0.00010157" izz="0.00126279"/>
    </inertial>
  </link>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 0 0.10915" rpy="1.5707963267949 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28318530717959" upper="6.28318530717959" effort="28" velocity="3.14159265358979"/>
  </joint>
  <link name="wrist_2_link">
    <inertial>
      <origin xyz="0 0.01634 0.09285" rpy="-1.5707963267949 0 0"/>
      <mass value="1.219"/>
      <inertia ixx="0.00135617" ixy="-2.74e-06" ixz="4.44e-06" iyy="0.00127827" iyz="-5.048e-05" izz="0.00096614"/>
    </inertial>
  </link>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0 0.09465" rpy="-1.5707963267949 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28318530717959" upper="6.28318530717959" effort="28" velocity="3.14159265358979"/>
  </joint>
  <link name="wrist_3_link">
    <inertial>
      <origin xyz="0 0 0.081141" rpy="0 0 0"/>
      <mass value="0.1879"/>
      <inertia ixx="0.00018694" ixy="6e-08" ixz="-1.7e-07" iyy="0.00018908" iyz="-9.2e-07" izz="0.00025756"/>
    </inertial>
  </link>
  <joint name="flange_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="tool0"/>
    <origin xyz="0 0 0.0823" rpy="0 0 0"/>
  </joint>
  <link name="tool0"/>
</robot>
