"""Which code does a sweep's state steps: the compiled kernel (`olp/sim/_sweepkernel.c`, built by
setup.py) or the Python code of `olp.sim.sweep` and `olp.sim.boxes`, which stays the reference.

`kernel` is the extension module, or None when it is not built, does not import, or the environment
sets OLP_PURE_PYTHON=1; then the sweep runs its Python code, with the same answers
(tests/sim/test_sweep_native.py holds the two to each other). The sweep reads `kernel` at each
phase, so a test can switch it off (monkeypatch `kernel` to None).
"""

from __future__ import annotations

from olp.native import load


kernel = load("olp.sim._sweepkernel")
