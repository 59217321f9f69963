"""Post-processors shipped with olp, one package per controller language (export and import).

Each is a plugin like any other: registered under the entry-point group `olp.postprocessors`
and found through `olp.post.registry`. Adding a vendor adds a package here (or anywhere) and
never edits the core.
"""
