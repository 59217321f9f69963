"""The virtual robot controller behind the teach pendant: modes, enabling switch, E-stop, drives,
overrides, jogging, program pointer, step / run / BCO, teaching and the message list.

    from olp.controller import VirtualController
    ctl = VirtualController(cell, program)
    ctl.set_enabling("middle"); ctl.jog_press(0, +1); ctl.step(); ctl.jog_release()

Modules, by the controller's parts: safety and stops (`state`: mode and safety rules, `stops`:
stop categories, which trigger brakes how, the `last_stop` record, `stopping`: carrying them out
and T1 speed monitoring, `speed`: the points it watches, `guard`: limits, singularities and
collisions ahead, its collision slack `clearance`); jogging (`jogging`, its ruckig engine `jog`,
`jog_maps`, `jog_values`); execution (`running`, `executor`, `stepping`, `window`, `path_brake`);
teaching (`teach`); readout (`readout`, the external axes `mechanisms`, the vendors' words
`conventions`, `messages`); hand-guiding (`leadthrough`: the guide, `admittance`: its law,
`guided_step`: a twist as one cycle's joints; `drag`: the operator's hand in a 3D view or on
keys, a virtual spring from the mouse to the TCP). `controller` is the facade over them, `cycle`
runs them one control cycle at a time, `workspace` is what they run.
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
