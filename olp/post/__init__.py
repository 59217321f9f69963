"""Post-processing: a Program (and its planned Trajectory) to controller text, and back.

    from olp.post import export_program
    result = export_program(program, cell, "kuka_krl", ExportOptions(style="plain"))
    result.write("out/")                      # weld_seams.src, weld_seams.dat
    for issue in result.issues: print(issue)

Plugins live outside the core (postprocessors/ ships KUKA KRL and ABB RAPID) and are found
through the entry-point group `olp.postprocessors` (olp.post.registry). The plugin API is in
olp.post.api; names, numbers, templates, kinematics and the fidelity check are shared helpers.
"""

from olp.post.api import ExportOptions, ImportResult, Issue, PostProcessor, PostResult
from olp.post.registry import plugins
from olp.post.registry import load as load_post
from olp.post.service import export_program, import_program

__all__ = [
    "ExportOptions",
    "ImportResult",
    "Issue",
    "PostProcessor",
    "PostResult",
    "export_program",
    "import_program",
    "load_post",
    "plugins",
]
