<!-- A quadrotor in the style of MuJoCo Menagerie's Skydio X2, written for formsim's tests: four
     motors on thrust sites at two heights (gear 0 0 1 0 0 +-0.0201, diagonal rotors turning the
     same way), ctrlrange 0..13 N, <compiler assetdir>, default classes and a mesh of its own.
     Mass 0.5 + 4 x 0.2 = 1.3 kg, from the geoms (the visual class has no density). -->
<mujoco model="x-style quad">
  <compiler autolimits="true" assetdir="meshes"/>

  <option timestep="0.01" density="1.225" viscosity="1.8e-5"/>

  <default>
    <default class="quad">
      <motor ctrlrange="0 13"/>
      <mesh scale="0.2 0.2 0.2"/>
      <default class="visual">
        <geom group="2" type="mesh" contype="0" conaffinity="0" density="0"/>
      </default>
      <default class="collision">
        <geom group="3" type="box"/>
        <default class="rotor">
          <geom type="cylinder" size=".11 .008"/>
        </default>
      </default>
      <site group="5"/>
    </default>
  </default>

  <asset>
    <material name="shell" rgba="0.15 0.35 0.8 1" specular="0.4"/>
    <material name="blade" rgba="0.85 0.85 0.9 0.7"/>
    <mesh class="quad" file="hull.obj"/>
  </asset>

  <worldbody>
    <light name="lamp" pos="0 -1 2" dir="0 1 -2"/>
    <body name="quad" pos="0 0 0.2" childclass="quad">
      <freejoint/>
      <geom class="visual" mesh="hull" material="shell" pos="0 0 .04"/>
      <geom class="visual" type="box" size=".227 .01 .006" pos="0 0 .07" euler="0 0 48.58" material="shell"/>
      <geom class="visual" type="box" size=".227 .01 .006" pos="0 0 .07" euler="0 0 -48.58" material="shell"/>
      <geom class="collision" size=".09 .07 .03" pos="0 0 .04" mass=".5"/>
      <geom name="prop1" class="rotor" pos="-.15 -.17 .05" mass=".2" material="blade"/>
      <geom name="prop2" class="rotor" pos="-.15 .17 .05" mass=".2" material="blade"/>
      <geom name="prop3" class="rotor" pos=".15 .17 .09" mass=".2" material="blade"/>
      <geom name="prop4" class="rotor" pos=".15 -.17 .09" mass=".2" material="blade"/>
      <site name="thrust1" pos="-.15 -.17 .05"/>
      <site name="thrust2" pos="-.15 .17 .05"/>
      <site name="thrust3" pos=".15 .17 .09"/>
      <site name="thrust4" pos=".15 -.17 .09"/>
    </body>
  </worldbody>

  <actuator>
    <motor class="quad" name="thrust1" site="thrust1" gear="0 0 1 0 0 -.0201"/>
    <motor class="quad" name="thrust2" site="thrust2" gear="0 0 1 0 0 .0201"/>
    <motor class="quad" name="thrust3" site="thrust3" gear="0 0 1 0 0 -.0201"/>
    <motor class="quad" name="thrust4" site="thrust4" gear="0 0 1 0 0 .0201"/>
  </actuator>

  <sensor>
    <gyro name="gyro" site="thrust1"/>
  </sensor>

  <keyframe>
    <key name="hover" qpos="0 0 .3 1 0 0 0" ctrl="3.188 3.188 3.188 3.188"/>
  </keyframe>
</mujoco>
