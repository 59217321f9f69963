<?xml version="1.0" encoding="UTF-8"?>
<program format="1" name="pick_and_place" robot="r1">
  <description>Move three boxes from the conveyor to the pallet.</description>
  <points>
    <point name="home">
      <joints j1_deg="0" j2_deg="0" j3_deg="0" j4_deg="0" j5_deg="30" j6_deg="0"/>
    </point>
    <point name="pick1_above">
      <pose frame="conveyor" x_mm="290" y_mm="0" z_mm="120" a_deg="180" b_deg="0" c_deg="180" shoulder="front" elbow="up" wrist="noflip">
        <joints_hint j1_deg="79.992" j2_deg="38.485" j3_deg="29.696" j4_deg="0" j5_deg="21.819" j6_deg="-100.008"/>
      </pose>
    </point>
    <point name="pick1">
      <pose frame="conveyor" x_mm="290" y_mm="0" z_mm="40" a_deg="180" b_deg="0" c_deg="180" shoulder="front" elbow="up" wrist="noflip">
        <joints_hint j1_deg="79.992" j2_deg="53.767" j3_deg="25.004" j4_deg="0" j5_deg="11.228" j6_deg="-100.008"/>
      </pose>
    </point>
    <point name="place1_above">
      <pose frame="pallet" x_mm="-90" y_mm="0" z_mm="120" a_deg="180" b_deg="0" c_deg="180" shoulder="front" elbow="up" wrist="noflip">
        <joints_hint j1_deg="-56.725" j2_deg="37.832" j3_deg="20.754" j4_deg="0" j5_deg="31.414" j6_deg="-56.725"/>
      </pose>
    </point>
    <point name="place1">
      <pose frame="pallet" x_mm="-90" y_mm="0" z_mm="40" a_deg="180" b_deg="0" c_deg="180" shoulder="front" elbow="up" wrist="noflip">
        <joints_hint j1_deg="-56.725" j2_deg="51.11" j3_deg="18.108" j4_deg="0" j5_deg="20.782" j6_deg="-56.725"/>
      </pose>
    </point>
    <point name="pick2_above">
      <pose frame="conveyor" x_mm="220" y_mm="0" z_mm="120" a_deg="180" b_deg="0" c_deg="180" shoulder="front" elbow="up" wrist="noflip">
        <joints_hint j1_deg="69.075" j2_deg="40.899" j3_deg="24.997" j4_deg="0" j5_deg="24.103" j6_deg="-110.925"/>
      </pose>
    </point>
    <point name="pick2">
      <pose frame="conveyor" x_mm="220" y_mm="0" z_mm="40" a_deg="180" b_deg="0" c_deg="180" shoulder="front" elbow="up" wrist="noflip">
        <joints_hint j1_deg="69.075" j2_deg="55.518" j3_deg="20.386" j4_deg="0" j5_deg="14.096" j6_deg="-110.925"/>
      </pose>
    </point>
    <point name="place2_above">
      <pose frame="pallet" x_mm="0" y_mm="0" z_mm="120" a_deg="180" b_deg="0" c_deg="180" shoulder="front" elbow="up" wrist="noflip">
        <joints_hint j1_deg="-46.848" j2_deg="46.645" j3_deg="4.994" j4_deg="0" j5_deg="38.361" j6_deg="-46.848"/>
      </pose>
    </point>
    <point name="place2">
      <pose frame="pallet" x_mm="0" y_mm="0" z_mm="40" a_deg="180" b_deg="0" c_deg="180" shoulder="front" elbow="up" wrist="noflip">
        <joints_hint j1_deg="-46.848" j2_deg="58.434" j3_deg="2.33" j4_deg="0" j5_deg="29.236" j6_deg="-46.848"/>
      </pose>
    </point>
    <point name="pick3_above">
      <pose frame="conveyor" x_mm="150" y_mm="0" z_mm="120" a_deg="180" b_deg="0" c_deg="180" shoulder="front" elbow="up" wrist="noflip">
        <joints_hint j1_deg="59.534" j2_deg="45.015" j3_deg="17.008" j4_deg="0" j5_deg="27.977" j6_deg="-120.466"/>
      </pose>
    </point>
    <point name="pick3">
      <pose frame="conveyor" x_mm="150" y_mm="0" z_mm="40" a_deg="180" b_deg="0" c_deg="180" shoulder="front" elbow="up" wrist="noflip">
        <joints_hint j1_deg="59.534" j2_deg="58.708" j3_deg="12.46" j4_deg="0" j5_deg="18.832" j6_deg="-120.466"/>
      </pose>
    </point>
    <point name="place3_above">
      <pose frame="pallet" x_mm="90" y_mm="0" z_mm="120" a_deg="180" b_deg="0" c_deg="180" shoulder="front" elbow="up" wrist="noflip">
        <joints_hint j1_deg="-39.369" j2_deg="59.03" j3_deg="-17.687" j4_deg="0" j5_deg="48.657" j6_deg="-39.369"/>
      </pose>
    </point>
    <point name="place3">
      <pose frame="pallet" x_mm="90" y_mm="0" z_mm="40" a_deg="180" b_deg="0" c_deg="180" shoulder="front" elbow="up" wrist="noflip">
        <joints_hint j1_deg="-39.369" j2_deg="69.711" j3_deg="-20.797" j4_deg="0" j5_deg="41.086" j6_deg="-39.369"/>
      </pose>
    </point>
  </points>
  <instructions>
    <ptp to="home" velocity_percent="100" tool="vacuum"/>
    <comment>box 1</comment>
    <ptp to="pick1_above" velocity_percent="80" tool="vacuum"/>
    <wait_input signal="part_present" value="true" timeout_s="10"/>
    <lin to="pick1" speed_mm_s="200" tool="vacuum"/>
    <set_output signal="vacuum_on" value="true"/>
    <wait_input signal="vacuum_ok" value="true" timeout_s="1"/>
    <gripper action="close" tool="vacuum" part="box_1"/>
    <lin to="pick1_above" speed_mm_s="400" zone_mm="20" tool="vacuum"/>
    <ptp to="place1_above" velocity_percent="80" zone_mm="30" tool="vacuum"/>
    <lin to="place1" speed_mm_s="200" tool="vacuum"/>
    <set_output signal="vacuum_on" value="false"/>
    <gripper action="open" tool="vacuum" part="box_1"/>
    <set_output signal="blow_off" value="true"/>
    <wait time_s="0.1"/>
    <set_output signal="blow_off" value="false"/>
    <lin to="place1_above" speed_mm_s="400" zone_mm="20" tool="vacuum"/>
    <comment>box 2</comment>
    <ptp to="pick2_above" velocity_percent="80" tool="vacuum"/>
    <wait_input signal="part_present" value="true" timeout_s="10"/>
    <lin to="pick2" speed_mm_s="200" tool="vacuum"/>
    <set_output signal="vacuum_on" value="true"/>
    <wait_input signal="vacuum_ok" value="true" timeout_s="1"/>
    <gripper action="close" tool="vacuum" part="box_2"/>
    <lin to="pick2_above" speed_mm_s="400" zone_mm="20" tool="vacuum"/>
    <ptp to="place2_above" velocity_percent="80" zone_mm="30" tool="vacuum"/>
    <lin to="place2" speed_mm_s="200" tool="vacuum"/>
    <set_output signal="vacuum_on" value="false"/>
    <gripper action="open" tool="vacuum" part="box_2"/>
    <set_output signal="blow_off" value="true"/>
    <wait time_s="0.1"/>
    <set_output signal="blow_off" value="false"/>
    <lin to="place2_above" speed_mm_s="400" zone_mm="20" tool="vacuum"/>
    <comment>box 3</comment>
    <ptp to="pick3_above" velocity_percent="80" tool="vacuum"/>
    <wait_input signal="part_present" value="true" timeout_s="10"/>
    <lin to="pick3" speed_mm_s="200" tool="vacuum"/>
    <set_output signal="vacuum_on" value="true"/>
    <wait_input signal="vacuum_ok" value="true" timeout_s="1"/>
    <gripper action="close" tool="vacuum" part="box_3"/>
    <lin to="pick3_above" speed_mm_s="400" zone_mm="20" tool="vacuum"/>
    <ptp to="place3_above" velocity_percent="80" zone_mm="30" tool="vacuum"/>
    <lin to="place3" speed_mm_s="200" tool="vacuum"/>
    <set_output signal="vacuum_on" value="false"/>
    <gripper action="open" tool="vacuum" part="box_3"/>
    <set_output signal="blow_off" value="true"/>
    <wait time_s="0.1"/>
    <set_output signal="blow_off" value="false"/>
    <lin to="place3_above" speed_mm_s="400" zone_mm="20" tool="vacuum"/>
    <ptp to="home" velocity_percent="100" tool="vacuum"/>
  </instructions>
</program>
