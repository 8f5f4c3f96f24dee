"""Every number in the report's prose is computed or read from seislvl.report.published: the
sections' string constants and the literal parts of their f-strings, and the page template's
text, hold no number typed by hand.

Allowed, and nothing else:

* references to a numbered part of the paper: ``Fig. 14``, ``Figs. 13-15``, ``Eq. 20``,
  ``Eqs. 1-10``, ``Table 1``, ``Table 1 row 5``, ``Sect. 5.1.2``, ``Sects. 3.3-3.4``;
* exponents of units and formulas: ``m^2``, ``s^-2``;
* digits inside a name: ``fig13``, ``SP2``, ``p95``, ``chi2``, ``RESP.XB.ELYSE.65.EHU``;
* the format specification of a replacement field (``{x:.2f}``) and what the field prints;
* the integer constants of an algebraic formula passed to
  :func:`seislvl.report.results.formula` (``1/k = 1/kh_p + 1/kh_g + L^2/C_g``), which may
  hold no decimal or exponent number;
* docstrings (code documentation, not the report's prose).
"""

import ast
import re
from pathlib import Path

import pytest

REPORT = Path(__file__).resolve().parents[1] / "src" / "seislvl" / "report"
SECTIONS = sorted((REPORT / "sections").glob("*.py"))
TEMPLATES = sorted((REPORT / "templates").glob("*.j2"))

NUMBER = re.compile(r"(?<![\w.^])(?<!\^[-+])[+-]?\d+(?:\.\d+)?(?:e[+-]?\d+)?(?![\w^])")
REFERENCE = re.compile(
    r"\b(?:Figs?|Eqs?|Tables?|Sects?)\.?\s+\d+(?:\.\d+)*[a-z]?"
    r"(?:\s*(?:-|,|and)\s*\d+(?:\.\d+)*)*(?:\s+rows?\s+(?=\d))?"
)
ROW_AFTER_TABLE = re.compile(r"\bTable\s+\d+\s+rows?\s+\d+")


def _numbers(text):
    text = ROW_AFTER_TABLE.sub(" ", text)
    return [m.group() for m in NUMBER.finditer(REFERENCE.sub(" ", text))]


def _prose(tree):
    """(line, text, in_formula) for each string constant outside docstrings and format specs."""
    skip, formula = set(), set()
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if isinstance(node, ast.Module | ast.FunctionDef | ast.ClassDef) and body:
            first = body[0]
            if isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant):
                skip.add(id(first.value))
        if isinstance(node, ast.FormattedValue) and node.format_spec is not None:
            skip |= {id(n) for n in ast.walk(node.format_spec)}
        if isinstance(node, ast.Call) and getattr(node.func, "id", None) == "formula":
            formula |= {id(n) for a in node.args for n in ast.walk(a)}
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and isinstance(node.value, str) and id(node) not in skip:
            yield node.lineno, node.value, id(node) in formula


@pytest.mark.parametrize("path", SECTIONS, ids=lambda p: p.name)
def test_section_prose_types_no_number(path):
    bad = []
    for line, text, in_formula in _prose(ast.parse(path.read_text())):
        if in_formula:
            bad += [f"{path.name}:{line}: {n!r} in formula {text!r}"
                    for n in _numbers(text) if not re.fullmatch(r"[+-]?\d{1,2}", n)]  # fmt: skip
            continue
        bad += [f"{path.name}:{line}: {n!r} in {text!r}" for n in _numbers(text)]
    assert not bad, "\n".join(bad)


def _template_text(source):
    source = re.sub(r"<style>.*?</style>", " ", source, flags=re.S)
    source = re.sub(r"\{#.*?#\}|\{\{.*?\}\}|\{%.*?%\}", " ", source, flags=re.S)
    source = re.sub(r"<[^>]*>", " ", source)
    return re.sub(r"&\w+;", " ", source)


@pytest.mark.parametrize("path", TEMPLATES, ids=lambda p: p.name)
def test_template_prose_types_no_number(path):
    assert not _numbers(_template_text(path.read_text()))


def test_the_scan_finds_what_it_must():
    """The scan flags typed numbers in prose and passes what it allows."""
    code = (
        'x = f"The fig14 fit gives 28.0/34.0 Hz (Fig. 14, Eq. 20, Table 1 row 5): {v:.2f}"\n'
        'y = "needs about 20 mm, near 42 Hz, about +6 %, would print as 1.3e3"\n'
        'z = formula("1/k = 1/kh_p + 1/kh_g + L^2/C_g")\n'
        'w = formula("k = 0.5 m")\n'
        'u = "SP2 and p95 in m^2 s^-2, Sects. 3.3-3.4, Figs. 13, 14 and 15"\n'
    )
    found = [(t, _numbers(t), f) for _, t, f in _prose(ast.parse(code))]
    by_text = {t[:6]: (n, f) for t, n, f in found}
    assert by_text["The fi"] == (["28.0", "34.0"], False)
    assert by_text["needs "] == (["20", "42", "+6", "1.3e3"], False)
    assert by_text["1/k = "][1] and all(re.fullmatch(r"\d", n) for n in by_text["1/k = "][0])
    assert by_text["k = 0."] == (["0.5"], True)
    assert by_text["SP2 an"] == ([], False)
    assert _numbers(_template_text("<p>{{ x }} values agree, 12 differ</p>")) == ["12"]
