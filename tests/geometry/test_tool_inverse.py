"""tool_inverse inverts a kept (read-only) tool matrix once and gives np.linalg.inv's numbers; a
writable matrix is inverted anew each time (it may change)."""

from __future__ import annotations

import numpy as np

from olp.geometry import Pose, flange_of, tool_inverse


def test_a_kept_tool_is_inverted_once_with_the_same_numbers():
    tool = Pose.from_xyz_rpy(0.01, 0.02, 0.15, 0.1, -0.2, 0.3).matrix
    tool.flags.writeable = False
    first = tool_inverse(tool)
    assert first is tool_inverse(tool) and not first.flags.writeable
    assert np.array_equal(first, np.linalg.inv(tool))
    tcp = Pose.from_xyz_rpy(0.5, 0.1, 0.4, 3.0, 0.1, 0.2).matrix
    assert np.array_equal(flange_of(tcp, tool), tcp @ np.linalg.inv(tool))


def test_a_writable_tool_is_inverted_each_time():
    tool = Pose.from_xyz_rpy(0.0, 0.0, 0.1, 0.0, 0.0, 0.0).matrix
    before = tool_inverse(tool)
    tool[2, 3] = 0.2
    assert tool_inverse(tool) is not before
    assert np.array_equal(tool_inverse(tool), np.linalg.inv(tool))
