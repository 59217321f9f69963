"""Which IK code runs: the compiled kernel (`olp/robot/_ikkernel.c`, built by setup.py) or the Python
code, which stays the reference.

`kernel` is the extension module, or None when it is not built, does not import, or the environment
sets OLP_PURE_PYTHON=1; then ik_opw, ik_ur and Robot.ik run their Python code, with the same
answers (tests/robot/test_native.py holds the two to each other). The callers read `kernel` at
each call, so a test can switch it off (monkeypatch `kernel` to None).
"""

from __future__ import annotations

from olp.native import load


kernel = load("olp.robot._ikkernel")
