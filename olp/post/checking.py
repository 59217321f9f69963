"""What the plugins' checks share: collecting Issues about a program's instructions."""

from __future__ import annotations

from olp.post.api import Issue
from olp.program.validate import label


class CheckContext:
    """The program being checked and the issues found so far; `once` keys report a thing once."""

    def __init__(self, program, cell, options, issues) -> None:
        self.program, self.cell, self.options, self.issues = program, cell, options, issues
        self.settings = options.settings
        self.seen: set = set()

    def add(self, severity, kind, message, index=None, once=None) -> None:
        if once is not None:
            if once in self.seen:
                return
            self.seen.add(once)
        source = None if index is None else getattr(self.program.instructions[index], "source", None)
        self.issues.append(Issue(severity, kind, message, index, source))

    def where(self, i) -> str:
        return label(self.program, i)
