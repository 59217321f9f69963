"""URDF reader (lxml). Every problem becomes one `OlpError` naming the file and line."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from lxml import etree

from olp.errors import OlpError
from olp.robot.model import JOINT_TYPES, Geometry, Joint, JointLimits, Link, UrdfModel

_PARSER = etree.XMLParser(
    resolve_entities=False, no_network=True, load_dtd=False, huge_tree=False, remove_comments=True
)


def _rpy_matrix(roll: float, pitch: float, yaw: float) -> np.ndarray:
    # URDF rpy is fixed-axis x, then y, then z: R = Rz(yaw) Ry(pitch) Rx(roll), as in the lecture.
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch),
                              math.cos(yaw), math.sin(yaw))
    return np.array([
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ])


class _Reader:
    def __init__(self, path: Path):
        self.path = path

    def fail(self, element, message: str, hint: str | None = None) -> OlpError:
        line = element.sourceline if element is not None else None
        return OlpError(message, file=self.path, line=line, hint=hint)

    def floats(self, element, attr: str, count: int, default: str | None = None) -> tuple[float, ...]:
        text = element.get(attr, default)
        if text is None:
            raise self.fail(element, f"<{element.tag}> needs the attribute {attr!r}")
        try:
            values = tuple(float(v) for v in text.split())
        except ValueError:
            raise self.fail(element, f"{attr}={text!r} is not a list of numbers") from None
        if len(values) != count:
            raise self.fail(element, f"{attr}={text!r} needs {count} numbers, has {len(values)}")
        if not all(math.isfinite(v) for v in values):
            raise self.fail(element, f"{attr}={text!r} contains NaN or infinity",
                            "write finite numbers in metres and radians")
        return values

    def origin(self, parent) -> np.ndarray:
        element = parent.find("origin")
        transform = np.eye(4)
        if element is None:
            return transform
        transform[:3, 3] = self.floats(element, "xyz", 3, "0 0 0")
        transform[:3, :3] = _rpy_matrix(*self.floats(element, "rpy", 3, "0 0 0"))
        return transform

    def mesh_path(self, element, filename: str) -> str:
        base = self.path.parent
        candidates: list[Path] = []
        if filename.startswith("package://"):
            package, _, rest = filename[len("package://"):].partition("/")
            candidates += [base / rest, base.parent / rest]
            candidates += [a / rest for a in base.parents if a.name == package]
        elif filename.startswith("file://"):
            candidates.append(Path(filename[len("file://"):]))
        else:
            candidates.append(base / filename)
        for candidate in candidates:
            if candidate.is_file():
                return str(candidate.resolve())
        raise self.fail(element, f"mesh file {filename!r} not found",
                        f"put the mesh next to the URDF (looked in {', '.join(str(c) for c in candidates[:2])})")

    def geometry(self, holder, materials: dict[str, tuple]) -> Geometry | None:
        geom = holder.find("geometry")
        if geom is None or len(geom) == 0:
            raise self.fail(holder, f"<{holder.tag}> has no <geometry>")
        shape = geom[0]
        origin = self.origin(holder)
        rgba = None
        material = holder.find("material")
        if material is not None:
            color = material.find("color")
            if color is not None:
                rgba = self.floats(color, "rgba", 4)
            elif material.get("name") in materials:
                rgba = materials[material.get("name")]
        if shape.tag == "mesh":
            filename = shape.get("filename")
            if not filename:
                raise self.fail(shape, "<mesh> needs a filename")
            scale = self.floats(shape, "scale", 3, "1 1 1")
            return Geometry("mesh", origin, self.mesh_path(shape, filename), scale=scale, rgba=rgba)
        if shape.tag == "box":
            return Geometry("box", origin, size=self.floats(shape, "size", 3), rgba=rgba)
        if shape.tag == "cylinder":
            size = (self.floats(shape, "radius", 1)[0], self.floats(shape, "length", 1)[0])
            return Geometry("cylinder", origin, size=size, rgba=rgba)
        if shape.tag == "sphere":
            return Geometry("sphere", origin, size=self.floats(shape, "radius", 1), rgba=rgba)
        raise self.fail(shape, f"unsupported geometry <{shape.tag}>", "use mesh, box, cylinder or sphere")

    def link(self, element, materials) -> Link:
        name = element.get("name")
        if not name:
            raise self.fail(element, "<link> without a name")
        visuals = tuple(self.geometry(v, materials) for v in element.findall("visual"))
        collisions = tuple(self.geometry(c, materials) for c in element.findall("collision"))
        mass = 0.0
        mass_el = element.find("inertial/mass")
        if mass_el is not None:
            mass = self.floats(mass_el, "value", 1)[0]
        return Link(name, visuals, collisions, mass, element.sourceline)

    def joint(self, element, link_names: set[str]) -> Joint:
        name = element.get("name")
        if not name:
            raise self.fail(element, "<joint> without a name")
        kind = element.get("type")
        if kind not in JOINT_TYPES:
            raise self.fail(element, f"joint {name!r} has unsupported type {kind!r}",
                            f"olp supports {', '.join(JOINT_TYPES)} joints")
        parent_el, child_el = element.find("parent"), element.find("child")
        if parent_el is None or child_el is None:
            raise self.fail(element, f"joint {name!r} needs <parent link=...> and <child link=...>")
        parent, child = parent_el.get("link"), child_el.get("link")
        for role, link, el in (("parent", parent, parent_el), ("child", child, child_el)):
            if link not in link_names:
                raise self.fail(el, f"joint {name!r}: {role} link {link!r} is not defined",
                                "add the <link> or fix the name")
        axis = np.array([1.0, 0.0, 0.0])
        axis_el = element.find("axis")
        if axis_el is not None:
            axis = np.array(self.floats(axis_el, "xyz", 3))
        norm = float(np.linalg.norm(axis))
        if kind != "fixed" and norm < 1e-9:
            raise self.fail(axis_el if axis_el is not None else element,
                            f"joint {name!r} has a zero axis", "give the axis as a unit vector, e.g. 0 0 1")
        limits = None
        limit_el = element.find("limit")
        if kind in ("revolute", "prismatic"):
            if limit_el is None:
                raise self.fail(element, f"{kind} joint {name!r} needs a <limit>")
            lower, upper = self.floats(limit_el, "lower", 1, "0")[0], self.floats(limit_el, "upper", 1, "0")[0]
            if lower > upper:
                raise self.fail(limit_el, f"joint {name!r}: lower limit {lower} is above upper limit {upper}")
            velocity = self.floats(limit_el, "velocity", 1)[0]
            if velocity <= 0:
                raise self.fail(limit_el, f"joint {name!r}: velocity limit must be positive")
            limits = JointLimits(lower, upper, velocity, self.floats(limit_el, "effort", 1, "0")[0])
        elif kind == "continuous":
            velocity = float("inf")
            if limit_el is not None and limit_el.get("velocity"):
                velocity = self.floats(limit_el, "velocity", 1)[0]
            limits = JointLimits(-math.inf, math.inf, velocity)
        return Joint(name, kind, parent, child, self.origin(element), axis / (norm or 1.0), limits,
                     element.sourceline)


def read_urdf(path: str | Path) -> UrdfModel:
    """Read and validate a URDF: tree structure, numbers, mesh files."""
    path = Path(path)
    try:
        tree = etree.parse(str(path), _PARSER)
    except OSError as err:
        raise OlpError(f"cannot read URDF: {err}", file=path) from None
    except etree.XMLSyntaxError as err:
        line, column = err.position if err.position else (None, None)
        raise OlpError(f"malformed XML: {err.msg}", file=path, line=line, column=column,
                       hint="fix the XML syntax (an unclosed tag or a stray character)") from None
    root = tree.getroot()
    reader = _Reader(path)
    if tree.docinfo.doctype:
        raise reader.fail(root, "DOCTYPE declarations are not allowed in a URDF")
    if root.tag != "robot":
        raise reader.fail(root, f"the root element is <{root.tag}>, a URDF needs <robot>")
    materials = {}
    for m in root.findall("material"):
        color = m.find("color")
        if m.get("name") and color is not None:
            materials[m.get("name")] = reader.floats(color, "rgba", 4)
    links: dict[str, Link] = {}
    for element in root.findall("link"):
        link = reader.link(element, materials)
        if link.name in links:
            raise reader.fail(element, f"link {link.name!r} is defined twice")
        links[link.name] = link
    if not links:
        raise reader.fail(root, "the URDF defines no links")
    joints: dict[str, Joint] = {}
    parent_of: dict[str, Joint] = {}
    for element in root.findall("joint"):
        joint = reader.joint(element, set(links))
        if joint.name in joints:
            raise reader.fail(element, f"joint {joint.name!r} is defined twice")
        if joint.child in parent_of:
            raise reader.fail(element, f"link {joint.child!r} has two parents "
                              f"({parent_of[joint.child].name!r} and {joint.name!r})")
        joints[joint.name] = joint
        parent_of[joint.child] = joint
    roots = [name for name in links if name not in parent_of]
    if len(roots) != 1:
        joint = next(iter(joints.values()), None)
        element = root if joint is None else None
        if not roots:
            raise OlpError("the joints form a cycle: no link is without a parent", file=path,
                           line=joint.line if joint else root.sourceline)
        raise reader.fail(element if element is not None else root,
                          f"the URDF has {len(roots)} root links ({', '.join(roots)}); it needs one tree")
    for name in links:  # a cycle elsewhere leaves links unreachable from the root
        seen, link = set(), name
        while link in parent_of:
            if link in seen:
                raise OlpError(f"the joints form a cycle through link {link!r}", file=path,
                               line=parent_of[link].line)
            seen.add(link)
            link = parent_of[link].parent
    return UrdfModel(root.get("name", path.stem), str(path), links, joints, roots[0])
