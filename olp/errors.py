"""The one error type users see: a message with where it happened and what to do.

Anything a user can get wrong (a file, an argument) raises an `OlpError`; the CLI prints it as
`file:line:column: error: message` plus a hint and exits with code 2, never with a traceback.
"""

from __future__ import annotations

from pathlib import Path


class OlpError(Exception):
    """A problem the user can fix. `file`, `line`, `column` locate it; `hint` says what to do."""

    def __init__(
        self,
        message: str,
        *,
        file: str | Path | None = None,
        line: int | None = None,
        column: int | None = None,
        hint: str | None = None,
    ) -> None:
        super().__init__(message)
        self.message = message
        self.file = str(file) if file is not None else None
        self.line = line
        self.column = column
        self.hint = hint

    @property
    def location(self) -> str:
        parts = [p for p in (self.file, self.line, self.column) if p is not None]
        return ":".join(str(p) for p in parts)

    def __str__(self) -> str:
        text = f"{self.location}: {self.message}" if self.location else self.message
        if self.hint:
            text += f"\n  hint: {self.hint}"
        return text
