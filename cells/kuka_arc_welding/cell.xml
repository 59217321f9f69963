<?xml version="1.0" encoding="UTF-8"?>
<cell format="1" name="kuka_arc_welding">
  <description>KUKA KR 6 R900 sixx on a riser welds a T-joint (two fillet seams) and half of the seam around a pipe stub on a welding table.</description>
  <robot name="r1" model="kuka_kr6_r900_sixx">
    <base x_mm="0" y_mm="0" z_mm="400" a_deg="0" b_deg="0" c_deg="0"/>
  </robot>
  <tool name="torch" number="1" mass_kg="1.9" colour="#c8a040">
    <tcp x_mm="50.26" y_mm="0" z_mm="413.55" a_deg="0" b_deg="22" c_deg="0"/>
    <cog x_mm="12" y_mm="0" z_mm="190"/>
    <mesh file="meshes/torch.stl" unit="mm"/>
  </tool>
  <frame name="table" parent="world" number="1">
    <pose x_mm="750" y_mm="0" z_mm="450" a_deg="0" b_deg="0" c_deg="0"/>
  </frame>
  <frame name="workpiece" parent="table" number="2">
    <pose x_mm="-150" y_mm="0" z_mm="0" a_deg="0" b_deg="0" c_deg="0"/>
  </frame>
  <fixture name="pedestal" frame="world" colour="#404850">
    <pose x_mm="0" y_mm="0" z_mm="400" a_deg="0" b_deg="0" c_deg="0"/>
    <mesh file="meshes/pedestal.stl" unit="mm"/>
  </fixture>
  <fixture name="welding_table" frame="table" colour="#5a6470">
    <pose x_mm="0" y_mm="0" z_mm="0" a_deg="0" b_deg="0" c_deg="0"/>
    <mesh file="meshes/welding_table.stl" unit="mm"/>
  </fixture>
  <fixture name="weldment" frame="workpiece" colour="#9aa4ae">
    <pose x_mm="0" y_mm="0" z_mm="0" a_deg="0" b_deg="0" c_deg="0"/>
    <mesh file="meshes/workpiece.stl" unit="mm"/>
  </fixture>
  <fixture name="seams" frame="workpiece" colour="#e07020">
    <pose x_mm="0" y_mm="0" z_mm="0" a_deg="0" b_deg="0" c_deg="0"/>
    <mesh file="meshes/seams.stl" unit="mm"/>
  </fixture>
  <allow_collision a="torch" b="seams"/>
  <allow_collision a="r1" b="pedestal"/>
  <allow_collision a="weldment" b="welding_table"/>
  <allow_collision a="seams" b="weldment"/>
  <signal name="torch_on" direction="out" number="1"/>
  <signal name="gas_on" direction="out" number="2"/>
  <signal name="arc_ok" direction="in" number="1"/>
</cell>
