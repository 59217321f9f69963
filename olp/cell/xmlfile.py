"""XML files as olp reads and writes them; shared by `olp.cell.io` and `olp.program.io`.

Reading is hardened (no DTD, no entities, no network, no huge trees) and every problem becomes
one `OlpError` with file:line:column. Writing is canonical and atomic.

Numbers: a file holds at most 6 decimals in its own unit (1 nm in mm, 1 micro-degree in deg).
Values are snapped to that grid when read, so load -> save -> load gives the same object and
the same bytes; a value set in Python is rounded to the grid when saved.
"""

from __future__ import annotations

import math
import os
import re
import secrets
from functools import cache
from pathlib import Path

from lxml import etree

from olp.errors import OlpError
from olp.geometry import Pose

FORMAT = "1"
MAX_FILE_BYTES = 50_000_000  # a cell or program file this big is a mistake, not a program

_PARSER_OPTIONS = dict(
    resolve_entities=False,
    no_network=True,
    load_dtd=False,
    dtd_validation=False,
    huge_tree=False,
    remove_comments=True,
    remove_pis=True,
)


# -- numbers ----------------------------------------------------------------------------------


def fmt(value: float) -> str:
    """Canonical text of a number in file units: at most 6 decimals, no trailing zeros."""
    text = f"{value:.6f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def snap(value: float) -> float:
    """The value a file would hold for `value` (see the module docstring)."""
    return float(fmt(value))


# -- reading ----------------------------------------------------------------------------------


class XmlFile:
    """A parsed file: its tree plus what is needed to point at a line and column in it."""

    def __init__(self, path: Path, root: etree._Element, text: str) -> None:
        self.path = path
        self.root = root
        self.lines = text.splitlines()

    def locate(self, element: etree._Element, attribute: str | None = None) -> tuple[int, int]:
        """(line, column), both from 1, of an element's start tag or of one of its attributes."""
        line = element.sourceline or 1
        i = line - 1
        if i >= len(self.lines):
            return line, 1
        col = self.lines[i].find(f"<{element.tag}")
        col = 0 if col < 0 else col
        if attribute is None:
            return line, col + 1
        # Attributes may continue on the following lines of a multi-line start tag.
        start = col
        for j in range(i, min(i + 20, len(self.lines))):
            k = _find_attribute(self.lines[j], attribute, start)
            if k >= 0:
                return j + 1, k + 1
            if ">" in self.lines[j][start:]:
                break
            start = 0
        return line, col + 1

    def error(
        self, message: str, element: etree._Element, attribute: str | None = None, hint=None
    ) -> OlpError:
        line, column = self.locate(element, attribute)
        return OlpError(message, file=self.path, line=line, column=column, hint=hint)


def _find_attribute(text: str, name: str, start: int) -> int:
    k = start
    while True:
        k = text.find(name, k)
        if k < 0:
            return -1
        before = text[k - 1] if k > 0 else " "
        after = text[k + len(name) :].lstrip()
        if before.isspace() and after.startswith("="):
            return k
        k += len(name)


def read(path: str | Path, root_tag: str, schema_file: Path) -> XmlFile:
    """Parse and schema-check `path`; raise one OlpError (file:line:col + hint) on any problem."""
    path = Path(path)
    what = root_tag  # 'cell' or 'program', for the messages
    try:
        size = path.stat().st_size
        if size > MAX_FILE_BYTES:
            raise OlpError(
                f"file is {size} bytes; olp reads {what} files of at most {MAX_FILE_BYTES}",
                file=path,
                hint="split it into smaller files",
            )
        data = path.read_bytes()
    except FileNotFoundError:
        raise OlpError("no such file", file=path, hint=f"check the path of the {what} file") from None
    except IsADirectoryError:
        raise OlpError("is a folder, not a file", file=path, hint=f"give the {what} XML file") from None
    except OSError as err:
        raise OlpError(f"cannot read: {err.strerror}", file=path) from None
    text = data.decode("utf-8", errors="replace")
    _reject_doctype(path, text)
    parser = etree.XMLParser(**_PARSER_OPTIONS)
    try:
        root = etree.fromstring(data, parser=parser, base_url=None)
    except etree.XMLSyntaxError as err:
        line, column = err.position if err.position else (None, None)
        raise OlpError(
            f"malformed XML: {err.msg}",
            file=path,
            line=line or 1,
            column=column or 1,
            hint="fix the XML syntax (matching tags, quoted attributes, & written as &amp;)",
        ) from None
    xml = XmlFile(path, root, text)
    if root.tag != root_tag:
        raise xml.error(
            f"expected a <{root_tag}> file, found <{root.tag}>",
            root,
            hint=f"give a {what} file; its first element is <{root_tag} format=\"{FORMAT}\" ...>",
        )
    version = root.get("format")
    if version is None:
        raise xml.error(
            f"<{root_tag}> has no format attribute", root, hint=f'add format="{FORMAT}"'
        )
    if version != FORMAT:
        raise xml.error(
            f"format {version!r} is not supported (this olp reads format {FORMAT!r})",
            root,
            "format",
            hint="the file was written by another version of olp; use that version or convert it",
        )
    _validate(xml, schema_file)
    return xml


def _reject_doctype(path: Path, text: str) -> None:
    k = text.find("<!DOCTYPE")
    if k >= 0:
        line = text.count("\n", 0, k) + 1
        column = k - (text.rfind("\n", 0, k) + 1) + 1
        raise OlpError(
            "DOCTYPE declarations are not allowed",
            file=path,
            line=line,
            column=column,
            hint="delete the <!DOCTYPE ...> line; olp files use no DTD or entities",
        )


@cache
def _schema(schema_file: Path) -> etree.XMLSchema:
    return etree.XMLSchema(etree.parse(str(schema_file)))


def _validate(xml: XmlFile, schema_file: Path) -> None:
    schema = _schema(schema_file)
    if schema.validate(etree.ElementTree(xml.root)):
        return
    entry = schema.error_log[0]
    line = entry.line or 1
    column = entry.column or _column_in_line(xml, line, entry.message)
    message = f"not a valid file: {entry.message.rstrip('.')}"
    hint = f"see {schema_file.name} in the olp package for the allowed elements and attributes"
    bad_number = _BAD_NUMBER.match(entry.message)
    if bad_number:  # the commonest slip gets a plain message: speed_mm_s="fast"
        tag, attribute, value, kind = bad_number.groups()
        whole = kind == "integer"
        message = f"<{tag}> {attribute}={value!r} is not a {'whole ' if whole else ''}number"
        hint = f"write a {'whole' if whole else 'decimal'} number, e.g. {'3' if whole else '12.5'}"
    raise OlpError(message, file=xml.path, line=line, column=column, hint=hint)


_BAD_NUMBER = re.compile(
    r"Element '(\w+)', attribute '(\w+)': '(.*)' is not a valid value of the atomic type "
    r"'xs:(double|integer)'",
    re.S,
)


def _column_in_line(xml: XmlFile, line: int, message: str) -> int:
    """libxml2 reports no column for schema errors: find the element or attribute named."""
    text = xml.lines[line - 1] if 0 < line <= len(xml.lines) else ""
    col = -1
    if message.startswith("Element '"):
        tag = message.split("'")[1]
        col = text.find(f"<{tag}")
        if ", attribute '" in message:
            attribute = message.split(", attribute '")[1].split("'")[0]
            k = _find_attribute(text, attribute, max(col, 0))
            col = k if k >= 0 else col
    return col + 1 if col >= 0 else 1


# -- values from attributes -------------------------------------------------------------------


_UNIT = {"_mm": " in mm", "deg": " in degrees"}


class Reader:
    """Typed attribute access on one XmlFile; each failure names the element and attribute."""

    def __init__(self, xml: XmlFile) -> None:
        self.xml = xml

    def number(self, el, name: str, default: float | None = None, unit: str = "") -> float | None:
        text = el.get(name)
        if text is None:
            return default
        try:
            value = float(text)
        except ValueError:
            raise self.xml.error(
                f"{name}={text!r} is not a number", el, name, hint=f"write a decimal number{unit}"
            ) from None
        if not math.isfinite(value):
            raise self.xml.error(
                f"{name}={text!r} is not a finite number",
                el,
                name,
                hint=f"write a decimal number{unit} such as 12.5; NaN and INF are not allowed",
            )
        return snap(value)

    def integer(self, el, name: str) -> int | None:
        text = el.get(name)
        return None if text is None else int(text)  # the schema has checked the digits

    def pose(self, el, limit_m: float = 50.0) -> Pose:
        """A pose from an element with x_mm .. c_deg (absent = 0); None element = identity.

        A position farther than `limit_m` from the origin is reported here, at the coordinate,
        because it almost always is a unit slip (m typed as mm, an extra zero)."""
        if el is None:
            return Pose()
        values = [self.number(el, n, 0.0, _UNIT[n[-3:]]) for n in POSE_ATTRIBUTES]
        distance = math.dist(values[:3], (0.0, 0.0, 0.0)) / 1000.0
        if distance > limit_m:
            worst = max(range(3), key=lambda i: abs(values[i]))
            raise self.xml.error(
                f"<{el.tag}> is {distance:g} m from its frame's origin, more than {limit_m:g} m",
                el,
                POSE_ATTRIBUTES[worst],
                hint="lengths are in mm: check the unit and the number of zeros",
            )
        return pose_from_abc(values)

    def mm(self, el, name: str, default: float | None = None) -> float | None:
        value = self.number(el, name, None, " in mm")
        return default if value is None else value / 1000.0

    def degrees(self, el, name: str, default: float | None = None) -> float | None:
        value = self.number(el, name, None, " in degrees")
        return default if value is None else math.radians(value)

    def boolean(self, el, name: str, default: bool = False) -> bool:
        text = el.get(name)
        return default if text is None else text.strip() in ("true", "1")


# -- poses ------------------------------------------------------------------------------------

POSE_ATTRIBUTES = ("x_mm", "y_mm", "z_mm", "a_deg", "b_deg", "c_deg")


def pose_from_abc(values) -> Pose:
    """A pose from file values (mm, deg), canonicalised so that saving writes these values back.

    The angles are replaced by the triple `to_kuka_abc` gives (B in [-90, 90], C = 0 at gimbal
    lock, 180 rather than -180); without that a file written as A=10 B=90 C=20 would come back
    as A=-10 B=90 C=0 and change on every save.
    """
    first = Pose.from_kuka_abc(*values)
    canonical = [_half_turn(snap(v)) for v in first.to_kuka_abc()]
    return Pose.from_kuka_abc(*values[:3], *canonical[3:])


def _half_turn(deg: float) -> float:
    return 180.0 if deg == -180.0 else deg


def pose_text(pose: Pose) -> list[tuple[str, str]]:
    """The six attributes of a pose, in file order, as canonical text."""
    values = list(pose.to_kuka_abc())
    values[3:] = [_half_turn(snap(v)) for v in values[3:]]
    return [(name, fmt(v)) for name, v in zip(POSE_ATTRIBUTES, values)]


# -- writing ----------------------------------------------------------------------------------


def to_bytes(root: etree._Element) -> bytes:
    """Canonical text: UTF-8, double-quoted declaration, two-space indent, trailing newline."""
    etree.indent(root, space="  ")
    body = etree.tostring(root, encoding="UTF-8", xml_declaration=False, pretty_print=True)
    return b'<?xml version="1.0" encoding="UTF-8"?>\n' + body


def write_atomic(path: str | Path, data: bytes) -> None:
    """Replace `path` by `data` so that a crash at any point leaves either the old or the new file.

    The data goes to a temporary file in the same folder (same file system), is flushed and
    fsynced, and then renamed over the target; the temporary file is removed on any failure.
    """
    path = Path(path)
    folder = path.parent if str(path.parent) else Path(".")
    try:
        mode = path.stat().st_mode & 0o777
    except FileNotFoundError:
        mode = None
    tmp = folder / f".{path.name}.{secrets.token_hex(4)}.tmp"
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
    try:
        try:
            view = memoryview(data)
            while view:
                view = view[os.write(fd, view) :]
            if mode is not None:
                os.fchmod(fd, mode)  # keep the permissions the user gave the old file
            os.fsync(fd)
        finally:
            os.close(fd)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    _fsync_folder(folder)


def _fsync_folder(folder: Path) -> None:
    # Makes the rename itself durable; not possible on every platform, and harmless to skip.
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def save_error(path: Path, err: OSError) -> OlpError:
    return OlpError(
        f"cannot save: {err.strerror or err}",
        file=path,
        hint="check that the folder exists and is writable; the old file is unchanged",
    )
