"""Which ``${...}`` and ``$(eval ...)`` expressions xacro may evaluate in a file not trusted.

xacro evaluates both with ``eval``: it refuses ``__`` names only in the outer code of a ``${}``
(not in a comprehension or generator, which reach ``os.system`` through ``().__class__`` or a
generator's ``gi_frame``), and ``$(eval)`` sees every builtin. The rule, on the syntax tree:

* literals (numbers, strings, booleans, ``None``), tuple/list/set/dict displays, ``+ - * / //
  %``, unary ``- + not``, comparisons, ``and``/``or``, ``a if c else b``, subscripts, slices;
* names, except ``_*``, ``load_yaml`` and the namespaces ``math``/``xacro``/``python`` as
  values (a property holding them could rebind an allowed function name);
* ``a ** b`` when ``b`` is a constant (number literals with ``+ - * / // %``) of magnitude at
  most :data:`MAX_EXPONENT`, nested exponents multiplying against the same bound: ``x**2``,
  ``2**0.5``, ``x**(1/3)`` pass, ``9**9**9``, ``(9**9)**9`` and ``x**y`` do not;
* calls without keyword or ``*`` arguments of :data:`FUNCTIONS`, ``math.<MATH_NAMES>`` and
  ``xacro.<XACRO_HELPERS>``, the only attributes read (``load_yaml`` opens a file: refused).

All else is refused: comprehensions, generators, lambdas, ``:=``, f-strings (a format spec runs
``__format__``), bit operators, other calls and attributes. Time and memory are not bounded
(``'a' * 10**9`` passes). :func:`guarded_evaluation` enforces the rule while xacro renders,
includes and macro expansions included; :func:`check_document` checks one file's text.
"""

from __future__ import annotations

import ast
import builtins
import contextlib
import functools
import math
import operator
import re
import xml.dom.minidom
from collections.abc import Callable, Iterator
from typing import Any, NamedTuple, NoReturn
from xml.dom import Node
from xml.parsers.expat import ExpatError

from ..errors import ModelError
from .xacro_patching import Refusals, patched

#: Largest magnitude of an exponent (and of a product of nested exponents) ``**`` accepts.
MAX_EXPONENT = 64
#: math functions and constants, usable bare and as ``math.<name>`` (xacro 2.2 exposes both).
MATH_NAMES = frozenset("sin cos tan asin acos atan atan2 sqrt exp log log10 pow fabs floor ceil"
                       " radians degrees pi e inf nan tau".split())
#: Functions a model file may call by name (xacro 2.2 has no bare ``abs``: ``python.abs``).
FUNCTIONS = MATH_NAMES - {"pi", "e", "inf", "nan", "tau"} | frozenset(
    "abs min max round int float str len bool".split())
#: ``xacro.<helper>`` functions that open nothing: they read xacro arguments, split strings,
#: wrap a dict, join a path to the including file's folder, print or raise.
XACRO_HELPERS = frozenset("arg tokenize dotify abs_filename message warning error print_location"
                          " fatal".split())
_TRUST = "pass --trust-xacro, or trust_xacro=True in the library, to render a file you trust"
TRUST_HINT = ("urdfscrew evaluates only arithmetic, comparisons, conditionals, property names and"
              f" xacro's math functions in files it does not trust ({_TRUST})")

_NAMESPACES = frozenset({"math", "xacro", "python"})
_LITERALS = (int, float, complex, str, bool, type(None))
_ARITHMETIC = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
               ast.Div: operator.truediv, ast.FloorDiv: operator.floordiv, ast.Mod: operator.mod}
_PLAIN = (ast.Expression, ast.BoolOp, ast.Compare, ast.IfExp, ast.Subscript, ast.Slice,
          ast.Tuple, ast.List, ast.Set, ast.Dict, ast.expr_context, ast.boolop, ast.cmpop,
          ast.operator, ast.unaryop)
_SYNTAX = {ast.GeneratorExp: "a generator expression", ast.ListComp: "a list comprehension",
           ast.SetComp: "a set comprehension", ast.DictComp: "a dict comprehension",
           ast.Lambda: "a lambda", ast.NamedExpr: "an assignment expression ':='",
           ast.JoinedStr: "an f-string", ast.FormattedValue: "an f-string",
           ast.Starred: "'*' unpacking"}
_OPERATORS = {ast.LShift: "<<", ast.RShift: ">>", ast.BitOr: "|", ast.BitAnd: "&",
              ast.BitXor: "^", ast.MatMult: "@", ast.Invert: "~"}
# xacro 2.2's lexer (xacro.LEXER): a ${ ends at its first }, a $( at its first ).
_LEXER = (("dollars", re.compile(r"^\$\$+(\{|\()")), ("expr", re.compile(r"^\$\{[^\}]*\}")),
          ("extension", re.compile(r"^\$\([^\)]*\)")),
          ("text", re.compile(r"[^$]+|\$+[^{($]+|\$+$")))


class UnsafeExpressionError(ModelError):
    """A xacro expression urdfscrew refuses to evaluate.

    Attributes:
        expression: the expression as shown, e.g. ``${x**y}`` or ``$(eval open('f'))``.
        reason: why it is refused, e.g. ``it uses a generator expression``.
    """

    def __init__(self, expression: str, reason: str, source: str | None = None) -> None:
        self.expression, self.reason = expression, reason
        super().__init__(
            f"xacro expression '{_clip(expression, 80)}' is refused: {reason}; {TRUST_HINT}",
            source)


class Expression(NamedTuple):
    """An expression of a document, of ``kind`` ``"${}"`` or ``"$(eval)"``.

    ``code`` is its Python text (inner substitutions as ``0``; ``None`` when the command is
    computed), ``text`` the substitution as written.
    """

    kind: str
    code: str | None
    text: str


def check_expression(expr: str) -> None:
    """Refuse ``expr`` (a ``${...}`` or ``$(eval ...)`` body) unless the rule allows it.

    Raises:
        UnsafeExpressionError: naming the first construct refused; invalid Python is refused.
    """
    reason = _static_reason(expr)
    if reason is not None:
        raise UnsafeExpressionError("${" + str(expr) + "}", reason)


def find_expressions(text: str, source: str | None = None) -> list[Expression]:
    """Every ``${...}`` and ``$(eval ...)`` of a xacro document's text, lexed as xacro does.

    Scans attributes, text and (after ``xacro:eval-comments``) comments, XML-decoded
    (``&#36;{`` is found); ``$${`` and ``$$(`` are escapes.

    Raises:
        ModelError: the text is not well-formed XML.
    """
    try:
        root = xml.dom.minidom.parseString(text).documentElement
    except ExpatError as exc:
        raise ModelError(f"not well-formed XML ({exc})", source) from None
    comments, found, stack = "xacro:eval-comments" in text, [], [root]
    while stack:
        node = stack.pop()
        if node.nodeType == Node.ELEMENT_NODE:
            for _, value in node.attributes.items():
                _scan(value, found)
            stack.extend(reversed(node.childNodes))
        elif node.nodeType == Node.TEXT_NODE or (comments and node.nodeType == Node.COMMENT_NODE):
            _scan(node.data, found)
    return found


def check_document(text: str, source: str | None = None) -> None:
    """Refuse a xacro document's text holding an expression off the rule (static, one file).

    Raises:
        UnsafeExpressionError: naming the first expression refused, with ``source``.
        ModelError: the text is not well-formed XML.
    """
    for found in find_expressions(text, source):
        reason = ("its substitution command is computed by an expression" if found.code is None
                  else _static_reason(found.code))
        if reason is not None:
            raise UnsafeExpressionError(found.text, reason, source)


@contextlib.contextmanager
def guarded_evaluation(source: str) -> Iterator[None]:
    """Check every expression xacro evaluates inside the ``with`` block before it runs.

    Wraps ``xacro.safe_eval`` (every ``${...}``, YAML unit tags too) and
    ``xacro.substitution_args._eval`` (``$(eval ...)``) and shadows ``eval``/``exec`` in both
    modules, refusing evaluation by any other path; restores all on exit. Process-wide: render
    in no other thread meanwhile. ``source`` is the file named in errors.

    Raises:
        UnsafeExpressionError: an expression is refused (raised from the block even when xacro
            wraps or swallows it); nothing refused is evaluated.
        ModelError: this xacro release lacks the functions wrapped (fail closed).
    """
    import xacro  # the package guarded, imported only to render
    from xacro import substitution_args

    hooks = {(xacro, "safe_eval"): ("${", "}"), (substitution_args, "_eval"): ("$(eval ", ")")}
    for module, name in hooks:
        if not callable(getattr(module, name, None)):
            raise ModelError(f"this xacro release has no {module.__name__}.{name}, through which"
                             " urdfscrew checks xacro expressions, so it renders no file it does"
                             f" not trust ({_TRUST})", source)
    refusals = Refusals()
    permits = [0]  # evaluations the wrapper in progress allows (the one of the original)

    def checked(original: Callable[..., Any], opening: str, closing: str) -> Callable[..., Any]:
        @functools.wraps(original)
        def wrapper(expr: Any, *args: Any, **kwargs: Any) -> Any:
            reason = _reason(expr)  # a SyntaxError propagates as xacro's compile would raise it
            if reason is not None:
                refusals.refuse(UnsafeExpressionError(f"{opening}{expr}{closing}", reason, source))
            before, permits[0] = permits[0], 1
            try:
                return original(expr, *args, **kwargs)
            finally:
                permits[0] = before
        return wrapper

    def counted_eval(*args: Any, **kwargs: Any) -> Any:
        if permits[0] <= 0:
            unchecked()
        permits[0] -= 1
        return builtins.eval(*args, **kwargs)

    def unchecked(*_: Any, **__: Any) -> NoReturn:
        refusals.refuse(ModelError("xacro evaluates an expression by a path urdfscrew does not"
                                   " check (a xacro release other than 2.2?), so it renders no"
                                   f" file it does not trust ({_TRUST})", source))

    patches = {key: (checked(getattr(*key), *form), "wraps to check every expression")
               for key, form in hooks.items()}
    for module in (xacro, substitution_args):
        patches[(module, "eval")] = (counted_eval, "shadows to count the checked evaluations")
        patches[(module, "exec")] = (unchecked, "shadows to refuse unchecked evaluation")
    try:
        with patched(patches, source):
            yield
    except Exception:
        refusals.raise_recorded()
        raise
    refusals.raise_recorded()


def _scan(text: str, found: list[Expression]) -> str:
    """Append the expressions of ``text`` to ``found``; return it with substitutions as ``0``."""
    out = []
    while text:
        match = next(((kind, m) for kind, p in _LEXER if (m := p.match(text))), None)
        if match is None:
            break  # xacro raises "invalid expression" here
        kind, lexeme, text = match[0], match[1].group(0), text[match[1].end():]
        if kind in ("text", "dollars"):
            out.append(lexeme[1:] if kind == "dollars" else lexeme)
            continue
        body = lexeme[2:-1]
        inner = _scan(body, found)
        if kind == "expr":
            found.append(Expression("${}", inner, lexeme))
        elif "$" in re.split(r"\s", body, maxsplit=1)[0]:  # `$(${cmd} ...)` may become eval
            found.append(Expression("$(eval)", None, lexeme))
        elif inner.startswith("eval "):  # xacro.substitution_args.resolve_args
            found.append(Expression("$(eval)", inner[5:], lexeme))
        out.append("0")
    return "".join(out)


def _static_reason(expr: object) -> str | None:
    try:
        return _reason(expr)
    except (SyntaxError, ValueError):
        return "it is not a valid Python expression"


def _reason(expr: object) -> str | None:
    """Why ``expr`` may not be evaluated, or ``None``; raises SyntaxError as ``compile`` would."""
    if type(expr) is not str:
        return "it is not a string"
    try:
        return _refusal(ast.parse(expr.strip(), "<expression>", "eval"))
    except (RecursionError, MemoryError):
        return "it is too deeply nested to check"


def _refusal(node: ast.AST) -> str | None:
    """Why the syntax tree ``node`` may not be evaluated, or ``None``."""
    if isinstance(node, ast.Constant):
        return None if type(node.value) in _LITERALS else (
            f"it uses a literal of type {type(node.value).__name__}")
    if isinstance(node, ast.Name):
        if node.id.startswith("_") or node.id == "load_yaml":
            return f"it uses the name '{_clip(node.id)}'" + (
                ", which reads a file" if node.id == "load_yaml" else "")
        return f"it uses the namespace '{node.id}' as a value" if node.id in _NAMESPACES else None
    if isinstance(node, ast.Attribute):
        return None if _allowed_attribute(node) else (
            f"it reads the attribute '{_clip(ast.unparse(node))}'; only math.<function> and"
            " xacro.<helper> may be used")
    if isinstance(node, ast.Call):
        callee = _clip(re.sub(r"\([^()]*\)", "(...)", ast.unparse(node.func)))
        if node.keywords:
            return f"it passes keyword arguments to '{callee}'"
        if not (isinstance(node.func, ast.Name) and node.func.id in FUNCTIONS
                or isinstance(node.func, ast.Attribute) and _allowed_attribute(node.func)):
            return f"it calls '{callee}', which " + (
                "reads a file" if callee.endswith("load_yaml")
                else "is not on the list of functions a model file may use")
    elif type(node) in _SYNTAX:
        return f"it uses {_SYNTAX[type(node)]}"
    elif type(getattr(node, "op", None)) in _OPERATORS:
        return f"it uses the operator '{_OPERATORS[type(node.op)]}'"
    elif isinstance(node, ast.BinOp) and isinstance(node.op, ast.Pow):
        exponent = _constant(node.right)
        if exponent is None or not abs(exponent) <= MAX_EXPONENT:
            return (f"it raises to the power '{_clip(ast.unparse(node.right))}', and exponents"
                    f" must be constant numbers of magnitude at most {MAX_EXPONENT}")
        if _degree(node) > MAX_EXPONENT:
            return f"it nests powers whose exponents multiply beyond {MAX_EXPONENT}"
    elif isinstance(node, ast.Dict) and None in node.keys:
        return "it uses '**' unpacking"
    elif not isinstance(node, (*_PLAIN, ast.BinOp, ast.UnaryOp)):
        return f"it uses Python syntax a model file may not use ({type(node).__name__})"
    return next(filter(None, map(_refusal, ast.iter_child_nodes(node))), None)


def _allowed_attribute(node: ast.Attribute) -> bool:
    names = {"math": MATH_NAMES, "xacro": XACRO_HELPERS}
    return isinstance(node.value, ast.Name) and node.attr in names.get(node.value.id, ())


def _constant(node: ast.AST) -> float | None:
    """The value of a constant exponent (numbers with ``+ - * / // %``), else ``None``."""
    if isinstance(node, ast.Constant):
        return node.value if type(node.value) in (int, float) else None
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub | ast.UAdd):
        value = _constant(node.operand)
        return None if value is None else -value if isinstance(node.op, ast.USub) else value
    if isinstance(node, ast.BinOp) and type(node.op) in _ARITHMETIC:
        left, right = _constant(node.left), _constant(node.right)
        with contextlib.suppress(ArithmeticError, TypeError):
            return None if None in (left, right) else _ARITHMETIC[type(node.op)](left, right)
    return None


def _degree(node: ast.AST) -> float:
    """The product of nested exponents in ``node`` (1 without powers)."""
    if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Pow):
        exponent = _constant(node.right)
        return math.inf if exponent is None else max(1.0, abs(exponent)) * _degree(node.left)
    return max(map(_degree, ast.iter_child_nodes(node)), default=1.0)


def _clip(text: str, width: int = 40) -> str:
    """``text`` on one line, cut to ``width`` characters."""
    text = " ".join(text.split())
    return text if len(text) <= width else text[:width - 3] + "..."
