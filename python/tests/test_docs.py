"""The docs say what the functions accept, and the functions accept what the docs say: the
.pyi stubs, the docstrings and python/README.md are checked against the signatures and the
names the extension takes (its SPACES, METHODS, VARIANTS and METRICS, made from the core's
own lists)."""

import ast
import inspect
import pathlib
import re

import numpy as np
import pytest

import slerpscope

HERE = pathlib.Path(__file__).resolve().parent
STUB = HERE.parent / "slerpscope" / "__init__.pyi"
README = HERE.parent / "README.md"
FUNCTIONS = ["sample", "velocity", "slerp", "render", "render_png"]

# a curve every method draws on the sphere (the projection method needs a surface)
KEYS = [[1, 0, 0], [0, 1, 0], [0, 0.6, 0.8]]


def stub_tree():
    return ast.parse(STUB.read_text(encoding="utf-8"))


def stub_literal(name):
    """The values of `Name = Literal[...]` in the stub."""
    for node in stub_tree().body:
        if isinstance(node, ast.Assign) and node.targets[0].id == name:
            sub = node.value.slice
            elts = sub.elts if isinstance(sub, ast.Tuple) else [sub]
            return [e.value for e in elts]
    raise AssertionError(f"the stub has no {name}")


def stub_params(func):
    """(name, default) of each parameter of `func` in the stub."""
    for node in stub_tree().body:
        if isinstance(node, ast.FunctionDef) and node.name == func:
            args = node.args.args
            defaults = [None] * (len(args) - len(node.args.defaults)) + [
                ast.literal_eval(d) for d in node.args.defaults
            ]
            return [(a.arg, d) for a, d in zip(args, defaults)]
    raise AssertionError(f"the stub has no {func}")


def runtime_params(func):
    sig = inspect.signature(getattr(slerpscope, func))
    return [
        (p.name, None if p.default is inspect.Parameter.empty else p.default)
        for p in sig.parameters.values()
    ]


@pytest.mark.parametrize(
    "literal, names",
    [
        ("Space", "SPACES"),
        ("Method", "METHODS"),
        ("Variant", "VARIANTS"),
        ("Metric", "METRICS"),
    ],
)
def test_the_stub_names_what_the_functions_take(literal, names):
    assert stub_literal(literal) == list(getattr(slerpscope, names))


@pytest.mark.parametrize("func", FUNCTIONS)
def test_the_stub_has_each_functions_signature(func):
    assert stub_params(func) == runtime_params(func)


@pytest.mark.parametrize("func", FUNCTIONS)
def test_readme_lists_each_functions_keywords_and_defaults(func):
    text = README.read_text(encoding="utf-8")
    row = re.search(r"^\| `" + func + r"\((.*?)\)` \|", text, re.M)
    assert row, f"python/README.md has no row for {func}"
    documented = []
    for part in row.group(1).split(", "):
        name, _, default = part.partition("=")
        documented.append((name, ast.literal_eval(default) if default else None))
    assert documented == runtime_params(func)


def test_every_method_and_variant_is_documented_and_accepted():
    doc = slerpscope.sample.__doc__
    readme = README.read_text(encoding="utf-8")
    for method in slerpscope.METHODS:
        assert f'"{method}"' in doc, f"sample's docstring does not name {method}"
        assert f"`{method}`" in readme, f"python/README.md does not name {method}"
        # every method takes key times, as the docs say
        t, pts = slerpscope.sample("sphere", method, KEYS, samples=4, times=[0, 1, 3])
        assert t[0] == 0 and t[-1] == 3 and np.all(np.isfinite(pts))
        t, v = slerpscope.velocity("sphere", method, KEYS, samples=4, times=[0, 1, 3])
        assert t[-1] == 3 and np.all(np.isfinite(v))
    for variant in slerpscope.VARIANTS:
        assert f"`{variant}`" in readme, f"python/README.md does not name {variant}"
        slerpscope.sample("sphere", "slerp", KEYS, variant=variant)
    for metric in slerpscope.METRICS:
        assert f'"{metric}"' in slerpscope.velocity.__doc__
        slerpscope.velocity("sphere", "slerp", KEYS, metric=metric)
    for space in slerpscope.SPACES:
        assert f'"{space}"' in doc


def test_no_doc_says_times_is_for_slerp_only():
    for text in [
        slerpscope.sample.__doc__,
        slerpscope.velocity.__doc__,
        STUB.read_text(encoding="utf-8"),
        README.read_text(encoding="utf-8"),
    ]:
        assert not re.search(r"slerp only|are refused\)|squad and bezier", text), text


def test_the_docs_name_no_keyword_the_functions_refuse():
    # every `name=` written in the stub's docstrings and in the README's code is a keyword
    # of one of the functions
    keywords = {n for f in FUNCTIONS for n, _ in runtime_params(f)}
    readme = README.read_text(encoding="utf-8")
    code = "\n".join(re.findall(r"```python\n(.*?)```", readme, re.S))
    for name in re.findall(r"slerpscope\.\w+\([^)]*?\b(\w+)=", code):
        assert name in keywords, name
    for call in re.findall(r"slerpscope\.(\w+)\((.*)", code):
        func, rest = call
        if func in FUNCTIONS:
            for kw in re.findall(r"\b(\w+)=", rest):
                assert kw in dict(runtime_params(func)), (func, kw)
