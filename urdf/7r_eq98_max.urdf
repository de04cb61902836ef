<?xml version="1.0"?>
<!-- {"convention": "standard DH T_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i); URDF joint_i value = DH joint angle q_i; design q = theta", "dh": {"a": [1.0033271703750726, 0.86639803354108, 0.022809421151437418, 0.5640387308932356, 1.3808107988507574, 1.2556883621188442, 1.000012309887512], "alpha_deg": [147.4241384176348, -69.24892026593957, -28.814913407244234, 49.52406733324429, -70.683489682276, 135.92241529444718, 0.0], "d": [0.0, -3.984629702617497, 4.454682090079194, -5.35464844495959, 2.759188347052713, -2.6192692493325955, -1.2049598524423397], "theta_deg": [0.0, 102.82551841220334, -41.71445379684903, 117.36729652052479, 152.60271146402872, 144.38379177943025, 105.4480428170932]}, "generator": "fault_tolerant_design.design.urdf.dh_to_urdf", "source": {"R_max": 12.099308394609851, "columns": [2, 7, 3, 5, 4, 1, 6], "convention": "away", "jacobian": "eq98", "method": "column-order sweep (all 7! orders, max reach) + dh_from_jacobian", "reference": "eq 98, Section 7.4.1 max reach, Table 14", "residual": 9.414723752474287e-05, "sweep": {"candidates": 6, "choice": "max", "cloud": 2048, "n_designs": 5040, "printed_columns": [2, 7, 3, 5, 4, 1, 6], "printed_columns_R_max": 12.099308394609851, "seed": 20260101, "tie_tolerance": 1e-06, "ties": [{"R_max": 12.099308394609851, "order": [2, 7, 3, 5, 4, 1, 6]}]}}} -->
<robot name="7r_eq98_max">
  <material name="ftd_base">
    <color rgba="0.35 0.35 0.38 1"/>
  </material>
  <material name="ftd_joint">
    <color rgba="0.90 0.45 0.10 1"/>
  </material>
  <material name="ftd_link">
    <color rgba="0.20 0.45 0.80 1"/>
  </material>
  <material name="ftd_offset">
    <color rgba="0.30 0.65 0.35 1"/>
  </material>
  <material name="ftd_tool">
    <color rgba="0.85 0.15 0.15 1"/>
  </material>
  <link name="base_link">
    <visual name="base_link_base">
      <origin xyz="0 0 -0.11301195259069596" rpy="0 0 0"/>
      <geometry><box size="0.45204781036278385 0.45204781036278385 0.07534130172713065"/></geometry>
      <material name="ftd_base"/>
    </visual>
    <collision name="base_link_base">
      <origin xyz="0 0 -0.11301195259069596" rpy="0 0 0"/>
      <geometry><box size="0.45204781036278385 0.45204781036278385 0.07534130172713065"/></geometry>
    </collision>
  </link>
  <link name="link_1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <visual name="link_1_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07534130172713065" length="0.3013652069085226"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_1_normal">
      <origin xyz="0.5016635851875363 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04520478103627839" length="1.0033271703750726"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_1_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07534130172713065" length="0.3013652069085226"/></geometry>
    </collision>
    <collision name="link_1_normal">
      <origin xyz="0.5016635851875363 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04520478103627839" length="1.0033271703750726"/></geometry>
    </collision>
  </link>
  <link name="link_2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <visual name="link_2_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07534130172713065" length="0.3013652069085226"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_2_offset">
      <origin xyz="0 0 -1.9923148513087485" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04520478103627839" length="3.984629702617497"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_2_normal">
      <origin xyz="0.43319901677054 0 -3.984629702617497" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04520478103627839" length="0.86639803354108"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_2_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07534130172713065" length="0.3013652069085226"/></geometry>
    </collision>
    <collision name="link_2_offset">
      <origin xyz="0 0 -1.9923148513087485" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04520478103627839" length="3.984629702617497"/></geometry>
    </collision>
    <collision name="link_2_normal">
      <origin xyz="0.43319901677054 0 -3.984629702617497" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04520478103627839" length="0.86639803354108"/></geometry>
    </collision>
  </link>
  <link name="link_3">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <visual name="link_3_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07534130172713065" length="0.3013652069085226"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_3_offset">
      <origin xyz="0 0 2.227341045039597" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04520478103627839" length="4.454682090079194"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_3_normal">
      <origin xyz="0.011404710575718709 0 4.454682090079194" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04520478103627839" length="0.022809421151437418"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_3_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07534130172713065" length="0.3013652069085226"/></geometry>
    </collision>
    <collision name="link_3_offset">
      <origin xyz="0 0 2.227341045039597" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04520478103627839" length="4.454682090079194"/></geometry>
    </collision>
    <collision name="link_3_normal">
      <origin xyz="0.011404710575718709 0 4.454682090079194" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04520478103627839" length="0.022809421151437418"/></geometry>
    </collision>
  </link>
  <link name="link_4">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <visual name="link_4_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07534130172713065" length="0.3013652069085226"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_4_offset">
      <origin xyz="0 0 -2.677324222479795" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04520478103627839" length="5.35464844495959"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_4_normal">
      <origin xyz="0.2820193654466178 0 -5.35464844495959" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04520478103627839" length="0.5640387308932356"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_4_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07534130172713065" length="0.3013652069085226"/></geometry>
    </collision>
    <collision name="link_4_offset">
      <origin xyz="0 0 -2.677324222479795" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04520478103627839" length="5.35464844495959"/></geometry>
    </collision>
    <collision name="link_4_normal">
      <origin xyz="0.2820193654466178 0 -5.35464844495959" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04520478103627839" length="0.5640387308932356"/></geometry>
    </collision>
  </link>
  <link name="link_5">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <visual name="link_5_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07534130172713065" length="0.3013652069085226"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_5_offset">
      <origin xyz="0 0 1.3795941735263566" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04520478103627839" length="2.759188347052713"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_5_normal">
      <origin xyz="0.6904053994253787 0 2.759188347052713" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04520478103627839" length="1.3808107988507574"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_5_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07534130172713065" length="0.3013652069085226"/></geometry>
    </collision>
    <collision name="link_5_offset">
      <origin xyz="0 0 1.3795941735263566" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04520478103627839" length="2.759188347052713"/></geometry>
    </collision>
    <collision name="link_5_normal">
      <origin xyz="0.6904053994253787 0 2.759188347052713" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04520478103627839" length="1.3808107988507574"/></geometry>
    </collision>
  </link>
  <link name="link_6">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <visual name="link_6_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07534130172713065" length="0.3013652069085226"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_6_offset">
      <origin xyz="0 0 -1.3096346246662978" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04520478103627839" length="2.6192692493325955"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_6_normal">
      <origin xyz="0.6278441810594221 0 -2.6192692493325955" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04520478103627839" length="1.2556883621188442"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_6_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07534130172713065" length="0.3013652069085226"/></geometry>
    </collision>
    <collision name="link_6_offset">
      <origin xyz="0 0 -1.3096346246662978" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04520478103627839" length="2.6192692493325955"/></geometry>
    </collision>
    <collision name="link_6_normal">
      <origin xyz="0.6278441810594221 0 -2.6192692493325955" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04520478103627839" length="1.2556883621188442"/></geometry>
    </collision>
  </link>
  <link name="link_7">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <visual name="link_7_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07534130172713065" length="0.3013652069085226"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_7_offset">
      <origin xyz="0 0 -0.6024799262211699" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04520478103627839" length="1.2049598524423397"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_7_normal">
      <origin xyz="0.500006154943756 0 -1.2049598524423397" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04520478103627839" length="1.000012309887512"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_7_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07534130172713065" length="0.3013652069085226"/></geometry>
    </collision>
    <collision name="link_7_offset">
      <origin xyz="0 0 -0.6024799262211699" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04520478103627839" length="1.2049598524423397"/></geometry>
    </collision>
    <collision name="link_7_normal">
      <origin xyz="0.500006154943756 0 -1.2049598524423397" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04520478103627839" length="1.000012309887512"/></geometry>
    </collision>
  </link>
  <link name="tool">
    <visual name="tool_tip">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.09040956207255678"/></geometry>
      <material name="ftd_tool"/>
    </visual>
    <collision name="tool_tip">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.09040956207255678"/></geometry>
    </collision>
  </link>
  <joint name="joint_1" type="revolute">
    <parent link="base_link"/>
    <child link="link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="1.0033271703750726 0 0" rpy="2.57303661230359 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0.86639803354108 0 -3.984629702617497" rpy="-1.2086216620916728 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0.022809421151437418 0 4.454682090079194" rpy="-0.5029151126334696 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0.5640387308932356 0 -5.35464844495959" rpy="0.8643580339444806 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="1.3808107988507574 0 2.759188347052713" rpy="-1.233659621755157 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_7" type="revolute">
    <parent link="link_6"/>
    <child link="link_7"/>
    <origin xyz="1.2556883621188442 0 -2.6192692493325955" rpy="2.372293674151201 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="link_7"/>
    <child link="tool"/>
    <origin xyz="1.000012309887512 0 -1.2049598524423397" rpy="0 0 0"/>
  </joint>
</robot>
