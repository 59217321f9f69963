"""RAPID text: statements (joined across lines up to ';'), comments and argument lists."""

from __future__ import annotations

import re
from dataclasses import dataclass

from olp.program.instructions import SourceLocation

BLOCK = re.compile(r"^(MODULE|ENDMODULE|PROC|ENDPROC|FUNC|ENDFUNC|TRAP|ENDTRAP|IF|ELSE|ELSEIF|ENDIF|FOR|ENDFOR|"
                   r"WHILE|ENDWHILE|TEST|CASE|DEFAULT|ENDTEST|ERROR|UNDO|BACKWARD|RECORD|ENDRECORD)\b", re.I)
DECL = re.compile(r"^(?:LOCAL\s+|TASK\s+)*(CONST|PERS|VAR)\s+(\w+)\s+(\w+)\s*(?::=\s*(.*))?$", re.I | re.S)


@dataclass
class Statement:
    text: str
    where: SourceLocation
    comment: bool = False


def statements(text: str, display: str):
    """Statements (joined across lines until ';', or block lines) and comment lines, with lines."""
    buffer, start = "", 0
    for n, raw in enumerate(text.split("\n"), 1):
        code, comment = split_comment(raw)
        code = code.strip()
        if comment is not None and not code and not buffer:
            yield Statement(comment, SourceLocation(display, n), comment=True)
            continue
        if not code:
            continue
        if not buffer:
            start = n
        buffer = f"{buffer} {code}" if buffer else code
        if buffer.endswith(";") or BLOCK.match(buffer) or buffer.upper().endswith("THEN"):
            yield Statement(buffer, SourceLocation(display, start))
            buffer = ""
    if buffer:
        yield Statement(buffer, SourceLocation(display, start))


def split_comment(line: str) -> tuple[str, str | None]:
    quoted = False
    for i, ch in enumerate(line):
        if ch == '"':
            quoted = not quoted
        elif ch == "!" and not quoted:
            return line[:i], line[i + 1:]
    return line, None


def arguments(text: str) -> tuple[list[str], dict[str, str]]:
    """' p10, v100, z10, tool1 \\WObj:=wobj1' -> (['p10', 'v100', 'z10', 'tool1'], {'WOBJ': 'wobj1'})."""
    args, options, current, depth, quoted = [], {}, "", 0, False
    pieces: list[str] = []
    if not any(c in text for c in '[("'):  # nothing nested: split at once
        pieces = [p for chunk in text.split(",") for p in chunk.replace("\\", ",\\").split(",")]
        text = ""
    for ch in text:
        if ch == '"':
            quoted = not quoted
        elif not quoted and ch in "[(":
            depth += 1
        elif not quoted and ch in "])":
            depth -= 1
        if not quoted and depth == 0 and ch in ",\\":
            pieces.append(current)
            current = "\\" if ch == "\\" else ""
            continue
        current += ch
    pieces.append(current)
    for piece in pieces:
        piece = piece.strip()
        if piece.startswith("\\"):
            name, _, value = piece[1:].partition(":=")
            options[name.strip().upper()] = value.strip()
        elif piece:
            args.append(piece)
    return args, options
