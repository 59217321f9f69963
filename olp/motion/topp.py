"""toppra's time-optimal parametrisation s(t) of a chain's joint path, rest to rest.

The constraints (a speed bound on x = s'^2 and acceleration rows, normalised by their limits) and
the stage-wise passes of toppra's TOPPRA.compute_parameterization(0, 0) on its seidel solver;
`Parametrisation` is the answer, s(t) with constant s'' between grid points. `olp.motion.timing`
builds the limits and checks the answer between grid points.

The whole solve is compiled too (`olp/motion/_toppkernel.c`, issue 15): the path's derivatives at
the grid points from the spline's coefficients, the constraint rows, the stage-wise LPs of toppra's
seidel solver and both passes in one call, with the same numbers. `kernel` is that extension
module, or None where it is not built, does not import, or the environment sets OLP_PURE_PYTHON=1;
then toppra runs (it stays the reference: tests/motion/test_topp_kernel.py holds the two equal).
`parametrise` reads `kernel` at each call, so a test can switch it off.
"""

from __future__ import annotations

import functools
import logging
import math

import numpy as np
from scipy.interpolate import PPoly

from olp.motion.chainpath import ChainPath
from olp.motion.errors import SpeedNotReachable
from olp.native import load

logging.getLogger("toppra").setLevel(logging.ERROR)


kernel = load("olp.motion._toppkernel")
# what kernel.rest_to_rest returns
DONE, NOT_CONTROLLABLE, GAVE_UP, BAD_GRID, NOT_TAKEN = range(5)


class GeometricPath:
    """A joint path for toppra (its AbstractGeometricPath protocol) from a scipy spline."""

    def __init__(self, spline: PPoly, length: float) -> None:
        self.spline, self.length = spline, length

    def __call__(self, s, order: int = 0):
        return self.spline(s, order)

    @property
    def dof(self) -> int:
        return self.spline.c.shape[2]

    @property
    def path_interval(self):
        return np.array([0.0, self.length])

    @property
    def waypoints(self):
        return None


def constraints(path, grid, limits, robot):
    """toppra constraint objects for the speed bound on s'^2 and the acceleration rows."""
    speed_bound, accelerations = _constraint_classes()
    return [speed_bound(limits), accelerations(path, limits)]


@functools.cache
def _constraint_classes():
    """The two constraint classes (made once: toppra is imported on first use)."""
    from toppra.constraint import DiscretizationType, LinearConstraint

    class SpeedBound(LinearConstraint):
        def __init__(self, limits):
            super().__init__()
            self.limits = limits

        def compute_constraint_params(self, path_, gridpoints):
            bound = np.column_stack([np.zeros(len(gridpoints)), self.limits["x_max"]])
            return None, None, None, None, None, None, bound

    class Accelerations(LinearConstraint):
        """|a u + b x| <= a_max per joint and for the TCP, at each grid point and (interpolation
        discretisation) at the next one reached with x + 2 delta u. The rows are divided by their
        limits so F and g are the same at every grid point ("identical"): toppra's seidel wrapper
        then sets up all grid points in one matrix product instead of a Python loop over them."""

        def __init__(self, path, limits):
            super().__init__()
            self.set_discretization_type(DiscretizationType.Interpolation)
            self.identical = True
            self.path, self.limits = path, limits

        def compute_constraint_params(self, path_, gridpoints):
            path, limits = self.path, self.limits
            scale = 1.0 / limits["a_max"]
            a = np.column_stack([path(gridpoints, 1), limits["p_rate"]]) * scale
            b = np.column_stack([path(gridpoints, 2), limits["p_rate_d"]]) * scale
            m = a.shape[1]
            step = 2.0 * np.diff(gridpoints)[:, None]
            a_next = np.vstack([a[1:] + step * b[1:], a[-1:]])  # the last point has no next one
            b_next = np.vstack([b[1:], b[-1:]])
            a2, b2 = np.hstack([a, a_next]), np.hstack([b, b_next])
            eye = np.eye(2 * m)
            return a2, b2, np.zeros_like(a2), np.vstack([eye, -eye]), np.ones(4 * m), None, None

    return SpeedBound, Accelerations


def parametrise(path: ChainPath, grid, limits, robot) -> Parametrisation:
    grid = np.array(grid, dtype=float)
    status, solved = _compiled(path, grid, limits)
    if status == DONE and math.isfinite(solved[2, -1]):  # (else numpy's warnings of a standstill)
        return Parametrisation(grid, solved[0], solved[1, :-1], solved[2])
    sd = toppra_rest_to_rest(path, grid, limits, robot) if status == NOT_TAKEN else _solution(status, solved)
    if sd is None or np.any(~np.isfinite(sd)):
        raise SpeedNotReachable("no motion along the path keeps within the robot's limits",
                                hint="the path probably runs too close to a singularity")
    return Parametrisation(grid, sd)


def _check_grid(path: ChainPath, grid: np.ndarray) -> None:
    if grid[0] != 0.0 or grid[-1] != path.length or np.any(np.diff(grid) <= 0.0):
        raise ValueError("toppra's grid must rise strictly over the whole path")


def toppra_rest_to_rest(path: ChainPath, grid: np.ndarray, limits, robot) -> np.ndarray | None:
    """`rest_to_rest` on toppra's seidel solver wrapper for the path (the reference)."""
    from toppra.solverwrapper.cy_seidel_solverwrapper import seidelWrapper

    # the seidel solver wrapper alone: toppra's TOPPRA class around it probes every optional
    # solver package on construction and keeps per-stage records; `rest_to_rest` runs its
    # compute_parameterization(0, 0) on the wrapper directly
    _check_grid(path, grid)
    geometric = GeometricPath(path.spline, path.length)
    solver = seidelWrapper(constraints(geometric, grid, limits, robot), geometric, grid, solve_lp1d=True)
    return rest_to_rest(solver)


def compiled_rest_to_rest(path: ChainPath, grid: np.ndarray, limits):
    """`toppra_rest_to_rest` in one call of the compiled kernel: the grid velocities s', None where
    the path is not controllable, NaNs from where the forward pass gives up; NotImplemented where
    there is no kernel or it does not take the arrays (then toppra runs)."""
    status, solved = _compiled(path, grid, limits)
    return NotImplemented if status == NOT_TAKEN else _solution(status, solved)


def _compiled(path: ChainPath, grid: np.ndarray, limits) -> tuple[int, np.ndarray | None]:
    """The kernel's status and its rows: s' at the grid points, then (when done) Parametrisation's
    u (all but the last entry) and times."""
    k = kernel
    spline = path.spline
    if k is None or not isinstance(spline.extrapolate, bool):  # (not 'periodic')
        return NOT_TAKEN, None
    solved = np.empty((3, len(grid)))
    status = k.rest_to_rest(spline.c, spline.x, spline.extrapolate, grid, path.length, limits["x_max"],
                            limits["a_max"], limits["p_rate"], limits["p_rate_d"], solved)
    if status == BAD_GRID:
        _check_grid(path, grid)  # (raises)
        return NOT_TAKEN, None
    return status, solved


def _solution(status: int, solved: np.ndarray):
    return None if status == NOT_CONTROLLABLE else solved[0]


def rest_to_rest(solver) -> np.ndarray | None:
    """The grid velocities s' of toppra's TOPPRA.compute_parameterization(0, 0) with the seidel
    solver: the same stage-wise solves with the same arguments, in the same order, so the same
    numbers, without the per-stage bookkeeping of toppra's Python loop (argument checks, logging
    tests, arrays of each stage's results we do not use), and without the solves whose answer is
    known (a set's lower end where the next one reaches rest: 0, which toppra gets up to rounding).
    None where toppra returns None (the path is not controllable); NaNs where its forward pass
    gives up."""
    from toppra.constants import MAX_TRIES, SMALL, TINY

    n = solver.get_no_stages()
    deltas = [float(d) for d in solver.get_deltas()]
    solve = solver.solve_stagewise_optim
    nan = math.nan
    upper = np.zeros(solver.get_no_vars())
    upper[0], upper[1] = 1e-9, -1.0
    lower = -upper
    # the controllable sets K[i] = (lo[i], hi[i]), backwards from rest at the end. Every constraint
    # here holds at rest (x = s'^2 = 0 and u = s'' = 0: the rows have no constant part and the speed
    # bound starts at 0), so where the next set reaches down to rest this one does too: lo[i] = 0
    # without the solve (whose answer there is 0 up to rounding, below 4e-15)
    lo, hi = [0.0] * (n + 1), [0.0] * (n + 1)
    solver.setup_solver()
    for i in range(n - 1, -1, -1):
        x_hi = solve(i, None, upper, nan, nan, lo[i + 1], hi[i + 1])[1]
        x_lo = 0.0 if lo[i + 1] == 0.0 else solve(i, None, lower, nan, nan, lo[i + 1], hi[i + 1])[1]
        if x_lo < 0:
            x_lo = 0.0
        if math.isnan(x_lo) or math.isnan(x_hi):
            return None  # (toppra leaves its solver open here too)
        lo[i], hi[i] = float(x_lo), float(x_hi)
    solver.close_solver()
    if SMALL < lo[0] or hi[0] + SMALL < 0.0:  # rest at the start is not controllable
        return None
    xs = [0.0] * (n + 1)
    forward = np.zeros(solver.get_no_vars())
    forward[1] = -1.0
    tries, i = 0, 0
    solver.setup_solver()
    while i < n:
        forward[0] = -2 * deltas[i]
        u = solve(i, None, forward, xs[i], xs[i], lo[i + 1], hi[i + 1])[0]
        if math.isnan(u):  # barely infeasible by rounding: toppra's remedy, a little slower here
            if tries < MAX_TRIES:
                xs[i] = max(xs[i] - TINY, 0.999 * xs[i])
                tries += 1
            else:
                xs[i + 1:] = [nan] * (n - i)
                break
        else:
            tries = 0
            x_next = xs[i] + 2 * deltas[i] * float(u)
            x_next = max(x_next - TINY, 0.9999 * x_next)
            xs[i + 1] = min(hi[i + 1], max(lo[i + 1], x_next))
            i += 1
    solver.close_solver()
    return np.sqrt(np.array(xs))


class Parametrisation:
    """s(t) with constant s'' between grid points, from the grid velocities (toppra's output). The
    compiled kernel computes u and times with the solve (numpy's operations, the same numbers) and
    evaluates s(t), s'(s) and t(s); numpy does where there is no kernel."""

    def __init__(self, grid: np.ndarray, sd: np.ndarray, u: np.ndarray | None = None,
                 times: np.ndarray | None = None) -> None:
        self.grid, self.sd = grid, sd
        if u is None or times is None:
            ds = np.diff(grid)
            u = (sd[1:] ** 2 - sd[:-1] ** 2) / (2.0 * ds)
            times = np.concatenate([[0.0], np.cumsum(2.0 * ds / (sd[:-1] + sd[1:]))])
        self.u, self.times = u, times
        self.scale = 1.0

    @property
    def duration(self) -> float:
        return float(self.times[-1] * self.scale)

    def slow_down(self, factor: float) -> None:
        self.scale *= max(1.0, factor)

    def _compiled(self, what: int, points, rows: int):
        """The kernel's evaluation at the points (rows of results shaped like them), or None."""
        k = kernel
        if k is None:
            return None
        points = np.asarray(points, dtype=float)
        out = np.empty((rows, points.size))
        if not k.evaluate(what, self.grid, self.sd, self.u, self.times, self.scale, self.scale**2,
                          np.ascontiguousarray(points), out):  # (any shape: its values in order)
            return None
        if points.ndim == 1:
            return tuple(out)
        if points.ndim == 0:
            return tuple(row[0] for row in out)
        return tuple(row.reshape(points.shape) for row in out)

    def at(self, t):
        compiled = self._compiled(0, t, 3)
        if compiled is not None:
            return compiled
        tau = np.asarray(t, dtype=float) / self.scale
        i = np.clip(np.searchsorted(self.times, tau, side="right") - 1, 0, len(self.u) - 1)
        dt = tau - self.times[i]
        s = self.grid[i] + self.sd[i] * dt + 0.5 * self.u[i] * dt * dt
        sd = self.sd[i] + self.u[i] * dt
        return np.minimum(s, self.grid[-1]), np.maximum(sd, 0.0) / self.scale, self.u[i] / self.scale**2

    def rates_at(self, s) -> tuple[np.ndarray, np.ndarray]:
        """s' and s'' at path positions s (s'^2 is linear in s between grid points)."""
        compiled = self._compiled(1, s, 2)
        if compiled is not None:
            return compiled
        s = np.asarray(s, dtype=float)
        i = np.clip(np.searchsorted(self.grid, s, side="right") - 1, 0, len(self.u) - 1)
        x = np.maximum(self.sd[i] ** 2 + 2.0 * self.u[i] * (s - self.grid[i]), 0.0)
        return np.sqrt(x) / self.scale, self.u[i] / self.scale**2

    def time_at(self, s) -> np.ndarray:
        compiled = self._compiled(2, s, 1)
        if compiled is not None:
            return compiled[0]
        s = np.asarray(s, dtype=float)
        i = np.clip(np.searchsorted(self.grid, s, side="right") - 1, 0, len(self.u) - 1)
        ds = s - self.grid[i]
        v0, u = self.sd[i], self.u[i]
        disc = np.sqrt(np.maximum(v0 * v0 + 2.0 * u * ds, 0.0))
        with np.errstate(divide="ignore", invalid="ignore"):
            dt = np.where(np.abs(u) > 1e-12, (disc - v0) / u, ds / np.maximum(v0, 1e-300))
        return (self.times[i] + np.where(ds > 0, dt, 0.0)) * self.scale
