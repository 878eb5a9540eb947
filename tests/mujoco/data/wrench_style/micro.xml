<!-- A micro quadrotor in the style of MuJoCo Menagerie's Bitcraze Crazyflie 2, written for
     formsim's tests: one body-thrust motor and three moment motors on one site, an explicit
     inertial (30 g), the RK4 integrator, meshes from meshdir. -->
<mujoco model="wrench-style micro">
  <option integrator="RK4" density="1.225" viscosity="1.8e-5"/>

  <compiler inertiafromgeom="false" meshdir="../x_style/meshes" autolimits="true"/>

  <default>
    <default class="visual">
      <geom group="2" type="mesh" contype="0" conaffinity="0"/>
    </default>
    <default class="collision">
      <geom group="3" type="cylinder"/>
    </default>
  </default>

  <asset>
    <material name="board" specular="0.5" shininess="0.2" rgba="0.1 0.45 0.15 1"/>
    <material name="rotor" specular="0.5" shininess="0.2" rgba="0.8 0.8 0.9 1"/>
    <mesh name="board" file="hull.obj" scale="0.05 0.05 0.02"/>
  </asset>

  <worldbody>
    <body name="micro" pos="0 0 0.1">
      <freejoint/>
      <inertial pos="0 0 0" mass="0.03" diaginertia="1.6e-5 1.6e-5 2.9e-5"/>
      <geom mesh="board" material="board" class="visual"/>
      <geom class="visual" type="cylinder" size=".022 .002" pos=".032 .032 .008" material="rotor"/>
      <geom class="visual" type="cylinder" size=".022 .002" pos="-.032 .032 .008" material="rotor"/>
      <geom class="visual" type="cylinder" size=".022 .002" pos="-.032 -.032 .008" material="rotor"/>
      <geom class="visual" type="cylinder" size=".022 .002" pos=".032 -.032 .008" material="rotor"/>
      <geom class="collision" size=".03 .006" pos="0 0 -.002"/>
      <site name="actuation" type="sphere" size="0.001" pos="0 0 0"/>
    </body>
  </worldbody>

  <actuator>
    <motor ctrlrange="0 0.6" gear="0 0 1 0 0 0" site="actuation" name="body_thrust"/>
    <motor ctrlrange="-0.01 0.01" gear="0 0 0 -1 0 0" site="actuation" name="x_moment"/>
    <motor ctrlrange="-0.01 0.01" gear="0 0 0 0 -1 0" site="actuation" name="y_moment"/>
    <motor ctrlrange="-0.01 0.01" gear="0 0 0 0 0 -1" site="actuation" name="z_moment"/>
  </actuator>
</mujoco>
