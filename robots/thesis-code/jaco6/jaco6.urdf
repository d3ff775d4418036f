<?xml version="1.0"?>
<!-- Kinova Jaco2 j2n6s300 (6-DoF, non-spherical 60 degree wrist) with 3-finger hand, for reachrl.
     Kinematics (link/joint names, origins, axes, limits) after kinova_description
     (github.com/Kinovarobotics/kinova-ros, urdf/j2n6s300_standalone.xacro).
     Derived from work licensed under BSD-3-Clause, Copyright (c) 2017, Kinova Robotics inc.
     Collision geometry: simple primitives sized to enclose the upstream collision meshes.
     No meshes, visuals or inertials. 
     thesis-code variant: joints 2 and 3 re-zeroed as the thesis author's URDF has them (an extra
     rotation of 3.1415 rad, written so, in each origin; limits [-2.618, 2.613]) and its end
     effector's orientation, so that its fixed point sets (data/thesis-code/jaco6) mean the same
     configurations. Collision geometry: the author's cylinders (radius 0.025 m on the arm, 0.01 m
     on the fingers; jaco6DOF.urdf of the thesis author's repository, MIT), which replace the
     enclosing primitives above. -->
<robot name="j2n6s300">
  <link name="world"/>
  <link name="root"/>
  <joint name="connect_root_and_world" type="fixed">
    <parent link="world"/>
    <child link="root"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="j2n6s300_link_base">
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.075"/></geometry>
    </collision>
  </link>
  <joint name="j2n6s300_joint_base" type="fixed">
    <parent link="root"/>
    <child link="j2n6s300_link_base"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="j2n6s300_link_1">
    <collision>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.06"/></geometry>
    </collision>
  </link>
  <joint name="j2n6s300_joint_1" type="continuous">
    <parent link="j2n6s300_link_base"/>
    <child link="j2n6s300_link_1"/>
    <origin xyz="0 0 0.15675" rpy="0 3.141592653589793 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="40" velocity="0.6283185307179586"/>
  </joint>
  <link name="j2n6s300_link_2">
    <collision>
      <origin xyz="0 -0.21 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.025" length="0.3"/></geometry>
    </collision>
  </link>
  <joint name="j2n6s300_joint_2" type="revolute">
    <parent link="j2n6s300_link_1"/>
    <child link="j2n6s300_link_2"/>
    <origin xyz="0 0.0016 -0.11875" rpy="-1.5707963267948966 3.1415 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.618" upper="2.613" effort="80" velocity="0.6283185307179586"/>
  </joint>
  <link name="j2n6s300_link_3">
    <collision>
      <origin xyz="0 0.12 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.025" length="0.17"/></geometry>
    </collision>
  </link>
  <joint name="j2n6s300_joint_3" type="revolute">
    <parent link="j2n6s300_link_2"/>
    <child link="j2n6s300_link_3"/>
    <origin xyz="0 -0.41 0" rpy="0 3.141592653589793 3.1415"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.618" upper="2.613" effort="40" velocity="0.6283185307179586"/>
  </joint>
  <link name="j2n6s300_link_4">
    <collision>
      <origin xyz="0 -0.01 -0.02" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.01"/></geometry>
    </collision>
  </link>
  <joint name="j2n6s300_joint_4" type="continuous">
    <parent link="j2n6s300_link_3"/>
    <child link="j2n6s300_link_4"/>
    <origin xyz="0 0.2073 -0.0114" rpy="-1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit effort="20" velocity="0.8377580409572781"/>
  </joint>
  <link name="j2n6s300_link_5">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.01"/></geometry>
    </collision>
  </link>
  <joint name="j2n6s300_joint_5" type="continuous">
    <parent link="j2n6s300_link_4"/>
    <child link="j2n6s300_link_5"/>
    <origin xyz="0 -0.03703 -0.06414" rpy="1.0471975511965976 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit effort="20" velocity="0.8377580409572781"/>
  </joint>
  <link name="j2n6s300_link_6">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.01"/></geometry>
    </collision>
  </link>
  <joint name="j2n6s300_joint_6" type="continuous">
    <parent link="j2n6s300_link_5"/>
    <child link="j2n6s300_link_6"/>
    <origin xyz="0 -0.03703 -0.06414" rpy="1.0471975511965976 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit effort="20" velocity="0.8377580409572781"/>
  </joint>
  <link name="j2n6s300_end_effector"/>
  <joint name="j2n6s300_joint_end_effector" type="fixed">
    <parent link="j2n6s300_link_6"/>
    <child link="j2n6s300_end_effector"/>
    <origin xyz="0 0 -0.16" rpy="3.141592653589793 0 0"/>
  </joint>
  <link name="j2n6s300_link_finger_1">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01" length="0.01"/></geometry>
    </collision>
  </link>
  <joint name="j2n6s300_joint_finger_1" type="revolute">
    <parent link="j2n6s300_link_6"/>
    <child link="j2n6s300_link_finger_1"/>
    <origin xyz="0.00279 0.03126 -0.11467" rpy="-1.7047873384941834 0.6476144647144773 1.67317415161155"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.51" effort="2" velocity="1"/>
  </joint>
  <link name="j2n6s300_link_finger_tip_1">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01" length="0.01"/></geometry>
    </collision>
  </link>
  <joint name="j2n6s300_joint_finger_tip_1" type="revolute">
    <parent link="j2n6s300_link_finger_1"/>
    <child link="j2n6s300_link_finger_tip_1"/>
    <origin xyz="0.044 -0.003 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="2" effort="2" velocity="1"/>
  </joint>
  <link name="j2n6s300_link_finger_2">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01" length="0.01"/></geometry>
    </collision>
  </link>
  <joint name="j2n6s300_joint_finger_2" type="revolute">
    <parent link="j2n6s300_link_6"/>
    <child link="j2n6s300_link_finger_2"/>
    <origin xyz="0.02226 -0.02707 -0.11482" rpy="-1.570796327 0.649262481663582 -1.38614049188413"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.51" effort="2" velocity="1"/>
  </joint>
  <link name="j2n6s300_link_finger_tip_2">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01" length="0.01"/></geometry>
    </collision>
  </link>
  <joint name="j2n6s300_joint_finger_tip_2" type="revolute">
    <parent link="j2n6s300_link_finger_2"/>
    <child link="j2n6s300_link_finger_tip_2"/>
    <origin xyz="0.044 -0.003 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="2" effort="2" velocity="1"/>
  </joint>
  <link name="j2n6s300_link_finger_3">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01" length="0.01"/></geometry>
    </collision>
  </link>
  <joint name="j2n6s300_joint_finger_3" type="revolute">
    <parent link="j2n6s300_link_6"/>
    <child link="j2n6s300_link_finger_3"/>
    <origin xyz="-0.02226 -0.02707 -0.11482" rpy="-1.570796327 0.649262481663582 -1.75545216211587"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.51" effort="2" velocity="1"/>
  </joint>
  <link name="j2n6s300_link_finger_tip_3">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01" length="0.01"/></geometry>
    </collision>
  </link>
  <joint name="j2n6s300_joint_finger_tip_3" type="revolute">
    <parent link="j2n6s300_link_finger_3"/>
    <child link="j2n6s300_link_finger_tip_3"/>
    <origin xyz="0.044 -0.003 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="2" effort="2" velocity="1"/>
  </joint>
</robot>
