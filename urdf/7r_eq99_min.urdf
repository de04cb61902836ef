<?xml version="1.0"?>
<!-- {"convention": "standard DH T_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i); URDF joint_i value = DH joint angle q_i; design q = theta", "dh": {"a": [0.3266602676300973, 1.4537343347637555, 0.32604827056381713, 0.5542511529761123, 1.443080961589931, 1.582061055632814e-05, 1.0000316544532575], "alpha_deg": [89.76260898999364, 108.14574505104397, -89.74742320160097, 107.82648194381345, 134.08614982949607, -91.89098483432214, 0.0], "d": [0.0, 0.4088045831818884, -0.5645235055111787, 0.8192374521969371, 0.06910915080773433, -1.248954869329232, -0.0021742083671860515], "theta_deg": [0.0, -58.523565424044044, -148.64052993520107, 58.14933657881138, 116.45009727326098, 179.97657440571598, 0.10124520948968847]}, "generator": "fault_tolerant_design.design.urdf.dh_to_urdf", "source": {"R_max": 5.936519087452646, "columns": [5, 1, 4, 6, 2, 7, 3], "convention": "away", "jacobian": "eq99", "method": "column-order sweep (all 7! orders, max reach) + dh_from_jacobian", "reference": "eq 99, Section 7.4.1 min reach", "residual": 0.00012357985353061518, "sweep": {"candidates": 6, "choice": "min", "cloud": 2048, "n_designs": 5040, "printed_columns": [5, 1, 4, 6, 2, 3, 7], "printed_columns_R_max": 5.9365246421692515, "seed": 20260101, "tie_tolerance": 1e-06, "ties": [{"R_max": 5.936519087452646, "order": [5, 1, 4, 6, 2, 7, 3]}]}}} -->
<robot name="7r_eq99_min">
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
      <origin xyz="0 0 -0.0498826037678501" rpy="0 0 0"/>
      <geometry><box size="0.1995304150714004 0.1995304150714004 0.033255069178566736"/></geometry>
      <material name="ftd_base"/>
    </visual>
    <collision name="base_link_base">
      <origin xyz="0 0 -0.0498826037678501" rpy="0 0 0"/>
      <geometry><box size="0.1995304150714004 0.1995304150714004 0.033255069178566736"/></geometry>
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
      <geometry><cylinder radius="0.033255069178566736" length="0.13302027671426694"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_1_normal">
      <origin xyz="0.16333013381504866 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.01995304150714004" length="0.3266602676300973"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_1_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.033255069178566736" length="0.13302027671426694"/></geometry>
    </collision>
    <collision name="link_1_normal">
      <origin xyz="0.16333013381504866 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.01995304150714004" length="0.3266602676300973"/></geometry>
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
      <geometry><cylinder radius="0.033255069178566736" length="0.13302027671426694"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_2_offset">
      <origin xyz="0 0 0.2044022915909442" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01995304150714004" length="0.4088045831818884"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_2_normal">
      <origin xyz="0.7268671673818777 0 0.4088045831818884" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.01995304150714004" length="1.4537343347637555"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_2_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.033255069178566736" length="0.13302027671426694"/></geometry>
    </collision>
    <collision name="link_2_offset">
      <origin xyz="0 0 0.2044022915909442" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01995304150714004" length="0.4088045831818884"/></geometry>
    </collision>
    <collision name="link_2_normal">
      <origin xyz="0.7268671673818777 0 0.4088045831818884" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.01995304150714004" length="1.4537343347637555"/></geometry>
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
      <geometry><cylinder radius="0.033255069178566736" length="0.13302027671426694"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_3_offset">
      <origin xyz="0 0 -0.28226175275558935" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01995304150714004" length="0.5645235055111787"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_3_normal">
      <origin xyz="0.16302413528190857 0 -0.5645235055111787" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.01995304150714004" length="0.32604827056381713"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_3_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.033255069178566736" length="0.13302027671426694"/></geometry>
    </collision>
    <collision name="link_3_offset">
      <origin xyz="0 0 -0.28226175275558935" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01995304150714004" length="0.5645235055111787"/></geometry>
    </collision>
    <collision name="link_3_normal">
      <origin xyz="0.16302413528190857 0 -0.5645235055111787" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.01995304150714004" length="0.32604827056381713"/></geometry>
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
      <geometry><cylinder radius="0.033255069178566736" length="0.13302027671426694"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_4_offset">
      <origin xyz="0 0 0.40961872609846856" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01995304150714004" length="0.8192374521969371"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_4_normal">
      <origin xyz="0.27712557648805614 0 0.8192374521969371" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.01995304150714004" length="0.5542511529761123"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_4_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.033255069178566736" length="0.13302027671426694"/></geometry>
    </collision>
    <collision name="link_4_offset">
      <origin xyz="0 0 0.40961872609846856" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01995304150714004" length="0.8192374521969371"/></geometry>
    </collision>
    <collision name="link_4_normal">
      <origin xyz="0.27712557648805614 0 0.8192374521969371" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.01995304150714004" length="0.5542511529761123"/></geometry>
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
      <geometry><cylinder radius="0.033255069178566736" length="0.13302027671426694"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_5_offset">
      <origin xyz="0 0 0.034554575403867166" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01995304150714004" length="0.06910915080773433"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_5_normal">
      <origin xyz="0.7215404807949655 0 0.06910915080773433" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.01995304150714004" length="1.443080961589931"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_5_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.033255069178566736" length="0.13302027671426694"/></geometry>
    </collision>
    <collision name="link_5_offset">
      <origin xyz="0 0 0.034554575403867166" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01995304150714004" length="0.06910915080773433"/></geometry>
    </collision>
    <collision name="link_5_normal">
      <origin xyz="0.7215404807949655 0 0.06910915080773433" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.01995304150714004" length="1.443080961589931"/></geometry>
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
      <geometry><cylinder radius="0.033255069178566736" length="0.13302027671426694"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_6_offset">
      <origin xyz="0 0 -0.624477434664616" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01995304150714004" length="1.248954869329232"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_6_normal">
      <origin xyz="7.91030527816407e-06 0 -1.248954869329232" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.01995304150714004" length="1.582061055632814e-05"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_6_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.033255069178566736" length="0.13302027671426694"/></geometry>
    </collision>
    <collision name="link_6_offset">
      <origin xyz="0 0 -0.624477434664616" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01995304150714004" length="1.248954869329232"/></geometry>
    </collision>
    <collision name="link_6_normal">
      <origin xyz="7.91030527816407e-06 0 -1.248954869329232" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.01995304150714004" length="1.582061055632814e-05"/></geometry>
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
      <geometry><cylinder radius="0.033255069178566736" length="0.13302027671426694"/></geometry>
      <material name="ftd_joint"/>
    </visual>
    <visual name="link_7_offset">
      <origin xyz="0 0 -0.0010871041835930257" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01995304150714004" length="0.0021742083671860515"/></geometry>
      <material name="ftd_offset"/>
    </visual>
    <visual name="link_7_normal">
      <origin xyz="0.5000158272266287 0 -0.0021742083671860515" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.01995304150714004" length="1.0000316544532575"/></geometry>
      <material name="ftd_link"/>
    </visual>
    <collision name="link_7_axis">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.033255069178566736" length="0.13302027671426694"/></geometry>
    </collision>
    <collision name="link_7_offset">
      <origin xyz="0 0 -0.0010871041835930257" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01995304150714004" length="0.0021742083671860515"/></geometry>
    </collision>
    <collision name="link_7_normal">
      <origin xyz="0.5000158272266287 0 -0.0021742083671860515" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.01995304150714004" length="1.0000316544532575"/></geometry>
    </collision>
  </link>
  <link name="tool">
    <visual name="tool_tip">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.03990608301428008"/></geometry>
      <material name="ftd_tool"/>
    </visual>
    <collision name="tool_tip">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.03990608301428008"/></geometry>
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
    <origin xyz="0.3266602676300973 0 0" rpy="1.5666530720556509 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="1.4537343347637555 0 0.4088045831818884" rpy="1.8874993231630803 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0.32604827056381713 0 -0.5645235055111787" rpy="-1.5663880300486874 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0.5542511529761123 0 0.8192374521969371" rpy="1.88192713076176 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="1.443080961589931 0 0.06910915080773433" rpy="2.3402447958471395 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_7" type="revolute">
    <parent link="link_6"/>
    <child link="link_7"/>
    <origin xyz="1.582061055632814e-05 0 -1.248954869329232" rpy="-1.6038002382590975 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="2"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="link_7"/>
    <child link="tool"/>
    <origin xyz="1.0000316544532575 0 -0.0021742083671860515" rpy="0 0 0"/>
  </joint>
</robot>
