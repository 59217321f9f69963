"""Settings of the KRL post-processor (ExportOptions.settings). Values marked (uncertain) follow
../shared/reference/controllers.md's uncertain items or common practice without a primary source."""

SETTINGS = {
    "kss_version": "8.3.21",  # written into the inline forms' %R field
    "cp_acceleration_max": 2.3,  # m/s^2 that LDAT ACC 100 % stands for (uncertain; machine data)
    "cp_speed_max": 2.0,  # m/s; faster CP moves are reported ($VEL_MA.CP of most KR C4 arms)
    "timer": 1,  # $TIMER[n] used for WAIT FOR with a timeout
    "tool_data_max": 16,  # TOOL_DATA[1..16]
    "base_data_max": 32,  # BASE_DATA[1..32]
    "spline": "block",  # "block": SPLINE ... SPL ... ENDSPLINE (uncertain); "slin": SLIN ... C_SPL
    "joint_orientation": "#JOINT",  # $ORI_TYPE for orientation="joint" on LIN/CIRC (uncertain)
    "load_data": True,  # plain style: $LOAD = LOAD_DATA[n] with every $TOOL = TOOL_DATA[n]
}
