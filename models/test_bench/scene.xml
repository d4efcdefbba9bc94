<mujoco model="test_bench scene">
  <include file="test_bench.xml"/>

  <statistic center="0 0 0" extent="0.5"/>

  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
    <global azimuth="90" elevation="-25"/>
  </visual>

  <worldbody>
    <light pos="0 -0.5 1" dir="0 0.4 -1" directional="true"/>
    <camera name="front" pos="0 -0.9 0.25" xyaxes="1 0 0 0 0.27 0.96"/>
  </worldbody>
</mujoco>
