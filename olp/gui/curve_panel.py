"""Curve teaching in the GUI: pick edges of a part in the 3D view, set the torch angles and the
path options, see the path and the tool frames live, and create the program statements.

    panel = CurvePanel(window.holder, window.view)
    window.add_dock("curves", "Curves", panel)

With "Pick edges" on, the edge under the mouse is highlighted; a click picks it, Shift+click
extends the path along tangent-continuous edges (and joins edges that meet the path). Dragging
still turns the view. All geometry comes from olp.teach; "Create statements" runs
olp.session.curves (`teach_curve`) in a worker thread, from the joints the window's plan took
before the insertion point when that plan is of the program as it is (`simulation`: the
window's SimulationDriver), and inserts the result after the selected line as one undo step.
Points the robot cannot take are listed, and nothing is inserted unless asked.
"""

from __future__ import annotations

import math

import numpy as np
import pyqtgraph.opengl as gl
from PySide6 import QtCore, QtWidgets
from PySide6.QtCore import Qt, Signal

from olp.gui.gl_items import OVERLAY, triad_segments
from olp.gui.style import spin_box as _spin
from olp.gui.worker import Task

PICK_RADIUS_PX = 10
CLICK_SLOP_PX = 4
HOVER_RGBA = (1.0, 0.92, 0.0, 1.0)
EXTEND_RGBA = (1.0, 0.92, 0.0, 0.45)
PATH_RGBA = (0.85, 0.05, 0.55, 1.0)
SEAM_RGBA = (0.05, 0.75, 0.95, 1.0)
TRAVEL_RGBA = (0.45, 0.48, 0.55, 0.9)
TRIAD_LENGTH = 0.022  # m
PREVIEW_DELAY_MS = 60




def _combo(items: list[tuple[str, str]], tip: str = "") -> QtWidgets.QComboBox:
    box = QtWidgets.QComboBox()
    for text, data in items:
        box.addItem(text, data)
    box.setToolTip(tip)
    return box


class CurvePanel(QtWidgets.QWidget):
    path_changed = Signal()
    statements_created = Signal(int, int)  # first inserted line, number of lines

    def __init__(self, source, view, parent=None, simulation=None) -> None:
        super().__init__(parent)
        self.holder = source if hasattr(source, "replaced") else None
        self._fixed_doc = None if self.holder is not None else source
        self.view = view
        self.simulation = simulation  # its `result` (services.PlanResult): the plan teaching starts from
        self._bodies: dict = {}  # name -> olp.teach.picking.PickableBody
        self.body: str | None = None
        self.vertex_path: list[int] = []
        self.curve = None
        self.plan = None
        self.taught = None  # the last result of Create statements, waiting if it has problems
        self._task: Task | None = None
        self._press: QtCore.QPointF | None = None
        self.hovered: tuple[str, int] | None = None
        self._preview_timer = QtCore.QTimer(self)
        self._preview_timer.setSingleShot(True)
        self._preview_timer.setInterval(PREVIEW_DELAY_MS)
        self._preview_timer.timeout.connect(self.refresh_preview)
        self._build()
        self._make_items()
        view.installEventFilter(self)
        if self.holder is not None:
            self.holder.replaced.connect(lambda _doc: self._document_replaced())
        self._fill_bodies()

    # -- building -----------------------------------------------------------------------------

    def _build(self) -> None:
        self.pick_button = QtWidgets.QPushButton("Pick edges")
        self.pick_button.setCheckable(True)
        self.pick_button.setToolTip("Hover an edge in the 3D view; click picks it, Shift+click extends the path "
                                    "along tangent-continuous edges")
        self.pick_button.toggled.connect(self._pick_mode_changed)
        self.reverse_button = QtWidgets.QPushButton("Reverse")
        self.reverse_button.setToolTip("Travel the path the other way")
        self.reverse_button.clicked.connect(self.reverse)
        self.clear_button = QtWidgets.QPushButton("Clear")
        self.clear_button.clicked.connect(lambda: self.clear())
        self.body_filter = _combo([("All bodies", None)], "Which bodies' edges can be picked (the others "
                                                         "neither highlight nor hide edges)")
        self.body_filter.currentIndexChanged.connect(lambda _i: self.set_hover(None))
        self.path_label = QtWidgets.QLabel("No path picked.")
        self.path_label.setWordWrap(True)
        self.path_label.setStyleSheet("color: #384050;")
        top = QtWidgets.QHBoxLayout()
        top.addWidget(self.pick_button, 1)
        top.addWidget(self.reverse_button)
        top.addWidget(self.clear_button)
        on = QtWidgets.QHBoxLayout()
        on.addWidget(QtWidgets.QLabel("Pick on"))
        on.addWidget(self.body_filter, 1)

        self.reference = _combo([("Bisector of both faces", "bisector"), ("Left face", "left"),
                                 ("Right face", "right")],
                                "Tool Z against the averaged normal (fillet seams: the bisector) or one face's")
        self.lead = _spin(0.0, -60, 60, " deg", tip="Travel angle: positive pushes (tool leans forward), negative drags")
        self.tilt = _spin(0.0, -60, 60, " deg", tip="Work angle about the travel direction: positive leans the torch "
                                                    "towards the left face")
        self.spin = _spin(0.0, -180, 180, " deg", step=5.0, tip="Turn about tool Z (the reachability check adds "
                                                                "more if the wrist needs it)")
        self.offset = _spin(0.0, -50, 50, " mm", 2, 0.1, "Stand-off along the surface normal")
        self.heading = _combo([("Auto", "auto"), ("Along the path", "path"), ("Held fixed", "fixed")],
                              "Tool X along the travel, or kept to the start's (no winding round a loop)")
        tool_box, tool_form = self._group("Torch")
        for label, widget in (("Tool Z", self.reference), ("Lead / lag", self.lead), ("Tilt (work)", self.tilt),
                              ("Turn about Z", self.spin), ("Offset", self.offset), ("Tool X", self.heading)):
            tool_form.addRow(label, widget)

        self.motion = _combo([("Auto: LIN, CIRC, SPLINE", "auto"), ("LIN only", "lin"), ("SPLINE", "spline")],
                             "Which moves follow the curve")
        self.use_circ = QtWidgets.QCheckBox("CIRC for arcs")
        self.use_circ.setChecked(True)
        self.use_spline = QtWidgets.QCheckBox("SPLINE for free curves")
        self.use_spline.setChecked(True)
        self.tolerance = _spin(0.05, 0.001, 5.0, " mm", 3, 0.01, "Largest distance of the path from the edge")
        self.angular = _spin(5.0, 0.5, 45.0, " deg", 1, 0.5, "Largest turn of the tool between two points")
        self.corner_angle = _spin(30.0, 5.0, 170.0, " deg", tip="The path turns more than this: a corner")
        self.corner_mode = _combo([("Blend orientation", "blend"), ("Turn in place", "reorient")])
        self.corner_blend = _spin(5.0, 0.0, 100.0, " mm", 1, 1.0, "Orientation blend either side of a corner")
        self.trim_start = _spin(0.0, 0.0, 1000.0, " mm", 1, 1.0, "Start this far into the path")
        self.trim_end = _spin(0.0, 0.0, 1000.0, " mm", 1, 1.0, "Stop this far before its end")
        path_box, path_form = self._group("Path")
        for label, widget in (("Moves", self.motion), ("", self.use_circ), ("", self.use_spline),
                              ("Tolerance", self.tolerance), ("Angular tol.", self.angular),
                              ("Corner above", self.corner_angle), ("At corners", self.corner_mode),
                              ("Corner blend", self.corner_blend), ("Trim start", self.trim_start),
                              ("Trim end", self.trim_end)):
            path_form.addRow(label, widget)

        self.speed = _spin(10.0, 0.1, 2000.0, " mm/s", 1, 1.0, "Speed along the curve")
        self.zone = _spin(1.0, 0.0, 50.0, " mm", 1, 0.5, "Blending between moves that continue smoothly (0: stop)")
        self.approach = _spin(50.0, 0.0, 500.0, " mm", 1, 5.0, "Approach and retract distance (Auto direction: "
                                                                  "shorter if the robot needs it)")
        self.approach_direction = _combo([("Auto", "auto"), ("Back along tool Z", "tool"), ("Straight up", "up"),
                                          ("Along the surface normal", "normal")],
                                         "Where the approach and retract points lie; Auto tries these in turn, then "
                                         "shorter distances, until the robot takes the whole path")
        self.approach_speed = _spin(100.0, 1.0, 2000.0, " mm/s", 1, 10.0, "Speed of the LIN onto and off the curve")
        self.approach_motion = _combo([("PTP", "PTP"), ("LIN", "LIN")], "How the robot gets to the approach point")
        move_box, move_form = self._group("Moves")
        for label, widget in (("Speed", self.speed), ("Zone", self.zone), ("Approach / retract", self.approach),
                              ("Direction", self.approach_direction), ("Approach speed", self.approach_speed),
                              ("Approach by", self.approach_motion)):
            move_form.addRow(label, widget)

        for widget in (self.lead, self.tilt, self.spin, self.offset, self.tolerance, self.angular,
                       self.corner_angle, self.corner_blend, self.trim_start, self.trim_end, self.speed,
                       self.zone, self.approach, self.approach_speed):
            widget.valueChanged.connect(self._schedule_preview)
        for widget in (self.reference, self.heading, self.motion, self.corner_mode, self.approach_motion,
                       self.approach_direction):
            widget.currentIndexChanged.connect(self._schedule_preview)
        for widget in (self.use_circ, self.use_spline):
            widget.toggled.connect(self._schedule_preview)

        self.create_button = QtWidgets.QPushButton("Create statements")
        self.create_button.setToolTip("Check every point for reach and insert the moves after the selected line")
        self.create_button.clicked.connect(self.create_statements)
        self.insert_anyway = QtWidgets.QPushButton("Insert anyway")
        self.insert_anyway.setVisible(False)
        self.insert_anyway.clicked.connect(self.insert_pending)
        self.summary = QtWidgets.QLabel("")
        self.summary.setWordWrap(True)
        self.issues = QtWidgets.QListWidget()
        self.issues.setWordWrap(True)
        self.issues.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        self.issues.setVisible(False)
        self.issues.setMaximumHeight(120)
        buttons = QtWidgets.QHBoxLayout()
        buttons.addWidget(self.create_button, 1)
        buttons.addWidget(self.insert_anyway)

        page = QtWidgets.QWidget()
        layout = QtWidgets.QVBoxLayout(page)
        layout.setContentsMargins(8, 0, 8, 4)
        layout.setSpacing(6)
        for box in (tool_box, path_box, move_box):
            layout.addWidget(box)
        layout.addStretch(1)
        scroll = QtWidgets.QScrollArea()
        scroll.setWidgetResizable(True)
        scroll.setFrameShape(QtWidgets.QFrame.Shape.NoFrame)
        scroll.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        scroll.setWidget(page)
        head = QtWidgets.QVBoxLayout()
        head.setContentsMargins(8, 6, 8, 2)
        head.addLayout(top)
        head.addLayout(on)
        head.addWidget(self.path_label)
        foot = QtWidgets.QVBoxLayout()
        foot.setContentsMargins(8, 4, 8, 8)
        foot.addLayout(buttons)
        foot.addWidget(self.summary)
        foot.addWidget(self.issues)
        outer = QtWidgets.QVBoxLayout(self)
        outer.setContentsMargins(0, 0, 0, 0)
        outer.setSpacing(0)
        outer.addLayout(head)
        outer.addWidget(scroll, 1)
        outer.addLayout(foot)
        self.setMinimumWidth(290)
        self._update_buttons()

    @staticmethod
    def _group(title: str):
        box = QtWidgets.QGroupBox(title)
        form = QtWidgets.QFormLayout(box)
        form.setLabelAlignment(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
        form.setFieldGrowthPolicy(QtWidgets.QFormLayout.FieldGrowthPolicy.AllNonFixedFieldsGrow)
        form.setContentsMargins(8, 10, 8, 6)
        form.setVerticalSpacing(4)
        return box, form

    def _make_items(self) -> None:
        def line(mode: str, width: float, colour=None):
            item = gl.GLLinePlotItem(mode=mode, width=width, antialias=False, glOptions=OVERLAY,
                                     **({} if colour is None else {"color": colour}))
            item.setDepthValue(60)
            item.setVisible(False)
            self.view.addItem(item)
            return item

        self.path_item = line("line_strip", 7.0, PATH_RGBA)
        self.preview_item = line("line_strip", 2.5)
        self.triads_item = line("lines", 2.0)
        self.extend_item = line("line_strip", 4.0, EXTEND_RGBA)
        self.hover_item = line("lines", 6.0, HOVER_RGBA)
        for depth, item in enumerate((self.path_item, self.preview_item, self.triads_item, self.extend_item,
                                      self.hover_item)):
            item.setDepthValue(60 + depth)
        self.items = [self.hover_item, self.extend_item, self.path_item, self.preview_item, self.triads_item]

    # -- the document -------------------------------------------------------------------------

    @property
    def doc(self):
        return self.holder.doc if self.holder is not None else self._fixed_doc

    def _document_replaced(self) -> None:
        self.clear(forget_bodies=True)
        self._fill_bodies()

    def _fill_bodies(self) -> None:
        self.body_filter.blockSignals(True)
        self.body_filter.clear()
        self.body_filter.addItem("All bodies", None)
        for name in ([] if self.doc is None else [p.name for p in self.doc.cell.parts]):
            self.body_filter.addItem(name, name)
        self.body_filter.blockSignals(False)

    def pick_on(self, name: str | None) -> None:
        """Restrict picking to one body (None: all)."""
        index = self.body_filter.findData(name)
        if index < 0:
            raise ValueError(f"no body {name!r} in the cell")
        self.body_filter.setCurrentIndex(index)

    def body_edges(self, name: str):
        """The body's edges, placed where the view shows its frame (a positioner where its axes are)."""
        from olp.teach.picking import PickableBody

        if name not in self._bodies:
            self._bodies[name] = PickableBody(self.doc.cell, name)
        body = self._bodies[name]
        shown = self.view.frame_positions().get(body.frame) if hasattr(self.view, "frame_positions") else None
        if shown is not None:
            body.place(shown)
        return body

    def pickable_bodies(self) -> list[str]:
        doc = self.doc
        if doc is None:
            return []
        chosen = self.body_filter.currentData()
        return [chosen] if chosen is not None else [p.name for p in doc.cell.parts]

    # -- picking --------------------------------------------------------------------------------

    def _pick_mode_changed(self, on: bool) -> None:
        if not on:
            self.set_hover(None)
        self.path_label.setText(self._path_text())

    def eventFilter(self, obj, event) -> bool:
        if obj is not self.view or not self.pick_button.isChecked() or self.doc is None:
            return False
        kind = event.type()
        if kind == QtCore.QEvent.Type.MouseMove and not event.buttons():
            self.set_hover(self.edge_at(event.position().x(), event.position().y()))
        elif kind == QtCore.QEvent.Type.MouseButtonPress and event.button() == Qt.MouseButton.LeftButton:
            self._press = event.position()
        elif kind == QtCore.QEvent.Type.MouseButtonRelease and event.button() == Qt.MouseButton.LeftButton:
            press, self._press = self._press, None
            if press is not None and (event.position() - press).manhattanLength() <= CLICK_SLOP_PX:
                hit = self.edge_at(event.position().x(), event.position().y())
                if hit is not None:
                    shift = bool(event.modifiers() & Qt.KeyboardModifier.ShiftModifier)
                    self.pick(hit[0], hit[1], extend=shift)
                    return True  # the click was ours: no target marker behind it gets selected
        return False

    def ray(self, x: float, y: float) -> tuple[np.ndarray, np.ndarray]:
        """World origin and unit direction of the ray through widget pixel (x, y)."""
        return self.view.ray(x, y)

    def edge_at(self, x: float, y: float) -> tuple[str, int] | None:
        """(body, edge index) of the visible edge under pixel (x, y), if one is near enough."""
        from olp.teach.picking import pick_segment, pixel_distances, ray_hit

        names = self.pickable_bodies()
        if not names:
            return None
        origin, direction = self.ray(x, y)
        bodies = [self.body_edges(n) for n in names]
        hit = min(ray_hit(origin, direction, b.triangles) for b in bodies)
        best, best_px = None, math.inf
        for body in bodies:
            if not len(body.world):
                continue
            a, front_a = self.view.project(body.world[:, 0])
            b, front_b = self.view.project(body.world[:, 1])
            k = pick_segment((x, y), a, b, front_a & front_b, body.world[:, 0], body.world[:, 1], origin,
                             direction, hit, PICK_RADIUS_PX)
            if k is not None:
                px = float(pixel_distances((x, y), a[k:k + 1], b[k:k + 1])[0][0])
                if px < best_px:
                    best, best_px = (body.name, k), px
        return best

    def set_hover(self, hit: tuple[str, int] | None) -> None:
        if hit == self.hovered:
            return
        self.hovered = hit
        if hit is None:
            self.hover_item.setVisible(False)
            self.extend_item.setVisible(False)
        elif hit[0] == self.body and self._in_path(*(int(v) for v in self.body_edges(hit[0]).edges.edges[hit[1]])):
            self.hover_item.setVisible(False)  # the path is drawn already
            self.extend_item.setVisible(False)
        else:
            body = self.body_edges(hit[0])
            self.hover_item.setData(pos=body.world[hit[1]].astype(np.float32))
            self.hover_item.setVisible(True)
            chain = body.edges.extend(hit[1])  # what Shift+click would add
            self.extend_item.setData(pos=body.world_points(chain).astype(np.float32))
            self.extend_item.setVisible(len(chain) > 2)
        self.path_label.setText(self._path_text())
        self.view.update()

    def pick(self, body_name: str, edge: int, extend: bool = False) -> None:
        """Pick one edge; with `extend`, grow along tangent-continuous edges and join the path."""
        body = self.body_edges(body_name)
        edges = body.edges
        a, b = (int(v) for v in edges.edges[edge])
        if not extend or body_name != self.body or not self.vertex_path:
            path = edges.extend(edge) if extend else [a, b]
        elif self._in_path(a, b):
            path = edges.extend_path(self.vertex_path)
        else:
            path = self._joined(self.vertex_path, edges.extend(edge)) or edges.extend(edge)
        self.set_path(body_name, path)

    def _in_path(self, a: int, b: int) -> bool:
        p = self.vertex_path
        return any({p[i], p[i + 1]} == {a, b} for i in range(len(p) - 1))

    @staticmethod
    def _joined(path: list[int], other: list[int]) -> list[int] | None:
        if path[0] == path[-1] or other[0] == other[-1]:
            return None
        for x, y in ((path, other), (path, other[::-1]), (other, path), (other[::-1], path)):
            if x[-1] == y[0]:
                return list(x) + list(y[1:])
        return None

    def set_path(self, body_name: str, vertex_path: list[int]) -> None:
        body = self.body_edges(body_name)
        self.body, self.vertex_path = body_name, list(vertex_path)
        self.curve = body.edges.curve(self.vertex_path)
        self.path_item.setData(pos=body.world_points(self.vertex_path).astype(np.float32))
        self.path_item.setVisible(True)
        self._forget_result()
        hovered, self.hovered = self.hovered, None
        self.set_hover(hovered)  # an edge of the path is not highlighted as hovered
        self.path_label.setText(self._path_text())
        self.refresh_preview()
        self.path_changed.emit()

    def reverse(self) -> None:
        if self.vertex_path:
            self.set_path(self.body, self.vertex_path[::-1])

    def clear(self, forget_bodies: bool = False) -> None:
        self.body, self.vertex_path, self.curve, self.plan = None, [], None, None
        self.hovered = None
        if forget_bodies:
            self._bodies.clear()
        for item in self.items:
            item.setVisible(False)
        self._forget_result()
        self.summary.setText("")
        self.path_label.setText(self._path_text())
        self._update_buttons()
        self.view.update()

    def _path_text(self) -> str:
        if self.curve is None:
            text = "No path picked."
            if self.pick_button.isChecked():
                text += " Click an edge in the 3D view; Shift+click extends it."
        else:
            shape = "closed loop" if self.curve.closed else "open path"
            count = len(self.curve.points) - 1
            text = (f"<b>{self.body}</b>: {count} edge{'s' if count != 1 else ''}, "
                    f"{1000 * self.curve.length:.1f} mm, {shape}")
        if self.hovered is not None and self.pick_button.isChecked():
            body = self.body_edges(self.hovered[0])
            seg = body.world[self.hovered[1]]
            text += (f"<br><span style='color:#b06000'>under the mouse: {self.hovered[0]}, "
                     f"{body.edges.kinds[self.hovered[1]]} edge {1000 * np.linalg.norm(seg[1] - seg[0]):.1f} mm</span>")
        return text

    # -- settings and preview ------------------------------------------------------------------

    def settings(self):
        """The panel's values as olp.teach settings (SI units)."""
        from olp.teach import FitSettings, PathSettings, TeachSettings, ToolSettings

        approach = self.approach.value() / 1000.0
        tool = ToolSettings(
            reference=self.reference.currentData(), lead=math.radians(self.lead.value()),
            tilt=math.radians(self.tilt.value()), spin=math.radians(self.spin.value()),
            offset=self.offset.value() / 1000.0, approach=approach, retract=approach,
            corner_angle=math.radians(self.corner_angle.value()), corner_mode=self.corner_mode.currentData(),
            corner_blend=self.corner_blend.value() / 1000.0, heading=self.heading.currentData(),
            approach_direction=self.approach_direction.currentData())
        fit = FitSettings(tolerance=self.tolerance.value() / 1000.0, angular=math.radians(self.angular.value()),
                          motion=self.motion.currentData(), circles=self.use_circ.isChecked(),
                          splines=self.use_spline.isChecked())
        zone = self.zone.value() / 1000.0
        path = PathSettings(tool=tool, fit=fit, speed=self.speed.value() / 1000.0,
                            approach_speed=self.approach_speed.value() / 1000.0,
                            approach_motion=self.approach_motion.currentData(), zone=zone if zone > 0 else None,
                            trim_start=self.trim_start.value() / 1000.0, trim_end=self.trim_end.value() / 1000.0)
        return TeachSettings(path=path)

    def _schedule_preview(self, *_) -> None:
        self._forget_result()
        self._preview_timer.start()

    def refresh_preview(self) -> None:
        """Plan the path (geometry only, no robot) and draw it with the tool frames."""
        from olp.teach import plan_seam

        self._preview_timer.stop()
        if self.curve is None:
            self._update_buttons()
            return
        try:
            self.plan = plan_seam(self.curve, self.settings().path)
        except ValueError as err:  # e.g. trimmed to nothing
            self.plan = None
            self.preview_item.setVisible(False)
            self.triads_item.setVisible(False)
            self.summary.setText(f"<span style='color:#a01c10'>{err}</span>")
            self._update_buttons()
            return
        to_world = self.body_edges(self.body).to_world
        self._draw(to_world @ self.plan.poses)
        counts = ", ".join(f"{n} {kind}" for kind, n in self.plan.counts().items())
        seam = sum(1 for r in self.plan.roles if r == "seam")
        self.summary.setText(f"Preview: {seam} points on the curve, {counts}")
        self._update_buttons()

    def _draw(self, world_poses: np.ndarray) -> None:
        from olp.teach.seam import path_samples

        samples = path_samples(self.plan)
        matrices = self.body_edges(self.body).to_world @ samples.matrices
        roles = [self.plan.moves[int(k)].role for k in samples.move]
        colours = np.array([SEAM_RGBA if r == "seam" else TRAVEL_RGBA for r in roles], dtype=np.float32)
        self.preview_item.setData(pos=matrices[:, :3, 3].astype(np.float32), color=colours)
        self.preview_item.setVisible(True)
        pos, col = triad_segments(world_poses, TRIAD_LENGTH)
        self.triads_item.setData(pos=pos, color=col)
        self.triads_item.setVisible(True)
        self.view.update()

    # -- statements ----------------------------------------------------------------------------

    def insert_index(self) -> int:
        doc = self.doc
        selected = self.holder.selected if self.holder is not None else None
        return len(doc.program.instructions) if selected is None else selected + 1

    def create_statements(self) -> None:
        """Check the path against the robot in a worker thread; insert it if every point is fine."""
        from olp.session import curves, snapshot

        doc = self.doc
        if doc is None or self.curve is None or self._task is not None:
            return
        frozen = snapshot(doc)
        index = self.insert_index()
        self._forget_result()
        self.summary.setText("Checking reach…")
        planned = curves.plan_for(frozen, getattr(self.simulation, "result", None))
        self._task = Task(curves.teach, frozen, self.curve, self.body_edges(self.body).frame, self.settings(), index,
                          planned)
        self._task.finished.connect(lambda result: self._taught(result, frozen.version, index))
        self._task.failed.connect(self._failed)
        self._update_buttons()
        self._task.start()

    @property
    def busy(self) -> bool:
        return self._task is not None

    def _taught(self, taught, version: int, index: int) -> None:
        self._task = None
        self.taught = (taught, version, index)
        self._draw(self.body_edges(self.body).to_world @ taught.poses)  # on the part as the view shows it
        if taught.ok:
            self.insert_pending()
            return
        self.summary.setText(f"<span style='color:#a01c10'>{taught.summary()}</span> — nothing inserted<br>"
                             f"<span style='color:#384050'>Best found: {taught.choices()}</span>")
        self.issues.clear()
        for issue in taught.issues:
            item = QtWidgets.QListWidgetItem(issue.message)
            item.setToolTip(issue.message)
            self.issues.addItem(item)
        self.issues.setVisible(True)
        self.insert_anyway.setVisible(True)
        self._update_buttons()

    def _failed(self, message: str) -> None:
        self._task = None
        self.summary.setText(f"<span style='color:#a01c10'>Curve teaching failed: "
                             f"{message.splitlines()[0]}</span>")
        self._update_buttons()

    def insert_pending(self) -> None:
        """Insert the last checked result (after a change of the program, check again first)."""
        from olp.teach import taught_edit

        if self.taught is None or self.doc is None:
            return
        taught, version, index = self.taught
        doc = self.doc
        if doc.version != version:
            self.taught = None
            self.create_statements()
            return
        edit = taught_edit(doc.program, taught, index)
        doc.apply(edit)
        first = edit.index
        self.taught = None
        self.issues.setVisible(False)
        self.insert_anyway.setVisible(False)
        self.summary.setText(f"Inserted at line {first + 1}: {taught.summary()}<br>"
                             f"<span style='color:#384050'>Chosen: {taught.choices()}</span>")
        if self.holder is not None:
            self.holder.select(first)
        self._update_buttons()
        self.statements_created.emit(first, len(taught.instructions))

    def _forget_result(self) -> None:
        self.taught = None
        self.issues.setVisible(False)
        self.insert_anyway.setVisible(False)

    def _update_buttons(self) -> None:
        ready = self.doc is not None and self.plan is not None and self._task is None
        self.create_button.setEnabled(ready)
        self.reverse_button.setEnabled(bool(self.vertex_path))
