<?xml version="1.0"?>
<!-- Kinova Jaco2 j2s7s300 (7-DoF, spherical wrist) with a Robotiq-85 gripper, for reachrl.
     Kinematics (link/joint names, origins, axes, limits) after kinova_description
     (github.com/Kinovarobotics/kinova-ros, urdf/j2s7s300_standalone.xacro).
     Derived from work licensed under BSD-3-Clause, Copyright (c) 2017, Kinova Robotics inc.
     Collision geometry: simple primitives sized to enclose the upstream collision meshes.
     No meshes, visuals or inertials. 
     thesis-code variant: the thesis author's joint 2 and 6 limits ([0.5236, 5.7596], as joint 4),
     its link 6 → link 7 transform and its end effector (the Robotiq-85 gripper's ee_link). The
     Kinova 3-finger hand is replaced by the author's Robotiq-85 gripper (below). -->
<robot name="j2s7s300">
  <link name="world"/>
  <link name="root"/>
  <joint name="connect_root_and_world" type="fixed">
    <parent link="world"/>
    <child link="root"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="j2s7s300_link_base">
    <collision>
      <origin xyz="0 0.005 0.0784" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0465" length="0.157"/></geometry>
    </collision>
  </link>
  <joint name="j2s7s300_joint_base" type="fixed">
    <parent link="root"/>
    <child link="j2s7s300_link_base"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="j2s7s300_link_1">
    <collision>
      <origin xyz="0 -0.0061 -0.0799" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0475" length="0.16"/></geometry>
    </collision>
  </link>
  <joint name="j2s7s300_joint_1" type="continuous">
    <parent link="j2s7s300_link_base"/>
    <child link="j2s7s300_link_1"/>
    <origin xyz="0 0 0.15675" rpy="0 3.141592653589793 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="40" velocity="0.6283185307179586"/>
  </joint>
  <link name="j2s7s300_link_2">
    <collision>
      <origin xyz="0 -0.0831 -0.0092" rpy="1.5028 0 0"/>
      <geometry><cylinder radius="0.044" length="0.25"/></geometry>
    </collision>
  </link>
  <joint name="j2s7s300_joint_2" type="revolute">
    <parent link="j2s7s300_link_1"/>
    <child link="j2s7s300_link_2"/>
    <origin xyz="0 0.0016 -0.11875" rpy="-1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.5235987755982988" upper="5.759586531581287" effort="80" velocity="0.6283185307179586"/>
  </joint>
  <link name="j2s7s300_link_3">
    <collision>
      <origin xyz="0 0.0093 -0.1218" rpy="0.068 0 0"/>
      <geometry><cylinder radius="0.044" length="0.25"/></geometry>
    </collision>
  </link>
  <joint name="j2s7s300_joint_3" type="continuous">
    <parent link="j2s7s300_link_2"/>
    <child link="j2s7s300_link_3"/>
    <origin xyz="0 -0.205 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="40" velocity="0.6283185307179586"/>
  </joint>
  <link name="j2s7s300_link_4">
    <collision>
      <origin xyz="0 0.083 -0.0153" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.044" length="0.249"/></geometry>
    </collision>
  </link>
  <joint name="j2s7s300_joint_4" type="revolute">
    <parent link="j2s7s300_link_3"/>
    <child link="j2s7s300_link_4"/>
    <origin xyz="0 0 -0.205" rpy="1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.5235987755982988" upper="5.759586531581287" effort="40" velocity="0.6283185307179586"/>
  </joint>
  <link name="j2s7s300_link_5">
    <collision>
      <origin xyz="0 0.0103 -0.0656" rpy="0.1546 0 0"/>
      <geometry><cylinder radius="0.0355" length="0.143"/></geometry>
    </collision>
  </link>
  <joint name="j2s7s300_joint_5" type="continuous">
    <parent link="j2s7s300_link_4"/>
    <child link="j2s7s300_link_5"/>
    <origin xyz="0 0.2073 -0.0114" rpy="-1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit effort="20" velocity="0.8377580409572781"/>
  </joint>
  <link name="j2s7s300_link_6">
    <collision>
      <origin xyz="0 0.0381 -0.0101" rpy="-1.4132 0 0"/>
      <geometry><cylinder radius="0.0355" length="0.143"/></geometry>
    </collision>
  </link>
  <joint name="j2s7s300_joint_6" type="revolute">
    <parent link="j2s7s300_link_5"/>
    <child link="j2s7s300_link_6"/>
    <origin xyz="0 0 -0.10375" rpy="1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.5235987755982988" upper="5.759586531581287" effort="20" velocity="0.8377580409572781"/>
  </joint>
  <link name="j2s7s300_link_7">
    <collision>
      <origin xyz="0 -0.0022 -0.0605" rpy="0 0 0"/>
      <geometry><cylinder radius="0.057" length="0.122"/></geometry>
    </collision>
  </link>
  <joint name="j2s7s300_joint_7" type="continuous">
    <parent link="j2s7s300_link_6"/>
    <child link="j2s7s300_link_7"/>
    <origin xyz="0 0.06075 0" rpy="1.5707 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="20" velocity="0.8377580409572781"/>
  </joint>
  <!-- The thesis author's end effector: the Robotiq-85 gripper's ee_link, 0.0938 + 0.13 m out
       of link 7. -->
  <link name="j2s7s300_ee_base"/>
  <joint name="j2s7s300_ee_fixed_joint" type="fixed">
    <parent link="j2s7s300_link_7"/>
    <child link="j2s7s300_ee_base"/>
    <origin xyz="0 0 -0.09380704" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="j2s7s300_ee_link"/>
  <joint name="j2s7s300_ee_gripper" type="fixed">
    <parent link="j2s7s300_ee_base"/>
    <child link="j2s7s300_ee_link"/>
    <origin xyz="0.13 0 0" rpy="1.5707963267948966 0 0"/>
  </joint>
  <link name="j2s7s300_end_effector"/>
  <joint name="j2s7s300_joint_end_effector" type="fixed">
    <parent link="j2s7s300_link_7"/>
    <child link="j2s7s300_end_effector"/>
    <origin xyz="0 0 -0.16" rpy="3.141592653589793 0 1.5707963267948966"/>
  </joint>
  <!-- The thesis author's Robotiq-85 gripper (jaco7DOF.urdf of the author's repository, MIT):
       its links and joints as the author has them (the revolute joints held at 0 by the robot.toml,
       as the author's blocked gripper holds them). Each link's box encloses the author's collision
       mesh of it; the robot's collision model (collision.toml) is fitted to those meshes
       themselves, so these boxes serve only a fit without them. -->
  <joint name="robotiq_85_base_joint" type="fixed">
    <parent link="j2s7s300_ee_base" />
    <child link="robotiq_85_base_link" />
    <origin rpy="0 0 0" xyz="0 0 0" />
  </joint>
  <link name="robotiq_85_base_link">
    <collision>
      <origin xyz="0.0430 0.0000 0.0000" rpy="0 0 0"/>
      <geometry><box size="0.0940 0.0849 0.0750"/></geometry>
    </collision>
  </link>
  <joint name="robotiq_85_left_knuckle_joint" type="revolute">
    <parent link="robotiq_85_base_link" />
    <child link="robotiq_85_left_knuckle_link" />
    <axis xyz="0 0 1" />
    <origin rpy="3.14159 0.0 0.0" xyz="0.05490451627 0.03060114443 0.0" />
    <limit effort="50" lower="-0.7" upper="0.9" velocity="100.0" />
  </joint>
  <joint name="robotiq_85_right_knuckle_joint" type="revolute">
    <parent link="robotiq_85_base_link" />
    <child link="robotiq_85_right_knuckle_link" />
    <axis xyz="0 0 1" />
    <origin rpy="0.0 0.0 0.0" xyz="0.05490451627 -0.03060114443 0.0" />
    <limit effort="50" lower="-0.7" upper="0.9" velocity="100.0" />
  </joint>
  <link name="robotiq_85_left_knuckle_link">
    <collision>
      <origin xyz="0.0014 -0.0156 0.0000" rpy="0 0 0"/>
      <geometry><box size="0.0229 0.0462 0.0240"/></geometry>
    </collision>
  </link>
  <link name="robotiq_85_right_knuckle_link">
    <collision>
      <origin xyz="0.0014 -0.0156 0.0000" rpy="0 0 0"/>
      <geometry><box size="0.0229 0.0462 0.0240"/></geometry>
    </collision>
  </link>
  <joint name="robotiq_85_left_finger_joint" type="fixed">
    <parent link="robotiq_85_left_knuckle_link" />
    <child link="robotiq_85_left_finger_link" />
    <origin rpy="0 0 0" xyz="-0.00408552455 -0.03148604435 0.0" />
    <limit effort="50" lower="-3.14" upper="3.14" velocity="100.0" />
  </joint>
  <joint name="robotiq_85_right_finger_joint" type="fixed">
    <parent link="robotiq_85_right_knuckle_link" />
    <child link="robotiq_85_right_finger_link" />
    <origin rpy="0 0 0" xyz="-0.00408552455 -0.03148604435 0.0" />
    <limit effort="50" lower="-3.14" upper="3.14" velocity="100.0" />
  </joint>
  <link name="robotiq_85_left_finger_link">
    <collision>
      <origin xyz="0.0236 -0.0031 0.0000" rpy="0 0 0"/>
      <geometry><box size="0.0591 0.0181 0.0270"/></geometry>
    </collision>
  </link>
  <link name="robotiq_85_right_finger_link">
    <collision>
      <origin xyz="0.0236 -0.0031 0.0000" rpy="0 0 0"/>
      <geometry><box size="0.0591 0.0181 0.0270"/></geometry>
    </collision>
  </link>
  <joint name="robotiq_85_left_inner_knuckle_joint" type="revolute">
    <parent link="robotiq_85_base_link" />
    <child link="robotiq_85_left_inner_knuckle_link" />
    <axis xyz="0 0 1" />
    <origin rpy="3.14159 0.0 0.0" xyz="0.06142 0.0127 0" />
    <limit effort="50" lower="-3.14" upper="3.14" velocity="100.0" />
  </joint>
  <joint name="robotiq_85_right_inner_knuckle_joint" type="revolute">
    <parent link="robotiq_85_base_link" />
    <child link="robotiq_85_right_inner_knuckle_link" />
    <axis xyz="0 0 1" />
    <origin rpy="0 0 0" xyz="0.06142 -0.0127 0" />
    <limit effort="50" lower="-3.14" upper="3.14" velocity="100.0" />
  </joint>
  <link name="robotiq_85_left_inner_knuckle_link">
    <collision>
      <origin xyz="0.0215 -0.0188 0.0000" rpy="0 0 0"/>
      <geometry><box size="0.0550 0.0496 0.0390"/></geometry>
    </collision>
  </link>
  <link name="robotiq_85_right_inner_knuckle_link">
    <collision>
      <origin xyz="0.0215 -0.0188 0.0000" rpy="0 0 0"/>
      <geometry><box size="0.0550 0.0496 0.0390"/></geometry>
    </collision>
  </link>
  <joint name="robotiq_85_left_finger_tip_joint" type="revolute">
    <parent link="robotiq_85_left_inner_knuckle_link" />
    <child link="robotiq_85_left_finger_tip_link" />
    <axis xyz="0 0 1" />
    <origin rpy="0.0 0.0 0.0" xyz="0.04303959807 -0.03759940821 0.0" />
    <limit effort="50" lower="-0.8" upper="0.1" velocity="100.0" />
  </joint>
  <joint name="robotiq_85_right_finger_tip_joint" type="revolute">
    <parent link="robotiq_85_right_inner_knuckle_link" />
    <child link="robotiq_85_right_finger_tip_link" />
    <axis xyz="0 0 1" />
    <origin rpy="0.0 0.0 0.0" xyz="0.04303959807 -0.03759940821  0.0" />
    <limit effort="50" lower="-0.8" upper="0.1" velocity="100.0" />
  </joint>
  <link name="robotiq_85_left_finger_tip_link">
    <collision>
      <origin xyz="0.0160 -0.0080 0.0000" rpy="0 0 0"/>
      <geometry><box size="0.0570 0.0317 0.0220"/></geometry>
    </collision>
  </link>
  <link name="robotiq_85_right_finger_tip_link">
    <collision>
      <origin xyz="0.0160 -0.0080 0.0000" rpy="0 0 0"/>
      <geometry><box size="0.0570 0.0317 0.0220"/></geometry>
    </collision>
  </link>
</robot>
