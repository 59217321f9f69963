<?xml version="1.0" encoding="UTF-8"?>
<program format="1" name="deburr_safe" robot="r1">
  <description>Deburr two castings; the move between them goes round the pillar.</description>
  <points>
    <point name="home">
      <joints j1_deg="-90" j2_deg="-60" j3_deg="20" j4_deg="0" j5_deg="90" j6_deg="0"/>
    </point>
    <point name="left_above">
      <pose frame="stand_left" x_mm="0" y_mm="0" z_mm="250" a_deg="180" b_deg="0" c_deg="180" shoulder="front" elbow="up" wrist="noflip">
        <joints_hint j1_deg="-41.634" j2_deg="22.478" j3_deg="-25.969" j4_deg="0" j5_deg="93.49" j6_deg="48.366"/>
      </pose>
    </point>
    <point name="left_edge">
      <pose frame="stand_left" x_mm="120" y_mm="0" z_mm="100" a_deg="180" b_deg="0" c_deg="180" shoulder="front" elbow="up" wrist="noflip">
        <joints_hint j1_deg="-45.63" j2_deg="28.594" j3_deg="-23.601" j4_deg="0" j5_deg="85.007" j6_deg="44.37"/>
      </pose>
    </point>
    <point name="left_aux">
      <pose frame="stand_left" x_mm="0" y_mm="120" z_mm="100" a_deg="180" b_deg="0" c_deg="180" shoulder="front" elbow="up" wrist="noflip">
        <joints_hint j1_deg="-38.108" j2_deg="29.494" j3_deg="-24.882" j4_deg="0" j5_deg="85.389" j6_deg="51.892"/>
      </pose>
    </point>
    <point name="left_edge2">
      <pose frame="stand_left" x_mm="-120" y_mm="0" z_mm="100" a_deg="180" b_deg="0" c_deg="180" shoulder="front" elbow="up" wrist="noflip">
        <joints_hint j1_deg="-37.073" j2_deg="14.472" j3_deg="-4.972" j4_deg="0" j5_deg="80.5" j6_deg="52.927"/>
      </pose>
    </point>
    <point name="past_pillar">
      <pose frame="world" x_mm="420" y_mm="0" z_mm="1100" a_deg="180" b_deg="0" c_deg="180" shoulder="front" elbow="up" wrist="noflip">
        <joints_hint j1_deg="-90" j2_deg="-37.341" j3_deg="15.421" j4_deg="0" j5_deg="111.92" j6_deg="0"/>
      </pose>
    </point>
    <point name="right_above">
      <pose frame="stand_right" x_mm="0" y_mm="0" z_mm="250" a_deg="180" b_deg="0" c_deg="180" shoulder="front" elbow="up" wrist="noflip">
        <joints_hint j1_deg="-138.366" j2_deg="22.478" j3_deg="-25.969" j4_deg="0" j5_deg="93.49" j6_deg="-48.366"/>
      </pose>
    </point>
    <point name="right_edge">
      <pose frame="stand_right" x_mm="120" y_mm="0" z_mm="100" a_deg="180" b_deg="0" c_deg="180" shoulder="front" elbow="up" wrist="noflip">
        <joints_hint j1_deg="-134.37" j2_deg="28.594" j3_deg="-23.601" j4_deg="0" j5_deg="85.007" j6_deg="-44.37"/>
      </pose>
    </point>
    <point name="right_aux">
      <pose frame="stand_right" x_mm="0" y_mm="120" z_mm="100" a_deg="180" b_deg="0" c_deg="180" shoulder="front" elbow="up" wrist="noflip">
        <joints_hint j1_deg="-134.275" j2_deg="13.575" j3_deg="-3.886" j4_deg="0" j5_deg="80.311" j6_deg="-44.275"/>
      </pose>
    </point>
    <point name="right_edge2">
      <pose frame="stand_right" x_mm="-120" y_mm="0" z_mm="100" a_deg="180" b_deg="0" c_deg="180" shoulder="front" elbow="up" wrist="noflip">
        <joints_hint j1_deg="-142.927" j2_deg="14.472" j3_deg="-4.972" j4_deg="0" j5_deg="80.5" j6_deg="-52.927"/>
      </pose>
    </point>
  </points>
  <instructions>
    <ptp to="home" velocity_percent="100" tool="spindle"/>
    <ptp to="left_above" velocity_percent="80" tool="spindle"/>
    <lin to="left_edge" speed_mm_s="200" tool="spindle"/>
    <set_output signal="spindle_on" value="true"/>
    <circ via="left_aux" to="left_edge2" speed_mm_s="50" tool="spindle"/>
    <set_output signal="spindle_on" value="false"/>
    <lin to="left_above" speed_mm_s="200" tool="spindle"/>
    <comment>round the pillar: a PTP via a point between the robot and the pillar (x = 420 mm) instead of the straight line through it</comment>
    <ptp to="past_pillar" velocity_percent="80" zone_mm="100" tool="spindle"/>
    <ptp to="right_above" velocity_percent="80" tool="spindle"/>
    <lin to="right_edge" speed_mm_s="200" tool="spindle"/>
    <set_output signal="spindle_on" value="true"/>
    <circ via="right_aux" to="right_edge2" speed_mm_s="50" tool="spindle"/>
    <set_output signal="spindle_on" value="false"/>
    <lin to="right_above" speed_mm_s="200" tool="spindle"/>
    <ptp to="home" velocity_percent="100" tool="spindle"/>
  </instructions>
</program>
