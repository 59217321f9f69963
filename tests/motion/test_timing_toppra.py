"""olp's rest-to-rest parametrisation on toppra's seidel solver (olp.motion.topp.rest_to_rest)
gives toppra's own TOPPRA.compute_parameterization(0, 0) numbers, to the bit, on the chains of a
small blended program."""

from __future__ import annotations

import numpy as np

import olp.motion.timing as timing
import olp.motion.topp as topp
from olp.motion import plan_instructions
from olp.program import Circ, Lin

from .conftest import nominal, offset_target


def _toppra_own(path, grid, limits, robot):
    from toppra.algorithm import TOPPRA
    from toppra.algorithm.algorithm import ParameterizationAlgorithm
    from toppra.solverwrapper.cy_seidel_solverwrapper import seidelWrapper

    class Toppra(TOPPRA):
        def __init__(self, constraints, geometric, gridpoints):  # seidel, without probing other solvers
            ParameterizationAlgorithm.__init__(self, constraints, geometric, gridpoints=gridpoints)
            self.solver_wrapper = seidelWrapper(self.constraints, self.path, self.gridpoints, solve_lp1d=True)

    geometric = topp.GeometricPath(path.spline, path.length)
    algo = Toppra(topp.constraints(geometric, grid, limits, robot), geometric, np.array(grid, dtype=float))
    return algo, algo.compute_parameterization(0.0, 0.0)[1]


def test_rest_to_rest_is_toppras_own_parametrisation(kr6, monkeypatch):
    compared = []
    ours = topp.parametrise

    def both(path, grid, limits, robot):
        algo, theirs = _toppra_own(path, grid, limits, robot)
        mine = topp.rest_to_rest(algo.solver_wrapper)
        compared.append(theirs is not None and mine is not None and np.array_equal(theirs, mine))
        return ours(path, grid, limits, robot)

    monkeypatch.setattr(timing, "parametrise", both)
    q = nominal("kuka_kr6_r900_sixx")
    moves = [Lin(offset_target(kr6, q, dx=0.1), speed=0.3, zone=0.02),
             Circ(offset_target(kr6, q, dx=0.15, dy=0.05), offset_target(kr6, q, dx=0.1, dy=0.1),
                  speed=0.2, zone=0.01),
             Lin(offset_target(kr6, q, dy=0.1, dz=-0.05), speed=0.5)]
    plan_instructions(kr6, moves, start=q)
    assert compared and all(compared)
