<!--
  HDU test bench (paper sect. II.B, Fig. 4): the tested HDU (left) and the
  load-simulation HDU (right) in line, rods joined through a force sensor.

  Axis: x. Both barrels are fixed to the frame (world). The two rods and the
  load cell move together on one slide joint; the load cell is the weld
  between the bodies `tested_rod` and `load_rod`, and the MuJoCo `force`
  sensor at site `load_cell` reports the force that `tested_rod` exerts on
  `load_rod`, i.e. the force transmitted between the rods.

  Each cylinder is a spatial tendon between a barrel pin (on the frame) and a
  rod pin, driven by a `general` actuator with unit gain (ctrl = force [N],
  positive = extends the cylinder). Piston position
  x_p = tendon length - retracted length (custom numerics below).
  With the slide at 0 both pistons are at mid-stroke (25 mm).
-->
<mujoco model="test_bench">
  <compiler angle="radian" autolimits="true"/>

  <option timestep="1e-4" gravity="0 0 -9.81" integrator="Euler"/>

  <custom>
    <numeric name="tested_cylinder_retracted_length" data="0.275"/>
    <numeric name="tested_cylinder_stroke" data="0.05"/>
    <numeric name="load_cylinder_retracted_length" data="0.275"/>
    <numeric name="load_cylinder_stroke" data="0.05"/>
  </custom>

  <default>
    <default class="test_bench">
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2"/>
      </default>
      <site group="3" size="0.004"/>
    </default>
  </default>

  <asset>
    <material name="barrel" rgba="0.55 0.57 0.6 1"/>
    <material name="rod" rgba="0.85 0.85 0.88 1"/>
    <material name="tested" rgba="0.2 0.45 0.8 1"/>
    <material name="load" rgba="0.8 0.35 0.2 1"/>
    <material name="cell" rgba="0.95 0.8 0.1 1"/>
    <material name="frame" rgba="0.3 0.3 0.32 1"/>
  </asset>

  <worldbody>
    <body name="frame" childclass="test_bench">
      <geom name="bed" class="visual" type="box" size="0.36 0.06 0.01" pos="0 0 -0.05"
        material="frame"/>
      <!-- tested HDU barrel, pin at x = -0.30 -->
      <geom name="tested_barrel" class="visual" type="cylinder" size="0.025 0.06"
        pos="-0.215 0 0" zaxis="1 0 0" material="tested"/>
      <site name="tested_cyl_base" pos="-0.3 0 0"/>
      <!-- load HDU barrel, pin at x = +0.30 -->
      <geom name="load_barrel" class="visual" type="cylinder" size="0.025 0.06"
        pos="0.215 0 0" zaxis="1 0 0" material="load"/>
      <site name="load_cyl_base" pos="0.3 0 0"/>
    </body>

    <!-- tested piston, rod, displacement-sensor slider and half of the load cell -->
    <body name="tested_rod" childclass="test_bench">
      <joint name="rod_slide" type="slide" axis="1 0 0" range="-0.03 0.03" damping="0"/>
      <inertial pos="-0.06 0 0" mass="1.5" diaginertia="1e-4 2e-3 2e-3"/>
      <geom name="tested_rod" class="visual" type="capsule" size="0.005"
        fromto="-0.14 0 0 -0.012 0 0" material="rod"/>
      <geom name="tested_piston" class="visual" type="cylinder" size="0.0095 0.004"
        pos="-0.14 0 0" zaxis="1 0 0" material="rod"/>
      <site name="tested_cyl_rod" pos="0 0 0"/>
      <!-- load-simulation piston and rod with the other half of the load cell,
           welded to the tested rod through the load cell -->
      <body name="load_rod">
        <inertial pos="0.06 0 0" mass="1.5" diaginertia="1e-4 2e-3 2e-3"/>
        <site name="load_cell" pos="0 0 0" size="0.012"/>
        <site name="load_cyl_rod" pos="0 0 0"/>
        <geom name="load_cell" class="visual" type="cylinder" size="0.016 0.012"
          zaxis="1 0 0" material="cell"/>
        <geom name="load_rod" class="visual" type="capsule" size="0.005"
          fromto="0.012 0 0 0.14 0 0" material="rod"/>
        <geom name="load_piston" class="visual" type="cylinder" size="0.0095 0.004"
          pos="0.14 0 0" zaxis="1 0 0" material="rod"/>
      </body>
    </body>
  </worldbody>

  <tendon>
    <spatial name="tested_cylinder" width="0.003">
      <site site="tested_cyl_base"/>
      <site site="tested_cyl_rod"/>
    </spatial>
    <spatial name="load_cylinder" width="0.003">
      <site site="load_cyl_base"/>
      <site site="load_cyl_rod"/>
    </spatial>
  </tendon>

  <actuator>
    <general name="tested_cylinder" tendon="tested_cylinder" gaintype="fixed" gainprm="1"
      biastype="none" ctrllimited="false"/>
    <general name="load_cylinder" tendon="load_cylinder" gaintype="fixed" gainprm="1"
      biastype="none" ctrllimited="false"/>
  </actuator>

  <sensor>
    <force name="load_cell" site="load_cell"/>
    <tendonpos name="tested_length" tendon="tested_cylinder"/>
    <tendonvel name="tested_velocity" tendon="tested_cylinder"/>
  </sensor>

  <keyframe>
    <key name="home" qpos="0" qvel="0"/>
  </keyframe>
</mujoco>
