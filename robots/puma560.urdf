<?xml version="1.0"?>
<!--
  PUMA 560, written for robotune from the parameter set of Corke's Robotics Toolbox
  (MATLAB mdl_puma560.m, Python models/DH/Puma560.py), which is that of P. Corke and
  B. Armstrong-Helouvry, "A search for consensus among model parameters reported for the
  PUMA 560 robot", ICRA 1994 (values via ../shared/spec/robots.md).

  Standard DH: d = [0, 0, 0.15005, 0.4318, 0, 0] m (the MATLAB model's d1 = 0; the Python
  model puts the base 0.67183 m lower), a = [0, 0.4318, 0.0203, 0, 0, 0] m,
  alpha = [pi/2, 0, -pi/2, pi/2, -pi/2, 0]; limits (deg) +-160, -45..225, -225..45, -110..170,
  +-100, +-266. Frames as in ur5.urdf: URDF link i is DH frame i-1 turned by q_i; joint i+1's
  origin is Tz(d_i) Tx(a_i) Rx(alpha_i); the inertial (centre of mass r and the diagonal
  inertia about it, both in DH frame i) sits at that transform applied to r with
  rpy = (alpha_i, 0, 0). tool0 is DH frame 6.

  This set is NOT physically consistent (link 1 has zero mass and a non-zero inertia,
  link 3 breaks the triangle inequality): the loader accepts it with warnings.

  Toolbox conventions not expressible in URDF: the motors (Jm = 200e-6, 200e-6, 200e-6,
  33e-6, 33e-6, 33e-6 kg m^2; G = -62.6111, 107.815, -53.7063, 76.0364, 71.923, 76.686;
  armature only, G^2 Jm on the diagonal of B) come from the problem file. <dynamics> holds
  the friction referred to the link: damping = G^2 B (viscous) and friction = |G| (Tc+ - Tc-)/2,
  the symmetric part of the toolbox's asymmetric Coulomb friction (its offset
  |G| (Tc+ + Tc-)/2 cannot be written in URDF). No effort or velocity limits are published:
  they are written as 0, which robotune reads as "no limit".
-->
<robot name="puma560">
  <link name="base_link"/>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.79252680319093" upper="2.79252680319093" effort="0" velocity="0"/>
    <dynamics damping="5.801821768" friction="25.9836065"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.35" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.785398163397448" upper="3.92699081698724" effort="0" velocity="0"/>
    <dynamics damping="9.496868642" friction="10.6197775"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.068 0.006 0.2275" rpy="0 0 0"/>
      <mass value="17.4"/>
      <inertia ixx="0.13" ixy="0" ixz="0" iyy="0.524" iyz="0" izz="0.539"/>
    </inertial>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.4318 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.92699081698724" upper="0.785398163397448" effort="0" velocity="0"/>
    <dynamics damping="3.98042599" friction="6.36419655"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0 0.07 0.16415" rpy="-1.5707963267949 0 0"/>
      <mass value="4.8"/>
      <inertia ixx="0.066" ixy="0" ixz="0" iyy="0.086" iyz="0" izz="0.0125"/>
    </inertial>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.0203 0 0.15005" rpy="-1.5707963267949 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.91986217719376" upper="2.96705972839036" effort="0" velocity="0"/>
    <dynamics damping="0.4116452297" friction="1.06831142"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0 1.163414459e-18 0.4508" rpy="1.5707963267949 0 0"/>
      <mass value="0.82"/>
      <inertia ixx="0.0018" ixy="0" ixz="0" iyy="0.0013" iyz="0" izz="0.0018"/>
    </inertial>
  </link>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0 0 0.4318" rpy="1.5707963267949 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.74532925199433" upper="1.74532925199433" effort="0" velocity="0"/>
    <dynamics damping="0.4272830209" friction="0.85444524"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="0 0 0" rpy="-1.5707963267949 0 0"/>
      <mass value="0.34"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0" rpy="-1.5707963267949 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.64257581" upper="4.64257581" effort="0" velocity="0"/>
    <dynamics damping="0.2158232533" friction="0.55443978"/>
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="0 0 0.032" rpy="0 0 0"/>
      <mass value="0.09"/>
      <inertia ixx="0.00015" ixy="0" ixz="0" iyy="0.00015" iyz="0" izz="4e-05"/>
    </inertial>
  </link>
  <joint name="flange_joint" type="fixed">
    <parent link="link6"/>
    <child link="tool0"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool0"/>
</robot>
