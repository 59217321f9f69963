<?xml version="1.0" encoding="UTF-8"?>
<program format="1" name="weld_seams" robot="r1">
  <description>Weld the T-joint fillets and the pipe stub.</description>
  <points>
    <point name="home">
      <joints j1_deg="0" j2_deg="-90" j3_deg="90" j4_deg="0" j5_deg="30" j6_deg="0"/>
    </point>
    <point name="L_approach">
      <pose frame="workpiece" x_mm="-150.42" y_mm="23.22" z_mm="51.78" a_deg="109.626" b_deg="-40.635" c_deg="156.581" shoulder="front" elbow="up" wrist="noflip">
        <joints_hint j1_deg="32.31" j2_deg="-77.982" j3_deg="132.443" j4_deg="-42.107" j5_deg="42.905" j6_deg="-17.249"/>
      </pose>
    </point>
    <point name="L_start">
      <pose frame="workpiece" x_mm="-140" y_mm="65" z_mm="10" a_deg="109.626" b_deg="-40.635" c_deg="156.581" shoulder="front" elbow="up" wrist="noflip">
        <joints_hint j1_deg="26.151" j2_deg="-73.612" j3_deg="135.682" j4_deg="-51.446" j5_deg="35.332" j6_deg="-11.993"/>
      </pose>
    </point>
    <point name="L_end">
      <pose frame="workpiece" x_mm="140" y_mm="65" z_mm="10" a_deg="109.626" b_deg="-40.635" c_deg="156.581" shoulder="front" elbow="up" wrist="noflip">
        <joints_hint j1_deg="15.108" j2_deg="-49.951" j3_deg="93.932" j4_deg="-38.817" j5_deg="43.526" j6_deg="-39.635"/>
      </pose>
    </point>
    <point name="L_retract">
      <pose frame="workpiece" x_mm="129.58" y_mm="23.22" z_mm="51.78" a_deg="109.626" b_deg="-40.635" c_deg="156.581" shoulder="front" elbow="up" wrist="noflip">
        <joints_hint j1_deg="18.926" j2_deg="-52.883" j3_deg="92.229" j4_deg="-35.761" j5_deg="48.94" j6_deg="-40.379"/>
      </pose>
    </point>
    <point name="R_approach">
      <pose frame="workpiece" x_mm="150.42" y_mm="116.78" z_mm="51.78" a_deg="-149.318" b_deg="-35.932" c_deg="-149.318" shoulder="front" elbow="up" wrist="noflip">
        <joints_hint j1_deg="-27.977" j2_deg="-28.377" j3_deg="47.083" j4_deg="29.035" j5_deg="81.78" j6_deg="11.023"/>
      </pose>
    </point>
    <point name="R_start">
      <pose frame="workpiece" x_mm="140" y_mm="75" z_mm="10" a_deg="-149.318" b_deg="-35.932" c_deg="-149.318" shoulder="front" elbow="up" wrist="noflip">
        <joints_hint j1_deg="-25.702" j2_deg="-30.729" j3_deg="57.74" j4_deg="30.425" j5_deg="73.527" j6_deg="8.675"/>
      </pose>
    </point>
    <point name="R_end">
      <pose frame="workpiece" x_mm="-140" y_mm="75" z_mm="10" a_deg="-149.318" b_deg="-35.932" c_deg="-149.318" shoulder="front" elbow="up" wrist="noflip">
        <joints_hint j1_deg="-38.067" j2_deg="-56.355" j3_deg="107.646" j4_deg="32.033" j5_deg="57.639" j6_deg="-14.104"/>
      </pose>
    </point>
    <point name="R_retract">
      <pose frame="workpiece" x_mm="-129.58" y_mm="116.78" z_mm="51.78" a_deg="-149.318" b_deg="-35.932" c_deg="-149.318" shoulder="front" elbow="up" wrist="noflip">
        <joints_hint j1_deg="-40.589" j2_deg="-56.744" j3_deg="100.603" j4_deg="28.905" j5_deg="64.908" j6_deg="-11.483"/>
      </pose>
    </point>
    <point name="C_approach">
      <pose frame="workpiece" x_mm="-127.05" y_mm="-21.29" z_mm="52.43" a_deg="-30" b_deg="-45" c_deg="180" shoulder="front" elbow="up" wrist="noflip">
        <joints_hint j1_deg="-20.284" j2_deg="-92.355" j3_deg="146.001" j4_deg="41.097" j5_deg="27.209" j6_deg="94.262"/>
      </pose>
    </point>
    <point name="C_start">
      <pose frame="workpiece" x_mm="-90.31" y_mm="-42.5" z_mm="10" a_deg="-30" b_deg="-45" c_deg="180" shoulder="front" elbow="up" wrist="noflip">
        <joints_hint j1_deg="-14.286" j2_deg="-82.188" j3_deg="144.616" j4_deg="56.86" j5_deg="19.015" j6_deg="82.709"/>
      </pose>
    </point>
    <point name="C_aux1">
      <pose frame="workpiece" x_mm="-93.81" y_mm="-69.06" z_mm="10" a_deg="15" b_deg="-45" c_deg="180" shoulder="front" elbow="up" wrist="flip">
        <joints_hint j1_deg="25.444" j2_deg="-82.976" j3_deg="145.609" j4_deg="122.108" j5_deg="-17.412" j6_deg="94.789"/>
      </pose>
    </point>
    <point name="C_mid">
      <pose frame="workpiece" x_mm="-77.5" y_mm="-90.31" z_mm="10" a_deg="60" b_deg="-45" c_deg="180" shoulder="front" elbow="up" wrist="flip">
        <joints_hint j1_deg="36.428" j2_deg="-64.405" j3_deg="117.673" j4_deg="146.454" j5_deg="-44.637" j6_deg="122.237"/>
      </pose>
    </point>
    <point name="C_aux2">
      <pose frame="workpiece" x_mm="-50.94" y_mm="-93.81" z_mm="10" a_deg="105" b_deg="-45" c_deg="180" shoulder="front" elbow="up" wrist="flip">
        <joints_hint j1_deg="27.995" j2_deg="-46.065" j3_deg="84.388" j4_deg="162.149" j5_deg="-68.792" j6_deg="142.011"/>
      </pose>
    </point>
    <point name="C_end">
      <pose frame="workpiece" x_mm="-29.69" y_mm="-77.5" z_mm="10" a_deg="150" b_deg="-45" c_deg="180" shoulder="front" elbow="up" wrist="flip">
        <joints_hint j1_deg="14.224" j2_deg="-32.604" j3_deg="58.288" j4_deg="173.891" j5_deg="-86.555" j6_deg="165.791"/>
      </pose>
    </point>
    <point name="C_retract">
      <pose frame="workpiece" x_mm="7.05" y_mm="-98.71" z_mm="52.43" a_deg="150" b_deg="-45" c_deg="180" shoulder="front" elbow="up" wrist="flip">
        <joints_hint j1_deg="15.008" j2_deg="-27.663" j3_deg="42.558" j4_deg="174.15" j5_deg="-97.362" j6_deg="165.4"/>
      </pose>
    </point>
  </points>
  <instructions>
    <comment>Arc welding: two fillet seams along the web plate, then half of the pipe seam</comment>
    <set_output signal="torch_on" value="false"/>
    <set_output signal="gas_on" value="false"/>
    <ptp to="home" velocity_percent="100" tool="torch"/>
    <comment>fillet seam left of the web</comment>
    <ptp to="L_approach" velocity_percent="60" zone_mm="20" tool="torch"/>
    <lin to="L_start" speed_mm_s="150" tool="torch"/>
    <set_output signal="gas_on" value="true"/>
    <wait time_s="0.3"/>
    <set_output signal="torch_on" value="true"/>
    <wait_input signal="arc_ok" value="true" timeout_s="2"/>
    <lin to="L_end" speed_mm_s="8" tool="torch"/>
    <set_output signal="torch_on" value="false"/>
    <wait time_s="0.5"/>
    <set_output signal="gas_on" value="false"/>
    <lin to="L_retract" speed_mm_s="150" zone_mm="10" tool="torch"/>
    <comment>fillet seam right of the web</comment>
    <ptp to="R_approach" velocity_percent="60" zone_mm="20" tool="torch"/>
    <lin to="R_start" speed_mm_s="150" tool="torch"/>
    <set_output signal="gas_on" value="true"/>
    <wait time_s="0.3"/>
    <set_output signal="torch_on" value="true"/>
    <wait_input signal="arc_ok" value="true" timeout_s="2"/>
    <lin to="R_end" speed_mm_s="8" tool="torch"/>
    <set_output signal="torch_on" value="false"/>
    <wait time_s="0.5"/>
    <set_output signal="gas_on" value="false"/>
    <lin to="R_retract" speed_mm_s="150" zone_mm="10" tool="torch"/>
    <comment>pipe stub, the half away from the web: two arcs of 90 deg</comment>
    <ptp to="C_approach" velocity_percent="60" zone_mm="20" tool="torch"/>
    <lin to="C_start" speed_mm_s="150" tool="torch"/>
    <set_output signal="gas_on" value="true"/>
    <wait time_s="0.3"/>
    <set_output signal="torch_on" value="true"/>
    <wait_input signal="arc_ok" value="true" timeout_s="2"/>
    <circ via="C_aux1" to="C_mid" speed_mm_s="8" zone_mm="2" tool="torch"/>
    <circ via="C_aux2" to="C_end" speed_mm_s="8" tool="torch"/>
    <set_output signal="torch_on" value="false"/>
    <wait time_s="0.5"/>
    <set_output signal="gas_on" value="false"/>
    <lin to="C_retract" speed_mm_s="150" zone_mm="10" tool="torch"/>
    <ptp to="home" velocity_percent="100" tool="torch"/>
  </instructions>
</program>
