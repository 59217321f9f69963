"""RAPID facts the plugin relies on (../shared/reference/controllers.md): names, data tables."""

from __future__ import annotations

import numpy as np

from olp.geometry import rotations as rot
from olp.post.names import NameRules

MAX_NAME = 32  # widely stated (uncertain)
RESERVED = frozenset("""
ALIAS AND BACKWARD CASE CONNECT CONST DEFAULT DIV DO ELSE ELSEIF ENDFOR ENDFUNC ENDIF ENDMODULE ENDPROC
ENDRECORD ENDTEST ENDTRAP ENDWHILE ERROR EXIT FALSE FOR FROM FUNC GOTO IF INOUT LOCAL MOD MODULE NOSTEPIN
NOT NOVIEW OR PERS PROC RAISE READONLY RECORD RETRY RETURN STEP SYSMODULE TEST THEN TO TRAP TRUE TRYNEXT
UNDO VAR VIEWONLY WHILE WITH XOR
""".split())
SPEEDS = (5, 10, 20, 30, 40, 50, 60, 80, 100, 150, 200, 300, 400, 500, 600, 800, 1000, 1500, 2000, 2500, 3000,
          4000, 5000, 6000, 7000)  # predefined vN = [N, 500, 5000, 1000]
SPEED_REST = (500.0, 5000.0, 1000.0)  # v_ori deg/s, v_leax mm/s, v_reax deg/s of the predefined speeds
# predefined zonedata: pzone_tcp, pzone_ori, pzone_eax (mm), zone_ori (deg), zone_leax (mm), zone_reax (deg)
ZONES = {
    "z0": (0.3, 0.3, 0.3, 0.03, 0.3, 0.03), "z1": (1, 1, 1, 0.1, 1, 0.1), "z5": (5, 8, 8, 0.8, 8, 0.8),
    "z10": (10, 15, 15, 1.5, 15, 1.5), "z15": (15, 23, 23, 2.3, 23, 2.3), "z20": (20, 30, 30, 3, 30, 3),
    "z30": (30, 45, 45, 4.5, 45, 4.5), "z40": (40, 60, 60, 6, 60, 6), "z50": (50, 75, 75, 7.5, 75, 7.5),
    "z60": (60, 90, 90, 9, 90, 9), "z80": (80, 120, 120, 12, 120, 12), "z100": (100, 150, 150, 15, 150, 15),
    "z150": (150, 225, 225, 23, 225, 23), "z200": (200, 300, 300, 30, 300, 30),
}
PREDEFINED = frozenset(
    ["tool0", "wobj0", "load0", "load1", "fine", "vmax"] + [f"v{s}" for s in SPEEDS] + list(ZONES)
    + """robtarget jointtarget tooldata wobjdata speeddata zonedata loaddata confdata extjoint pose pos orient
    num bool string MoveJ MoveL MoveC MoveAbsJ SetDO WaitDI WaitTime ConfJ ConfL AccSet PathAccLim Offs RelTool
    Set Reset""".split()
)
RULES = NameRules(MAX_NAME, RESERVED | PREDEFINED, first_letter=True, fallback="p")
EXTERNAL = "[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]"


class QuaternionCodec:
    """robtarget trans (mm, 3 decimals) and rot [q1, q2, q3, q4] (9 decimals: normalised to 1e-9)."""

    decimals = (3, 3, 3, 9, 9, 9, 9)
    min_decimals = (0,) * 7

    def encode(self, positions: np.ndarray, quaternions: np.ndarray) -> np.ndarray:
        return np.column_stack([positions * 1000.0, quaternions])

    def decode(self, values: np.ndarray) -> np.ndarray:
        values = np.asarray(values, dtype=float).reshape(-1, 7)
        T = np.zeros((len(values), 4, 4))
        T[:, :3, :3] = rot.quat_to_matrix(values[:, 3:])
        T[:, :3, 3] = values[:, :3] / 1000.0
        T[:, 3, 3] = 1.0
        return T


CODEC = QuaternionCodec()
