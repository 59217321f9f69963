<?xml version="1.0" encoding="UTF-8"?>
<cell format="1" name="abb_pick_and_place">
  <description>ABB IRB 120 with a vacuum cup picks boxes from the end of a belt conveyor and places them on a pallet.</description>
  <robot name="r1" model="abb_irb120">
    <base x_mm="0" y_mm="0" z_mm="500" a_deg="0" b_deg="0" c_deg="0"/>
  </robot>
  <tool name="vacuum" number="1" mass_kg="0.45" colour="#e0e0e0">
    <tcp x_mm="0" y_mm="0" z_mm="105" a_deg="0" b_deg="0" c_deg="0"/>
    <cog x_mm="0" y_mm="0" z_mm="35"/>
    <mesh file="meshes/vacuum_gripper.stl" unit="mm"/>
  </tool>
  <frame name="conveyor" parent="world" number="1">
    <pose x_mm="350" y_mm="340" z_mm="450" a_deg="180" b_deg="0" c_deg="0"/>
  </frame>
  <frame name="pallet" parent="world" number="2">
    <pose x_mm="300" y_mm="-320" z_mm="485" a_deg="0" b_deg="0" c_deg="0"/>
  </frame>
  <fixture name="robot_stand" frame="world" colour="#3c4048">
    <pose x_mm="0" y_mm="0" z_mm="500" a_deg="0" b_deg="0" c_deg="0"/>
    <mesh file="meshes/robot_stand.stl" unit="mm"/>
  </fixture>
  <fixture name="conveyor_belt" frame="conveyor" colour="#30343a">
    <pose x_mm="0" y_mm="0" z_mm="0" a_deg="0" b_deg="0" c_deg="0"/>
    <mesh file="meshes/conveyor.stl" unit="mm"/>
  </fixture>
  <fixture name="pallet_table" frame="world" colour="#707880">
    <pose x_mm="300" y_mm="-320" z_mm="225" a_deg="0" b_deg="0" c_deg="0"/>
    <box size_x_mm="400" size_y_mm="400" size_z_mm="450"/>
  </fixture>
  <fixture name="pallet_deck" frame="pallet" colour="#c89858">
    <pose x_mm="0" y_mm="0" z_mm="0" a_deg="0" b_deg="0" c_deg="0"/>
    <mesh file="meshes/pallet.stl" unit="mm"/>
  </fixture>
  <part name="box_1" frame="conveyor" colour="#d04030">
    <pose x_mm="290" y_mm="0" z_mm="20" a_deg="0" b_deg="0" c_deg="0"/>
    <box size_x_mm="50" size_y_mm="50" size_z_mm="40"/>
  </part>
  <part name="box_2" frame="conveyor" colour="#3070c0">
    <pose x_mm="220" y_mm="0" z_mm="20" a_deg="0" b_deg="0" c_deg="0"/>
    <box size_x_mm="50" size_y_mm="50" size_z_mm="40"/>
  </part>
  <part name="box_3" frame="conveyor" colour="#40a050">
    <pose x_mm="150" y_mm="0" z_mm="20" a_deg="0" b_deg="0" c_deg="0"/>
    <box size_x_mm="50" size_y_mm="50" size_z_mm="40"/>
  </part>
  <allow_collision a="r1" b="robot_stand"/>
  <allow_collision a="pallet_deck" b="pallet_table"/>
  <allow_collision a="box_1" b="conveyor_belt"/>
  <allow_collision a="box_2" b="conveyor_belt"/>
  <allow_collision a="box_3" b="conveyor_belt"/>
  <allow_collision a="vacuum" b="box_1"/>
  <allow_collision a="vacuum" b="box_2"/>
  <allow_collision a="vacuum" b="box_3"/>
  <signal name="vacuum_on" direction="out" number="1"/>
  <signal name="blow_off" direction="out" number="2"/>
  <signal name="part_present" direction="in" number="1"/>
  <signal name="vacuum_ok" direction="in" number="2"/>
</cell>
