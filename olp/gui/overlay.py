"""Screen-space overlay drawn with OpenGL: text labels at 3D points, a HUD line and the corner axis
gizmo. Text is rasterised once into textures (QPainter on a QImage) and drawn as quads; painting
with QPainter onto the GL window every frame would cost more than the whole scene."""

from __future__ import annotations

import numpy as np
from OpenGL import GL
from PySide6 import QtCore, QtGui
from pyqtgraph.opengl import shaders
from pyqtgraph.opengl.GLGraphicsItem import GLGraphicsItem

_VERTEX = """
attribute vec2 a_position;
attribute vec2 a_uv;
attribute vec4 a_color;
varying vec2 v_uv;
varying vec4 v_color;
void main() { v_uv = a_uv; v_color = a_color; gl_Position = vec4(a_position, 0.0, 1.0); }
"""
_FRAGMENT = """
#ifdef GL_ES
precision mediump float;
#endif
uniform sampler2D u_texture;
uniform float u_textured;
varying vec2 v_uv;
varying vec4 v_color;
void main() {
    gl_FragColor = u_textured > 0.5 ? texture2D(u_texture, v_uv) : v_color;
}
"""
GIZMO_PX = 30  # axis length in the corner
GIZMO_AT = (44, 44)  # from the lower left corner, px
AXES = (("X", (220, 30, 25)), ("Y", (25, 160, 45)), ("Z", (30, 75, 230)))


def _text_image(text: str, colour, backing: bool) -> QtGui.QImage:
    font = QtGui.QFont()
    font.setPointSizeF(9.0)
    metrics = QtGui.QFontMetrics(font)
    w, h = metrics.horizontalAdvance(text) + 8, metrics.height() + 2
    image = QtGui.QImage(w, h, QtGui.QImage.Format.Format_RGBA8888_Premultiplied)
    image.fill(QtCore.Qt.GlobalColor.transparent)
    painter = QtGui.QPainter(image)
    painter.setRenderHint(QtGui.QPainter.RenderHint.Antialiasing)
    painter.setRenderHint(QtGui.QPainter.RenderHint.TextAntialiasing)
    if backing:
        painter.setPen(QtCore.Qt.PenStyle.NoPen)
        painter.setBrush(QtGui.QColor(255, 255, 255, 200))  # readable on dark and light bodies
        painter.drawRoundedRect(QtCore.QRectF(0, 0, w, h), 3, 3)
    painter.setFont(font)
    painter.setPen(QtGui.QColor(*colour))
    painter.drawText(QtCore.QRectF(0, 0, w, h), QtCore.Qt.AlignmentFlag.AlignCenter, text)
    painter.end()
    return image


class Overlay(GLGraphicsItem):
    """Call `set_labels`, `set_hud`; the view calls nothing else: paint() does the rest."""

    def __init__(self) -> None:
        super().__init__()
        self.setDepthValue(1e6)  # after everything
        self._program = shaders.ShaderProgram("olp_overlay", [
            shaders.VertexShader(_VERTEX), shaders.FragmentShader(_FRAGMENT)])
        self._labels: list[tuple[np.ndarray, str, tuple]] = []
        self._hud = ""
        self._textures: dict[tuple, tuple[int, int, int]] = {}  # key -> (GL texture, width, height)
        self._stale: list[int] = []

    def set_labels(self, labels) -> None:
        """[(world point (3,), text, (r, g, b))]"""
        self._labels = [(np.asarray(p, dtype=float), text, tuple(colour)) for p, text, colour in labels]
        self.update()

    def set_hud(self, text: str) -> None:
        self._hud = text
        self.update()

    def _texture(self, text: str, colour, backing: bool = True):
        key = (text, colour, backing)
        if key not in self._textures:
            image = _text_image(text, colour, backing)
            texture = int(GL.glGenTextures(1))
            GL.glBindTexture(GL.GL_TEXTURE_2D, texture)
            GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_MIN_FILTER, GL.GL_NEAREST)
            GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_MAG_FILTER, GL.GL_NEAREST)
            GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_WRAP_S, GL.GL_CLAMP_TO_EDGE)
            GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_WRAP_T, GL.GL_CLAMP_TO_EDGE)
            pixels = np.frombuffer(image.constBits(), dtype=np.uint8, count=image.sizeInBytes())
            pixels = pixels.reshape(image.height(), image.bytesPerLine())[:, : image.width() * 4].copy()
            GL.glPixelStorei(GL.GL_UNPACK_ALIGNMENT, 4)
            GL.glTexImage2D(GL.GL_TEXTURE_2D, 0, GL.GL_RGBA, image.width(), image.height(), 0, GL.GL_RGBA,
                            GL.GL_UNSIGNED_BYTE, pixels)
            GL.glBindTexture(GL.GL_TEXTURE_2D, 0)
            self._textures[key] = (texture, image.width(), image.height())
            if len(self._textures) > 200:  # labels come and go with the selection: keep it bounded
                oldest = next(iter(self._textures))
                self._stale.append(self._textures.pop(oldest)[0])
        return self._textures[key]

    # -- drawing ---------------------------------------------------------------------------------

    def paint(self) -> None:
        view = self.view()
        w, h = max(view.width(), 1), max(view.height(), 1)
        if self._stale:
            GL.glDeleteTextures(self._stale)
            self._stale.clear()
        GL.glDisable(GL.GL_DEPTH_TEST)
        GL.glEnable(GL.GL_BLEND)
        GL.glBlendFunc(GL.GL_ONE, GL.GL_ONE_MINUS_SRC_ALPHA)  # textures are premultiplied
        GL.glBindBuffer(GL.GL_ARRAY_BUFFER, 0)
        program = self._program.program()
        GL.glUseProgram(program)
        self._locations = {name: GL.glGetAttribLocation(program, name) for name in ("a_position", "a_uv", "a_color")}
        self._textured = GL.glGetUniformLocation(program, "u_textured")
        GL.glUniform1i(GL.glGetUniformLocation(program, "u_texture"), 0)
        self._gizmo(view, w, h)
        if self._labels:
            pixels, front = view.project(np.array([p for p, _, _ in self._labels]))
            placed: list[QtCore.QRectF] = []
            for (x, y), ok, (_, text, colour) in zip(pixels, front, self._labels):
                if ok:
                    texture, tw, th = self._texture(text, colour)
                    box = QtCore.QRectF(x + 6, y - 4 - th, tw, th)
                    while any(box.intersects(other) for other in placed):  # frames close together
                        box.translate(0, th + 1)
                    placed.append(box)
                    self._quad(texture, box, w, h)
        if self._hud:
            texture, tw, th = self._texture(self._hud, (60, 66, 80), backing=False)
            self._quad(texture, QtCore.QRectF(10, 8, tw, th), w, h)
        GL.glUseProgram(0)
        GL.glEnable(GL.GL_DEPTH_TEST)

    def _attributes(self, positions, uv=None, colours=None) -> None:
        for name, data, size in (("a_position", positions, 2), ("a_uv", uv, 2), ("a_color", colours, 4)):
            loc = self._locations[name]
            if loc < 0:
                continue
            if data is None:
                GL.glDisableVertexAttribArray(loc)
                GL.glVertexAttrib4f(loc, 0.0, 0.0, 0.0, 1.0)
            else:
                GL.glEnableVertexAttribArray(loc)
                GL.glVertexAttribPointer(loc, size, GL.GL_FLOAT, False, 0, np.ascontiguousarray(data, np.float32))

    def _quad(self, texture: int, box: QtCore.QRectF, w: int, h: int) -> None:
        x0, x1 = 2 * box.left() / w - 1, 2 * box.right() / w - 1
        y0, y1 = 1 - 2 * box.bottom() / h, 1 - 2 * box.top() / h
        x0, x1 = round((x0 + 1) * w / 2) * 2 / w - 1, round((x1 + 1) * w / 2) * 2 / w - 1  # whole pixels: crisp text
        y0, y1 = round((y0 + 1) * h / 2) * 2 / h - 1, round((y1 + 1) * h / 2) * 2 / h - 1
        positions = [(x0, y0), (x1, y0), (x1, y1), (x0, y0), (x1, y1), (x0, y1)]
        uv = [(0, 1), (1, 1), (1, 0), (0, 1), (1, 0), (0, 0)]
        GL.glUniform1f(self._textured, 1.0)
        GL.glActiveTexture(GL.GL_TEXTURE0)
        GL.glBindTexture(GL.GL_TEXTURE_2D, texture)
        self._attributes(positions, uv)
        GL.glDrawArrays(GL.GL_TRIANGLES, 0, 6)
        GL.glBindTexture(GL.GL_TEXTURE_2D, 0)

    def _gizmo(self, view, w: int, h: int) -> None:
        """World axes in the lower left corner, turning with the camera."""
        rotation = np.array(view.viewMatrix().data(), dtype=float).reshape(4, 4).T[:3, :3]
        ox, oy = GIZMO_AT
        segments, colours, tips = [], [], []
        for axis, (name, colour) in enumerate(AXES):
            d = rotation[:, axis]
            tip = (ox + GIZMO_PX * d[0], oy + GIZMO_PX * d[1])
            segments += [(ox, oy), tip]
            colours += [tuple(c / 255 for c in colour) + (1.0,)] * 2
            tips.append((tip, d, name, colour))
        ndc = [(2 * x / w - 1, 2 * y / h - 1) for x, y in segments]  # y measured from the bottom
        GL.glUniform1f(self._textured, 0.0)
        GL.glLineWidth(2.0)
        self._attributes(ndc, None, colours)
        GL.glDrawArrays(GL.GL_LINES, 0, len(ndc))
        for (x, y), d, name, colour in tips:
            texture, tw, th = self._texture(name, colour, backing=False)
            cx, cy = x + 7 * np.sign(d[0]), y + 7 * np.sign(d[1])
            self._quad(texture, QtCore.QRectF(cx - tw / 2, h - cy - th / 2, tw, th), w, h)
