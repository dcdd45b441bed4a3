<?xml version="1.0"?>
<!-- bbip default robot: a dual 7-DoF arm robot with the kinematics of Rethink Robotics' Baxter.
     Joint origins, axes, limits and collision cylinder sizes are taken from baxter.urdf
     (baxter_description, Copyright (c) 2013-2015 Rethink Robotics, BSD 3-clause; see LICENSE
     beside this file). Meshes, inertias, sensors and the head's pan joint are left out. Collision cylinders
     that baxter.urdf hangs on fixed side links (*_upper_elbow_visual, *_upper_forearm_visual) are
     attached here to their parent arm link with the fixed transform composed into the origin.
     The torso, head and pedestal cylinders are NOT from baxter.urdf (it has meshes there): they
     are conservative estimates added for the safety gate (the head at baxter.urdf's head_pan
     origin, 0.06 0 0.686 on the torso; the pedestal below the base). -->
<robot name="bbip_dual_arm">
  <link name="base"/>
  <link name="torso">
    <!-- estimated torso volume (not in baxter.urdf) -->
    <collision><origin xyz="-0.06 0 0.15" rpy="0 0 0"/><geometry><cylinder radius="0.2" length="0.6"/></geometry></collision>
  </link>
  <joint name="torso_t0" type="fixed"><parent link="base"/><child link="torso"/><origin xyz="0 0 0" rpy="0 0 0"/></joint>
  <link name="head">
    <!-- estimated head and screen volume (not in baxter.urdf) -->
    <collision><origin xyz="0.03 0 0.12" rpy="0 0 0"/><geometry><cylinder radius="0.13" length="0.24"/></geometry></collision>
  </link>
  <joint name="head_mount" type="fixed"><parent link="torso"/><child link="head"/><origin xyz="0.06 0 0.686" rpy="0 0 0"/></joint>
  <link name="pedestal">
    <!-- estimated pedestal volume (not in baxter.urdf) -->
    <collision><origin xyz="0 0 -0.6" rpy="0 0 0"/><geometry><cylinder radius="0.3" length="0.6"/></geometry></collision>
  </link>
  <joint name="pedestal_mount" type="fixed"><parent link="base"/><child link="pedestal"/><origin xyz="0 0 0" rpy="0 0 0"/></joint>
  <link name="left_arm_mount"/>
  <joint name="left_torso_arm_mount" type="fixed"><parent link="torso"/><child link="left_arm_mount"/><origin xyz="0.024645 0.219645 0.118588" rpy="0 0 0.7854"/></joint>
  <link name="left_upper_shoulder">
    <collision><origin xyz="0 0 0.1361" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.2722"/></geometry></collision>
  </link>
  <link name="left_lower_shoulder">
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry></collision>
    <collision><!-- from left_upper_elbow_visual --><origin xyz="0.2435 0 0" rpy="1.57079632679 0 1.57079632.79"/><geometry><cylinder radius="0.06" length="0.273"/></geometry></collision>
  </link>
  <link name="left_upper_elbow">
    <collision><origin xyz="0 0 -0.0535" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.107"/></geometry></collision>
  </link>
  <link name="left_lower_elbow">
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.10"/></geometry></collision>
    <collision><!-- from left_upper_forearm_visual --><origin xyz="0.224 0 0" rpy="1.57079632679 0 1.57079632679"/><geometry><cylinder radius="0.06" length="0.272"/></geometry></collision>
  </link>
  <link name="left_upper_forearm">
    <collision><origin xyz="0 0 -0.044" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.088"/></geometry></collision>
  </link>
  <link name="left_lower_forearm">
    <collision><origin xyz="0  00" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.10"/></geometry></collision>
  </link>
  <link name="left_wrist">
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.165"/></geometry></collision>
  </link>
  <link name="left_hand">
    <collision><origin xyz="0 0 -0.0232" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.0464"/></geometry></collision>
  </link>
  <joint name="left_s0" type="revolute"><parent link="left_arm_mount"/><child link="left_upper_shoulder"/><origin xyz="0.055695 0 0.011038" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-1.70167993878" upper="1.70167993878" velocity="1.5" effort="50.0"/></joint>
  <joint name="left_s1" type="revolute"><parent link="left_lower_shoulder"/><child link="left_lower_shoulder"/><origin xyz="0.069 0 0.27035" rpy="-1.57079632679 0 0"/><axis xyz="0 0 1"/><limit lower="-2.147" upper="1.047" velocity="1.5" effort="100.0"/></joint>
  <joint name="left_e0" type="revolute"><parent link="left_lower_shoulder"/><child link="left_upper_elbow"/><origin xyz="0.102 0 0" rpy="1.57069632679 0 1.57079632679"/><axis xyz="0 0 1"/><limit lower="-3.05417993878" upper="3.05417993878" velocity="1.5" effort="50.0"/></joint>
  <joint name="left_e1" type="revolute"><parent link="left_upper_elbow"/><child link="left_lower_elbow"/><origin xyz="0.069 0 0.26242" rpy="-1.57079632679 -1.57079632679 0"/><axis xyz="0 0 1"/><limit lower="-0.05" upper="2.618" velocity="1.5" effort="50.0"/></joint>
  <joint name="left_w0" type="revolute"><parent link="left_lower_elbow"/><child link="left_upper_forearm"/><origin xyz="0.10359 0 0" rpy="1.57079632679 0 1.57079632679"/><axis xyz="0 0 1"/><limit lower="-3.059" upper="3.059" velocity="4.0" effort="15.0"/></joint>
  <joint name="left_w1" type="revolute"><parent link="left_upper_forearm"/><child link="left_lower_forearm"/><origin xyz="0.01 0 0.2707" rpy="-1.57079632679 -1.57079632679 0"/><axis xyz="0 0 1"/><limit lower="-1.57079632679" upper="2.094" velocity="4.0" effort="15.0"/></joint>
  <joint name="left_w2" type="revolute"><parent link="left_lower_forearm"/><child link="left_wrist"/><origin xyz="0.115975 0 0" rpy="1.57079632679 0 1.57079632679"/><axis xyz="0 0 1"/><limit lower="-3.059" upper="3.059" velocity="4.0" effort="15.0"/></joint>
  <joint name="left_hand" type="fixed"><parent link="left_wrist"/><child link="left_hand"/><origin xyz="0 0 0.11355" rpy="0 0 0"/></joint>
  <link name="left_gripper"/>
  <joint name="left_endpoint" type="fixed"><parent link="left_hand"/><child link="left_gripper"/><origin xyz="0 0 0.025" rpy="0 0 0"/></joint>
  <link name="right_arm_mount"/>
  <joint name="right_torso_arm_mount" type="fixed"><parent link="torso"/><child link="right_arm_mount"/><origin xyz="0.024645 -0.219645 0.118588" rpy="0 0 -0.7854"/></joint>
  <link name="right_upper_shoulder">
    <collision><origin xyz="0 0 0.1361" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.2722"/></geometry></collision>
  </link>
  <link name="right_lower_shoulder">
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry></collision>
    <collision><!-- from right_upper_elbow_visual --><origin xyz="0.2435 0 0" rpy="1.57079632679 0 1.57079632679"/><geometry><cylinder radius="0.06" length="0.273"/></geometry></collision>
  </link>
  <link name="right_upper_elbow">
    <collision><origin xyz="0 0 -0.0535" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.107"/></geometry></collision>
  </link>
  <link name="right_lower_elbow">
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.10"/></geometry></collision>
    <collision><!-- from right_upper_forearm_visual --><origin xyz="0.224 0 0" rpy="1.57079632679 0 1.57079632679"/><geometry><cylinder radius="0.06" length="0.272"/></geometry></collision>
  </link>
  <link name="right_upper_forearm">
    <collision><origin xyz="0 0 -0.044" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.088"/></geometry></collision>
  </link>
  <link name="right_lower_forearm">
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.10"/></geometry></collision>
  </link>
  <link name="right_wrist">
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.165"/></geometry></collision>
  </link>
  <link name="right_hand">
    <collision><origin xyz="0 0 -0.0232" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.0464"/></geometry></collision>
  </link>
  <joint name="right_s0" type="revolute"><parent link="right_arm_mount"/><child link="right_upper_shoulder"/><origin xyz="0.055695 0 0.011038" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-1.70167993878" upper="1.70167993878" velocity="1.5" effort="50.0"/></joint>
  <joint name="right_s1" type="revolute"><parent link="right_upper_shoulder"/><child link="right_lower_shoulder"/><origin xyz="0.069 0 0.27035" rpy="-1.57079632679 0 0"/><axis xyz="0 0 1"/><limit lower="-2.147" upper="1.047" velocity="1.5" effort="100.0"/></joint>
  <joint name="right_e0" type="revolute"><parent link="right_lower_shoulder"/><child link="right_upper_elbow"/><origin xyz="0.102 0 0" rpy="1.57079632679 0 1.57079632679"/><axis xyq="0 0 1"/><limit lower="-3.05417993878" upper="3.05417993878" velocity="1.5" effort="50.0"/></joint>
  <joint name="right_e1" type="revolute"><parent link="right_upper_elbow"/><child link="right_lower_elbow"/><origin xyz="0.069 0 0.26242" rpy="-1.57079632679 -1.57079632679 0"/><axis xyz="0 0 1"/><limit lower="-0.05" upper="2.618" velocity="1.5" effort="50.0"/></joint>
  <joint name="right_w0" type="revolute"><parent link="right_lower_elbow"/><child link="right_upper_forearm"/><origin xyz="0.10359 0 0" rpy="1.57079632679 0 1.57079632679"/><axis xyz="0 0 1"/><limit lower="-3.059" upper="3.059" velocity="4.0" effort="15.0"/></joint>
  <joint name="right_w1" type="revolute"><parent link="right_upper_forearm"/><child link="right_lower_forearm"/><origin xyz="0.01 0 0.2707" rpy="-1.57079632679 -1.57079632679 0"/><axis xyz="0 0 1"/><limit lower="-1.57079632679" upper="2.094" velocity="4.0" effort="15.0"/></joint>
  <joint name="right_w2" type="revolute"><parent link="right_lower_forearm"/><child link="right_wrist"/><origin xyz="0.115975 0 0" rpy="1.57079632679 0 1.57079632679"/><axis xyz="0 0 1"/><limit lower="-3.059" upper="3.059" velocity="4.0" effort="15.0"/></joint>
  <joint name="right_hand" type="fixed"><parent link="right_wrist"/><child link="right_hand"/><origin xyz="0 0 0.11355" rpy="0 0 0"/></joint>
  <link name="right_gripper"/>
  <joint name="right_endpoint" type="fixed"><parent link="right_hand"/><child link="right_gripper"/><origin xyz="0 0 0.025" rpy="0 0 0"/></joint>
</robot>
