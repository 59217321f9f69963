"""Post-processing: a Program (and its planned Trajectory) to controller text, and back.

    from olp.post import ExportOptions, export_program
    result = export_program(program, cell, "kuka_krl", ExportOptions(style="plain"))
    result.write("out/")                      # weld_seams.src, weld_seams.dat (CRLF, cp1252)
    for issue in result.issues: print(issue)  # what KRL cannot say, fidelity findings ...

Plugins live outside the core (postprocessors/ ships KUKA KRL and ABB RAPID) and are found
through the entry-point group `olp.postprocessors` (olp.post.registry). The plugin API is in
olp.post.api; names, numbers, templates, batch kinematics, target solving and the fidelity check
are shared helpers. Names load lazily, so `from olp.post import registry` stays cheap.
"""

from __future__ import annotations

_EXPORTS = {
    "ExportOptions": "olp.post.api",
    "ImportResult": "olp.post.api",
    "Issue": "olp.post.api",
    "PostProcessor": "olp.post.api",
    "PostResult": "olp.post.api",
    "export_program": "olp.post.service",
    "import_program": "olp.post.service",
    "plugins": "olp.post.registry",
    "load_post": "olp.post.registry",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str):
    if name in _EXPORTS:
        import importlib

        module = importlib.import_module(_EXPORTS[name])
        return getattr(module, "load" if name == "load_post" else name)
    raise AttributeError(f"module 'olp.post' has no attribute {name!r}")
