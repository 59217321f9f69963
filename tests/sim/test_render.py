"""Pictures of each demo cell, written to tests/_artifacts/ to be looked at."""

from __future__ import annotations

import numpy as np
import pytest

from olp.sim.checks import check_path, plan_head
from olp.sim.render import render_cell
from tests.sim.conftest import DEMOS, demo, planned

SIZE = (960, 600)


@pytest.mark.parametrize("name", sorted(DEMOS))
def test_render_each_demo_cell(name, artifacts):
    from olp.errors import OlpError

    try:
        cell, program, path = planned(name)
        title = f"{name}: {program.name}"
    except OlpError as err:  # not plannable to the end (yet): what plans
        cell, program = demo(name)
        program, path, _ = plan_head(program, cell, err.instruction)
        title = f"{name}: {program.name}, instructions 1-{err.instruction} (the next does not plan)"
    issues = check_path(cell, program, path).issues
    picture = render_cell(cell, program, path, size=SIZE, issues=issues, title=title)
    picture.save(artifacts / f"render_{name}.png")
    pixels = np.asarray(picture)
    assert pixels.shape == (SIZE[1], SIZE[0], 3)
    # the floor is light grey, the title white: much of the picture must be something else
    coloured = np.abs(pixels.astype(int) - pixels.mean(axis=2, keepdims=True)).max(axis=2) > 25
    dark = pixels.max(axis=2) < 120
    assert (coloured | dark).mean() > 0.05
