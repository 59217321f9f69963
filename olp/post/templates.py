"""User-replaceable text templates: string.Template with `@` fields (`@name`, `@{name}`).

`$` and `%` belong to KRL ($OUT[1], %{PE}) and `{}` to its aggregates, so fields use `@`, which
neither KRL nor RAPID uses; `@@` writes a literal `@`.

A plugin ships default templates for its header, footer and each instruction; a user replaces
any of them through `ExportOptions.templates` (or a [templates] table in an options TOML file)
without touching the plugin. A template naming an unknown field fails on first use with the
list of fields it may use.
"""

from __future__ import annotations

import string
from operator import itemgetter
from typing import Callable, Mapping


class TemplateError(ValueError):
    pass


class _Template(string.Template):
    delimiter = "@"


def _compile(name: str, text: str) -> tuple[str, Callable[[Mapping], tuple]]:
    """The template as a %-format string and the function giving its fields' values in order
    from a mapping (one C-level format per use, no parsing and no regex)."""
    out, fields, end = [], [], 0
    for m in _Template.pattern.finditer(text):
        out.append(text[end:m.start()].replace("%", "%%"))
        if m.group("escaped") is not None:
            out.append("@")
        elif m.group("invalid") is not None:
            raise TemplateError(f"template {name!r}: a lone '@' at position {m.start()} (write @@ for a literal @)")
        else:
            out.append("%s")  # format(value, "") is str(value): what str.format wrote
            fields.append(m.group("named") or m.group("braced"))
        end = m.end()
    out.append(text[end:].replace("%", "%%"))
    if not fields:
        values = _no_fields
    elif len(fields) == 1:
        field = fields[0]
        values = lambda mapping: (mapping[field],)  # noqa: E731
    else:
        values = itemgetter(*fields)
    return "".join(out), values


def _no_fields(mapping) -> tuple:
    return ()


class Templates:
    def __init__(self, defaults: Mapping[str, str], overrides: Mapping[str, str] | None = None) -> None:
        overrides = dict(overrides or {})
        unknown = sorted(set(overrides) - set(defaults))
        if unknown:
            raise TemplateError(
                f"there is no template {unknown[0]!r}; the templates are: {', '.join(sorted(defaults))}"
            )
        self.texts = {**defaults, **overrides}
        self.overridden = frozenset(overrides)
        self._compiled = {name: _compile(name, text) for name, text in self.texts.items()}

    def render(self, template: str, /, **fields) -> str:
        return self.fill(template, fields)

    def fill(self, template: str, fields: dict) -> str:
        """render() with the fields as one dict (no copy of them)."""
        text, values = self._compiled[template]
        try:
            return text % values(fields)
        except KeyError as err:
            raise TemplateError(
                f"template {template!r} uses @{{{err.args[0]}}}, which it is not given; "
                f"its fields are: {', '.join(sorted(fields)) or 'none'}"
            ) from None

    def lines(self, template: str, /, **fields) -> list[str]:
        """The rendered template as lines (an empty rendering gives no lines)."""
        text = self.render(template, **fields)
        return text.split("\n") if text else []
