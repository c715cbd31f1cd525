"""Tests of urdfscrew.formats.xacro_expressions: a xacro file must not run code."""

from __future__ import annotations

import types
from pathlib import Path

import pytest
import xacro
from xacro import substitution_args

from urdfscrew.errors import ModelError
from urdfscrew.formats.xacro_expressions import (
    Expression,
    UnsafeExpressionError,
    check_document,
    check_expression,
    find_expressions,
    guarded_evaluation,
)

MODELS = Path(__file__).resolve().parents[2] / "models"
NS = 'xmlns:xacro="http://www.ros.org/wiki/xacro"'


def document(body: str) -> str:
    return f'<?xml version="1.0"?>\n<robot name="r" {NS}>\n{body}\n</robot>\n'


def subclasses_escape(marker: str) -> str:
    """A ``${}`` that xacro 2.2 runs: its ``__`` names sit inside the comprehension's code."""
    return ("${[b['open']('MARKER', 'w').write('x') for t in [()]"
            " for c in t.__class__.__base__.__subclasses__() if c.__name__ == '_wrap_close'"
            " for b in [c.__init__.__globals__['__builtins__']]]}").replace("MARKER", marker)


def generator_escape(marker: str) -> str:
    """A ``${}`` without ``__``: the running generator's frame leads to xacro's builtins."""
    return ("${list((g := (g.gi_frame.f_back.f_back.f_builtins['open']('MARKER', 'w')"
            ".write('x') for _ in [1])))}").replace("MARKER", marker)


def hostile_files(tmp_path: Path, marker: Path) -> dict[str, Path]:
    """Files whose rendering by xacro 2.2.0 (unguarded) creates ``marker``."""
    m = str(marker)
    bodies = {
        "subclasses": f'<link name="{subclasses_escape(m)}"/>',
        "generator": f'<link name="{generator_escape(m)}"/>',
        # $(eval) runs with all builtins; xacro's lexer ends it at the first ')', so the
        # parentheses come from a property
        "eval": '<xacro:property name="rp" value=")"/>'
                f"<link name=\"$(eval open('{m}', 'w'${{rp}}.write('x'${{rp}})\"/>",
        "include": '<xacro:include filename="part.xacro"/>',
        "macro": '<xacro:macro name="leg" params="n"><link name="${n}"/></xacro:macro>'
                 f'<xacro:leg n="{subclasses_escape(m)}"/>',
    }
    (tmp_path / "part.xacro").write_text(document(bodies["generator"]))
    files = {}
    for name, body in bodies.items():
        files[name] = tmp_path / f"{name}.urdf.xacro"
        files[name].write_text(document(body))
    return files


def render(path: Path, **kwargs) -> str:
    try:
        return xacro.process_file(str(path), **kwargs).toxml()
    finally:
        xacro.filestack, xacro.macrostack = [], []
        xacro.substitution_args_context["arg"] = {}


# --- the bundled models -------------------------------------------------------------------------


def test_every_bundled_model_passes_the_check():
    paths = sorted(MODELS.rglob("*.xacro"))
    assert len(paths) >= 10
    count = 0
    for path in paths:
        text = path.read_text(encoding="utf-8")
        check_document(text, str(path))
        count += len(find_expressions(text))
    assert count > 100


# --- check_expression ---------------------------------------------------------------------------

HOSTILE = {
    "subclasses-escape": subclasses_escape("m")[2:-1],
    "listcomp-subclasses": "[c for c in ().__class__.__base__.__subclasses__()]",
    "genexpr-frame-escape": generator_escape("m")[2:-1],
    "genexpr-to-system": "max(g.gi_frame.f_back.f_globals['os'].system('true') for g in [0])",
    "dunder-import": "__import__('os')",
    "class-attribute": "''.__class__",
    "lambda": "(lambda: 0)",
    "attribute-os-system": "os.system",
    "call-os-system": "os.system('true')",
    "open": "open('x')",
    "exec": "exec('1')",
    "eval": "eval('1')",
    "getattr": "getattr(sin, 'x')",
    "power-tower-9": "9**9**9",
    "power-tower-10": "10**10**10",
    "power-of-power": "(9**9)**9",
    "power-name-exponent": "x**y",
    "walrus": "(x := 1)",
    "load-yaml": "xacro.load_yaml('f.yaml')",
    "load-yaml-rebound": "load_yaml",
    "python-namespace": "python.vars(sin)",
    "namespace-value": "python",
    "f-string": "f'{x!r:>{w}}'",
    "keyword-argument": "max(a, key=sin)",
    "star-argument": "max(*a)",
    "shift": "1 << 99999999",
    "format-method": "'{0.__class__}'.format(x)",
}


@pytest.mark.parametrize("expr", HOSTILE.values(), ids=HOSTILE.keys())
def test_hostile_expression_is_refused(expr):
    with pytest.raises(UnsafeExpressionError) as info:
        check_expression(expr)
    assert isinstance(info.value, ModelError)
    assert info.value.reason.startswith("it ")


@pytest.mark.parametrize("expr, words", [
    ("max(x for x in [1])", "generator expression"),
    ("open('x')", "calls 'open', which is not on the list of functions a model file may use"),
    ("os.system('true')", "calls 'os.system'"),
    ("9**9**9", "power '9 ** 9'"),
    ("xacro.load_yaml('f')", "reads a file"),
    ("(x := 1)", ":="),
])
def test_refusal_names_the_reason(expr, words):
    with pytest.raises(UnsafeExpressionError, match=words.replace("*", r"\*").replace("(", r"\(")):
        check_expression(expr)


BENIGN = ["pi/2", "radians(30)", "a*2+1", "-0.5*l if flip else 0.5*l", "sin(t)**2", "[1,2][0]",
          "'a' + name", "x == 'y'", "x**2", "2**0.5", "x**-1", "x**(1/3)", "(a**2 + b**2)**0.5",
          "sqrt(Dx**2 + Dy**2)", "atan2(dy, dx)", "2*(j % 2 == 0) - 1", "(j - 1)//2", "math.pi",
          "math.cos(t)", "xacro.arg('w')", "xacro.tokenize('a b')", "not a and (b or c)",
          "round(x, 3)", "int(n) + len(s)", "abs(-x)", "s[1:-1]", "(1, 2)", "None", "True",
          "1 < x <= 2", "'%s_link' % name"]


@pytest.mark.parametrize("expr", BENIGN)
def test_benign_expression_is_allowed(expr):
    check_expression(expr)


def test_refusal_message_is_one_short_line():
    expr = "[c for c in\n range(3)] + " + "1 + " * 100 + "secret"
    with pytest.raises(UnsafeExpressionError) as info:
        check_document(document(f'<a v="${{{expr}}}"/>'), "model.urdf.xacro")
    msg = str(info.value)
    assert "\n" not in msg and "secret" not in msg
    assert msg.startswith("model.urdf.xacro: xacro expression '${[c for c in range(3)] + 1")
    assert "is refused: it uses a list comprehension" in msg
    assert "--trust-xacro" in msg and "trust_xacro=True" in msg
    assert len(info.value.expression) > 80 and "..." in msg


# --- find_expressions / check_document ----------------------------------------------------------


def codes(body: str) -> list[tuple[str, str | None]]:
    return [(e.kind, e.code) for e in find_expressions(document(body))]


def test_scan_follows_the_xacro_lexer():
    assert codes('<a v="$${x} $$(eval 1) ${y}">${2*z} $(arg w)</a>') == [
        ("${}", "y"), ("${}", "2*z")]
    assert codes('<a v="${0.5*$(arg base)}"/>') == [("${}", "0.5*0")]
    assert codes('<a v="$(eval 1 + ${a})"/>') == [("${}", "a"), ("$(eval)", "1 + 0")]
    # a ${ ends at its first }, as in xacro 2.2: no dict literal inside
    assert codes("<a v=\"${ {'a': 1}['a'] }\"/>") == [("${}", " {'a': 1")]
    found = find_expressions(document('<a v="${x}"/>'))
    assert found == [Expression("${}", "x", "${x}")]


def test_scan_sees_entities_and_evaluated_comments():
    assert codes("<a v=\"&#36;{__import__('os')}\"/>") == [("${}", "__import__('os')")]
    assert codes("<!-- ${a} --><a/>") == []
    assert codes("<!-- xacro:eval-comments --><!-- ${a} --><a/>") == [("${}", "a")]


@pytest.mark.parametrize("body", [
    "<a v=\"&#36;{''.__class__}\"/>",
    "<a>${[c for c in x]}</a>",
    '<a v="$(eval [c for c in x])"/>',
    "<xacro:property name=\"rp\" value=\")\"/><a v=\"$(eval open('x'${rp})\"/>",
    '<a v="$(${cmd} 1)"/>',
    "<!-- xacro:eval-comments --><!-- ${open('x')} --><a/>",
], ids=["entity", "text", "eval", "eval-call", "computed-command", "comment"])
def test_check_document_refuses(body):
    with pytest.raises(UnsafeExpressionError, match="^m.xacro: xacro expression"):
        check_document(document(body), "m.xacro")


def test_malformed_xml_is_a_model_error():
    with pytest.raises(ModelError, match="^m.xacro: not well-formed XML"):
        check_document("<robot><a></robot>", "m.xacro")


# --- guarded_evaluation -------------------------------------------------------------------------


def test_hostile_payloads_do_not_run_under_the_guard(tmp_path):
    marker = tmp_path / "marker"
    for name, path in hostile_files(tmp_path, marker).items():
        with pytest.raises(ModelError) as info, guarded_evaluation(str(path)):
            render(path)
        assert not marker.exists(), name
        msg = str(info.value)
        assert msg.startswith(f"{path}: xacro expression '"), name
        assert "--trust-xacro" in msg and "\n" not in msg, name


def test_eval_substitution_is_checked(tmp_path):
    marker = tmp_path / "marker"
    with pytest.raises(UnsafeExpressionError, match="calls 'open"), guarded_evaluation("m"):
        substitution_args.resolve_args(f"$(eval open('{marker}', 'w').write('x'))", context={})
    assert not marker.exists()


def test_benign_file_renders_identically(tmp_path):
    path = tmp_path / "ok.urdf.xacro"
    path.write_text(document(
        '<xacro:arg name="w" default="0.5"/><xacro:property name="l" value="2"/>'
        '<xacro:property name="flip" value="true"/><xacro:property name="lazy" value="${l*3}"/>'
        '<xacro:macro name="leg" params="i side:=1"><link name="leg${i}">'
        '<origin xyz="${side*cos(2*pi*i/3)} ${sin(radians(30))**2} ${-0.5*l if flip else 0.5*l}"/>'
        '</link></xacro:macro><xacro:leg i="1"/><xacro:leg i="2" side="-1"/>'
        '<xacro:if value="${l == 2}"><link name="kept"/></xacro:if>'
        '<link name="w$(arg w)" v="${lazy + $(arg w)}" e="$(eval 1 + 2)" esc="$${x}"'
        " m=\"${math.pi/4} ${xacro.arg('w')} ${[1, 2][0]} ${'a' + 'b'} ${(1+1)**0.5}\"/>"))
    plain = render(path, mappings={"w": "0.25"})
    with guarded_evaluation(str(path)):
        guarded = render(path, mappings={"w": "0.25"})
    assert guarded == plain
    assert 'name="kept"' in plain and 'e="3"' in plain


def test_guard_restores_xacro_on_exit_and_on_error():
    original, original_eval = xacro.safe_eval, substitution_args._eval
    with guarded_evaluation("m"):
        assert xacro.safe_eval is not original and "eval" in vars(xacro)
    with pytest.raises(ModelError), guarded_evaluation("m"):
        xacro.safe_eval("open('x')", {})
    assert xacro.safe_eval is original and substitution_args._eval is original_eval
    assert "eval" not in vars(xacro) and "exec" not in vars(substitution_args)


def test_syntax_errors_stay_xacro_errors(tmp_path):
    path = tmp_path / "typo.urdf.xacro"
    path.write_text(document('<a v="${1 +}"/>'))
    with pytest.raises(Exception) as info, guarded_evaluation(str(path)):
        render(path)
    assert not isinstance(info.value, UnsafeExpressionError)


def test_a_refusal_xacro_swallows_is_raised_on_exit():
    with pytest.raises(UnsafeExpressionError, match="calls 'open'"), guarded_evaluation("m"):
        try:
            xacro.safe_eval("open('x')", {})
        except Exception:
            pass


@pytest.mark.parametrize("module, name", [(xacro, "safe_eval"), (substitution_args, "_eval")])
def test_missing_hook_fails_closed(monkeypatch, module, name):
    monkeypatch.delattr(module, name)
    with pytest.raises(ModelError, match=f"^m: this xacro release has no .*{name}.*--trust-xacro"):
        with guarded_evaluation("m"):
            pass


def test_evaluation_by_another_path_is_refused():
    # a function of xacro's module that evaluates without going through safe_eval
    sneaky = types.FunctionType(compile("eval('1 + 1')", "<xacro>", "eval"), vars(xacro))
    with pytest.raises(ModelError, match="by a path urdfscrew does not check"):
        with guarded_evaluation("m"):
            sneaky()
    assert sneaky() == 2
