"""The compiled kernels (issue 15): IK (olp/robot/_ikkernel.c), toppra's rest-to-rest solve
(olp/motion/_toppkernel.c) and the collision sweep's state step (olp/sim/_sweepkernel.c); everything
else is in pyproject.toml.

setuptools reads [tool.setuptools] ext-modules only from 74.1 on; the pinned 69.5 needs this file.
Optional: where no C compiler is found the build goes on without them and olp runs its Python code.
Flags: portable (no -march=native, the wheel runs on other CPUs), no -ffast-math, and
-ffp-contract=off so that no multiply-add is fused: the kernels' numbers are the Python code's.
"""

from setuptools import Extension, setup

FLAGS = ["-O2", "-ffp-contract=off", "-fno-math-errno", "-std=c99"]

setup(ext_modules=[
    Extension("olp.robot._ikkernel", sources=["olp/robot/_ikkernel.c"], optional=True, extra_compile_args=FLAGS),
    Extension("olp.motion._toppkernel", sources=["olp/motion/_toppkernel.c"], optional=True,
              extra_compile_args=FLAGS),
    Extension("olp.sim._sweepkernel", sources=["olp/sim/_sweepkernel.c"], optional=True, extra_compile_args=FLAGS),
])
