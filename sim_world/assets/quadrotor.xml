<!--
  mavfusion quadrotor: 2.5 kg X-frame, 0.30 m arms, over a terrain heightfield.

  Frames: the body "quad" is FLU (x forward, y left, z up) with its origin at the centre of mass;
  the site "imu" is FRD (x forward, y right, z down), the estimator's body frame b.
  Rotors: <general> actuators on the rotor sites. ctrl = commanded thrust [N]; act = thrust [N],
  a first-order lag (dyntype filterexact, time constant dynprm [s]). gear = (0 0 1 0 0 -s k_q/k_f):
  thrust along site z and the reaction drag torque of a rotor spinning s = +1 (counter-clockwise
  seen from above) or -1 about site z. Rotor speed = sqrt(thrust / thrust_coefficient).
  Drag: three affine-bias actuators on the "com" site give the linear body drag F_b = -diag(c) v_b.
  The heightfield "terrain" is a placeholder; sim_world.quadrotor fills it from Terrain.heights_m.
-->
<mujoco model="mavfusion_quadrotor">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="Euler" gravity="0 0 -9.80665"/>

  <custom>
    <!-- rotor thrust T = k_f w^2 [N s^2 / rad^2]; 15.3 N max thrust at about 1090 rad/s. -->
    <numeric name="thrust_coefficient_N_s2" data="1.3e-5"/>
  </custom>

  <asset>
    <hfield name="terrain" nrow="2" ncol="2" size="1 1 1 1"/>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.32 0.42 0.25" rgb2="0.36 0.46 0.28" width="512"
             height="512"/>
    <material name="ground" texture="grid" texrepeat="64 64"/>
  </asset>

  <worldbody>
    <light pos="0 0 1000" dir="0 0 -1" directional="true"/>
    <geom name="terrain" type="hfield" hfield="terrain" material="ground" contype="0" conaffinity="1"
          friction="1.0 0.005 0.0001"/>

    <body name="quad" pos="0 0 0.1485">
      <freejoint name="root"/>
      <inertial pos="0 0 0" mass="2.5" diaginertia="0.0300 0.0300 0.0540"/>
      <site name="com" pos="0 0 0" size="0.005"/>
      <site name="imu" pos="0.03 0.0 0.02" quat="0 1 0 0" size="0.01"/>

      <geom name="hull" type="box" size="0.09 0.07 0.04" rgba="0.15 0.15 0.18 1" contype="0" conaffinity="0"
            mass="0"/>
      <geom name="arm_fl_rr" type="capsule" fromto="0.2121 0.2121 0 -0.2121 -0.2121 0" size="0.012"
            rgba="0.2 0.2 0.2 1" contype="0" conaffinity="0" mass="0"/>
      <geom name="arm_fr_rl" type="capsule" fromto="0.2121 -0.2121 0 -0.2121 0.2121 0" size="0.012"
            rgba="0.2 0.2 0.2 1" contype="0" conaffinity="0" mass="0"/>
      <geom name="prop0" type="cylinder" pos="0.2121 -0.2121 0.03" size="0.12 0.004" rgba="0.8 0.3 0.2 0.5"
            contype="0" conaffinity="0" mass="0"/>
      <geom name="prop1" type="cylinder" pos="-0.2121 0.2121 0.03" size="0.12 0.004" rgba="0.8 0.8 0.8 0.5"
            contype="0" conaffinity="0" mass="0"/>
      <geom name="prop2" type="cylinder" pos="0.2121 0.2121 0.03" size="0.12 0.004" rgba="0.8 0.3 0.2 0.5"
            contype="0" conaffinity="0" mass="0"/>
      <geom name="prop3" type="cylinder" pos="-0.2121 -0.2121 0.03" size="0.12 0.004" rgba="0.8 0.8 0.8 0.5"
            contype="0" conaffinity="0" mass="0"/>
      <!-- landing gear: four feet, the only geoms that touch the ground -->
      <geom name="foot0" type="sphere" pos="0.15 0.15 -0.1285" size="0.02" contype="1" conaffinity="0" mass="0"/>
      <geom name="foot1" type="sphere" pos="0.15 -0.15 -0.1285" size="0.02" contype="1" conaffinity="0" mass="0"/>
      <geom name="foot2" type="sphere" pos="-0.15 0.15 -0.1285" size="0.02" contype="1" conaffinity="0" mass="0"/>
      <geom name="foot3" type="sphere" pos="-0.15 -0.15 -0.1285" size="0.02" contype="1" conaffinity="0" mass="0"/>

      <!-- PX4 quad-X numbering: 0 front-right CCW, 1 rear-left CCW, 2 front-left CW, 3 rear-right CW -->
      <site name="rotor0" pos="0.2121 -0.2121 0.03" size="0.01"/>
      <site name="rotor1" pos="-0.2121 0.2121 0.03" size="0.01"/>
      <site name="rotor2" pos="0.2121 0.2121 0.03" size="0.01"/>
      <site name="rotor3" pos="-0.2121 -0.2121 0.03" size="0.01"/>
    </body>
  </worldbody>

  <actuator>
    <general name="rotor0" site="rotor0" gear="0 0 1 0 0 -0.016" dyntype="filterexact" dynprm="0.04"
             ctrlrange="0 15.3"/>
    <general name="rotor1" site="rotor1" gear="0 0 1 0 0 -0.016" dyntype="filterexact" dynprm="0.04"
             ctrlrange="0 15.3"/>
    <general name="rotor2" site="rotor2" gear="0 0 1 0 0 0.016" dyntype="filterexact" dynprm="0.04"
             ctrlrange="0 15.3"/>
    <general name="rotor3" site="rotor3" gear="0 0 1 0 0 0.016" dyntype="filterexact" dynprm="0.04"
             ctrlrange="0 15.3"/>
    <!-- linear body drag [N s/m] along body x, y, z: force = -c * (site velocity along the axis) -->
    <general name="drag_x" site="com" gear="1 0 0 0 0 0" gainprm="0" biastype="affine" biasprm="0 0 -0.30"/>
    <general name="drag_y" site="com" gear="0 1 0 0 0 0" gainprm="0" biastype="affine" biasprm="0 0 -0.30"/>
    <general name="drag_z" site="com" gear="0 0 1 0 0 0" gainprm="0" biastype="affine" biasprm="0 0 -0.50"/>
  </actuator>

  <sensor>
    <framepos name="imu_pos" objtype="site" objname="imu"/>
    <framequat name="imu_quat" objtype="site" objname="imu"/>
    <framelinvel name="imu_linvel" objtype="site" objname="imu"/>
    <gyro name="imu_gyro" site="imu"/>
    <framelinacc name="imu_linacc" objtype="site" objname="imu"/>
    <actuatorfrc name="thrust0" actuator="rotor0"/>
    <actuatorfrc name="thrust1" actuator="rotor1"/>
    <actuatorfrc name="thrust2" actuator="rotor2"/>
    <actuatorfrc name="thrust3" actuator="rotor3"/>
  </sensor>

  <keyframe>
    <!-- hover 10 m above the take-off point, rotors at the hover thrust m g / 4 -->
    <key name="hover" qpos="0 0 10 1 0 0 0" act="6.12916 6.12916 6.12916 6.12916"
         ctrl="6.12916 6.12916 6.12916 6.12916 0 0 0"/>
  </keyframe>
</mujoco>
