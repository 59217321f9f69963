from __future__ import annotations

import pytest

OPW_ROBOTS = ["kuka_kr6_r900_sixx", "kuka_kr16_2", "abb_irb120", "abb_irb2600"]
ALL_ROBOTS = OPW_ROBOTS + ["ur5e"]


@pytest.fixture(params=OPW_ROBOTS)
def opw_robot(request):
    from olp.robot.library import load_robot

    return load_robot(request.param)
