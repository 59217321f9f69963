"""The virtual robot controller behind the teach pendant: modes, enabling switch, E-stop, drives,
overrides, jogging, program pointer, step / run / BCO, teaching and the message list.

    from olp.controller import VirtualController
    ctl = VirtualController(cell, program)
    ctl.set_enabling("middle"); ctl.jog_press(0, +1); ctl.step(); ctl.jog_release()

Modules: `state` (mode and safety rules), `jog` (ruckig jogging), `guard` (limits, singularities,
collisions ahead), `executor` (program execution), `teach` (record, touch up), `messages`,
`speed` (the points T1 monitoring watches), `stops` (stop categories: which trigger brakes how,
the `last_stop` record), `controller` (all of it, one cycle at a time),
`leadthrough` (hand-guiding: the admittance law), `drag` (the operator's hand in a 3D view or
on keys: a virtual spring from the mouse to the TCP).
"""

from olp.controller.controller import ControllerSettings, Readout, VirtualController
from olp.controller.guard import GuardOptions, MotionGuard
from olp.controller.jog_values import CYCLE, INCREMENTS, Increment, JogSpeeds
from olp.controller.leadthrough import FRAMES as GUIDE_FRAMES
from olp.controller.leadthrough import MODES as GUIDE_MODES
from olp.controller.leadthrough import LeadThrough
from olp.controller.messages import Message, MessageList
from olp.controller.state import T1_SPEED_LIMIT, Enabling, Mode
from olp.controller.stops import DEFAULT_REACTIONS, StopCategory, StopRecord

__all__ = [
    "CYCLE", "ControllerSettings", "DEFAULT_REACTIONS", "Enabling", "GUIDE_FRAMES", "GUIDE_MODES", "GuardOptions",
    "INCREMENTS", "Increment", "JogSpeeds", "LeadThrough", "Message", "MessageList", "Mode", "MotionGuard",
    "Readout", "StopCategory", "StopRecord", "T1_SPEED_LIMIT", "VirtualController",
]
