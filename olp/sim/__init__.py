"""Simulation and checks in PyBullet (DIRECT mode, one client per world)."""
