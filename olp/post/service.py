"""Export and import as the CLI and the GUI call them: plugin lookup, options, fidelity check,
and user mistakes (a bad template, an unknown style) turned into OlpError."""

from __future__ import annotations

from pathlib import Path

from olp.errors import OlpError
from olp.post import registry
from olp.post.api import ExportOptions, ImportResult, PostResult
from olp.post.fidelity import verify
from olp.post.numbers import NonFiniteNumber
from olp.post.templates import TemplateError


def export_program(program, cell, post, options: ExportOptions | None = None, *, trajectory=None) -> PostResult:
    """Export with the post-processor `post` (a name or an instance); unless options.verify is
    False, the fidelity check's findings are added to the result's issues."""
    post = registry.load(post) if isinstance(post, str) else post
    options = options or ExportOptions()
    try:
        result = post.export(program, cell, options, trajectory=trajectory)
    except TemplateError as err:
        raise OlpError(str(err), hint="correct the template (see the plugin's templates)") from None
    except NonFiniteNumber as err:
        raise OlpError(f"a value of the program is not a number: {err}") from None
    except ValueError as err:
        if "style" in str(err) or "setting" in str(err):
            raise OlpError(str(err)) from None
        raise
    if options.verify and getattr(post, "can_import", False) and result.files:
        result.issues += verify(post, program, cell, result, result.solution)
    return result


def import_program(path, *, cell=None, post: str | None = None) -> ImportResult:
    """Import a controller file; the post-processor is chosen by the file's suffix unless named."""
    if post is None:
        names = registry.for_file(path)
        if not names:
            raise OlpError(f"no post-processor imports {Path(path).suffix or 'files without a suffix'}",
                           file=path, hint="see `olp posts`, or name one with --post")
        post = names[0]
    plugin = registry.load(post)
    if not getattr(plugin, "can_import", False):
        raise OlpError(f"post-processor {post!r} cannot import", file=path)
    return plugin.import_(path, cell=cell)
