"""Text that a controller file can hold: its encoding, no line breaks inside one comment."""

from __future__ import annotations


def encodable(text: str, encoding: str) -> tuple[str, bool]:
    """`text` with every character the encoding lacks replaced by '?'; and whether any was."""
    try:
        text.encode(encoding)
        return text, False
    except UnicodeEncodeError:
        return "".join(c if _fits(c, encoding) else "?" for c in text), True


def _fits(char: str, encoding: str) -> bool:
    try:
        char.encode(encoding)
        return True
    except UnicodeEncodeError:
        return False
