"""Bounds on what rendering one ``.xacro`` file may expand and compute (time and memory).

A few hundred bytes of xacro can ask for more than any machine has: 40 nested macros that each
call the previous twice expand 2^40 times, ``'a' * 10**9`` is a gigabyte, and a property chain
``p2 = p1 + p1``, ``p3 = p2 + p2`` ... doubles at every step. urdfscrew stops a render, with one
line naming the limit, when it goes past any of these (the bundled models use under 1 % of each):

* :data:`MAX_ELEMENTS` element evaluations, macro bodies, included files and inserted blocks
  counted each time they are expanded;
* :data:`MAX_MACRO_CALLS` macro calls, nested at most :data:`MAX_MACRO_DEPTH` deep;
* :data:`MAX_INCLUDE_DEPTH` nested ``<xacro:include>`` files;
* :data:`MAX_RENDERED_TEXT` characters of text and attribute values produced in total.

In a file not trusted (:mod:`urdfscrew.formats.xacro_expressions`), every ``+ * % **`` and
every call of an expression is also checked *before* it runs: no value may exceed
:data:`MAX_VALUE_SIZE` (characters of a string, digits of an integer, items of a list counting
nested ones), and the values an expression computes may not exceed :data:`MAX_COMPUTED` in
total over the render. The limits hold for files rendered with ``trust_xacro`` too, except these
two (a trusted file runs Python: it can do anything anyway).
"""

from __future__ import annotations

import ast
import contextlib
import functools
import operator
import re
import time
from collections.abc import Callable, Iterator
from typing import Any

from ..errors import ModelError
from .xacro_patching import Refusals, missing_attribute, patched, patched_items

#: Element evaluations of one render (each macro expansion and inserted block counted again).
MAX_ELEMENTS = 20_000
#: Macro calls of one render.
MAX_MACRO_CALLS = 5_000
#: Macro calls nested inside one another (a recursive macro's depth).
MAX_MACRO_DEPTH = 100
#: ``<xacro:include>`` files nested inside one another.
MAX_INCLUDE_DEPTH = 32
#: Characters of text and attribute values xacro produces in one render.
MAX_RENDERED_TEXT = 32 * 2**20
#: Size of one value an expression of an untrusted file computes (characters, digits, items).
MAX_VALUE_SIZE = 2**20
#: Total size of the values the expressions of one untrusted file compute.
MAX_COMPUTED = 64 * 2**20
#: Wall-clock seconds of one render, a last resort: xacro's time grows with the square of the
#: number of siblings an expansion lands among, so a file within the counts above can still
#: take minutes (the bundled models render in under 0.1 s).
MAX_SECONDS = 20.0

_WHY = "urdfscrew bounds xacro rendering (the limits are in docs/formats.md)"
#: Names under which the bounded operations are reached from a rewritten expression (no ``__``,
#: which xacro refuses; a file cannot shadow them: they are looked up before its properties).
BINOP, CALL, VALUE = "urdfscrew_binop", "urdfscrew_call", "urdfscrew_value"
_OPERATORS = {ast.Add: "+", ast.Mult: "*", ast.Mod: "%", ast.Pow: "**"}
_APPLY = {"+": operator.add, "*": operator.mul, "%": operator.mod, "**": operator.pow}
_RAW_ITER = ((dict, lambda d: [*dict.keys(d), *dict.values(d)]), (list, list.__iter__),
             (tuple, tuple.__iter__), (set, set.__iter__), (frozenset, frozenset.__iter__))
_CONTAINERS = tuple(kind for kind, _ in _RAW_ITER)
_SEQUENCES = (str, bytes, list, tuple)
# a %-conversion: %[(key)][flags][width][.precision][length]type
_CONVERSION = re.compile(r"%(?:\([^)]*\))?[#0\- +]*(\*|\d*)(?:\.(\*|\d*))?[hlL]?.", re.S)


class _Rewrite(ast.NodeTransformer):
    """Route ``+ * % **`` and calls through the bounded operations.

    ``a + b`` becomes ``urdfscrew_binop('+', a, b)``, ``f(x)`` becomes ``urdfscrew_call(f, x)``.
    """

    def visit_BinOp(self, node: ast.BinOp) -> ast.AST:
        self.generic_visit(node)
        symbol = _OPERATORS.get(type(node.op))
        if symbol is None:
            return node
        return ast.Call(ast.Name(BINOP, ast.Load()), [ast.Constant(symbol), node.left,
                                                      node.right], [])

    def visit_Call(self, node: ast.Call) -> ast.AST:
        self.generic_visit(node)
        return ast.Call(ast.Name(CALL, ast.Load()), [node.func, *node.args], node.keywords)


@functools.lru_cache(maxsize=4096)
def bounded_expression(expr: str) -> str:
    """``expr`` rewritten so that its ``+ * % **``, its calls and its value are checked.

    An expression that does not parse is returned as it is (xacro then reports it).
    """
    try:
        tree = ast.parse(expr.strip(), "<expression>", "eval")
    except (SyntaxError, ValueError, RecursionError, MemoryError):
        return expr
    body = _Rewrite().visit(tree.body)
    tree.body = ast.Call(ast.Name(VALUE, ast.Load()), [body], [])
    return ast.unparse(ast.fix_missing_locations(tree))


class _Scope:
    """The names of a rewritten ``${...}``: the bounded operations, then the file's symbols."""

    def __init__(self, guards: dict[str, Callable[..., Any]], symbols: Any) -> None:
        self.guards, self.symbols = guards, symbols

    def __getitem__(self, key: str) -> Any:
        if key in self.guards:
            return self.guards[key]
        return self.symbols[key]


class _Budget:
    """The counters of one render and the checks that refuse past a limit."""

    def __init__(self, source: str, refusals: Refusals) -> None:
        self.source, self.refusals = source, refusals
        self.deadline = time.monotonic() + MAX_SECONDS
        self.elements = self.macro_calls = self.macro_depth = self.include_depth = 0
        self.text = self.computed = 0
        self.expression = ""
        self._sizes: dict[int, tuple[object, int]] = {}  # id -> (the object, kept alive; size)

    def refuse(self, message: str) -> None:
        self.refusals.refuse(ModelError(f"{message}; {_WHY}", self.source))

    def check_time(self) -> None:
        if time.monotonic() > self.deadline:
            self.refuse(f"the rendering takes more than {MAX_SECONDS:g} s (xacro slows down"
                        " with the square of an element's number of siblings)")

    def size(self, value: object) -> int:
        """The size of ``value``: characters, digits, or items counted at every occurrence.

        Characters of a string, digits of an integer, items of a container (nested ones at
        every occurrence, their own sizes added); 1 for anything else.
        """
        if isinstance(value, str | bytes):
            return len(value)
        if isinstance(value, bool) or not isinstance(value, (int, *_CONTAINERS)):
            return 1
        if isinstance(value, int):
            return abs(value).bit_length() * 3 // 10 + 1
        return self._container_size(value)

    def _container_size(self, value: object) -> int:
        memo = self._sizes
        stack: list[tuple[object, bool]] = [(value, False)]
        while stack:  # post-order without recursion (nesting may be deep)
            obj, finished = stack.pop()
            key = id(obj)
            if not finished:
                entry = memo.get(key)
                if entry is not None:
                    if entry[1] < 0:  # started, not finished: an ancestor, so a cycle
                        return MAX_COMPUTED + 1
                    continue
                memo[key] = (obj, -1)
                stack.append((obj, True))
                stack.extend((c, False) for c in _children(obj) if isinstance(c, _CONTAINERS))
            else:
                total = 0
                for child in _children(obj):
                    total += 1 + (memo[id(child)][1] if isinstance(child, _CONTAINERS)
                                  else self.size(child))
                memo[key] = (obj, total)
        return memo[id(value)][1]

    @contextlib.contextmanager
    def evaluating(self, expression: str) -> Iterator[None]:
        """Name ``expression`` in refusals while it is evaluated (nested ones restore it)."""
        before, self.expression = self.expression, expression
        try:
            yield
        finally:
            self.expression = before

    def spend(self, amount: int) -> None:
        self.computed += amount
        if self.computed > MAX_COMPUTED:
            self.refuse(f"the file's expressions compute more than {MAX_COMPUTED} characters"
                        " or items in total")

    def check_value(self, amount: int) -> None:
        if amount > MAX_VALUE_SIZE:
            self.refuse(f"xacro expression '{_clip(self.expression)}' would make a value of"
                        f" more than {MAX_VALUE_SIZE} characters, digits or items")
        self.spend(amount)

    def binop(self, symbol: str, a: Any, b: Any) -> Any:
        self.check_value(self._estimate(symbol, a, b))
        return _APPLY[symbol](a, b)

    def call(self, function: Callable[..., Any], *args: Any) -> Any:
        self.check_value(sum(map(self.size, args)))
        return function(*args)

    def value(self, result: Any) -> Any:
        self.check_value(self.size(result))
        return result

    def _estimate(self, symbol: str, a: Any, b: Any) -> int:
        """An upper bound of the size of ``a <symbol> b``, computed without computing it."""
        ints = _is_int(a) and _is_int(b)
        if symbol == "+":
            if isinstance(a, _SEQUENCES) and isinstance(b, _SEQUENCES) or ints:
                return self.size(a) + self.size(b)
        elif symbol == "*":
            if isinstance(a, _SEQUENCES) and _is_int(b):
                return self.size(a) * max(int(b), 0)
            if _is_int(a) and isinstance(b, _SEQUENCES):
                return self.size(b) * max(int(a), 0)
            if ints:
                return self.size(a) + self.size(b)
        elif symbol == "%":
            if isinstance(a, str | bytes):
                return len(a) + self._formatted(a, b)
            return self.size(a) + self.size(b)
        elif symbol == "**" and ints and b > 0:
            return self.size(a) * int(b)
        return 1

    def _formatted(self, fmt: str | bytes, args: Any) -> int:
        """An upper bound of what the conversions of ``fmt % args`` write."""
        text = fmt.decode("latin-1") if isinstance(fmt, bytes) else fmt
        items = args if isinstance(args, tuple) else (args,)
        stars = sum(abs(int(x)) for x in items if _is_int(x))
        per_conversion, total = self.size(args), 0
        for match in _CONVERSION.finditer(text):
            for field in match.groups():
                if field == "*":
                    total += stars
                elif field:
                    total += int(field) if len(field) < 10 else MAX_COMPUTED + 1
            total += per_conversion
        return total


def _children(obj: object) -> Any:
    for kind, items in _RAW_ITER:
        if isinstance(obj, kind):
            return items(obj)  # the stored items (wrappers of xacro's YAML iterate copies)
    return ()


def _is_int(value: object) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _clip(text: str, width: int = 60) -> str:
    text = " ".join(str(text).split())
    return text if len(text) <= width else text[:width - 3] + "..."


@contextlib.contextmanager
def bounded_rendering(source: str, refusals: Refusals, trusted: bool = False) -> Iterator[None]:
    """Enforce the module's limits on xacro inside the ``with`` block.

    Wraps ``xacro.eval_all``, ``handle_macro_call``, ``process_include`` and ``eval_text``
    (counts) and, unless ``trusted``, ``xacro.safe_eval`` and ``substitution_args._eval``
    (each expression rewritten by :func:`bounded_expression`). Enter it before
    :func:`urdfscrew.formats.xacro_expressions.guarded_evaluation`, which must see the
    expression as written. Process-wide: render in no other thread meanwhile.

    Args:
        source: the file named in errors.
        refusals: where a refusal is recorded (xacro re-wraps the exception raised).
        trusted: the file is trusted: only the structural limits apply.

    Raises:
        ModelError: a limit is exceeded (also recorded in ``refusals``); or this xacro release
            lacks a function wrapped (fail closed).
    """
    import xacro
    from xacro import substitution_args

    budget = _Budget(source, refusals)
    originals = {name: getattr(xacro, name, None) for name in
                 ("eval_all", "handle_macro_call", "process_include", "eval_text", "safe_eval")}
    original_eval = getattr(substitution_args, "_eval", None)

    def eval_all(*args: Any, **kwargs: Any) -> Any:
        budget.elements += 1
        budget.check_time()
        if budget.elements > MAX_ELEMENTS:
            budget.refuse(f"the rendering expands more than {MAX_ELEMENTS} elements (nested"
                          " macros or includes that repeat one another?)")
        return originals["eval_all"](*args, **kwargs)

    def handle_macro_call(node: Any, *args: Any, **kwargs: Any) -> Any:
        if not str(getattr(node, "tagName", "")).startswith("xacro:"):
            return originals["handle_macro_call"](node, *args, **kwargs)
        budget.macro_calls += 1
        if budget.macro_calls > MAX_MACRO_CALLS:
            budget.refuse(f"the rendering calls macros more than {MAX_MACRO_CALLS} times"
                          " (macros that each call another more than once grow exponentially)")
        budget.macro_depth += 1
        try:
            if budget.macro_depth > MAX_MACRO_DEPTH:
                budget.refuse(f"macro calls nest more than {MAX_MACRO_DEPTH} deep (a macro"
                              " that calls itself without end?)")
            return originals["handle_macro_call"](node, *args, **kwargs)
        finally:
            budget.macro_depth -= 1

    def process_include(*args: Any, **kwargs: Any) -> Any:
        budget.include_depth += 1
        try:
            if budget.include_depth > MAX_INCLUDE_DEPTH:
                budget.refuse(f"includes nest more than {MAX_INCLUDE_DEPTH} files deep (a file"
                              " that includes itself?)")
            return originals["process_include"](*args, **kwargs)
        finally:
            budget.include_depth -= 1

    def eval_text(*args: Any, **kwargs: Any) -> Any:
        result = originals["eval_text"](*args, **kwargs)
        budget.check_time()
        budget.text += budget.size(result)
        if budget.text > MAX_RENDERED_TEXT:
            budget.refuse(f"the rendered document grows past {MAX_RENDERED_TEXT} characters")
        return result

    guards = {BINOP: budget.binop, CALL: budget.call, VALUE: budget.value}

    def safe_eval(expr: Any, globals: Any, locals: Any = None) -> Any:
        if not isinstance(expr, str):
            return originals["safe_eval"](expr, globals, locals)
        scope = _Scope(guards, globals if locals is None else locals)
        with budget.evaluating("${" + expr + "}"):
            return originals["safe_eval"](bounded_expression(expr), globals, scope)

    def substitution_eval(s: Any, context: Any) -> Any:
        if not isinstance(s, str):
            return original_eval(s, context)
        with budget.evaluating(f"$(eval {s})"):
            return original_eval(bounded_expression(s), context)

    counting = "counts to bound the rendering"
    patches: dict[Any, tuple[Any, str]] = {
        (xacro, "eval_all"): (eval_all, counting),
        (xacro, "handle_macro_call"): (handle_macro_call, counting),
        (xacro, "process_include"): (process_include, counting),
        (xacro, "eval_text"): (eval_text, counting)}
    items: dict[str, Any] = {}
    if not trusted:
        bounding = "wraps to bound the values expressions compute"
        patches[(xacro, "safe_eval")] = (safe_eval, bounding)
        patches[(substitution_args, "_eval")] = (substitution_eval, bounding)
        items = guards
    table = getattr(substitution_args, "_eval_dict", None)  # the names $(eval ...) sees
    if items and not isinstance(table, dict):
        raise missing_attribute(substitution_args, "_eval_dict", "extends to bound $(eval)",
                                source)
    with patched(patches, source), patched_items(table if items else {}, items):
        yield
