"""The lead-through panel (issue 9): hand-guiding mode and its directions, whether guiding is
possible now (T1, enabling switch) and why not, recording a guided path or single points, and
turning them into program moves.

Everything it does goes through `olp.controller.LeadThrough` (the admittance), `olp.teach`
(PathRecorder, simplification, path_edit / marks_edit applied to the document: one undo step)
and `olp.controller.drag` (the mouse spring, key pushes); the 3D side is `guiding.TcpDrag`.
Keys, while the panel has the focus: hold Shift = enabling switch; ← → = −X / +X, ↓ ↑ = −Y / +Y,
PgDn PgUp = −Z / +Z in the chosen frame (turns about those axes in the rotation mode).
"""

from __future__ import annotations

import math

import numpy as np
import shiboken6
from PySide6 import QtCore, QtWidgets
from PySide6.QtCore import Qt, Signal

from olp.controller import LeadThrough, conventions
from olp.controller.drag import key_wrench
from olp.controller.leadthrough import DEFAULT_FLOATING_STIFFNESS
from olp.controller.teach import path_speed
from olp.gui.pendant.controls import no_focus
from olp.gui.pendant.guiding import TcpDrag
from olp.gui.style import spin_box as _spin
from olp.teach.recording import PathRecorder, marks_edit, path_edit, path_polyline

AXES = (("X", (1.0, 0.0, 0.0)), ("Y", (0.0, 1.0, 0.0)), ("Z", (0.0, 0.0, 1.0)))
KEYS = {Qt.Key.Key_Right: (0, +1), Qt.Key.Key_Left: (0, -1), Qt.Key.Key_Up: (1, +1), Qt.Key.Key_Down: (1, -1),
        Qt.Key.Key_PageUp: (2, +1), Qt.Key.Key_PageDown: (2, -1)}
STOP_CODES = ("refused", "limit", "singularity", "collision", "speed")
REFRESH_MS = 100
STYLE = """
QPushButton#recordButton:checked { background: #c0392b; color: white; font-weight: bold; border: 1px solid #8e2a1f;
                                   border-radius: 3px; padding: 3px; }
QPushButton#makeProgram { font-weight: bold; }
QLabel#keyHint { color: #6b737d; font-size: 8pt; }
QListWidget#guideReadout { font-family: "DejaVu Sans Mono"; }
"""
DRAG_TIP = ("Drag TCP: press the left mouse button on the TCP triad in the 3D view (the cursor turns into a "
            "hand) and pull; a spring from the mouse to the TCP pushes the robot. Release: the arm stays. "
            "Elsewhere the mouse turns the view as usual. Needs T1 and the enabling switch (hold Shift with "
            "the pendant or this panel focused).")




class LeadThroughPanel(QtWidgets.QWidget):
    inserted = Signal(int, int)  # first new line, number of lines

    def __init__(self, controller, view, insert_index=None, parent=None) -> None:
        super().__init__(parent)
        self.controller = controller
        self.lt = LeadThrough(controller)
        self.recorder = PathRecorder(controller)
        self.path = None  # the recording simplified (olp.teach.recording.Simplified)
        self.drag = TcpDrag(view, self.lt, self)
        self._insert_index = insert_index or (lambda: None)
        self._keys: set[tuple[int, int]] = set()
        self._made: tuple[range | None, int | None] = (None, None)  # the lines inserted, at document version
        self._listed = None  # (path, number of marks) the readout shows
        self.setObjectName("leadThroughPanel")
        self.setStyleSheet(STYLE)
        self.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self.setToolTip(DRAG_TIP)
        self._build()
        self._timer = QtCore.QTimer(self)
        self._timer.setSingleShot(True)
        self._timer.timeout.connect(self.refresh)
        controller.changed.connect(self._on_changed)
        self.drag.grabbed.connect(lambda _on: self.refresh())
        self._apply_mode()
        self.refresh()

    # -- layout ---------------------------------------------------------------------------------

    def _build(self) -> None:
        c = self.controller
        self.state = QtWidgets.QLabel()
        self.state.setObjectName("guideState")
        self.state.setTextFormat(Qt.TextFormat.RichText)
        self.state.setWordWrap(True)
        self.stop_reason = QtWidgets.QLabel()
        self.stop_reason.setWordWrap(True)
        self.mode = no_focus(QtWidgets.QComboBox())
        for key, text in conventions.leadthrough_modes(c.vendor):  # FANUC: its hand-guidance names
            self.mode.addItem(text, key)
        self.mode.setToolTip("Which directions the robot yields in; the others are held where guiding began")
        self.frame = no_focus(QtWidgets.QComboBox())
        for key, text in (("world", "World"), ("robot", "Robot base"), ("base", f"Base ({c.base})"),
                          ("tool", "Tool")):
            self.frame.addItem(text, key)
        self.frame.setToolTip("The frame of the axis, the plane normal, the floating springs and the keys")
        self.axis = no_focus(QtWidgets.QComboBox())
        for text, vector in AXES:
            self.axis.addItem(text, vector)
        self.axis.setToolTip("Single axis: the direction it moves along; Plane: the plane's normal")
        self.axis_label = QtWidgets.QLabel("Axis")
        self.stiffness = [_spin(v / 1000.0, 0.0, 20.0, " N/mm", 2, 0.1) for v in DEFAULT_FLOATING_STIFFNESS[:3]]
        self.stiffness += [_spin(v * math.pi / 180.0, 0.0, 10.0, " N·m/°", 2, 0.05)
                           for v in DEFAULT_FLOATING_STIFFNESS[3:]]
        for box, name in zip(self.stiffness, ("X", "Y", "Z", "A (about X)", "B (about Y)", "C (about Z)")):
            box.setToolTip(f"Floating: spring back to where guiding began, {name}; 0 = floats freely")
        self.drag_on = no_focus(QtWidgets.QCheckBox("Drag TCP in 3D view"))
        self.drag_on.setChecked(True)
        self.drag_on.setToolTip(DRAG_TIP)
        self.drag_on.toggled.connect(self._set_drag)
        for combo in (self.mode, self.frame, self.axis):
            combo.currentIndexChanged.connect(self._apply_mode)
        for box in self.stiffness:
            box.valueChanged.connect(self._apply_mode)

        guide_box = QtWidgets.QGroupBox("Hand guiding")
        form = QtWidgets.QFormLayout(guide_box)
        form.setContentsMargins(8, 6, 8, 6)
        form.setVerticalSpacing(4)
        form.addRow(self.state)
        form.addRow(self.stop_reason)
        form.addRow("Mode", self.mode)
        row = QtWidgets.QHBoxLayout()
        row.addWidget(self.frame, 1)
        row.addWidget(self.axis_label)
        row.addWidget(self.axis)
        form.addRow("Frame", row)
        stiff = QtWidgets.QGridLayout()
        stiff.setHorizontalSpacing(4)
        stiff.setVerticalSpacing(2)
        for k, (box, name) in enumerate(zip(self.stiffness, "XYZABC")):
            stiff.addWidget(QtWidgets.QLabel(name), k // 3, 2 * (k % 3))
            stiff.addWidget(box, k // 3, 2 * (k % 3) + 1)
        self.stiffness_label = QtWidgets.QLabel("Floating\nstiffness")
        form.addRow(self.stiffness_label, stiff)
        form.addRow(self.drag_on)

        self.record = no_focus(QtWidgets.QPushButton("● Record"))
        self.record.setCheckable(True)
        self.record.setObjectName("recordButton")
        self.record.setToolTip("Start / stop recording the guided TCP path (sampled at "
                               f"{self.recorder.rate:.0f} Hz)")
        self.record.toggled.connect(self._record)
        self.teach = no_focus(QtWidgets.QPushButton("Teach point"))
        self.teach.setToolTip("Point-by-point: keep the pose now; with no path recorded, Make program "
                              "turns the taught points into LIN moves")
        self.teach.clicked.connect(self._teach)
        self.clear = no_focus(QtWidgets.QPushButton("Clear"))
        self.clear.setToolTip("Forget the recorded path and the taught points")
        self.clear.clicked.connect(self._clear)
        self.tolerance = _spin(0.5, 0.05, 20.0, " mm", 2, 0.1,
                               "Position tolerance: how far the moves may leave the recorded path")
        self.angular = _spin(2.0, 0.1, 45.0, " °", 1, 0.5,
                             "Orientation tolerance: how far the tool axis may turn away from the recording")
        self.speed = _spin(path_speed(c.program) * 1000.0, 1.0, 2000.0, " mm/s", 0, 10.0,
                           "Path speed of the new LIN / CIRC / SPLINE moves")
        for box in (self.tolerance, self.angular):
            box.valueChanged.connect(self._simplify)
        self.make = no_focus(QtWidgets.QPushButton("Make program"))
        self.make.setObjectName("makeProgram")
        self.make.setToolTip("Simplify the recording into LIN / CIRC / SPLINE moves within the tolerances and "
                             "insert them after the pendant's selected line (else at the end): one undo step")
        self.make.clicked.connect(self.make_program)
        rec_box = QtWidgets.QGroupBox("Recording")
        rec = QtWidgets.QFormLayout(rec_box)
        rec.setContentsMargins(8, 6, 8, 6)
        rec.setVerticalSpacing(4)
        buttons = QtWidgets.QHBoxLayout()
        for button in (self.record, self.teach, self.clear):
            buttons.addWidget(button)
        rec.addRow(buttons)
        rec.addRow("Position tolerance", self.tolerance)
        rec.addRow("Orientation tolerance", self.angular)
        rec.addRow("Speed", self.speed)
        rec.addRow(self.make)

        self.readout = no_focus(QtWidgets.QListWidget())
        self.readout.setObjectName("guideReadout")
        self.summary = QtWidgets.QLabel()
        self.summary.setWordWrap(True)
        out_box = QtWidgets.QGroupBox("Recorded (TCP in world, mm)")
        out = QtWidgets.QVBoxLayout(out_box)
        out.setContentsMargins(8, 6, 8, 6)
        out.addWidget(self.summary)
        out.addWidget(self.readout, 1)

        hint = QtWidgets.QLabel("Keys (panel focused): hold Shift = enabling switch · ← → = −X/+X · ↓ ↑ = −Y/+Y · "
                                "PgDn PgUp = −Z/+Z in the frame chosen · drag the TCP triad in the 3D view")
        hint.setObjectName("keyHint")
        columns = QtWidgets.QHBoxLayout()
        columns.addWidget(guide_box, 5)
        columns.addWidget(rec_box, 4)
        columns.addWidget(out_box, 5)
        layout = QtWidgets.QVBoxLayout(self)
        layout.setContentsMargins(6, 4, 6, 4)
        layout.setSpacing(3)
        layout.addLayout(columns, 1)
        layout.addWidget(hint)

    # -- settings ---------------------------------------------------------------------------------

    def _apply_mode(self, *_) -> None:
        mode = self.mode.currentData()
        vector = self.axis.currentData()
        self.lt.set_mode(mode, axis=vector, normal=vector, frame=self.frame.currentData())
        k = [b.value() for b in self.stiffness]
        self.lt.set_stiffness([v * 1000.0 for v in k[:3]] + [v * 180.0 / math.pi for v in k[3:]])
        self.axis_label.setText("Normal" if mode == "plane" else "Axis")
        self.axis.setEnabled(mode in ("axis", "plane"))
        self.axis_label.setEnabled(mode in ("axis", "plane"))
        for box in self.stiffness:
            box.setEnabled(mode == "floating")
        self.drag.spring.rotate = mode == "rotation"
        self._push_keys()

    def set_mode(self, mode: str, axis: str = "X", frame: str = "world") -> None:
        """Choose mode, axis (or plane normal) and frame as the combo boxes do."""
        self.frame.setCurrentIndex(self.frame.findData(frame))
        self.axis.setCurrentIndex(self.axis.findText(axis))
        self.mode.setCurrentIndex(self.mode.findData(mode))
        self._apply_mode()

    def _set_drag(self, on: bool) -> None:
        if not on and self.drag.holding:
            self.drag.let_go()
        self.drag.enabled = on

    # -- recording ----------------------------------------------------------------------------------

    def _record(self, on: bool) -> None:
        if on:
            self.path = None
            self.recorder.start()
        else:
            self.recorder.stop()
            self._simplify()
        self.record.setText("■ Stop recording" if on else "● Record")
        self.refresh()

    def _teach(self) -> None:
        self.recorder.mark()
        self.refresh()

    def _clear(self) -> None:
        if self.record.isChecked():
            self.record.setChecked(False)
        self.recorder.samples, self.recorder.marks, self.path = [], [], None
        self.refresh()

    def _simplify(self, *_) -> None:
        if self.recorder.recording or len(self.recorder.samples) < 2:
            self.path = None
        else:
            self.path = self.recorder.simplify(self.tolerance.value() / 1000.0, math.radians(self.angular.value()))
        self.refresh()

    def make_program(self) -> range | None:
        """Insert the simplified recording (or, with none, the taught points) into the document."""
        if self.record.isChecked():
            self.record.setChecked(False)
        doc, c = self.controller.document, self.controller
        index = self._insert_index()
        options = dict(speed=self.speed.value(), frame=c.base)
        if self.path is not None and self.path.moves:
            self.path.names.clear()
            edit = path_edit(doc.program, self.path, index, cell=doc.cell, robot=doc.robot, **options)
        elif self.recorder.marks:
            edit = marks_edit(doc.program, self.recorder, index, **options)
        else:
            self.summary.setText("<span style='color:#a01c10'>Nothing to make a program of: press Record and "
                                 "guide the robot, or Teach point</span>")
            return None
        doc.apply(edit)
        lines = edit.lines
        self._made = (lines, doc.version)
        self.refresh()  # before `inserted`: its receivers may look at the readout
        self.inserted.emit(lines.start, len(lines))
        return lines

    # -- keys ------------------------------------------------------------------------------------

    def event(self, event) -> bool:
        # the window's arrow-key shortcuts (step motion) must not take the guiding keys
        if event.type() == QtCore.QEvent.Type.ShortcutOverride and (event.key() in KEYS or
                                                                   event.key() == Qt.Key.Key_Shift):
            event.accept()
            return True
        return super().event(event)

    def keyPressEvent(self, event) -> None:
        if event.isAutoRepeat():
            return
        if event.key() == Qt.Key.Key_Shift:
            self.controller.set_enabling("middle")
        elif event.key() in KEYS:
            self._keys.add(KEYS[event.key()])
            self._push_keys()
        else:
            super().keyPressEvent(event)

    def keyReleaseEvent(self, event) -> None:
        if event.isAutoRepeat():
            return
        if event.key() == Qt.Key.Key_Shift:
            self.controller.set_enabling("released")
        elif event.key() in KEYS:
            self._keys.discard(KEYS[event.key()])
            self._push_keys()
        else:
            super().keyReleaseEvent(event)

    def _push_keys(self) -> None:
        if self.drag.holding:
            return
        if not self._keys:
            self.lt.release()
            return
        self.lt.push(*key_wrench(self._keys, self.lt.frame_rotation(), self.lt.mode == "rotation"))

    def focusOutEvent(self, event) -> None:
        self._keys.clear()
        self.lt.release()
        if self.controller.safety.enabling.value == "middle":
            self.controller.set_enabling("released")
        super().focusOutEvent(event)

    # -- refresh ---------------------------------------------------------------------------------

    def _on_changed(self, topics) -> None:
        if not shiboken6.isValid(self._timer):  # the panel was destroyed without shutdown()
            self.controller.changed.disconnect(self._on_changed)
            return
        if not self._timer.isActive():
            self._timer.start(0 if topics & {"state", "messages"} else REFRESH_MS)

    def refresh(self) -> None:
        c, lt = self.controller, self.lt
        why = lt.refusal()
        mode = c.safety.mode.value
        if why is None:
            held = " — <b>holding the TCP</b>" if self.drag.holding else ""
            self.state.setText(f"<span style='color:#1f7a38;font-weight:bold'>● Guiding possible</span>: "
                               f"{mode}, enabling switch held{held}")
        else:
            self.state.setText(f"<span style='color:#b0261c;font-weight:bold'>○ Guiding refused</span>: {why}")
        stop = next((m for m in c.messages if m.code in STOP_CODES), None)
        self.stop_reason.setText("" if stop is None else f"<span style='color:#8a5a00'>Controller: {stop.text}</span>")
        self.stop_reason.setVisible(stop is not None)
        self._refresh_recording()

    def _refresh_recording(self) -> None:
        rec = self.recorder
        samples = rec.samples
        points = np.array([s.position for s in samples]) if samples else np.zeros((0, 3))
        length = float(np.linalg.norm(np.diff(points, axis=0), axis=1).sum()) if len(points) > 1 else 0.0
        duration = samples[-1].time - samples[0].time if len(samples) > 1 else 0.0
        state = "<b style='color:#c0392b'>recording</b> · " if rec.recording else ""
        text = (f"{state}{len(samples)} samples, {duration:.1f} s, path {length * 1000:.0f} mm · "
                f"{len(rec.marks)} taught point{'s' * (len(rec.marks) != 1)}")
        fitted = ends = None
        self._fill_readout()
        if self.path is not None and self.path.moves:
            text += (f"<br>→ {len(self.path.moves)} moves, max deviation {self.path.deviation * 1000:.2f} mm, "
                     f"{math.degrees(self.path.angular_deviation):.1f}° (tolerance {self.tolerance.value():.2f} mm, "
                     f"{self.angular.value():.1f}°)")
            kept = np.array([s.position for s in self.path.samples])
            fitted = path_polyline(kept, self.path.moves)
            ends = kept[[0] + [m.targets[-1] for m in self.path.moves]]
        made, version = self._made
        if made is not None and len(made) and version == self.controller.document.version:
            text += f"<br>Inserted as lines {made.start + 1}–{made.stop} (Undo takes them out in one step)"
        self.summary.setText(text)
        self.record.blockSignals(True)
        self.record.setChecked(rec.recording)
        self.record.blockSignals(False)
        self.make.setEnabled(rec.recording or bool((self.path and self.path.moves) or rec.marks))
        marks = np.array([m.position for m in rec.marks]) if rec.marks else None
        self.drag.show_path(points if len(points) > 1 else None, fitted, marks, ends)

    def _fill_readout(self) -> None:
        """The moves (or taught points), rebuilt only when they change: the list keeps its scroll."""
        listed = self._listed
        if listed is not None and listed[0] is self.path and listed[1] == len(self.recorder.marks):
            return
        self._listed = (self.path, len(self.recorder.marks))
        self.readout.clear()
        if self.path is not None and self.path.moves:
            self.readout.addItem(f"start   {_mm(self.path.samples[0].position)}")
            for k, move in enumerate(self.path.moves, 1):
                self.readout.addItem(f"{k:>2} {move.kind:<6} to {_mm(self.path.samples[move.targets[-1]].position)}")
        else:
            for k, m in enumerate(self.recorder.marks, 1):
                self.readout.addItem(f"T{k:<3} {_mm(m.position)}")

    def shutdown(self) -> None:
        self._timer.stop()
        self.controller.changed.disconnect(self._on_changed)
        self.drag.close()
        self.recorder.close()
        self.lt.close()


def _mm(p) -> str:
    return "X {:8.1f}  Y {:8.1f}  Z {:8.1f} mm".format(*(np.asarray(p) * 1000.0))
