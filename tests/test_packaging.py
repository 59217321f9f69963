"""Packaging: pyproject lists every package (the list is explicit because robots/, cells/ and
postprocessors/ map into olp), nothing installs a top-level package but olp, the dependency
bounds hold the pinned versions."""

from __future__ import annotations

import tomllib
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def test_every_package_is_listed_in_pyproject():
    listed = set(tomllib.loads((REPO / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    found = {".".join(p.parent.relative_to(REPO).parts) for p in (REPO / "olp").rglob("__init__.py")}
    found |= {".".join(("olp",) + p.parent.relative_to(REPO).parts) for p in (REPO / "postprocessors").rglob("__init__.py")}
    missing = sorted(found - listed)
    assert not missing, f"add these to [tool.setuptools] packages in pyproject.toml: {missing}"


# -- the wheel ---------------------------------------------------------------------------------

import importlib.metadata as metadata  # noqa: E402
import os  # noqa: E402
import shutil  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import zipfile  # noqa: E402

import pytest  # noqa: E402

QT = ("pyside6", "pyside6-essentials", "shiboken6", "pyqtgraph", "pyopengl")
SOURCES = ("pyproject.toml", "setup.py", "README.md", "olp", "postprocessors", "robots", "cells")


def _norm(name: str) -> str:
    import re

    return re.sub(r"[-_.]+", "-", name).lower()


def test_the_dependency_bounds_hold_the_pins():
    """Every dependency (and extra) has lower and upper bounds, and the pinned version is inside them."""
    from packaging.requirements import Requirement

    project = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
    pins = {}
    for line in (REPO / "scripts" / "pins.txt").read_text().splitlines():
        line = line.split("#")[0].strip()
        if line:
            name, _, version = line.partition("==")
            pins[_norm(name)] = version
    requirements = [Requirement(r) for r in project["dependencies"]]
    requirements += [Requirement(r) for extra in project["optional-dependencies"].values() for r in extra]
    for req in requirements:
        operators = {s.operator for s in req.specifier}
        assert ">=" in operators and "<" in operators, f"{req}: give a lower (>=) and an upper (<) bound"
        assert _norm(req.name) in pins, f"{req.name} is not pinned in scripts/pins.txt"
        assert req.specifier.contains(pins[_norm(req.name)]), f"the pin {req.name}=={pins[_norm(req.name)]} is outside {req}"
    assert not {_norm(r.name) for r in map(Requirement, project["dependencies"])} & set(QT), "Qt is for the [gui] extra"
    assert {_norm(Requirement(r).name) for r in project["optional-dependencies"]["gui"]} >= {"pyside6-essentials", "pyqtgraph", "pyopengl"}


def test_demo_cells_are_copied_out_and_refused_over_existing_ones(tmp_path, capsys):
    from olp.cli import main

    assert main(["demo-cells", str(tmp_path / "mine"), "collision_demo"]) == 0
    assert (tmp_path / "mine" / "collision_demo" / "cell.xml").is_file()
    assert (tmp_path / "mine" / "collision_demo" / "programs" / "deburr_naive.xml").is_file()
    assert main(["demo-cells", str(tmp_path / "mine"), "collision_demo"]) == 2
    assert "exists already" in capsys.readouterr().err
    assert main(["demo-cells", str(tmp_path / "mine"), "collision_demo", "--force", "--quiet"]) == 0
    assert main(["demo-cells", str(tmp_path / "mine"), "no_such_cell"]) == 2
    assert "bundled: abb_pick_and_place" in capsys.readouterr().err


def _build_wheel(tmp_path) -> Path:
    """The wheel of a copy of the sources (the build writes build/ and egg-info next to them)."""
    source = tmp_path / "source"
    for name in SOURCES:
        if (REPO / name).is_dir():
            shutil.copytree(REPO / name, source / name,  # (the checkout's built kernel left out: the wheel builds its own)
                            ignore=shutil.ignore_patterns("__pycache__", "*.pyc", "*.so", "*.pyd"))
        else:
            source.mkdir(exist_ok=True)
            shutil.copy2(REPO / name, source / name)
    wheels = tmp_path / "wheels"
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "--no-index",
                    "--disable-pip-version-check", "-q", str(source), "-w", str(wheels)], check=True,
                   capture_output=True, text=True)
    (wheel,) = wheels.glob("olp_robotics-*.whl")
    return wheel


def _closure(requirements) -> list[metadata.Distribution]:
    """The installed distributions `requirements` need (markers evaluated without extras)."""
    from packaging.requirements import Requirement

    seen: dict[str, metadata.Distribution] = {}
    todo = [Requirement(r) for r in requirements]
    while todo:
        req = todo.pop()
        if req.marker is not None and not req.marker.evaluate({"extra": ""}):
            continue
        if _norm(req.name) in seen:
            continue
        dist = metadata.distribution(req.name)
        seen[_norm(req.name)] = dist
        todo += [Requirement(r) for r in dist.requires or ()]
    return list(seen.values())


def _dependency_view(dists, folder: Path) -> None:
    """`folder` holds links to the dev environment's installed files of `dists`, nothing else."""
    folder.mkdir()
    for dist in dists:
        top = {Path(str(f)).parts[0] for f in dist.files or () if not str(f).startswith("..")}
        for name in top:
            target = Path(dist.locate_file(name))
            if target.exists() and not (folder / name).exists():
                (folder / name).symlink_to(target)


@pytest.mark.slow
def test_the_wheel_installs_headless_into_a_fresh_environment(tmp_path):
    """Built from the sources, installed into a new venv without Qt: the demo cells copied out,
    checked, exported as KRL and RAPID; `olp gui` and `olp check-all --scheduler` name their extras. Offline: the dependencies are
    the dev environment's installed files, linked in (only those the wheel's metadata asks for)."""
    wheel = _build_wheel(tmp_path)
    with zipfile.ZipFile(wheel) as archive:
        names = archive.namelist()
        meta = archive.read(next(n for n in names if n.endswith(".dist-info/METADATA"))).decode()
    tops = {n.split("/")[0] for n in names}
    assert {t for t in tops if not t.endswith(".dist-info")} == {"olp"}, "only olp at the top"
    for shipped in ("olp/postprocessors/kuka_krl/__init__.py", "olp/postprocessors/abb_rapid/__init__.py",
                    "olp/sim/report_schema.json", "olp/data/cells/collision_demo/cell.xml",
                    "olp/data/robots/kuka_kr6_r900_sixx/robot.urdf"):
        assert shipped in names, shipped
    assert [n for n in names if n.startswith("olp/robot/_ikkernel.")], "the compiled IK kernel is not in the wheel"
    assert [n for n in names if n.startswith("olp/motion/_toppkernel.")], "the compiled topp kernel is not in the wheel"
    assert [n for n in names if n.startswith("olp/sim/_sweepkernel.")], "the compiled sweep kernel is not in the wheel"
    requires = [line.split(":", 1)[1].strip() for line in meta.splitlines() if line.startswith("Requires-Dist:")]
    assert "Name: olp-robotics" in meta
    dists = _closure(requires)
    assert not {_norm(d.metadata["Name"]) for d in dists} & set(QT), "the headless install pulls in Qt"

    env_dir = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(env_dir)], check=True)
    python = env_dir / "bin" / "python"
    site = Path(subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                               check=True, capture_output=True, text=True).stdout.strip())
    _dependency_view(dists, tmp_path / "deps")
    (site / "olp_test_dependencies.pth").write_text(str(tmp_path / "deps") + "\n")
    pip = [sys.executable, "-m", "pip", "--python", str(python), "--disable-pip-version-check"]
    subprocess.run(pip + ["install", "--no-deps", "--no-index", "-q", str(wheel)], check=True,
                   capture_output=True, text=True)
    check = subprocess.run(pip + ["check"], capture_output=True, text=True)
    assert check.returncode == 0, check.stdout + check.stderr

    work = tmp_path / "work"
    work.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV", "DISPLAY")}
    olp = str(env_dir / "bin" / "olp")

    def run(*args):
        return subprocess.run(list(args), cwd=work, env=env, capture_output=True, text=True, timeout=600)

    probe = run(str(python), "-c", "import importlib.util as u, olp; print(olp.__file__); "
                "print([m for m in ('PySide6', 'pyqtgraph', 'OpenGL', 'postprocessors') if u.find_spec(m)]); "
                "from olp.robot import native; print(native.kernel is not None); "
                "from olp.motion import topp; print(topp.kernel is not None)")
    assert probe.returncode == 0, probe.stderr
    assert str(env_dir) in probe.stdout.splitlines()[0] and probe.stdout.splitlines()[1] == "[]"
    assert probe.stdout.splitlines()[2] == "True", "the wheel's IK kernel does not import"
    assert probe.stdout.splitlines()[3] == "True", "the wheel's topp kernel does not import"
    result = run(olp, "demo-cells", "cells")
    assert result.returncode == 0, result.stderr
    result = run(olp, "check", "cells/collision_demo", "deburr_naive", "--junit", "naive.xml", "--quiet")
    assert result.returncode == 1 and "FAILED" in result.stdout, result.stdout + result.stderr
    result = run(olp, "check", "cells/abb_pick_and_place", "pick_and_place", "--json", "pick.json", "--quiet")
    assert result.returncode == 0, result.stdout + result.stderr
    for cell, program, post in (("kuka_arc_welding", "weld_seams", "kuka_krl"),
                                ("abb_pick_and_place", "pick_and_place", "abb_rapid")):
        result = run(olp, "export", f"cells/{cell}", program, "--post", post, "-o", f"out_{post}")
        assert result.returncode == 0, result.stdout + result.stderr
    assert (work / "out_kuka_krl" / "weld_seams.src").is_file() and any((work / "out_abb_rapid").glob("*.mod"))
    posts = run(olp, "posts")
    assert "kuka_krl" in posts.stdout and "abb_rapid" in posts.stdout
    gui = run(olp, "gui", "cells/collision_demo")
    assert gui.returncode == 2 and len(gui.stderr.strip().splitlines()) == 1, gui.stderr
    assert 'pip install "olp-robotics[gui]"' in gui.stderr and "PySide6" in gui.stderr
    assert not {_norm(d.metadata["Name"]) for d in dists} & {"dask", "distributed"}, "Dask is for the [fleet] extra"
    fleet = run(olp, "check-all", "cells", "--scheduler", "tcp://127.0.0.1:9")
    assert fleet.returncode == 2 and "Traceback" not in fleet.stderr, fleet.stderr
    assert fleet.stderr.startswith("olp check-all: error: --scheduler needs the Dask"), fleet.stderr
    assert 'pip install "olp-robotics[fleet]"' in fleet.stderr
