"""The main window: menus, toolbar, status bar and docks around the 3D cell view.

It wires panels to the shared DocumentHolder and SimulationDriver and turns actions into calls
on olp.session (edits, Document, Autosaver, Settings). Dialogs that ask the user something go
through small methods (`ask_unsaved`, `ask_restore`, `choose_*`) so tests can answer them.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from PySide6 import QtCore, QtGui, QtWidgets
from PySide6.QtCore import Qt

from olp.gui.actions import KEYS_HELP, make_actions
from olp.gui.check_panel import CheckPanel
from olp.gui.path_finder import PathFinder
from olp.gui.calibration_dialog import open_calibration
from olp.gui.reach_view import ReachView
from olp.gui.curve_panel import CurvePanel
from olp.gui.document_holder import DocumentHolder
from olp.gui.files import DocumentFiles
from olp.gui.history_panel import HistoryPanel
from olp.gui.layout import DockDefault, WindowLayout
from olp.gui.plots import PlotsPanel
from olp.gui.program_editor import ProgramEditor
from olp.gui.properties_panel import PropertiesPanel
from olp.gui.cell_tree import CellTree, PoseDialog
from olp.gui.reach_colours import ReachColours, marker_colours
from olp.gui.robot_dock import RobotDock
from olp.gui.sim_bar import SimulationBar
from olp.gui.simulation import SimulationDriver
from olp.gui.view3d import CellView
from olp.gui.worker import Task
from olp.errors import OlpError
from olp.program.instructions import MOVES, Ptp
from olp.session import Autosaver, Document, Settings, edits, services, snapshot, station, target_markers
from olp.session.cell_tree import pose_of, rename as rename_item, set_pose as set_item_pose
from olp.session.contacts import Contacts
from olp.session.manual import ManualPose
from olp.session.nested_lines import line_document
from olp.session.scene import program_moves
from olp.session.target_reach import point_grades
from olp.session.scene import active_tool

APP_NAME = "olp"
AUTOSAVE_TICK_MS = 1000
CURSOR_EVERY_S = 0.2  # plot cursor refresh while playing (the plots are raster-painted)
CURSOR_COALESCE_MS = 50  # while scrubbing, the plots follow at most this often
PLAN_LIGHTS = "collisions from the plan (not yet checked)"  # status line while the plan's sweep lights bodies
CLOCK_EVERY_S = 0.1  # the time display and slider while playing (each repaint is raster work)
PREVIEW_TICK_MS = 30  # "Move to line": the preview's animation step
PREVIEW_POINTS = 200  # TCP points drawn for a previewed move


class MainWindow(DocumentFiles, WindowLayout, QtWidgets.QMainWindow):
    def __init__(self, settings: Settings | None = None) -> None:
        super().__init__()
        self.settings = settings or Settings()
        self.setWindowTitle(APP_NAME)
        self.setDockOptions(QtWidgets.QMainWindow.DockOption.AllowTabbedDocks
                            | QtWidgets.QMainWindow.DockOption.AnimatedDocks)
        self.holder = DocumentHolder(self)
        self.simulation = SimulationDriver(self.holder, self)
        self.autosaver: Autosaver | None = None
        self._last_cursor = -1.0
        self._last_clock = -1.0
        self.manual: ManualPose | None = None  # the pose the Robot dock and the drag handle set
        self._manual_time: float | None = None  # the simulation time when the user took the robot
        self._grip = None
        self._picked: tuple[int, int] | None = None  # (line, slot) of the target clicked last
        self._preview = None  # (trajectory, tool, started) while "Move to line" animates
        self._preview_timer = QtCore.QTimer(self)
        self._preview_timer.setInterval(PREVIEW_TICK_MS)
        self._preview_timer.timeout.connect(self._preview_tick)
        self._cursor_timer = QtCore.QTimer(self)
        self._cursor_timer.setSingleShot(True)
        self._cursor_timer.setInterval(CURSOR_COALESCE_MS)
        self._cursor_timer.timeout.connect(self._move_cursor)
        self.actions = make_actions(self, self._handlers())
        self._build_central()
        self._build_docks()
        self._build_menus()
        self._build_toolbar()
        self._build_status()
        self._connect()
        self._restore_layout()
        self._autosave_timer = QtCore.QTimer(self)
        self._autosave_timer.timeout.connect(self._autosave_tick)
        self._autosave_timer.start(AUTOSAVE_TICK_MS)
        self._update_actions()

    # -- building ---------------------------------------------------------------------------------

    def _handlers(self) -> dict:
        return {
            "new": self.new_program, "open": self.choose_and_open, "save": self.save, "save_as": self.save_as,
            "revert": self.revert,
            "export": self.export, "quit": self.close, "undo": self.undo, "redo": self.redo,
            "delete": self.delete_lines, "move_up": lambda: self.move_line(-1),
            "move_down": lambda: self.move_line(1), "teach_ptp": lambda: self.teach("PTP"),
            "teach_lin": lambda: self.teach("LIN"), "touch_up": self.touch_up,
            "add_wait": lambda: self.add_logic("WAIT"), "add_output": lambda: self.add_logic("OUT"),
            "add_comment": lambda: self.add_logic("COMMENT"), "play": self.play_pause,
            "step_forward": lambda: self.simulation.playback.step_forward(),
            "step_back": lambda: self.simulation.playback.step_backward(),
            "to_start": lambda: self._seek_edge(start=True), "to_end": lambda: self._seek_edge(start=False),
            "loop": self._set_loop, "replan": lambda: self.simulation.replan(), "check": self.run_checks,
            "find_path": lambda: self.path_finder.find(),
            "calibrate": lambda: open_calibration(self), "reach_map": lambda on: self.reach_view.toggle(on),
            "cancel_check": lambda: self.checks.cancel(),
            "view_front": lambda: self.view.standard_view("front"),
            "view_side": lambda: self.view.standard_view("side"),
            "view_top": lambda: self.view.standard_view("top"),
            "view_iso": lambda: self.view.standard_view("iso"), "fit_all": lambda: self.view.fit_all(),
            "orthographic": lambda on: (self.view.set_orthographic(on), self.view.fit_all()),
            "reset_layout": self.reset_layout, "help_keys": self.show_keys, "about": self.show_about,
        }

    def _build_central(self) -> None:
        self.view = CellView()
        self.view_widget = self.view.container(self)
        self.sim_bar = SimulationBar(self.actions, self)
        self.banner = QtWidgets.QLabel(self)
        self.banner.setObjectName("bannerError")
        self.banner.setWordWrap(True)
        self.banner.hide()
        central = QtWidgets.QWidget(self)
        layout = QtWidgets.QVBoxLayout(central)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.setSpacing(0)
        layout.addWidget(self.banner)
        layout.addWidget(self.view_widget, 1)
        layout.addWidget(self.sim_bar)
        self.setCentralWidget(central)

    def _dock(self, name: str, title: str, widget, area, tab_with: str | None = None, floating: bool = False,
              front: bool = False, add: bool = True) -> QtWidgets.QDockWidget:
        """A dock, side by side in `area`: the tab groups come from the restored layout or from
        `arrange_default` (see olp.gui.layout for why not here)."""
        dock = QtWidgets.QDockWidget(title, self)
        dock.setObjectName(name)  # saveState needs a stable name
        dock.setWidget(widget)
        dock.setFeatures(QtWidgets.QDockWidget.DockWidgetFeature.DockWidgetMovable
                         | QtWidgets.QDockWidget.DockWidgetFeature.DockWidgetClosable
                         | QtWidgets.QDockWidget.DockWidgetFeature.DockWidgetFloatable)
        self._dock_defaults[name] = DockDefault(area, tab_with, floating, front)
        if add:
            self.addDockWidget(area, dock)
        return dock

    def _build_docks(self) -> None:
        self.editor = ProgramEditor(self.holder, self.actions, self)
        for key in ("delete", "move_up", "move_down"):
            self.editor.addAction(self.actions[key])
        self.properties = PropertiesPanel(self.holder, self.show_problem, self)
        self.plots = PlotsPanel(self)
        self.checks = CheckPanel(self.holder, self.simulation, self)
        self.path_finder = PathFinder(self)
        self.reach_view = ReachView(self)
        self._dock_defaults: dict[str, DockDefault] = {}
        left, right, bottom = (Qt.DockWidgetArea.LeftDockWidgetArea, Qt.DockWidgetArea.RightDockWidgetArea,
                               Qt.DockWidgetArea.BottomDockWidgetArea)
        self.program_dock = self._dock("program", "Program", self.editor, left)
        self.properties_dock = self._dock("properties", "Properties", self.properties, right, front=True)
        self.plots_dock = self._dock("plots", "Plots", self.plots, bottom, front=True)
        self.checks_dock = self._dock("checks", "Checks", self.checks, bottom, tab_with="plots")
        self.curves = CurvePanel(self.holder, self.view, self, simulation=self.simulation)
        self.curves_dock = self._dock("curves", "Curves", self.curves, right, tab_with="properties")
        # at the bottom: a third tab on the narrow right side would cut every tab's title short
        self.history = HistoryPanel(self.holder, self)
        self.history_dock = self._dock("history", "Undo History", self.history, bottom, tab_with="checks")
        self.robot_panel = RobotDock(self.actions, self)
        self.robot_dock = self._dock("robot", "Robot", self.robot_panel, right, tab_with="curves")
        self.cell_tree = CellTree(self)
        self.cell_dock = self._dock("cell", "Cell", self.cell_tree, left, tab_with="program")
        self.reach_colours = ReachColours(self)
        self.contacts = Contacts()  # collision intervals of the last check of the current plan
        self._contacts_version: int | None = None
        self._plan_sweep: Task | None = None  # the collision sweep of the last plan, in the background
        self._lit: tuple = ((), ())  # bodies drawn red now: (issue bodies, links)
        self._tree_lit: tuple = ((), ())  # the body picked in the cell tree: lit while no contact is
        # the teach pendant (issue 8) comes in through add_dock(), as a window of its own
        self._sized = False
        self._fit_on_plan = True
        self._seek_selected_on_plan = False

    def _build_menus(self) -> None:
        a = self.actions
        bar = self.menuBar()
        file_menu = bar.addMenu("&File")
        file_menu.addAction(a["new"])
        file_menu.addAction(a["open"])
        self.recent_menu = file_menu.addMenu("Open &Recent")
        self.cell_programs_menu = file_menu.addMenu("Programs of this &Cell")
        file_menu.addSeparator()
        for key in ("save", "save_as", "revert"):
            file_menu.addAction(a[key])
        file_menu.addSeparator()
        file_menu.addAction(a["export"])
        file_menu.addSeparator()
        file_menu.addAction(a["quit"])
        edit = bar.addMenu("&Edit")
        for key in ("undo", "redo", None, "delete", "move_up", "move_down"):
            edit.addSeparator() if key is None else edit.addAction(a[key])
        program = bar.addMenu("&Program")
        for key in ("teach_ptp", "teach_lin", "touch_up", None, "add_wait", "add_output", "add_comment",
                    None, "find_path", "replan"):
            program.addSeparator() if key is None else program.addAction(a[key])
        sim = bar.addMenu("&Simulation")
        for key in ("play", "step_forward", "step_back", "to_start", "to_end", None, "loop", None,
                    "check", "cancel_check"):
            sim.addSeparator() if key is None else sim.addAction(a[key])
        sim.addSeparator()
        self.partners_menu = sim.addMenu("Other &Robots")  # a program for each other robot of the cell
        self.partners_menu.aboutToShow.connect(self._fill_partners)
        bar.addMenu("&Cell").addAction(a["calibrate"])
        view = self.view_menu = bar.addMenu("&View")
        for key in ("view_iso", "view_front", "view_side", "view_top", "fit_all", "orthographic", "reach_map", None):
            view.addSeparator() if key is None else view.addAction(a[key])
        for dock in (self.program_dock, self.cell_dock, self.properties_dock, self.curves_dock, self.robot_dock,
                     self.history_dock, self.plots_dock, self.checks_dock):
            view.addAction(dock.toggleViewAction())
        view.addSeparator()
        view.addAction(a["reset_layout"])
        help_menu = bar.addMenu("&Help")
        help_menu.addAction(a["help_keys"])
        help_menu.addAction(a["about"])
        self.recent_menu.aboutToShow.connect(self._fill_recent)
        self.cell_programs_menu.aboutToShow.connect(self._fill_cell_programs)

    def _build_toolbar(self) -> None:
        bar = self.addToolBar("Main")
        bar.setObjectName("main_toolbar")
        bar.setIconSize(QtCore.QSize(18, 18))
        bar.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextBesideIcon)
        for key in ("new", "open", "save", None, "undo", "redo", None, "check", "export", None):
            bar.addSeparator() if key is None else bar.addAction(self.actions[key])
        views = QtWidgets.QToolButton(self)
        views.setText("View")
        views.setPopupMode(QtWidgets.QToolButton.ToolButtonPopupMode.InstantPopup)
        menu = QtWidgets.QMenu(views)
        for key in ("view_iso", "view_front", "view_side", "view_top", "fit_all", "orthographic"):
            menu.addAction(self.actions[key])
        views.setMenu(menu)
        bar.addWidget(views)
        fit = QtWidgets.QToolButton(self)
        fit.setDefaultAction(self.actions["fit_all"])
        bar.addWidget(fit)

    def _build_status(self) -> None:
        status = self.statusBar()
        self.robot_label = QtWidgets.QLabel()
        self.pointer_label = QtWidgets.QLabel()
        self.cycle_label = QtWidgets.QLabel()
        self.plan_label = QtWidgets.QLabel()
        for label in (self.robot_label, self.pointer_label, self.cycle_label, self.plan_label):
            status.addPermanentWidget(label)

    def _connect(self) -> None:
        h, sim = self.holder, self.simulation
        h.replaced.connect(self._on_replaced)
        h.edited.connect(self._on_edited)
        h.dirty_changed.connect(lambda _d: self._update_title())
        h.saved.connect(lambda _p: self._update_title())
        h.selection_changed.connect(self._on_selection)
        sim.planned.connect(self._on_planned)
        sim.planning_started.connect(lambda: self.plan_label.setText("planning…"))
        sim.time_changed.connect(self._on_time)
        sim.playing_changed.connect(self._on_playing)
        self.view.target_clicked.connect(self._target_clicked)
        self.view.tcp_grabbed.connect(self._grab)
        self.view.tcp_dragged.connect(self._drag)
        self.view.tcp_released.connect(self._release)
        self.robot_panel.move_requested.connect(lambda kind: self.move_to_line(kind=kind or None))
        self.robot_panel.handle_changed.connect(self._update_handle)
        self.reach_colours.graded.connect(self._on_graded)
        self.cell_tree.selected.connect(self._tree_selected)
        self.cell_tree.visibility_changed.connect(self.view.set_hidden)
        self.cell_tree.rename_requested.connect(self.rename_item)
        self.cell_tree.context_requested.connect(lambda kind, name, at: self._exec_menu(self.item_menu(kind, name), at))
        self.view.context_requested.connect(self._view_context)
        table = self.editor.table
        table.setContextMenuPolicy(Qt.ContextMenuPolicy.CustomContextMenu)
        table.customContextMenuRequested.connect(self._line_context)
        self.plots.time_clicked.connect(sim.playback.seek)
        self.sim_bar.seek_requested.connect(self._scrub)
        self.sim_bar.override_changed.connect(self._set_override)
        self.sim_bar.rate_changed.connect(self._set_rate)
        self.checks.issue_selected.connect(self._show_issue)
        self.checks.checked.connect(self._on_checked)
        self.editor.line_activated.connect(self._go_to_line)
        self.editor.structure.problem.connect(lambda text: self.statusBar().showMessage(text, 10000))

    # -- documents (opening and saving: olp.gui.files) ----------------------------------------------

    @property
    def doc(self) -> Document | None:
        return self.holder.doc

    def add_dock(self, name: str, title: str, widget, tab_with=None, floating: bool = False,
                 area=Qt.DockWidgetArea.RightDockWidgetArea) -> QtWidgets.QDockWidget:
        """A further panel (the teach pendant): by default tabbed with the line properties, or
        `floating` as a window of its own; where the saved layout had it if it had it."""
        tab_with = tab_with or self.properties_dock
        dock = self._dock(name, title, widget, area, tab_with=tab_with.objectName(), floating=floating, add=False)
        self.place_added_dock(dock)
        self.view_menu.addAction(dock.toggleViewAction())
        return dock

    # -- editing ----------------------------------------------------------------------------------

    def _edit(self, function, *args) -> None:
        try:
            function(*args)
        except (ValueError, KeyError, OlpError) as err:  # OlpError: e.g. a calibrated cell file not written back
            self.show_problem(str(err).strip("'\""))

    def undo(self) -> None:
        if self.doc is not None:
            self._edit(self.doc.undo)

    def redo(self) -> None:
        if self.doc is not None:
            self._edit(self.doc.redo)

    def _insert_at(self) -> int:
        """Where a new line of a flat program goes: after the table's selected lines (the
        nested view inserts at its cursor itself)."""
        rows = self.editor.selection().rows
        return (rows[-1] + 1) if rows else len(self.doc.program.instructions)

    def selected_line(self):
        """(document, index) that line edits (Touch Up) act on: the flat line, or the nested view's
        statement as a line (olp.session.nested_lines); (None, None) without one."""
        selected = self.editor.selection()
        if self.doc is None or not selected:
            return None, None
        if selected.nested:
            return line_document(self.doc, selected.routine, selected.path, selected.row), selected.row
        return self.doc, self.holder.selected

    def delete_lines(self) -> None:
        selected = self.editor.selection()
        if self.doc is None or not selected:
            return
        if selected.nested:
            self.editor.structure.delete_current()
            return
        rows = list(selected.rows)
        self._edit(edits.delete, self.doc, rows)
        self.holder.select(min(rows[0], len(self.doc.program.instructions) - 1))

    def move_line(self, offset: int) -> None:
        selected = self.editor.selection()
        if self.doc is None or not selected:
            return
        if selected.nested:
            self.editor.structure.move_current(offset)
            return
        if self.holder.selected is None:
            return
        rows = list(selected.rows)
        if len(rows) > 1:  # a block moves as one, as a drag moves it
            to = max(rows[0] - 1, 0) if offset < 0 else min(rows[-1] + 2, len(self.doc.program.instructions))
            self.editor.move_lines(rows, to)
            return
        new = edits.move(self.doc, self.holder.selected, offset)
        self.holder.select(new)

    def current_q(self):
        """The pose teaching records: the one the Robot dock, the drag handle or "Move to line"
        set, else the simulated one."""
        if self.manual is not None and self.manual.active:
            return self.manual.q.copy()
        q = self.simulation.playback.q
        if q is not None:
            return q
        return self.manual.q.copy() if self.manual is not None else self.doc.robot.home

    def current_ext(self):
        """The external axes' values (SI) teaching records with `current_q` (None: none)."""
        manual = self.manual
        if manual is None or manual.mechanisms is None:
            return None
        timeline = self.simulation.playback.timeline
        if not manual.active and timeline is not None and timeline.ext is not None:
            return timeline.ext_at(self.simulation.playback.time)
        return manual.ext.copy()

    # -- moving the robot by hand (the Robot dock, the drag handle, move to line) -------------------

    def _new_manual(self, doc) -> None:
        self.stop_preview()
        self.manual = None if doc is None else ManualPose(doc)
        if self.manual is not None:
            self.manual.changed.connect(self._on_manual)
            self.manual.refused.connect(self._manual_refused)
        self.robot_panel.set_pose(self.manual)

    def _on_manual(self, q) -> None:
        """The user moved the robot: show it there; the simulation's pose gives way until it moves."""
        self._manual_time = self.simulation.playback.time
        self.simulation.playback.pause()
        self.view.set_robot(q, self.manual.tool, axes=self.manual.axes())
        self.robot_panel.refresh()
        self.robot_panel.show_message("")
        self._update_handle()

    def _manual_refused(self, text: str) -> None:
        self.robot_panel.refresh()  # a slider the user pulled goes back to the pose the robot keeps
        self.robot_panel.show_message(text)
        self.statusBar().showMessage(f"Robot: {text}", 5000)

    def _nested_move(self, line: int):
        """(routine, path) of a marker's move inside a block or routine (its number is past the
        flat list: olp.session.scene.program_moves), else None."""
        if self.doc is None or line < len(self.doc.program.instructions):
            return None
        return next((m.where for m in program_moves(self.doc.program) if m.key == line), None)

    def _marker_selected(self) -> int | None:
        """The marker number of the selected line or nested statement (highlighted in 3D)."""
        if self.doc is None or self.holder.statement is None or self.holder.selected is not None:
            return self.holder.selected
        routine, path, _row = self.holder.statement
        return next((m.key for m in program_moves(self.doc.program) if m.where == (routine, tuple(path))), None)

    def _show_properties(self) -> None:
        self.properties_dock.show()
        self.properties_dock.raise_()

    def _target_clicked(self, line: int, slot: int) -> None:
        self._picked = (line, slot)
        where = self._nested_move(line)
        if where is not None:  # a move inside a block or routine: shown in the nested view
            self.editor.structure.show_statement(*where)
            return
        self.holder.select(line)

    def _grab(self, origin, direction, towards) -> None:
        if self.manual is None or self._preview is not None:
            return
        panel = self.robot_panel
        axis = panel.axis if not panel.rotate or panel.axis is not None else 2
        self._grip = self.manual.grab(origin, direction, towards, axis=axis, rotate=panel.rotate, frame=panel.frame)

    def _drag(self, origin, direction) -> None:
        if self.manual is not None and self._grip is not None:
            self.manual.drag(self._grip, origin, direction)

    def _release(self) -> None:
        self._grip = None

    def _update_handle(self) -> None:
        manual = self.manual
        if manual is None or self.simulation.playback.playing or self._preview is not None:
            self.view.set_handle(None)
            return
        axes = manual.tcp_world()
        axes[:3, :3] = manual.frame_rotation(self.robot_panel.frame)
        panel = self.robot_panel
        self.view.set_handle(axes, panel.axis if not panel.rotate or panel.axis is not None else 2, panel.rotate)

    def move_to_line(self, line: int | None = None, slot: int | None = None, kind: str | None = None,
                     animate: bool = True) -> bool:
        """Preview the PTP (or LIN) from where the robot stands to line `line`'s target (default the
        selected line; the target clicked in 3D if it was one of its), animated; the robot then
        stands there. False (with the reason in the status bar) if it cannot be planned."""
        line = self.holder.selected if line is None else line
        if self.manual is None or line is None:
            self.show_problem("Move to line: select a line with a target first")
            return False
        if slot is None:
            slot = self._picked[1] if self._picked is not None and self._picked[0] == line else -1
        self.stop_preview()
        try:
            trajectory = self.manual.move_to(line, slot, kind)
        except ValueError as err:
            self._manual_refused(str(err))
            return False
        tool = self.doc.program.instructions[line].tool
        self.simulation.playback.pause()
        step = max(1, len(trajectory.q) // PREVIEW_POINTS)
        tcp = [self.manual.tcp_world(q)[:3, 3] for q in trajectory.q[::step]] + \
              [self.manual.tcp_world(trajectory.q[-1])[:3, 3]]
        if getattr(trajectory, "ext", None) is not None:  # a track moves the base along: the planner's world TCP
            tcp = list(trajectory.tcp[::step, :3, 3]) + [trajectory.tcp[-1, :3, 3]]
        self.manual.tool = tool
        self.view.set_preview(tcp)
        self._preview = (trajectory, tool, QtCore.QElapsedTimer())
        self._preview[2].start()
        self.view.set_handle(None)
        self.statusBar().showMessage(f"Moving to line {line + 1}: {trajectory.duration:.2f} s", 3000)
        if animate:
            self._preview_timer.start()
        else:
            self.stop_preview(finish=True)
        return True

    def _preview_tick(self) -> None:
        if self._preview is None:
            self._preview_timer.stop()
            return
        trajectory, tool, clock = self._preview
        t = trajectory.t[0] + clock.elapsed() / 1000.0 * self.simulation.playback.rate
        if t >= trajectory.t[-1]:
            self.stop_preview(finish=True)
            return
        k = min(int(np.searchsorted(trajectory.t, t)), len(trajectory.q) - 1)
        ext = getattr(trajectory, "ext", None)
        mechanisms = self.view.mechanisms
        axes = None if ext is None or mechanisms is None else mechanisms.at(ext[k])
        self.view.set_robot(trajectory.q[k], tool, axes=axes)

    def stop_preview(self, finish: bool = False) -> None:
        """End a running "Move to line" preview; `finish`: the robot stands at its end."""
        self._preview_timer.stop()
        preview, self._preview = self._preview, None
        if preview is not None and finish and self.manual is not None:
            self.manual.finish(preview[0], tool=preview[1])
        elif preview is not None:
            self.view.set_robot(self.manual.q, self.manual.tool, axes=self.manual.axes())
            self._update_handle()

    @property
    def previewing(self) -> bool:
        return self._preview is not None

    def teach(self, kind: str) -> None:
        if self.doc is None:
            return
        if self.editor.structured:  # nested view: inside the block at its cursor
            self.editor.structure.teach(kind, self.current_q())
            return
        index = self._insert_at()
        try:
            new = edits.teach_move(self.doc, index, kind, self.current_q(), ext=self.current_ext())
        except (ValueError, KeyError) as err:
            self.show_problem(str(err))
            return
        self.holder.select(new)

    def touch_up(self) -> None:
        doc, index = self.selected_line()
        if doc is not None and index is not None:
            self._edit(edits.touch_up, doc, index, self.current_q(), -1, self.current_ext())

    def add_logic(self, kind: str) -> None:
        if self.doc is None:
            return
        try:
            if self.editor.structured:  # nested view: inside the block at its cursor
                self.editor.structure.insert_statement(edits.logic_instruction(self.doc, kind))
                return
            new = edits.insert_logic(self.doc, self._insert_at(), kind)
        except ValueError as err:
            self.show_problem(str(err))
            return
        self.holder.select(new)

    # -- reacting to the document -----------------------------------------------------------------

    def _on_replaced(self, doc) -> None:
        self._fit_on_plan = True
        self.view.camera_touched = False
        if doc is not None:
            self.view.show_document(doc)
        self.banner.hide()
        self._new_manual(doc)
        self.cell_tree.show_document(doc)
        self._regrade()
        self._set_contacts(None)
        if doc is not None:
            self.robot_label.setText(f"{doc.robot.controller.display_name}  ·  cell {doc.cell.name}")
            self.view.set_robot(self.manual.q, self.manual.tool, axes=self.manual.axes())
            self._update_handle()
        self._refresh_markers()
        self._update_title()
        self._update_actions()

    def _on_edited(self, change) -> None:
        if change.cell:  # a calibrated cell, or its undo: the scene is built again (the plan follows)
            self.view.show_document(self.doc)
            self.view.set_hidden(self.cell_tree.hidden)
            self._new_manual(self.doc)
        if change.structural and not change.reset:
            self._seek_selected_on_plan = True  # lines moved: the old times point at other lines
        self._refresh_markers()
        self.cell_tree.show_document(self.doc)
        self._regrade()
        self._update_title()
        self._update_actions()
        self._show_pointer(self.editor.model.pointer)
        self.statusBar().showMessage(change.text, 3000)

    def _refresh_markers(self) -> None:
        doc = self.doc
        markers = [] if doc is None else target_markers(doc.cell, doc.program, doc.placement, doc.robot,
                                                        self.view.mechanisms)
        self.view.set_markers(markers, self._marker_selected())

    def _regrade(self) -> None:
        """Grade the targets again (a worker); the colours come in `_on_graded`."""
        self.reach_colours.refresh(self.doc)

    def _on_graded(self, grades) -> None:
        doc = self.doc
        markers = [] if doc is None else target_markers(doc.cell, doc.program, doc.placement, doc.robot,
                                                        self.view.mechanisms)
        self.view.set_markers(markers, self._marker_selected(), marker_colours(grades))
        self.cell_tree.set_grades(point_grades(grades))

    # -- the cell tree ------------------------------------------------------------------------------

    def _tree_selected(self, kind: str, name: str) -> None:
        """An item picked in the tree: highlighted in 3D (a point: its first line is selected)."""
        self.view.select_frame(name if kind == "frame" else None)
        if kind in ("robot", "tool", "part", "mechanism"):
            self._lit = self._tree_lit = ((name,), ())
            self.view.set_issues([], *self._lit)
            return
        if self._tree_lit != ((), ()):  # a frame or point picked: the body picked before goes out
            self._tree_lit = ((), ())
            self._show_contacts(self.simulation.playback.time)
        if kind == "point":
            users = self.doc.program.users_of(name) if self.doc is not None else []
            if users:
                self.holder.select(users[0])

    def rename_item(self, kind: str, name: str, new: str) -> bool:
        """Rename a point or frame of the tree (undoable); False with the reason shown if refused."""
        if self.doc is None:
            return False
        try:
            rename_item(self.doc, kind, name, new)
        except (ValueError, KeyError, OlpError) as err:
            self.show_problem(f"Rename {name}: {str(err).strip(chr(39))}")
            return False
        self.cell_tree.select(kind, new)
        return True

    def edit_pose(self, kind: str, name: str, values=None) -> bool:
        """Edit Pose of a frame, part or point: a dialog in mm / deg (or `values` given, for
        scripts and tests); one undo step."""
        doc = self.doc
        if doc is None:
            return False
        try:
            old = pose_of(doc, kind, name)
        except (ValueError, KeyError) as err:
            self.show_problem(str(err).strip("'"))
            return False
        if values is None:
            where = {"frame": lambda: doc.cell.frame(name).parent, "part": lambda: doc.cell.part(name).frame,
                     "point": lambda: doc.program.points[name].frame}[kind]()
            dialog = PoseDialog(f"Edit pose of {name}", old, where, self)
            if not self.ask_pose(dialog):
                return False
            values = dialog.values()
        try:
            set_item_pose(doc, kind, name, values)
        except (ValueError, KeyError, OlpError) as err:
            self.show_problem(f"Edit pose of {name}: {str(err).strip(chr(39))}")
            return False
        return True

    def ask_pose(self, dialog) -> bool:
        """Run the Edit Pose dialog (tests answer it themselves)."""
        return dialog.exec() == QtWidgets.QDialog.DialogCode.Accepted

    def set_hidden(self, kind: str, name: str, hidden: bool) -> None:
        self.cell_tree.set_visible(kind, name, not hidden)

    # -- context menus --------------------------------------------------------------------------------

    @staticmethod
    def _menu_of(title: str, entries) -> QtWidgets.QMenu:
        """A menu from (text, function or None = disabled) entries; None entries are separators."""
        menu = QtWidgets.QMenu(title)
        for entry in entries:
            if entry is None:
                menu.addSeparator()
                continue
            text, function = entry
            action = menu.addAction(text)
            action.setEnabled(function is not None)
            if function is not None:
                action.triggered.connect(lambda _checked=False, f=function: f())
        return menu

    def _exec_menu(self, menu: QtWidgets.QMenu | None, at) -> None:
        if menu is not None and not menu.isEmpty():
            self._menu = menu  # kept for tests and until it closes
            menu.popup(at)

    def target_menu(self, line: int, slot: int = -1) -> QtWidgets.QMenu:
        """A target's menu (3D marker, tree point, program line)."""
        doc = self.doc
        ins = doc.program.instructions[line]
        is_move = isinstance(ins, MOVES)
        point = None
        if is_move:
            from olp.program.instructions import targets_of
            from olp.program.targets import PointRef

            ref = targets_of(ins)[slot]
            point = ref.name if isinstance(ref, PointRef) else None
        entries = [
            ("Move Here (PTP)", (lambda: self.move_to_line(line, slot, "PTP")) if is_move else None),
            ("Move Here (LIN)", (lambda: self.move_to_line(line, slot, "LIN")) if is_move else None),
            ("Touch Up", (lambda: self._touch_up_line(line, slot)) if is_move else None),
            ("Go to Line", lambda: self.go_to_line(line)),
            ("Edit…", lambda: self.edit_line(line)),
        ]
        if point is not None and hasattr(doc.program.points.get(point), "pose"):
            entries.append(("Edit Pose…", lambda: self.edit_pose("point", point)))
        return self._menu_of(f"Line {line + 1}", entries)

    def item_menu(self, kind: str, name: str) -> QtWidgets.QMenu | None:
        """A cell item's menu (tree item, 3D part or frame)."""
        doc = self.doc
        if doc is None:
            return None
        if kind == "point":
            users = doc.program.users_of(name)
            if users:
                menu = self.target_menu(users[0])
            else:
                menu = self._menu_of(name, [("Edit Pose…", lambda: self.edit_pose("point", name))])
            menu.addSeparator()
            menu.addAction("Rename…").triggered.connect(lambda: self._rename_dialog(kind, name))
            self._add_visibility(menu, kind, name)
            return menu
        entries = []
        if kind in ("frame", "part") and name != "world":
            entries.append(("Edit Pose…", lambda: self.edit_pose(kind, name)))
        if kind == "frame" and name != "world":
            entries.append(("Rename…", lambda: self._rename_dialog(kind, name)))
        menu = self._menu_of(name, entries)
        self._add_visibility(menu, kind, name)
        return menu

    def _add_visibility(self, menu: QtWidgets.QMenu, kind: str, name: str) -> None:
        hidden = (kind, name) in self.cell_tree.hidden
        menu.addAction("Show" if hidden else "Hide").triggered.connect(
            lambda: self.set_hidden(kind, name, not hidden))

    def line_menu(self, line: int) -> QtWidgets.QMenu:
        """A program line's menu: Teach here, Move here, Touch up, Go to, Edit, Delete."""
        ins = self.doc.program.instructions[line]
        is_move = isinstance(ins, MOVES)
        return self._menu_of(f"Line {line + 1}", [
            ("Teach PTP Here (after this line)", lambda: self._teach_after(line, "PTP")),
            ("Teach LIN Here (after this line)", lambda: self._teach_after(line, "LIN")),
            None,
            ("Move Here", (lambda: self.move_to_line(line)) if is_move else None),
            ("Touch Up", (lambda: self._touch_up_line(line)) if is_move else None),
            ("Go to Line", lambda: self.go_to_line(line)),
            ("Edit…", lambda: self.edit_line(line)),
            None,
            ("Delete", lambda: self._edit(edits.delete, self.doc, [line])),
        ])

    def _line_context(self, point) -> None:
        table = self.editor.table
        index = table.indexAt(point)
        if self.doc is None or not index.isValid():
            return
        row = index.row()
        if row not in self.editor.selected_rows():
            self.holder.select(row)
        self._exec_menu(self.line_menu(row), table.viewport().mapToGlobal(point))

    def _view_context(self, hit, at) -> None:
        if self.doc is None:
            return
        if hit is None:
            menu = self._menu_of("View", [("Fit All", self.view.fit_all)])
        elif hit[0] == "target" and self._nested_move(hit[1][0]) is not None:
            self._target_clicked(*hit[1])
            menu = self._menu_of("Statement", [("Touch Up", self.touch_up),
                                               ("Properties", self._show_properties)])
        elif hit[0] == "target":
            line, slot = hit[1]
            self._picked = (line, slot)
            self.holder.select(line)
            menu = self.target_menu(line, slot)
        else:
            menu = self.item_menu(*hit)
        self._exec_menu(menu, at)

    def _rename_dialog(self, kind: str, name: str) -> None:
        new, ok = QtWidgets.QInputDialog.getText(self, f"Rename {name}", "New name:", text=name)
        if ok:
            self.rename_item(kind, name, new)

    def _teach_after(self, line: int, kind: str) -> None:
        self.holder.select(line)
        self.teach(kind)

    def _touch_up_line(self, line: int, slot: int = -1) -> None:
        self._edit(edits.touch_up, self.doc, line, self.current_q(), slot, self.current_ext())

    def go_to_line(self, line: int) -> None:
        """Select the line and show the robot at its target (the simulation's pose)."""
        if self.manual is not None:
            self.manual.active = False
        self.holder.select(line)
        timeline = self.simulation.playback.timeline
        end = None if timeline is None else timeline.end_of(line)
        if end is not None:
            self.simulation.playback.pause()
            self.simulation.playback.seek(end)

    def edit_line(self, line: int) -> None:
        """Select the line and bring its Properties to the front."""
        self.holder.select(line)
        self.properties_dock.show()
        self.properties_dock.raise_()

    def _on_selection(self, index) -> None:
        self._refresh_markers()
        self._update_actions()
        playback = self.simulation.playback
        if self.manual is not None and self.manual.active:
            if index is not None:  # the robot stays where the user put it
                self.statusBar().showMessage("The robot stays where you moved it: Move to Line (Robot dock, right "
                                             "click) takes it to the line, Go to Line shows the simulated pose", 4000)
            return
        if index is not None and not playback.playing and playback.timeline is not None:
            end = playback.timeline.end_of(index)
            if end is not None and playback.instruction != index:
                playback.seek(end)  # show the robot at the line's target, as OLP tools do

    def _go_to_line(self, index: int) -> None:
        self.simulation.playback.go_to_instruction(index)

    def _on_planned(self, result) -> None:
        doc = self.doc
        timeline = result.timeline
        kinds = {}
        if doc is not None:
            kinds = {i: "PTP" if isinstance(ins, Ptp) else "PATH"
                     for i, ins in enumerate(doc.program.instructions) if isinstance(ins, MOVES)}
        self.view.set_path(timeline, kinds)
        # a station's plots run on its clock, as the cursor does (the waits flat)
        self.plots.show_plan(result if result.station is None else replace(result, timeline=result.station.timeline),
                             doc)
        self.editor.model.set_marks(result.error_instruction if result.error else None,
                                    self.editor.model.issue_lines)
        if result.error:
            where = f"Line {result.error_instruction + 1}: " if result.error_instruction is not None else ""
            more = " The robot is shown up to the line before." if result.partial else ""
            self.banner.setText(f"<b>Planning stopped.</b> {where}{result.error}.{more}")
            self.banner.show()
        else:
            self.banner.hide()
        played = self.simulation.playback.timeline  # a station's: on the clock of all its robots
        if result.station_error:
            self.statusBar().showMessage(f"Other robots not played: {result.station_error}", 10000)
        if timeline is None:
            self.sim_bar.set_range(0.0, 0.0)
            self.cycle_label.setText("cycle time –")
            self.plan_label.setText("not planned")
            self.view.hud_text = ""
        else:
            self.sim_bar.set_range(played.start, played.duration)
            if result.partial:
                self.cycle_label.setText(f"to line {result.error_instruction}: {timeline.duration:.2f} s")
                self.plan_label.setText("planning error")
            else:
                self.cycle_label.setText(f"cycle time {timeline.duration:.2f} s")
                self.cycle_label.setToolTip("planned at the override shown below the view")
                if result.station is not None:
                    holds = ", ".join(f"{h.robot} waits {h.seconds or 0:.2f} s for {h.signal}"
                                      for h in result.station.cell_timeline.holds())
                    self.cycle_label.setText(f"cycle time {timeline.duration:.2f} s · cell "
                                             f"{result.station.duration:.2f} s")
                    self.cycle_label.setToolTip(f"robots {', '.join(result.station.cell_timeline.robots)} on one "
                                                f"clock{': ' + holds if holds else ''}")
                warnings = len(result.warnings)
                self.plan_label.setText(f"planned, {warnings} warning{'s' * (warnings != 1)}" if warnings
                                        else "planned")
                self.plan_label.setToolTip("\n".join(str(w) for w in result.warnings[:20]))
                found = [] if result.station is None else result.station.issues
                if found:  # between the robots: deadlock, a wait never released, robot-robot collisions
                    self.plan_label.setText(f"{self.plan_label.text()} · station: {len(found)} "
                                            f"issue{'s' * (len(found) != 1)}")
                    self.plan_label.setToolTip("\n".join(i.message for i in found[:20]))
            self.view.hud_text = ""
        playback = self.simulation.playback
        if self._seek_selected_on_plan and timeline is not None and doc is not None and result.version == doc.version:
            self._seek_selected_on_plan = False
            end = None if self.holder.selected is None else timeline.end_of(self.holder.selected)
            if end is not None and not playback.playing:
                playback.seek(end)  # the robot stays at the selected line, as selecting it showed
        self._last_cursor = -1.0
        self._on_time(playback.time)
        self._update_actions()
        if self._fit_on_plan and timeline is not None:
            self._fit_on_plan = False
            if not self.view.camera_touched:  # the user placed the camera: keep it there
                self.view.fit_all()
        self._sweep_plan(result)

    # -- the cell's other robots (a station, issue 21) --------------------------------------------------

    def _fill_partners(self) -> None:
        menu = self.partners_menu
        menu.clear()
        found = station.partners(self.doc)
        if not found:
            menu.addAction("(the cell has one robot)").setEnabled(False)
            return
        for partner in found:
            sub = menu.addMenu(f"{partner.name} ({partner.robot.controller.display_name})")
            group = QtGui.QActionGroup(sub)
            chosen = self.simulation.partners.get(partner.name)
            for name in (None,) + partner.programs:
                action = sub.addAction("stands at home" if name is None else name)
                action.setCheckable(True)
                action.setChecked(name == (chosen.name if chosen is not None else None))
                group.addAction(action)
                action.triggered.connect(lambda _on=False, r=partner.name, n=name: self.play_partner(r, n))

    def play_partner(self, robot: str, program: str | None) -> bool:
        """Play `program` of the cell (by name; None: none) on the other robot `robot` with the
        document's, on one clock; False with the reason shown if it does not load."""
        if self.doc is None:
            return False
        loaded = None
        if program is not None:
            try:
                loaded = station.load_partner_program(self.doc, program)
            except (OlpError, ValueError, KeyError) as err:
                self.show_problem(f"Program {program}: {getattr(err, 'message', None) or err}")
                return False
        if loaded is None and self.view.bodies is not None and robot in self.view.bodies.others:
            poser = self.view.bodies.others[robot][0]
            self.view.bodies.set_other(robot, poser.robot.home, None)  # back home
        self.simulation.set_partner(robot, loaded)
        return True

    def _show_others(self, time: float) -> None:
        """The other robots of a station where they are at station time `time`."""
        play, bodies = self.simulation.station, self.view.bodies
        if play is None or bodies is None:
            return
        for robot in play.others:
            pose = play.pose(robot, time)
            bodies.set_other(robot, pose.q, pose.tool, pose.base, pose.carried)

    def _lights(self):
        """The collision intervals shown now: the document's (while it is as checked or swept) and,
        in a station, the other robots' and those between the robots, all in station time."""
        doc, play = self.doc, self.simulation.station
        own = self.contacts if doc is not None and doc.version == self._contacts_version else None
        if play is None:
            return own
        key = (id(play), id(own))
        if getattr(self, "_station_key", None) != key:
            self._station_key = key
            self._station_lights = station.station_contacts(play, own, self.simulation.result.timeline)
        return self._station_lights

    def _sweep_plan(self, result) -> None:
        """Light collisions without a check: the collision sweep of a new plan in a worker thread
        (a newer plan cancels it; a check of this version makes it pointless)."""
        if self._plan_sweep is not None:
            self._plan_sweep.cancel()
            self._plan_sweep = None
        doc = self.doc
        if (doc is None or result.error or result.timeline is None or result.version != doc.version
                or (self._contacts_version == doc.version and self.contacts.origin == "check")):
            return
        task = self._plan_sweep = Task(services.run_collisions, snapshot(doc), result.timeline.trajectory)
        task.finished.connect(lambda outcome: self._on_plan_swept(task, outcome))
        task.failed.connect(lambda _message: self._on_plan_swept(task, None))
        task.start()

    def _on_plan_swept(self, task, outcome) -> None:
        if task is not self._plan_sweep:
            return  # a newer plan or a check came meanwhile: its result is late
        self._plan_sweep = None
        doc = self.doc
        if outcome is None or outcome.cancelled or outcome.error is not None or doc is None \
                or outcome.version != doc.version:
            return
        self.contacts, self._contacts_version = Contacts.from_issues(outcome.issues, "plan"), outcome.version
        self._show_contacts(self.simulation.playback.time)

    def wait_for_plan_sweep(self, timeout_ms: int = 60000) -> bool:
        """For scripts and tests: process events until the plan's collision sweep has reported."""
        deadline = QtCore.QDeadlineTimer(timeout_ms)
        while self._plan_sweep is not None and not deadline.hasExpired():
            QtCore.QCoreApplication.processEvents()
        return self._plan_sweep is None

    def _on_time(self, time: float) -> None:
        playback = self.simulation.playback
        doc = self.doc
        if doc is None:
            return
        timeline = playback.timeline
        line = playback.instruction
        moved = line != self.editor.model.pointer
        self.editor.model.set_pointer(line)
        manual = self.manual
        held = (manual is not None and manual.active and not playback.playing and self._manual_time is not None
                and abs(time - self._manual_time) < 1e-9)
        if held or self._preview is not None:
            pass  # the robot stands where the user put it until the simulation moves
        elif timeline is not None:
            q, tool, ext = timeline.q_at(time), active_tool(doc.program, line), timeline.ext_at(time)
            axes = None if timeline.mechanisms is None else timeline.mechanisms.at(ext)
            self.view.set_robot(q, tool, carried=timeline.part_matrices(time), axes=axes)
            self._show_others(time)
            if manual is not None:
                manual.follow(q, tool, ext)
                if not playback.playing:
                    self.robot_panel.refresh()
                    self._update_handle()
            if playback.playing:
                if abs(time - self._last_cursor) >= CURSOR_EVERY_S:
                    self._move_cursor()
            elif not self._cursor_timer.isActive():
                self._cursor_timer.start()
        self._show_contacts(time)
        if timeline is None or not playback.playing or abs(time - self._last_clock) >= CLOCK_EVERY_S:
            self._last_clock = time
            self.sim_bar.show_time(time)
        self._show_pointer(line)
        if moved and playback.playing:
            self.editor.scroll_to_pointer()

    def _show_pointer(self, line) -> None:
        """'line 4 / 18' in the status bar; the total changes with edits while the pointer stays."""
        doc = self.doc
        text = "" if line is None or doc is None else f"line {line + 1} / {len(doc.program.instructions)}"
        if text and doc.program.is_structured:  # a line of the executed path
            text = self.editor.pointer_text(line)
        if text != self.pointer_label.text():
            self.pointer_label.setText(text)

    def _move_cursor(self) -> None:
        self._last_cursor = self.simulation.playback.time
        self.plots.set_cursor(self._last_cursor)

    def _on_playing(self, playing: bool) -> None:
        style_ = self.style()
        self.actions["play"].setText("Pause" if playing else "Play")
        self.actions["play"].setIcon(style_.standardIcon(
            QtWidgets.QStyle.StandardPixmap.SP_MediaPause if playing else QtWidgets.QStyle.StandardPixmap.SP_MediaPlay))
        if playing:
            self.stop_preview()
            self.view.set_handle(None)
        else:
            self._move_cursor()
            self.sim_bar.show_time(self.simulation.playback.time)
            self.robot_panel.refresh()
            self._update_handle()

    def _update_title(self) -> None:
        doc = self.doc
        name = None if doc is None else (doc.path.name if doc.path else f"{doc.program.name} (not saved)")
        self.setWindowTitle(APP_NAME if doc is None else f"{name}[*] – {doc.cell.name} – {APP_NAME}")
        self.setWindowModified(bool(doc and doc.dirty))

    def _update_actions(self) -> None:
        doc, a = self.doc, self.actions
        has_doc = doc is not None
        a["undo"].setEnabled(has_doc and doc.can_undo)
        a["undo"].setText(f"&Undo {doc.undo_text}" if has_doc and doc.can_undo else "&Undo")
        a["redo"].setEnabled(has_doc and doc.can_redo)
        a["redo"].setText(f"&Redo {doc.redo_text}" if has_doc and doc.can_redo else "&Redo")
        for key in ("save", "save_as", "teach_ptp", "teach_lin", "add_wait", "add_output", "add_comment", "replan",
                    "calibrate", "reach_map"):
            a[key].setEnabled(has_doc)
        a["revert"].setEnabled(has_doc and doc.path is not None and doc.dirty)
        line_doc, index = self.selected_line()
        selected = has_doc and bool(self.editor.selection())
        is_move = index is not None and isinstance(line_doc.program.instructions[index], MOVES)
        for key in ("delete", "move_up", "move_down"):
            a[key].setEnabled(selected)
        a["touch_up"].setEnabled(bool(is_move))
        finder = getattr(self, "path_finder", None)
        flat_move = bool(is_move) and line_doc is doc  # the path finder works on a line of the flat list
        a["find_path"].setEnabled(flat_move and finder is not None and not finder.busy)
        planned = self.simulation.timeline is not None
        for key in ("play", "step_forward", "step_back", "to_start", "to_end"):
            a[key].setEnabled(planned)
        a["check"].setEnabled(has_doc)
        a["check"].setToolTip("Reach, limits, singularities, collisions (F5)")
        posts = services.post_status()
        a["export"].setEnabled(has_doc and posts.available)
        a["export"].setToolTip("Post-process to controller code (Ctrl+E)" if posts.available
                               else f"Not available yet: {posts.reason}")

    # -- simulation ---------------------------------------------------------------------------------

    def play_pause(self) -> None:
        self.simulation.playback.toggle()

    def _seek_edge(self, start: bool) -> None:
        timeline = self.simulation.timeline
        if timeline is not None:
            self.simulation.playback.pause()
            self.simulation.playback.seek(timeline.start if start else timeline.end)

    def _scrub(self, time: float) -> None:
        self.simulation.playback.pause()
        self.simulation.playback.seek(time)

    def _set_loop(self, on: bool) -> None:
        self.simulation.playback.loop = on
        self.settings["loop_playback"] = on

    def _set_override(self, fraction: float) -> None:
        self.simulation.set_override(fraction)
        self.settings["override_percent"] = round(fraction * 100)

    def _set_rate(self, rate: float) -> None:
        self.simulation.playback.rate = rate
        self.settings["playback_rate"] = rate

    # -- checks and export --------------------------------------------------------------------------

    def run_checks(self) -> None:
        self.checks_dock.show()
        self.checks_dock.raise_()
        self.checks.run()

    def _on_checked(self, outcome) -> None:
        lines = {i.instruction for i in outcome.issues if i.instruction is not None and i.severity == "error"}
        self.editor.model.set_marks(self.editor.model.error_line, lines)
        self._set_contacts(outcome)

    def _set_contacts(self, outcome) -> None:
        """The collisions of a check, drawn red while the simulation passes through them (they
        replace those of the plan's sweep, which stops if it still runs)."""
        if self._plan_sweep is not None and (outcome is None or not outcome.cancelled):
            self._plan_sweep.cancel()
            self._plan_sweep = None
        if outcome is None or outcome.cancelled or outcome.error is not None:
            self.contacts, self._contacts_version = Contacts(), None
        else:
            self.contacts, self._contacts_version = Contacts.from_issues(outcome.issues), outcome.version
        self._show_contacts(self.simulation.playback.time)

    def _show_contacts(self, time: float) -> None:
        """Tint the bodies in contact at `time` (the last check's intervals, while the document is
        as it was checked); a look-up in a short list per frame, no collision query."""
        contacts = self._lights()
        lit = contacts.at(time) if contacts else ((), ())
        if lit == ((), ()):  # no contact now: the tree's pick stays lit (a late sweep or seek cleared it)
            lit = self._tree_lit
        if lit != self._lit and self.view.bodies is not None and (lit != ((), ()) or self._lit[0]):
            self._lit = lit
            self.view.bodies.highlight(*lit)
            self.view.update()
            status = self.statusBar()
            if lit[0] and contacts.origin == "plan":
                status.showMessage(PLAN_LIGHTS, 10000)
            elif status.currentMessage() == PLAN_LIGHTS:
                status.clearMessage()

    def _show_issue(self, issue) -> None:
        timeline = self.simulation.timeline
        if issue is None:
            self.view.set_issues([])
            return
        positions = []
        if issue.time is not None and timeline is not None:
            self.simulation.playback.pause()
            self.simulation.playback.seek(issue.time)
            if issue.severity != "info":  # a finding at a place; an info row (cycle time) is not one
                positions = [timeline.tcp[timeline.sample_index(issue.time)]]
        if issue.instruction is not None:
            self.holder.select(issue.instruction)
            if issue.time is not None:
                self.simulation.playback.seek(issue.time)  # selecting a line moves the robot; the issue wins
        self.view.set_issues(positions, issue.bodies, [x for x in issue.links if x])
        self._lit = (tuple(issue.bodies), tuple(x for x in issue.links if x))
        if issue.severity != "info" and issue.time is not None:
            self.frame_issue(issue)

    def frame_issue(self, issue) -> None:
        """Zoom and centre the camera on an issue: its colliding bodies (at the issue's time) and
        its worst point, or the TCP at its time."""
        points = []
        links = [x for x in issue.links if x]
        if issue.point is not None:  # the worst point and the robot links in contact (not a whole fixture)
            points.append(np.asarray(issue.point, dtype=float))
            if links and self.view.bodies is not None:
                points += list(self.view.bodies.points_of((), links))
        elif issue.bodies and self.view.bodies is not None:
            points += list(self.view.bodies.points_of(issue.bodies, links))
        timeline = self.simulation.timeline
        if not points and timeline is not None and issue.time is not None:
            points.append(timeline.tcp[timeline.sample_index(issue.time)])
        if points:
            self.view.frame_on(np.array(points), size=1.2)  # the pair and some of the cell around it

    def export(self, modal: bool = True) -> None:
        if self.doc is None:
            return
        from olp.gui.export_dialog import ExportDialog

        result = self.simulation.result
        trajectory = result.timeline.trajectory if result is not None and result.ok else None
        self.export_dialog = ExportDialog(self.doc, self.settings, trajectory, self)
        if modal:
            self.export_dialog.exec()
            self._save_settings()
        else:
            self.export_dialog.show()

    # -- misc -----------------------------------------------------------------------------------------

    def show_problem(self, message: str) -> None:
        self.statusBar().showMessage(message, 10000)

    def show_error(self, title: str, message: str) -> None:
        """A file that failed to open or save: a dialog with the whole message (file:line, what
        is wrong, what to do; the text can be selected and copied), not a status line that goes;
        the open document stays as it was. Not modal, so scripts and tests are not blocked."""
        self.statusBar().showMessage(message.splitlines()[0], 10000)
        box = QtWidgets.QMessageBox(QtWidgets.QMessageBox.Icon.Critical, title, message,
                                    QtWidgets.QMessageBox.StandardButton.Ok, self)
        box.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        box.setModal(False)
        box.show()
        self.error_box = box

    def show_keys(self) -> None:
        QtWidgets.QMessageBox.information(self, "Mouse and keys", KEYS_HELP)

    def show_about(self) -> None:
        from olp import __version__

        QtWidgets.QMessageBox.about(self, "About olp", f"olp {__version__}\nOffline programming and "
                                    "teach-pendant simulation for industrial robots.")

    def _autosave_tick(self) -> None:
        if self.autosaver is not None:
            try:
                self.autosaver.tick()
            except OSError as err:
                self.show_problem(f"Autosave failed: {err}")

    def closeEvent(self, event: QtGui.QCloseEvent) -> None:
        if not self.maybe_keep_changes():
            event.ignore()
            return
        self.simulation.playback.pause()
        self.checks.cancel()
        self.reach_colours.cancel()
        if self._plan_sweep is not None:
            self._plan_sweep.cancel()
            self._plan_sweep = None  # its late result is dropped
        self.stop_preview()
        if self.autosaver is not None:
            self.autosaver.close()
        self._save_settings()
        event.accept()
