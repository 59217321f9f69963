"""One kind enumeration in one spelling: every kind olp creates or compares is in olp.issues.KINDS.

The source tree is read with `ast`: every string passed as the kind of an `Issue` or of a helper
that passes its `kind` on to one (found by following the `kind` parameter, so new helpers are
covered), kinds unpacked from literal tuples in a loop, kinds of the records that become issues
(sweep episodes, teach point problems), and kinds compared with issues' `.kind` in code and tests.
"""

from __future__ import annotations

import ast
import functools
import re
from pathlib import Path

import pytest

from olp.issues import CALIBRATION, CHECKS, EXPORT, GROUPS, IMPORT, KINDS, PLANNING, Issue, check_kind

ROOT = Path(__file__).resolve().parents[1]
TREES = ("olp", "postprocessors", "tests", "bench", "scripts")
# Records whose `kind` becomes an Issue's kind (class name -> position of `kind` in its fields).
CARRIERS = {"Episode": 1, "PointProblem": 1}
# Names of collections of issues in comprehensions ('for i in result.issues').
ISSUE_LISTS = re.compile(r"(issues|warnings|errors|of_kind)\b")


def _files():
    for tree in TREES:
        for path in sorted((ROOT / tree).rglob("*.py")):
            if ".venv" not in path.parts and path != Path(__file__).resolve():  # this file makes bad kinds
                yield path


def _parsed():
    out = []
    for path in _files():
        try:
            out.append((path.relative_to(ROOT).as_posix(), ast.parse(path.read_text(encoding="utf-8"))))
        except SyntaxError:  # not this test's business (e.g. a fuzz corpus file)
            continue
    return out


PARSED = _parsed()


def _name(func) -> str | None:
    return func.id if isinstance(func, ast.Name) else func.attr if isinstance(func, ast.Attribute) else None


def _arg(call: ast.Call, position: int | None, keyword: str = "kind"):
    for kw in call.keywords:
        if kw.arg == keyword:
            return kw.value
    if position is not None and position < len(call.args) and not any(
            isinstance(a, ast.Starred) for a in call.args[:position + 1]):
        return call.args[position]
    return None


def _functions(tree):
    """(function node, position of its `kind` parameter as callers pass it) for every def with one."""
    for cls in [n for n in ast.walk(tree) if isinstance(n, ast.ClassDef)] + [tree]:
        for node in cls.body:
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                names = [a.arg for a in node.args.posonlyargs + node.args.args]
                if "kind" in names:
                    offset = 1 if names and names[0] in ("self", "cls") else 0
                    yield node, names.index("kind") - offset
                elif any(a.arg == "kind" for a in node.args.kwonlyargs):
                    yield node, None
    for node in ast.walk(tree):  # nested helpers
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            for inner in node.body:
                if isinstance(inner, (ast.FunctionDef, ast.AsyncFunctionDef)):
                    names = [a.arg for a in inner.args.posonlyargs + inner.args.args]
                    if "kind" in names:
                        yield inner, names.index("kind")


def _helpers() -> dict[tuple[str | None, str], set]:
    """Issue and every function that hands its `kind` parameter on to an Issue (or to such a
    function): (file, name) and (None, name) -> the positions callers pass the kind at."""
    helpers: dict[tuple[str | None, str], set] = {(None, "Issue"): {1}}
    candidates = [(rel, fn, pos) for rel, tree in PARSED for fn, pos in _functions(tree)]
    changed = True
    while changed:
        changed = False
        for rel, fn, pos in candidates:
            if pos in helpers.get((rel, fn.name), ()):
                continue
            for call in (n for n in ast.walk(fn) if isinstance(n, ast.Call)):
                if any(isinstance(arg := _arg(call, p), ast.Name) and arg.id == "kind"
                       for p in _positions(helpers, rel, _name(call.func))):
                    for key in ((rel, fn.name), (None, fn.name)):
                        helpers.setdefault(key, set()).add(pos)
                    changed = True
                    break
    return helpers


def _positions(helpers, rel: str, name: str | None) -> set:
    """Where a call of `name` in file `rel` passes a kind: the helper of that name in the same
    file if there is one (solve._issue and a writer's _issue differ), else any helper's."""
    return helpers.get((rel, name)) or helpers.get((None, name), set())


HELPERS = _helpers()


def _strings(node) -> list[str] | None:
    """The string constants `node` can be (a literal, a conditional of literals), or None."""
    if isinstance(node, ast.Constant) and isinstance(node.value, str):
        return [node.value]
    if isinstance(node, ast.IfExp):
        a, b = _strings(node.body), _strings(node.orelse)
        return None if a is None or b is None else a + b
    return None


def _loop_values(scope, name: str) -> list[str]:
    """Strings a loop variable `name` takes from a literal sequence of tuples in `scope`, and
    strings assigned to it."""
    out = []
    for node in ast.walk(scope):
        if isinstance(node, (ast.For, ast.comprehension)) and isinstance(node.target, ast.Tuple) \
                and isinstance(node.iter, (ast.Tuple, ast.List)):
            slots = [k for k, t in enumerate(node.target.elts) if isinstance(t, ast.Name) and t.id == name]
            for row in node.iter.elts:
                if slots and isinstance(row, (ast.Tuple, ast.List)):
                    out += _strings(row.elts[slots[0]]) or []
        elif isinstance(node, ast.Assign) and any(isinstance(t, ast.Name) and t.id == name for t in node.targets):
            out += _strings(node.value) or []
    return out


@functools.cache
def _enclosing_functions(tree):
    parents = {}
    for node in ast.walk(tree):
        for child in ast.iter_child_nodes(node):
            parents[child] = node
    return parents


@functools.cache
def created_kinds():
    """(file:line, kind) for every kind passed to an Issue or an issue helper, or to a record
    whose kind becomes one; and (file:line, source) of kinds that are neither."""
    found, indirect = [], []
    for rel, tree in PARSED:
        parents = _enclosing_functions(tree)
        for call in (n for n in ast.walk(tree) if isinstance(n, ast.Call)):
            name = _name(call.func)
            if isinstance(call.func, ast.Attribute) and ast.unparse(call.func.value) == "pytest":
                continue  # pytest.skip(reason)
            positions = _positions(HELPERS, rel, name) | ({CARRIERS[name]} if name in CARRIERS else set())
            if not positions:
                continue
            for position in positions:
                arg = _arg(call, position)
                if arg is None:
                    continue
                where = f"{rel}:{call.lineno}"
                values = _strings(arg)
                if values is not None:
                    found += [(where, v) for v in values]
                elif isinstance(arg, ast.Name):
                    scope = parents.get(call)
                    while scope is not None and not isinstance(scope, (ast.FunctionDef, ast.AsyncFunctionDef)):
                        scope = parents.get(scope)
                    params = {a.arg for a in scope.args.args + scope.args.kwonlyargs} if scope else set()
                    values = _loop_values(scope or tree, arg.id)
                    if values:
                        found += [(where, v) for v in values]
                    elif arg.id not in params and name == "Issue":  # a helper's parameter: see its callers
                        indirect.append((where, ast.unparse(arg)))
                elif name == "Issue" and not (isinstance(arg, ast.Attribute) and arg.attr == "kind"):
                    indirect.append((where, ast.unparse(arg)))  # (a carrier's kind is checked where it is made)
    return found, indirect


def _over_issues(comp) -> bool:
    return any(ISSUE_LISTS.search(ast.unparse(g.iter)) for g in comp.generators)


def _kind_side(node, scope) -> bool:
    """`issue.kind`, `i["kind"]`, a comprehension of issues' kinds, or a name bound to one in `scope`."""
    if isinstance(node, ast.Attribute) and node.attr == "kind":
        return True
    if isinstance(node, ast.Subscript) and isinstance(node.slice, ast.Constant) and node.slice.value == "kind":
        return True
    if isinstance(node, (ast.ListComp, ast.SetComp, ast.GeneratorExp)) and _over_issues(node):
        return _kind_side(node.elt, scope) or (isinstance(node.elt, ast.Tuple)
                                               and any(_kind_side(e, scope) for e in node.elt.elts))
    if isinstance(node, ast.Name) and scope is not None:
        return any(isinstance(a, ast.Assign) and any(isinstance(t, ast.Name) and t.id == node.id for t in a.targets)
                   and isinstance(a.value, (ast.ListComp, ast.SetComp)) and _kind_side(a.value, None)
                   for a in ast.walk(scope))
    return False


def _about_issues(node, parents) -> bool:
    """Whether `node` sits in a comprehension over issues, warnings or errors."""
    while node is not None:
        if isinstance(node, (ast.ListComp, ast.SetComp, ast.GeneratorExp, ast.DictComp)) and _over_issues(node):
            return True
        node = parents.get(node)
    return False


def _scope(node, parents):
    while node is not None and not isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Module)):
        node = parents.get(node)
    return node


def compared_kinds():
    """(file:line, kind) for every string compared with an issue's kind: `i.kind == "reach"`,
    `[w.kind for w in traj.warnings] == ["zone_ignored"]`, `report.of_kind("collision")`,
    `issues_of(result, "advance_stop")`, `i["kind"] == "collision"` over a report's issues."""
    out = []
    for rel, tree in PARSED:
        parents = _enclosing_functions(tree)
        for node in ast.walk(tree):
            if isinstance(node, ast.Call) and _name(node.func) in ("of_kind", "issues_of"):
                for arg in node.args:
                    out += [(f"{rel}:{node.lineno}", v) for v in _strings(arg) or []]
            if not isinstance(node, ast.Compare):
                continue
            sides = [node.left, *node.comparators]
            scope = _scope(node, parents)
            kind_sides = [s for s in sides if _kind_side(s, scope)]
            if not kind_sides:
                continue
            plain = [s for s in kind_sides if isinstance(s, (ast.Attribute, ast.Subscript))]
            if plain and not _about_issues(node, parents) and not any(
                    isinstance(s.value, ast.Name) and s.value.id in ("issue", "warning")
                    for s in plain if isinstance(s, ast.Attribute)):
                continue  # a geometry's, a move's, a part's kind ...
            for side in sides:
                if side in kind_sides:
                    continue
                items = side.elts if isinstance(side, (ast.Tuple, ast.List, ast.Set)) else [side]
                for item in items:
                    if isinstance(item, ast.Tuple):  # [(w.kind, w.instruction)] == [("zero_length_move", 0)]
                        item = item.elts[0]
                    out += [(f"{rel}:{node.lineno}", v) for v in _strings(item) or []]
    return out


def test_the_groups_share_no_kind_and_make_up_the_enumeration():
    seen = [k for group in GROUPS.values() for k in group]
    assert len(seen) == len(set(seen)) == len(KINDS)
    assert set(KINDS) == set(PLANNING) | set(CHECKS) | set(EXPORT) | set(IMPORT) | set(CALIBRATION)


def test_every_kind_is_snake_case_with_one_line_of_meaning():
    for kind, meaning in KINDS.items():
        assert re.fullmatch(r"[a-z][a-z0-9]*(_[a-z0-9]+)*", kind), kind
        assert meaning and "\n" not in meaning and not meaning.endswith("."), kind


def test_the_walk_finds_the_helpers_and_the_creation_sites():
    assert {"Issue", "_issue", "_once", "add", "skip", "_warn"} <= {name for _, name in HELPERS}
    found, _ = created_kinds()
    sites = {(where.split(":")[0], kind) for where, kind in found}
    for expected in [("postprocessors/kuka_krl/check.py", "advance_stop"), ("olp/post/solve.py", "reach"),
                     ("olp/post/importing.py", "reach"), ("olp/motion/blending.py", "zone_shrunk"),
                     ("olp/sim/motion_checks.py", "joint_limit_margin"), ("olp/sim/sweep.py", "clearance"),
                     ("olp/teach/reach.py", "singularity"), ("postprocessors/abb_rapid/reader.py", "unknown_data"),
                     ("olp/motion/planner.py", "zone_ignored")]:
        assert expected in sites, expected
    assert len(found) > 150


def test_every_created_kind_is_in_the_enumeration():
    found, indirect = created_kinds()
    unknown = sorted({(where, kind) for where, kind in found if kind not in KINDS and not _plugin_kind(kind)})
    assert not unknown, f"kinds not in olp.issues.KINDS (add them there, snake_case): {unknown}"
    assert not indirect, f"issue kinds the walk cannot read (pass a literal, or a literal tuple in a loop): {indirect}"


def test_every_compared_kind_is_in_the_enumeration():
    compared = compared_kinds()
    assert any(kind == "zero_length_move" for _, kind in compared)  # olp/motion/cycle.py
    assert any(kind == "advance_stop" for _, kind in compared)  # tests/post/test_behaviour.py
    unknown = sorted({(where, kind) for where, kind in compared if kind not in KINDS and not _plugin_kind(kind)})
    assert not unknown, f"compared with an issue's kind but not in olp.issues.KINDS: {unknown}"


def _plugin_kind(kind: str) -> bool:
    try:
        return "." in check_kind(kind)
    except ValueError:
        return False


def test_the_planners_error_kinds_are_planning_kinds():
    from olp.motion import errors

    def subclasses(cls):
        for sub in cls.__subclasses__():
            yield sub
            yield from subclasses(sub)

    kinds = {errors.MotionError.kind} | {c.kind for c in subclasses(errors.MotionError)}
    assert kinds <= set(KINDS), kinds - set(KINDS)


def test_every_kind_in_the_enumeration_is_reported_somewhere():
    from olp.motion import errors

    found, _ = created_kinds()
    made = {kind for _, kind in found} | {errors.MotionError.kind} | {
        c.kind for c in vars(errors).values() if isinstance(c, type) and issubclass(c, errors.MotionError)}
    assert set(KINDS) <= made, f"kinds nothing reports (remove them from olp.issues): {set(KINDS) - made}"


def test_report_tables_use_the_enumeration():
    from olp.sim.report import CHECKS as REPORT_CHECKS
    from olp.sim.report import KIND_CHECK
    from olp.testing import HINTS

    assert set(REPORT_CHECKS) <= set(CHECKS)
    assert set(KIND_CHECK) | set(KIND_CHECK.values()) <= set(CHECKS)
    assert set(HINTS) <= set(KINDS)


def test_the_report_schema_lists_the_check_kinds():
    """olp/sim/report_schema.md lists every kind a check report holds: the CHECKS group."""
    from olp.sim.report import CHECKS as REPORT_CHECKS

    text = (ROOT / "olp/sim/report_schema.md").read_text(encoding="utf-8")
    table = text.split("## Kinds and their details", 1)[1].split("\n## ", 1)[0]
    listed = set()
    for row in table.splitlines():
        if row.startswith("| `"):
            listed |= set(re.findall(r"`([a-z_]+)`", row.split("|")[1]))
    assert listed == set(CHECKS)
    check_row = next(r for r in text.splitlines() if r.startswith("| `check` |"))
    assert re.findall(r"`([a-z_]+)`", check_row.split("|")[3]) == list(REPORT_CHECKS)


def test_issue_refuses_a_kind_not_in_the_enumeration():
    with pytest.raises(ValueError) as err:
        Issue("warning", "hint-mismatch", "its joints_hint is not a solution of its pose")
    message = str(err.value)
    assert "'hint-mismatch'" in message and "hint_mismatch" in message and "acme.some_kind" in message
    for bad in ("unreachable", "Reach", "", "acme.", ".reach", "acme.Some-Kind", None):
        with pytest.raises(ValueError):
            Issue("error", bad, "no joint solution")


def test_issue_takes_every_kind_and_a_plugins_own_kinds():
    for kind in KINDS:
        assert Issue("info", kind, "m").kind == kind
    assert Issue("info", "acme.weld_schedule", "m").kind == "acme.weld_schedule"
    assert Issue("info", "fixture_csv.checked", "m").kind == "fixture_csv.checked"


def test_an_issue_is_a_frozen_value_with_its_defaults_and_checks():
    import dataclasses

    from olp.issues import Issue

    a = Issue("warning", "clipped", "too big", 3, source="p.script:4")
    assert (a.time, a.bodies, a.links, a.details) == (None, (), (), {})
    assert a == Issue("warning", "clipped", "too big", 3, source="p.script:4", details={"x": 1})  # details not compared
    assert hash(a) == hash(Issue("warning", "clipped", "too big", 3, source="p.script:4"))
    assert str(dataclasses.replace(a, message="other")) == "p.script:4: warning: other"
    assert Issue("info", "split", "m").details is not Issue("info", "split", "m").details
    with pytest.raises(dataclasses.FrozenInstanceError):
        a.kind = "reach"
    with pytest.raises(ValueError, match="severity"):
        Issue("fatal", "reach", "m")
    with pytest.raises(ValueError, match="unknown issue kind"):
        Issue("error", "no_such_kind", "m")
    assert Issue("info", "acme.own_kind", "m").kind == "acme.own_kind"
