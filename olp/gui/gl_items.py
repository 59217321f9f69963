"""Small OpenGL building blocks for the cell view: background gradient, floor with grid, axis
triads (X red, Y green, Z blue, as robot programmers expect), and GL option sets."""

from __future__ import annotations

import numpy as np
import pyqtgraph.opengl as gl
from OpenGL import GL
from pyqtgraph.opengl import shaders

# Drawn on top of everything, blended (markers must stay visible inside parts)
OVERLAY = {GL.GL_DEPTH_TEST: False, GL.GL_BLEND: True, GL.GL_CULL_FACE: False,
           "glBlendFuncSeparate": (GL.GL_SRC_ALPHA, GL.GL_ONE_MINUS_SRC_ALPHA, GL.GL_ONE, GL.GL_ONE_MINUS_SRC_ALPHA)}
# Depth-tested and blended: lines and translucent bodies
BLENDED = {GL.GL_DEPTH_TEST: True, GL.GL_BLEND: True, GL.GL_CULL_FACE: False,
           "glBlendFuncSeparate": (GL.GL_SRC_ALPHA, GL.GL_ONE_MINUS_SRC_ALPHA, GL.GL_ONE, GL.GL_ONE_MINUS_SRC_ALPHA)}

AXIS_COLOURS = np.array([[0.86, 0.12, 0.10, 1.0], [0.10, 0.62, 0.18, 1.0], [0.12, 0.30, 0.90, 1.0]],
                        dtype=np.float32)

_BACKGROUND_VERTEX = """
attribute vec4 a_position;
attribute vec4 a_color;
varying vec4 v_color;
void main() { v_color = a_color; gl_Position = a_position; }
"""
_BACKGROUND_FRAGMENT = """
#ifdef GL_ES
precision mediump float;
#endif
varying vec4 v_color;
void main() { gl_FragColor = v_color; }
"""


class GradientBackground(gl.GLGraphicsItem.GLGraphicsItem):
    """A vertical gradient behind the scene (drawn first, without depth)."""

    def __init__(self, top=(0.80, 0.84, 0.89, 1.0), bottom=(0.97, 0.97, 0.98, 1.0)) -> None:
        super().__init__()
        self.setDepthValue(-1e6)
        self._quad = np.array([[-1, -1, 0.999], [1, -1, 0.999], [1, 1, 0.999],
                               [-1, -1, 0.999], [1, 1, 0.999], [-1, 1, 0.999]], dtype=np.float32)
        self._colours = np.array([bottom, bottom, top, bottom, top, top], dtype=np.float32)
        self._program = shaders.ShaderProgram("olp_background", [
            shaders.VertexShader(_BACKGROUND_VERTEX), shaders.FragmentShader(_BACKGROUND_FRAGMENT)])

    def paint(self) -> None:
        GL.glDisable(GL.GL_DEPTH_TEST)
        GL.glDepthMask(GL.GL_FALSE)
        GL.glDisable(GL.GL_BLEND)
        program = self._program.program()
        GL.glBindBuffer(GL.GL_ARRAY_BUFFER, 0)
        GL.glUseProgram(program)
        pos = GL.glGetAttribLocation(program, "a_position")
        col = GL.glGetAttribLocation(program, "a_color")
        GL.glEnableVertexAttribArray(pos)
        GL.glVertexAttribPointer(pos, 3, GL.GL_FLOAT, False, 0, self._quad)
        GL.glEnableVertexAttribArray(col)
        GL.glVertexAttribPointer(col, 4, GL.GL_FLOAT, False, 0, self._colours)
        GL.glDrawArrays(GL.GL_TRIANGLES, 0, 6)
        GL.glDisableVertexAttribArray(pos)
        GL.glDisableVertexAttribArray(col)
        GL.glUseProgram(0)
        GL.glDepthMask(GL.GL_TRUE)


def floor_grid(half: float, minor: float = 0.1, major: float = 1.0):
    """Line segments (pos, colours) of a floor grid of +-half m: light minor and darker major lines."""
    n = int(round(half / minor))
    values = np.arange(-n, n + 1) * minor
    segments, colours = [], []
    for v in values:
        is_major = abs(v / major - round(v / major)) < 1e-6
        colour = (0.45, 0.48, 0.52, 0.55) if is_major else (0.55, 0.58, 0.62, 0.22)
        segments += [(v, -half, 0.0), (v, half, 0.0), (-half, v, 0.0), (half, v, 0.0)]
        colours += [colour] * 4
    return np.array(segments, dtype=np.float32), np.array(colours, dtype=np.float32)


def floor_item(half: float) -> gl.GLMeshItem:
    """A matte floor plate just below z = 0 so the grid lines lie on it."""
    verts = np.array([[-half, -half, -0.0005], [half, -half, -0.0005], [half, half, -0.0005],
                      [-half, half, -0.0005]], dtype=np.float32)
    faces = np.array([[0, 1, 2], [0, 2, 3]])
    item = gl.GLMeshItem(vertexes=verts, faces=faces, color=(0.90, 0.91, 0.92, 0.55), smooth=False,
                         computeNormals=False, glOptions=BLENDED)
    item.setDepthValue(-10)
    return item


def triad_segments(matrices: np.ndarray, length: float):
    """Three axis segments per frame (N, 4, 4) -> (pos (6N, 3), colours (6N, 4)) for mode='lines'."""
    matrices = np.asarray(matrices, dtype=float).reshape(-1, 4, 4)
    origins = matrices[:, :3, 3]
    pos = np.empty((len(matrices), 3, 2, 3), dtype=np.float32)
    for axis in range(3):
        pos[:, axis, 0] = origins
        pos[:, axis, 1] = origins + matrices[:, :3, axis] * length
    colours = np.repeat(np.repeat(AXIS_COLOURS[None, :, None, :], 2, axis=2), len(matrices), axis=0)
    return pos.reshape(-1, 3), colours.reshape(-1, 4)


def triad_item(length: float, width: float = 2.0, options=BLENDED) -> gl.GLLinePlotItem:
    pos, colours = triad_segments(np.eye(4)[None], length)
    return gl.GLLinePlotItem(pos=pos, color=colours, mode="lines", width=width, antialias=False,
                             glOptions=options)
