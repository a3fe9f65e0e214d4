<!-- The paper's 2-link planar arm: links 1 m, 1 kg, centre of mass at 0.5 m, rotational inertia 1 kg m^2 about the centre of mass (what the paper's figures used, docs/paper_setups.rst, common part), hinges about world z without damping, limits or armature, unlimited torque motors, gravity off, 1 ms semi-implicit Euler. -->
<mujoco model="planar2">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="Euler" gravity="0 0 0"/>
  <visual>
    <headlight ambient="0.5 0.5 0.5" diffuse="0.6 0.6 0.6"/>
  </visual>
  <default>
    <joint type="hinge" axis="0 0 1" damping="0" armature="0" limited="false"/>
    <geom contype="1" conaffinity="1" rgba="0.55 0.55 0.6 1" mass="0"/>
    <motor gear="1" ctrllimited="false"/>
  </default>
  <worldbody>
    <body name="link1" pos="0 0 0">
      <joint name="joint1"/>
      <inertial pos="0.5 0 0" mass="1" diaginertia="1 1 1"/>
      <geom name="joint1_sphere" type="sphere" size="0.16" pos="0 0 0"/>
      <geom name="link1_cylinder" type="cylinder" size="0.08" fromto="0 0 0 1 0 0"/>
      <body name="link2" pos="1 0 0">
        <joint name="joint2"/>
        <inertial pos="0.5 0 0" mass="1" diaginertia="1 1 1"/>
        <geom name="joint2_sphere" type="sphere" size="0.16" pos="0 0 0"/>
        <geom name="link2_cylinder" type="cylinder" size="0.08" fromto="0 0 0 1 0 0"/>
        <geom name="tip_sphere" type="sphere" size="0.16" pos="1 0 0" rgba="0.9 0.5 0.1 1"/>
        <site name="ee" pos="1 0 0" size="0.02"/>
      </body>
    </body>
  </worldbody>
  <contact>
    <exclude body1="link1" body2="link2"/>
  </contact>
  <actuator>
    <motor name="motor1" joint="joint1"/>
    <motor name="motor2" joint="joint2"/>
  </actuator>
</mujoco>
