"""The JSON documents of every command: the version keys first, then the command's keys.

Every document the CLI prints starts with ``urdfscrew_version`` (the package version) and
``schema`` (:data:`SCHEMA`, the version of the JSON layout: raised when a key changes meaning
or is removed; keys added keep it). The keys of each command are in docs/analysis.md.
"""

from __future__ import annotations

import json
from collections.abc import Mapping

#: The version of the JSON layout (docs/analysis.md, 'JSON documents').
SCHEMA = 1


def document(body: Mapping) -> dict:
    """``body`` with ``urdfscrew_version`` (the installed package's) and ``schema`` at the top."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        installed = version("urdfscrew")
    except PackageNotFoundError:  # pragma: no cover - a source tree not installed
        installed = "unknown (not installed)"
    return {"urdfscrew_version": installed, "schema": SCHEMA, **body}


def print_json(body: Mapping) -> None:
    """Print :func:`document` of ``body``, indented (the ``--json`` output)."""
    print(json.dumps(document(body), indent=2))
