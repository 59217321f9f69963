"""Structured programs: routines, calls, loops, conditions, variables; frozen values.

A program's `instructions` are the statements of its main routine; `Program.routines` holds
the named subprograms. A statement is either an instruction of `olp.program.instructions`
(moves, waits, I/O, gripper, comments) or one of the control statements here. Blocks hold
their statements in a tuple (`body`, `then`, `orelse`, ...). Conditions, counters and
assignments are expressions (`olp.program.expressions`).

    For("i", 1, 3, body=(...))        FOR i = 1 TO 3 (bounds inclusive, as KRL and RAPID count)
    While("n < 3", (...))              WHILE; Repeat((...), until="in(done)"): body at least once
    Loop((..., Exit(), ...))           endless LOOP; Exit leaves the innermost loop
    If("in(part_present)", then=(...), elifs=(ElseIf("n > 2", (...)),), orelse=(...))
    Switch("k", (Case((1, 2), (...)),), default=(...))           SWITCH/CASE, RAPID TEST
    Call("pick", (PointRef("P1"), "i * 2"))                       a routine with its arguments
    Assign("n", "n + 1"); Assign("p", PointRef("P1").offset(z=100))
    SetTool("gripper"), SetBase("table"), Halt(), Stop(), Message("text")
    WaitUntil("in(a) and not in(b)", timeout=5.0)   WAIT FOR a condition (KRL WAIT FOR, RAPID WaitUntil)

Variables are declared (`Variable`) at program level (`Program.variables`) or in a routine;
types: bool, int, real, point. A routine's parameters (`Param`) are points or numbers; a point
parameter or variable is used by name where a move names a point (`PointRef("p")`).

Simulation does not read this tree directly: `olp.program.unroll` runs it with an input
scenario into the flat instruction list the planner takes, remembering where each executed
instruction came from.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from olp.cell.model import check_name, check_text
from olp.program.expressions import Bool, Expr, Num, as_expr
from olp.program.instructions import (
    MAX_WAIT, MOVES, Circ, Comment, Gripper, Instruction, Lin, Ptp, SetOutput, SourceLocation, Spline, Wait,
    WaitInput, _in_range, _source_field,
)
from olp.program.targets import CartesianTarget, JointTarget, MoveTarget, Offset, PointRef

TYPES = ("bool", "int", "real", "point")
PARAM_TYPES = ("point", "int", "real", "bool")
MAX_BODY = 100_000


def _body(value, what: str) -> tuple:
    body = tuple(value)
    if len(body) > MAX_BODY:
        raise ValueError(f"{what} has {len(body)} statements, more than {MAX_BODY}")
    for item in body:
        if not isinstance(item, STATEMENTS):
            raise TypeError(f"{what} holds a {type(item).__name__}, which is not a statement")
    return body


def _point_value(value, what: str):
    if isinstance(value, str):
        return PointRef(value)
    if not isinstance(value, (PointRef, CartesianTarget, JointTarget, Offset)):
        raise TypeError(f"{what} is a point name, target or offset, not {type(value).__name__}")
    return value


@dataclass(frozen=True)
class Variable:
    """A declared variable: `type` bool, int, real or point; `initial` an expression (numbers,
    truth values) or a target (points); None: 0, false, or (points) unset until assigned."""

    name: str
    type: str
    initial: Expr | MoveTarget | None = None
    source: SourceLocation | None = _source_field()

    def __post_init__(self) -> None:
        check_name(self.name, "variable")
        if self.type not in TYPES:
            raise ValueError(f"variable {self.name!r}: type must be one of {', '.join(TYPES)}, not {self.type!r}")
        if self.initial is not None:
            if self.type == "point":
                object.__setattr__(self, "initial", _point_value(self.initial, f"point variable {self.name!r}"))
            else:
                object.__setattr__(self, "initial", as_expr(self.initial))


@dataclass(frozen=True)
class Param:
    name: str
    type: str = "point"

    def __post_init__(self) -> None:
        check_name(self.name, "parameter")
        if self.type not in PARAM_TYPES:
            raise ValueError(f"parameter {self.name!r}: type must be one of {', '.join(PARAM_TYPES)}, "
                             f"not {self.type!r}")


@dataclass(frozen=True)
class Routine:
    """A named subprogram (KRL DEF, RAPID PROC) with parameters and local variables."""

    name: str
    params: tuple[Param, ...] = ()
    body: tuple = ()
    variables: tuple[Variable, ...] = ()
    source: SourceLocation | None = _source_field()

    def __post_init__(self) -> None:
        check_name(self.name, "routine")
        object.__setattr__(self, "params", tuple(self.params))
        object.__setattr__(self, "variables", tuple(self.variables))
        object.__setattr__(self, "body", _body(self.body, f"routine {self.name!r}"))
        names = [p.name for p in self.params] + [v.name for v in self.variables]
        for p in self.params:
            if not isinstance(p, Param):
                raise TypeError(f"routine {self.name!r}: a parameter is a Param, not {type(p).__name__}")
        for v in self.variables:
            if not isinstance(v, Variable):
                raise TypeError(f"routine {self.name!r}: a variable is a Variable, not {type(v).__name__}")
        dup = next((n for n in names if names.count(n) > 1), None)
        if dup is not None:
            raise ValueError(f"routine {self.name!r} declares {dup!r} twice (as parameter or variable)")


@dataclass(frozen=True)
class Call:
    """Run routine `routine`; `args` one per parameter: targets (point names as PointRef) for
    point parameters, expressions for numbers and truth values."""

    routine: str
    args: tuple = ()
    source: SourceLocation | None = _source_field()

    def __post_init__(self) -> None:
        check_name(self.routine, "routine")
        args = []
        for a in self.args:
            if isinstance(a, (PointRef, CartesianTarget, JointTarget, Offset)):
                args.append(a)
            else:
                args.append(as_expr(a))
        object.__setattr__(self, "args", tuple(args))


@dataclass(frozen=True)
class For:
    """FOR var = start TO stop STEP step (inclusive bounds; step nonzero, may be negative)."""

    var: str
    start: Expr
    stop: Expr
    step: Expr = Num(1)
    body: tuple = ()
    source: SourceLocation | None = _source_field()

    def __post_init__(self) -> None:
        check_name(self.var, "loop variable")
        for name in ("start", "stop", "step"):
            object.__setattr__(self, name, as_expr(getattr(self, name)))
        if isinstance(self.step, Num) and self.step.value == 0:
            raise ValueError(f"FOR {self.var}: the step must not be 0")
        object.__setattr__(self, "body", _body(self.body, "FOR"))


@dataclass(frozen=True)
class While:
    cond: Expr
    body: tuple = ()
    source: SourceLocation | None = _source_field()

    def __post_init__(self) -> None:
        object.__setattr__(self, "cond", as_expr(self.cond))
        object.__setattr__(self, "body", _body(self.body, "WHILE"))


@dataclass(frozen=True)
class Repeat:
    """REPEAT body UNTIL until: the body runs at least once."""

    body: tuple = ()
    until: Expr = None  # type: ignore[assignment]
    source: SourceLocation | None = _source_field()

    def __post_init__(self) -> None:
        if self.until is None:
            raise ValueError("REPEAT needs an UNTIL condition")
        object.__setattr__(self, "until", as_expr(self.until))
        object.__setattr__(self, "body", _body(self.body, "REPEAT"))


@dataclass(frozen=True)
class Loop:
    """An endless LOOP; an `Exit` inside leaves it."""

    body: tuple = ()
    source: SourceLocation | None = _source_field()

    def __post_init__(self) -> None:
        object.__setattr__(self, "body", _body(self.body, "LOOP"))


@dataclass(frozen=True)
class Exit:
    """Leave the innermost loop (KRL EXIT; RAPID has no EXIT of loops: its post writes a flag)."""

    source: SourceLocation | None = _source_field()


@dataclass(frozen=True)
class ElseIf:
    cond: Expr
    body: tuple = ()
    source: SourceLocation | None = _source_field()

    def __post_init__(self) -> None:
        object.__setattr__(self, "cond", as_expr(self.cond))
        object.__setattr__(self, "body", _body(self.body, "ELSE IF"))


@dataclass(frozen=True)
class If:
    cond: Expr
    then: tuple = ()
    elifs: tuple[ElseIf, ...] = ()
    orelse: tuple = ()
    source: SourceLocation | None = _source_field()

    def __post_init__(self) -> None:
        object.__setattr__(self, "cond", as_expr(self.cond))
        object.__setattr__(self, "then", _body(self.then, "IF"))
        object.__setattr__(self, "elifs", tuple(self.elifs))
        for e in self.elifs:
            if not isinstance(e, ElseIf):
                raise TypeError(f"an IF's further branches are ElseIf, not {type(e).__name__}")
        object.__setattr__(self, "orelse", _body(self.orelse, "ELSE"))

    @property
    def branches(self) -> tuple[str, ...]:
        """Names of its branches for coverage: 'then', 'elif 1', ..., 'else' (always listed)."""
        return ("then",) + tuple(f"elif {k}" for k in range(1, len(self.elifs) + 1)) + ("else",)


@dataclass(frozen=True)
class Case:
    """One case of a SWITCH: the constant values (ints, or truth values) it takes."""

    values: tuple
    body: tuple = ()
    source: SourceLocation | None = _source_field()

    def __post_init__(self) -> None:
        values = tuple(as_expr(v) for v in (self.values if isinstance(self.values, (tuple, list))
                                              else (self.values,)))
        if not values:
            raise ValueError("a CASE needs at least one value")
        for v in values:
            if not isinstance(v, (Num, Bool)):
                raise ValueError(f"a CASE value is a constant, not {v}")
            if isinstance(v, Num) and not isinstance(v.value, int):
                raise ValueError(f"a CASE value is an integer, not {v}")
        object.__setattr__(self, "values", values)
        object.__setattr__(self, "body", _body(self.body, "CASE"))


@dataclass(frozen=True)
class Switch:
    """SWITCH on (KRL) / TEST (RAPID): the first case holding the value runs, else `default`."""

    on: Expr
    cases: tuple[Case, ...] = ()
    default: tuple = ()
    source: SourceLocation | None = _source_field()

    def __post_init__(self) -> None:
        object.__setattr__(self, "on", as_expr(self.on))
        object.__setattr__(self, "cases", tuple(self.cases))
        if not self.cases:
            raise ValueError("a SWITCH needs at least one CASE")
        seen = set()
        for c in self.cases:
            if not isinstance(c, Case):
                raise TypeError(f"a SWITCH holds Case values, not {type(c).__name__}")
            for v in c.values:
                if v in seen:
                    raise ValueError(f"SWITCH: the value {v} is in two cases")
                seen.add(v)
        object.__setattr__(self, "default", _body(self.default, "DEFAULT"))

    @property
    def branches(self) -> tuple[str, ...]:
        return tuple(f"case {' '.join(str(v) for v in c.values)}" for c in self.cases) + ("default",)


@dataclass(frozen=True)
class Assign:
    """var = value: an expression, or for a point variable a target (point name, offset)."""

    var: str
    value: Expr | MoveTarget
    source: SourceLocation | None = _source_field()

    def __post_init__(self) -> None:
        check_name(self.var, "variable")
        if not isinstance(self.value, (PointRef, CartesianTarget, JointTarget, Offset)):
            object.__setattr__(self, "value", as_expr(self.value))


@dataclass(frozen=True)
class SetTool:
    """The active tool from here on (KRL `$TOOL`, RAPID's tool argument). Moves still name their
    tool; the simulation reports a move whose tool differs from the active one."""

    tool: str
    source: SourceLocation | None = _source_field()

    def __post_init__(self) -> None:
        check_name(self.tool, "tool")


@dataclass(frozen=True)
class SetBase:
    """The active base (work object) from here on (KRL `$BASE`, RAPID's \\WObj)."""

    frame: str
    source: SourceLocation | None = _source_field()

    def __post_init__(self) -> None:
        check_name(self.frame, "frame")


@dataclass(frozen=True)
class Halt:
    """Pause (KRL HALT, RAPID Stop): the operator restarts; the simulation goes on and notes it."""

    source: SourceLocation | None = _source_field()


@dataclass(frozen=True)
class Stop:
    """End the program here (RAPID EXIT, KRL's end of the main routine)."""

    source: SourceLocation | None = _source_field()


@dataclass(frozen=True)
class Message:
    """A message for the operator (KRL MsgNotify, RAPID TPWrite)."""

    text: str
    source: SourceLocation | None = _source_field()

    def __post_init__(self) -> None:
        check_text(self.text, "message")


@dataclass(frozen=True)
class WaitUntil:
    """Wait until the condition `cond` holds (KRL `WAIT FOR (NOT $IN[4]) AND $IN[3]`, RAPID
    `WaitUntil`); give up after `timeout` s (None = forever). A wait for one input is the
    instruction WaitInput; this is for conditions of several inputs, outputs and variables."""

    cond: Expr
    timeout: float | None = None
    source: SourceLocation | None = _source_field()

    def __post_init__(self) -> None:
        object.__setattr__(self, "cond", as_expr(self.cond))
        if self.timeout is not None:
            object.__setattr__(self, "timeout", _in_range(self.timeout, 0.0, MAX_WAIT, "timeout", "s"))


CONTROL = (For, While, Repeat, Loop, Exit, If, Switch, Call, Assign, SetTool, SetBase, Halt, Stop, Message,
           WaitUntil)

INSTRUCTIONS = (Ptp, Lin, Circ, Spline, Wait, SetOutput, WaitInput, Gripper, Comment)
STATEMENTS = INSTRUCTIONS + CONTROL
Statement = Instruction | For | While | Repeat | Loop | Exit | If | Switch | Call | Assign | SetTool | SetBase | \
    Halt | Stop | Message | WaitUntil

KEYWORDS = {For: "FOR", While: "WHILE", Repeat: "REPEAT", Loop: "LOOP", Exit: "EXIT", If: "IF", Switch: "SWITCH",
            Call: "CALL", Assign: "=", SetTool: "TOOL", SetBase: "BASE", Halt: "HALT", Stop: "STOP",
            Message: "MESSAGE", WaitUntil: "WAIT FOR"}


def is_control(statement) -> bool:
    return isinstance(statement, CONTROL)


def blocks_of(statement) -> list[tuple[str, tuple]]:
    """(branch name, body) of each block a statement holds, in order (empty for simple ones)."""
    if isinstance(statement, (For, While, Repeat, Loop)):
        return [("body", statement.body)]
    if isinstance(statement, If):
        return [("then", statement.then)] + [(f"elif {k}", e.body) for k, e in enumerate(statement.elifs, 1)] + \
            [("else", statement.orelse)]
    if isinstance(statement, Switch):
        return [(name, c.body) for name, c in zip(statement.branches, statement.cases)] + \
            [("default", statement.default)]
    return []


def walk(body, path: tuple = ()):
    """(path, statement) for every statement of a body, depth first; a path is a tuple of
    indices and branch names: (3, 'then', 0) = the first statement of the IF at index 3."""
    for i, statement in enumerate(body):
        here = path + (i,)
        yield here, statement
        for name, inner in blocks_of(statement):
            yield from walk(inner, here + (name,))


_PLAIN_TARGETS = frozenset((PointRef, CartesianTarget, JointTarget))  # targets that are no Offset


def is_structured(program) -> bool:
    """True when a program uses anything beyond format 1 (then it is saved as format 2)."""
    if program.routines or program.variables or program.globals or program.scenarios:
        return True
    from olp.program.instructions import targets_of

    plain = _PLAIN_TARGETS
    for s in program.instructions:  # a plain loop: an export asks this of 10,000-move programs
        kind = type(s)
        if (kind is Ptp or kind is Lin) and type(s.target) in plain:  # the usual move, by exact types
            continue
        if isinstance(s, CONTROL):
            return True
        if isinstance(s, MOVES):
            for t in targets_of(s):
                if isinstance(t, Offset):
                    return True
    return False
