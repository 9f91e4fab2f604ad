<?xml version="1.0"?>
<!-- A seven-axis arm written for kinerr from the published standard DH table of the KUKA LBR iiwa 7
     R800 (a = 0; d = 0.34, 0, 0.40, 0, 0.40, 0, 0.126 m; alpha = -90, 90, 90, -90, -90, 90, 0 deg;
     limits +-170, 120, 170, 120, 170, 120, 175 deg). Joint k turns about z of its frame; the origin
     of joint k+1 is Tz(d_k) Rx(alpha_k) (URDF: translation, then rpy), the last fixed joint the flange. -->
<robot name="arm7">
  <link name="link0"/>
  <link name="link1"/>
  <link name="link2"/>
  <link name="link3"/>
  <link name="link4"/>
  <link name="link5"/>
  <link name="link6"/>
  <link name="link7"/>
  <link name="flange"/>
  <joint name="joint1" type="revolute"><parent link="link0"/><child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="100" velocity="1"/></joint>
  <joint name="joint2" type="revolute"><parent link="link1"/><child link="link2"/>
    <origin xyz="0 0 0.34" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" effort="100" velocity="1"/></joint>
  <joint name="joint3" type="revolute"><parent link="link2"/><child link="link3"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="100" velocity="1"/></joint>
  <joint name="joint4" type="revolute"><parent link="link3"/><child link="link4"/>
    <origin xyz="0 0 0.4" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" effort="100" velocity="1"/></joint>
  <joint name="joint5" type="revolute"><parent link="link4"/><child link="link5"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="100" velocity="1"/></joint>
  <joint name="joint6" type="revolute"><parent link="link5"/><child link="link6"/>
    <origin xyz="0 0 0.4" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" effort="100" velocity="1"/></joint>
  <joint name="joint7" type="revolute"><parent link="link6"/><child link="link7"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.0543261909900767" upper="3.0543261909900767" effort="100" velocity="1"/></joint>
  <joint name="flange_joint" type="fixed"><parent link="link7"/><child link="flange"/>
    <origin xyz="0 0 0.126" rpy="0 0 0"/></joint>
</robot>
