<?xml version="1.0" encoding="UTF-8"?>
<cell format="1" name="collision_demo">
  <description>ABB IRB 2600 with a deburring spindle between two castings; a building pillar stands between them. deburr_naive's straight move hits the pillar; deburr_safe goes round it.</description>
  <robot name="r1" model="abb_irb2600">
    <base x_mm="0" y_mm="0" z_mm="0" a_deg="90" b_deg="0" c_deg="0"/>
  </robot>
  <tool name="spindle" number="1" mass_kg="6.5" colour="#d0d4d8">
    <tcp x_mm="0" y_mm="0" z_mm="220" a_deg="0" b_deg="0" c_deg="0"/>
    <cog x_mm="0" y_mm="0" z_mm="80"/>
    <mesh file="meshes/spindle.stl" unit="mm"/>
  </tool>
  <frame name="stand_left" parent="world" number="1">
    <pose x_mm="800" y_mm="900" z_mm="700" a_deg="0" b_deg="0" c_deg="0"/>
  </frame>
  <frame name="stand_right" parent="world" number="2">
    <pose x_mm="800" y_mm="-900" z_mm="700" a_deg="0" b_deg="0" c_deg="0"/>
  </frame>
  <fixture name="pillar" frame="world" colour="#b0a898">
    <pose x_mm="900" y_mm="0" z_mm="1500" a_deg="0" b_deg="0" c_deg="0"/>
    <cylinder radius_mm="200" length_mm="3000"/>
  </fixture>
  <fixture name="fence" frame="world" colour="#e8c02060">
    <pose x_mm="300" y_mm="0" z_mm="0" a_deg="0" b_deg="0" c_deg="0"/>
    <mesh file="meshes/fence.stl" unit="mm"/>
  </fixture>
  <fixture name="table_left" frame="stand_left" colour="#707880">
    <pose x_mm="0" y_mm="0" z_mm="-350" a_deg="0" b_deg="0" c_deg="0"/>
    <box size_x_mm="500" size_y_mm="500" size_z_mm="700"/>
  </fixture>
  <fixture name="table_right" frame="stand_right" colour="#707880">
    <pose x_mm="0" y_mm="0" z_mm="-350" a_deg="0" b_deg="0" c_deg="0"/>
    <box size_x_mm="500" size_y_mm="500" size_z_mm="700"/>
  </fixture>
  <part name="casting_left" frame="stand_left" colour="#8a8f96">
    <pose x_mm="0" y_mm="0" z_mm="50" a_deg="0" b_deg="0" c_deg="0"/>
    <cylinder radius_mm="120" length_mm="100"/>
  </part>
  <part name="casting_right" frame="stand_right" colour="#8a8f96">
    <pose x_mm="0" y_mm="0" z_mm="50" a_deg="0" b_deg="0" c_deg="0"/>
    <cylinder radius_mm="120" length_mm="100"/>
  </part>
  <allow_collision a="spindle" b="casting_left"/>
  <allow_collision a="spindle" b="casting_right"/>
  <allow_collision a="casting_left" b="table_left"/>
  <allow_collision a="casting_right" b="table_right"/>
  <signal name="spindle_on" direction="out" number="1"/>
</cell>
