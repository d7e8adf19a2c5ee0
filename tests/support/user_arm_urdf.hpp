#pragma once
// A URDF "written by a user", not in robots/: three moving joints (a revolute about an odd
// unit axis, a prismatic joint along another odd axis, a continuous joint), a fixed joint
// between two moving joints whose child link has mass (merged into its parent), and a fixed
// tail with a massive tool link (merged, and the tool frame). Inertias with products.

#include <string>

namespace robotune::test {

inline const char* user_arm_urdf() {
  return R"(<?xml version="1.0"?>
<robot name="user_arm">
  <link name="world"/>
  <joint name="mount" type="fixed">
    <parent link="world"/>
    <child link="pedestal"/>
    <origin xyz="0.1 -0.2 0.3" rpy="0.1 0.2 0.3"/>
  </joint>
  <link name="pedestal">
    <inertial>
      <origin xyz="0 0 0.1"/>
      <mass value="7"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <joint name="swing" type="revolute">
    <parent link="pedestal"/>
    <child link="arm"/>
    <origin xyz="0 0 0.25" rpy="0 0 0.4"/>
    <axis xyz="0.267261241912424 0.534522483824849 0.801783725737273"/>
    <limit lower="-2" upper="2" effort="80" velocity="3"/>
    <dynamics damping="0.3" friction="0.2"/>
  </joint>
  <link name="arm">
    <inertial>
      <origin xyz="0.2 0.01 -0.02" rpy="0.3 -0.2 0.1"/>
      <mass value="3.5"/>
      <inertia ixx="0.02" ixy="0.001" ixz="-0.002" iyy="0.08" iyz="0.0015" izz="0.075"/>
    </inertial>
  </link>
  <joint name="arm_bracket" type="fixed">
    <parent link="arm"/>
    <child link="bracket"/>
    <origin xyz="0.4 0 0.05" rpy="0 -0.5 0"/>
  </joint>
  <link name="bracket">
    <inertial>
      <origin xyz="0.02 0.03 0" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <joint name="slide" type="prismatic">
    <parent link="bracket"/>
    <child link="carriage"/>
    <origin xyz="0.05 0.02 0" rpy="0.2 0 0"/>
    <axis xyz="0.6 0 0.8"/>
    <limit lower="-0.1" upper="0.3" effort="200" velocity="0.5"/>
  </joint>
  <link name="carriage">
    <inertial>
      <origin xyz="0.03 -0.01 0.02" rpy="0 0.4 0"/>
      <mass value="1.7"/>
      <inertia ixx="0.006" ixy="-0.0005" ixz="0.0002" iyy="0.005" iyz="0" izz="0.004"/>
    </inertial>
  </link>
  <joint name="twist" type="continuous">
    <parent link="carriage"/>
    <child link="wrist"/>
    <origin xyz="0.1 0 0.03" rpy="-0.3 0.1 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <link name="wrist">
    <inertial>
      <origin xyz="0 0.05 0.01" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.001" ixy="0" ixz="0.0001" iyy="0.0012" iyz="0" izz="0.0009"/>
    </inertial>
  </link>
  <joint name="tool_mount" type="fixed">
    <parent link="wrist"/>
    <child link="gripper"/>
    <origin xyz="0 0.12 0" rpy="1.5707963267949 0 0"/>
  </joint>
  <link name="gripper">
    <inertial>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0002"/>
    </inertial>
  </link>
</robot>
)";
}

}  // namespace robotune::test
