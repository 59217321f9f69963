"""The virtual robot controller behind the teach pendant: modes, enabling switch, E-stop, drives,
overrides, jogging, program pointer, step / run / BCO, teaching and the message list.

    from olp.controller import VirtualController
    ctl = VirtualController(cell, program)
    ctl.set_enabling("middle"); ctl.jog_press(0, +1); ctl.step(); ctl.jog_release()

Modules: `state` (mode and safety rules), `jog` (ruckig jogging), `guard` (limits, singularities,
collisions ahead), `executor` (program execution), `teach` (record, touch up), `messages`,
`speed` (the points T1 monitoring watches), `controller` (all of it, one cycle at a time).
"""

from olp.controller.controller import ControllerSettings, Readout, VirtualController
from olp.controller.guard import GuardOptions, MotionGuard
from olp.controller.jog import CYCLE, INCREMENTS, Increment, JogSpeeds
from olp.controller.messages import Message, MessageList
from olp.controller.state import T1_SPEED_LIMIT, Enabling, Mode

__all__ = [
    "CYCLE", "ControllerSettings", "Enabling", "GuardOptions", "INCREMENTS", "Increment", "JogSpeeds",
    "Message", "MessageList", "Mode", "MotionGuard", "Readout", "T1_SPEED_LIMIT", "VirtualController",
]
