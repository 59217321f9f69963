"""`olp check` and `olp export` plan the same cycle: the same cycle time, and the export writes
every target, slot by slot (a CIRC's auxiliary and end point, each point of a SPLINE), on the joint
solution and configuration the checked trajectory took there (`Trajectory.solution`).

Every demo program under cells/ is covered: the flat ones as `olp export` plans them
(`olp.cli.export._plan`), the structured ones (pick_palletise, CONVLOOP, weld_subroutines) per
declared scenario, each scenario's executed path planned as the structured export plans it."""

from __future__ import annotations

import numpy as np
import pytest

from olp.cell import load_cell
from olp.cli.export import _plan
from olp.motion.blending import wants_blend
from olp.motion.cycle import plan_cycle
from olp.motion.external import resolver_at
from olp.motion.resolve import TargetResolver
from olp.post import export_program, registry
from olp.post.api import ExportOptions
from olp.program import load_program
from olp.program.instructions import targets_of
from olp.robot.library import load_robot
from olp.sim.checks import check_program
from tests.cell.test_demo_programs import CELLS, PROGRAMS

FLAT = [demo for demo in PROGRAMS if not load_program(CELLS / demo[0] / "programs" / f"{demo[1]}.xml").is_structured]
STRUCTURED = [demo for demo in PROGRAMS if demo not in FLAT]
JOINTS = 1e-6  # rad
POSITION = 1e-6  # m


def _demo(cell_name, program_name):
    cell = load_cell(CELLS / cell_name)
    program = load_program(CELLS / cell_name / "programs" / f"{program_name}.xml", cell)
    return cell, program, load_robot(cell.robot(program.robot).model)


@pytest.mark.parametrize("cell_name, program_name", FLAT)
def test_check_and_export_see_the_same_cycle(cell_name, program_name):
    cell, program, robot = _demo(cell_name, program_name)
    trajectory = _plan(program, cell, quiet=True)  # what `olp export` plans
    report = check_program(cell, program)
    assert report.cycle_time == pytest.approx(trajectory.duration, abs=1e-9)
    result = export_program(program, cell, _post(robot), ExportOptions(verify=False), trajectory=trajectory)
    assert result.solution is not None
    _same_targets(robot, cell, program, trajectory, result.solution, f"{cell_name}/{program_name}")
    # a move that stops exactly stops on its target's joints
    for index, taken in trajectory.target_joints.items():
        if not wants_blend(program.instructions[index]):
            stop = trajectory.sample(trajectory.segment(index).end)[0]
            assert np.max(np.abs(stop - taken)) < JOINTS, f"{program_name} instruction {index + 1}"


@pytest.mark.parametrize("cell_name, program_name", STRUCTURED)
def test_a_structured_export_writes_each_scenario_as_planned(cell_name, program_name):
    cell, program, robot = _demo(cell_name, program_name)
    result = export_program(program, cell, _post(robot), ExportOptions(verify=False))
    solved = result.solution
    assert len(solved.runs) == len(program.scenarios) >= 1
    for run, solution in zip(solved.runs, solved.solutions):
        trajectory = plan_cycle(run.program, cell, robot)[0]
        _same_targets(robot, cell, run.program, trajectory, solution,
                      f"{cell_name}/{program_name} [scenario {run.scenario}]")


def _same_targets(robot, cell, program, trajectory, solution, where: str) -> None:
    """Every target slot written on the planner's joints there (where the planner's TCP has the
    target's pose) or at least on its configuration code with the TCP through the target's position
    (a CIRC's auxiliary point: the path passes it with the path's orientation, not the point's)."""
    placement = cell.robot(program.robot)
    fixed = TargetResolver.from_cell(robot, program, cell, placement)
    checked = 0
    for index, ins in enumerate(program.instructions):
        refs = targets_of(ins)
        for slot, ref in enumerate(refs):
            written = solution.at(index, slot).joints_sim
            label = f"{where} instruction {index + 1} target {slot + 1}"
            if (index, slot) not in trajectory.solutions:
                # (every planner records every slot now; this stays for a last target in target_joints only)
                assert placement.external_mechanisms, f"{label}: no solution recorded"
                if slot == len(refs) - 1:
                    taken = trajectory.target_joints[index]
                    assert np.max(np.abs(written - taken)) < JOINTS, label
                    checked += 1
                continue
            planned = trajectory.solution(index, slot)
            assert planned.code == robot.branch(planned.joints).code, label
            assert robot.branch(written).code == planned.code, \
                f"{label}: export writes {robot.branch(written)}, the check took {planned.branch}"
            ext = solution.at(index, slot).ext  # where the export has the axes at this point (a coordinated
            # move's auxiliary or inner point: where the path passes it), else at the move's end
            resolver = fixed if not placement.external_mechanisms else resolver_at(  # where the axes stand
                cell, placement, robot, _ext_at(trajectory, index) if ext is None else ext, program.points)
            tool = resolver.tool(ins.tool)
            target = resolver.resolve(ref, tool).tcp
            tcp = robot.fk_matrix(planned.joints) @ tool
            assert np.linalg.norm(tcp[:3, 3] - target[:3, 3]) < POSITION, f"{label}: the path misses the point"
            if np.allclose(tcp[:3, :3], target[:3, :3], atol=1e-9):
                assert np.max(np.abs(written - planned.joints)) < JOINTS, \
                    f"{label}: export solves {np.degrees(written)}, the check took {np.degrees(planned.joints)} (deg)"
            checked += 1
    assert checked, where


def _ext_at(trajectory, index: int) -> np.ndarray:
    """The external axes at the end of move `index` (a zero-length first move has no samples of its own)."""
    if index in trajectory.target_ext:
        return np.asarray(trajectory.target_ext[index])
    sample = min(int(np.searchsorted(trajectory.t, trajectory.segment(index).end)), len(trajectory.t) - 1)
    return trajectory.ext[sample]


def _post(robot) -> str:
    return registry.for_language(robot.controller.language)
