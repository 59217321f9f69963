"""Identifiers for controller languages: sanitised, short enough, not reserved, unique.

KRL and RAPID are case-insensitive, so `Home` and `HOME` collide; both limit the length
(KRL 24 characters, RAPID 32). A `NameTable` hands out one name per (kind, original) and keeps
handing out the same one, so a point used by ten moves keeps its name; what it had to change
is listed by `renamed()` for the post-processor to report.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Iterable

_INVALID = re.compile(r"[^A-Za-z0-9_]")
_PREFIXES: dict[tuple[str, ...], tuple[int, tuple[str, ...]]] = {}  # prefixes -> (the room the longest takes, upper case)


@dataclass(frozen=True)
class NameRules:
    """What a language allows. `reserved` is compared case-insensitively."""

    max_length: int
    reserved: frozenset[str] = frozenset()
    first_letter: bool = True  # RAPID: must start with a letter; KRL also allows '_'
    fallback: str = "P"  # put in front of names that do not start as required

    def __post_init__(self) -> None:
        object.__setattr__(self, "reserved", frozenset(w.upper() for w in self.reserved))


def sanitise(original: str, rules: NameRules, room: int = 0) -> str:
    """Characters the language accepts, a valid first character, at most max_length - room long."""
    name = _INVALID.sub("_", original) or rules.fallback
    first = name[0]
    if first.isdigit() or (rules.first_letter and first == "_"):
        name = rules.fallback + name
    return name[: rules.max_length - room]


@dataclass
class NameTable:
    """Unique names in one namespace (a KRL module, a RAPID module)."""

    rules: NameRules
    _taken: set[str] = field(default_factory=set)
    _given: dict[tuple[str, str], str] = field(default_factory=dict)
    _renamed: list[tuple[str, str, str]] = field(default_factory=list)

    def reserve(self, names: Iterable[str]) -> None:
        """Names used by the generated text itself (system variables, predefined data)."""
        self._taken.update(n.upper() for n in names)

    def is_free(self, name: str) -> bool:
        key = name.upper()
        return key not in self._taken and key not in self.rules.reserved

    def take(self, name: str) -> bool:
        """Reserve `name` if it is free; whether it was."""
        key = name.upper()
        if key in self._taken or key in self.rules.reserved:
            return False
        self._taken.add(key)
        return True

    def name(self, original: str, kind: str = "", prefixes: tuple[str, ...] = ("",)) -> str:
        """The name for `original`. With prefixes (KRL's X/F for a point), every prefixed form
        must be free and fit; the base name is returned and all forms are taken."""
        key = (kind, original)
        known = self._given.get(key)
        if known is not None:
            return known
        spec = _PREFIXES.get(prefixes)
        if spec is None:
            spec = _PREFIXES[prefixes] = (max(len(p) for p in prefixes), tuple(p.upper() for p in prefixes))
        room, upper_prefixes = spec
        rules = self.rules
        if (len(original) <= rules.max_length - room and original.isascii() and original.isidentifier()
                and not (rules.first_letter and original[0] == "_")):
            # the usual case, [A-Za-z_][A-Za-z0-9_]*: the name stands as it is, if all its forms are free
            upper = original.upper()
            if len(upper_prefixes) == 1:
                forms = (upper_prefixes[0] + upper,)
            elif len(upper_prefixes) == 2:  # KRL's X and F
                forms = (upper_prefixes[0] + upper, upper_prefixes[1] + upper)
            else:
                forms = tuple(p + upper for p in upper_prefixes)
            taken = self._taken
            if taken.isdisjoint(forms) and rules.reserved.isdisjoint(forms):
                taken.update(forms)
                self._given[key] = original
                return original
        base = sanitise(original, rules, room)
        candidate, n = base, 0
        while not all(self.is_free(p + candidate) for p in prefixes):
            n += 1
            suffix = f"_{n}"
            candidate = base[: rules.max_length - room - len(suffix)] + suffix
        self._taken.update((p + candidate).upper() for p in prefixes)
        self._given[key] = candidate
        if candidate != original:
            self._renamed.append((kind, original, candidate))
        return candidate

    def renamed(self) -> list[tuple[str, str, str]]:
        """(kind, original, written) for every name that had to change."""
        return list(self._renamed)
