"""Reading a small YAML file (a closure file) with bounds on what it may expand to.

PyYAML builds an alias as a reference to the node it names, so a 1 KB file of nine anchors,
each a list of nine aliases of the previous one (billion laughs), loads quickly, but it stands
for 9^9 values: anything that walks or prints it runs out of memory. :func:`load_bounded`
refuses, before constructing anything, a file that

* is larger than :data:`MAX_BYTES` or is not a regular file (``/dev/zero`` is never read),
* nests values more than :data:`MAX_DEPTH` deep (PyYAML's composer recurses),
* stands for more than :data:`MAX_VALUES` values once every alias is expanded, or holds an
  alias of a value that contains it (a recursive structure).

Only PyYAML's safe tags are read (no ``!!python/...`` objects). Messages name the file and the
limit, never the data.
"""

from __future__ import annotations

import functools
from pathlib import Path
from typing import Any

from ..errors import ModelError

#: Largest file read, in bytes.
MAX_BYTES = 2**20
#: Deepest nesting of lists and mappings.
MAX_DEPTH = 32
#: Values (scalars, lists, mappings) the document may stand for, aliases expanded.
MAX_VALUES = 10_000
_LIMITS = (f"urdfscrew reads YAML files of at most {MAX_BYTES} bytes and {MAX_VALUES} values"
           f" (aliases expanded), nested at most {MAX_DEPTH} deep")


class _Refused(Exception):
    def __init__(self, reason: str, line: int | None = None) -> None:
        super().__init__(reason)
        self.reason, self.line = reason, line


def read_text_bounded(path: Path, source: str) -> str:
    """The text of the regular file ``path`` (UTF-8), refused past :data:`MAX_BYTES`.

    Raises:
        FileNotFoundError: no such file (the caller says which option named it).
        ModelError: not a regular file, too large, unreadable or not UTF-8.
    """
    try:
        if not path.is_file():
            if not path.exists():
                raise FileNotFoundError(str(path))
            raise ModelError("not a regular file; expected a YAML file", source)
        with path.open("rb") as f:
            data = f.read(MAX_BYTES + 1)
    except (FileNotFoundError, ModelError):
        raise
    except OSError as exc:
        raise ModelError(f"cannot read the file: {exc.strerror or 'read error'}", source) from None
    if len(data) > MAX_BYTES:
        raise ModelError(f"the file is larger than {MAX_BYTES} bytes; {_LIMITS}", source)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        raise ModelError("not a UTF-8 text file", source) from None


def load_bounded(text: str, source: str) -> Any:
    """The YAML document ``text`` as Python data (safe tags only), within the module's limits.

    Raises:
        ModelError: malformed YAML (with its line and PyYAML's problem, never the data) or a
            limit exceeded, naming ``source``.
    """
    import yaml

    if len(text.encode("utf-8")) > MAX_BYTES:
        raise ModelError(f"the file is larger than {MAX_BYTES} bytes; {_LIMITS}", source)
    loader = _loader_class()(text)
    try:
        return loader.get_single_data()
    except _Refused as exc:
        at = f" (line {exc.line + 1})" if exc.line is not None else ""
        raise ModelError(f"{exc.reason}{at}; {_LIMITS}", source) from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        at = f" at line {mark.line + 1}" if mark is not None else ""
        problem = " ".join(str(getattr(exc, "problem", None) or "").split())[:120]
        raise ModelError(f"malformed YAML{at}: {problem or 'cannot be read'}", source) from None
    except (ValueError, TypeError, OverflowError):  # e.g. an integer of 5 000 digits
        raise ModelError("malformed YAML: a value cannot be converted", source) from None
    finally:
        loader.dispose()


@functools.cache
def _loader_class() -> type:
    import yaml

    class BoundedLoader(yaml.SafeLoader):
        """PyYAML's safe loader, refusing deep nesting and documents that expand too far."""

        def __init__(self, stream: str) -> None:
            super().__init__(stream)
            self._depth, self._aliases = 0, 0

        def compose_node(self, parent: Any, index: Any) -> Any:
            if self.check_event(yaml.AliasEvent):
                self._aliases += 1
            self._depth += 1
            try:
                if self._depth > MAX_DEPTH:
                    raise _Refused(f"values are nested more than {MAX_DEPTH} deep",
                                   self.peek_event().start_mark.line)
                return super().compose_node(parent, index)
            finally:
                self._depth -= 1

        def get_single_node(self) -> Any:
            node = super().get_single_node()
            if node is not None:
                _expanded_size(node, {}, set(), self._aliases)
            return node

    return BoundedLoader


def _expanded_size(node: Any, sizes: dict[int, int], open_nodes: set[int], aliases: int
                   ) -> int:
    """Values ``node`` stands for, each alias counted with what it names (depth <= MAX_DEPTH)."""
    key = id(node)
    if key in sizes:
        return sizes[key]
    if key in open_nodes:
        raise _Refused("an alias refers to itself or to a value containing it (a recursive"
                       " structure)",
                       node.start_mark.line)
    open_nodes.add(key)
    total = 1
    value = node.value
    if isinstance(value, list):
        for item in value:
            for child in item if isinstance(item, tuple) else (item,):
                total += _expanded_size(child, sizes, open_nodes, aliases)
                if total > MAX_VALUES:
                    what = (f"its aliases expand to more than {MAX_VALUES} values (a"
                            " billion-laughs file?)" if aliases else
                            f"it holds more than {MAX_VALUES} values")
                    raise _Refused(what)
    open_nodes.discard(key)
    sizes[key] = total
    return total
