"""Every difference's explanation is built from the numbers it explains: only where the model
differs, stating a computed quantity, and different from every other difference's
(seislvl.report.results, the report's sections)."""

import json

import pytest

from seislvl.report import PaperValue, SectionResult, statement
from seislvl.report.results import ExplanationError, explanation_problem

#: Explanations the report once gave: each restates its verdict and names no measured value.
RESTATED = (
    ("check", "sect52.sources", "The ranking of the error sources differs."),
    (
        "check",
        "sect6.decimation",
        "The FIR does not remove the resonance or the alias is not where expected.",
    ),
    (
        "check",
        "fig8.agreement",
        "The synthetic picks differ by more than the paper's largest deviation.",
    ),
    ("check", "fig8.agreement", "The picks differ by more than the paper's 0.3 Hz."),
    ("comparison", "", "The spread differs from the paper's 5 %."),
    ("comparison", "", "The model does not reproduce the 45.4 Hz of Table 1."),
)


@pytest.mark.parametrize(("kind", "key", "text"), RESTATED)
def test_an_explanation_that_restates_the_verdict_is_rejected(kind, key, text):
    sec = SectionResult("s", "S")
    with pytest.raises(ExplanationError, match="no computed quantity"):
        if kind == "check":
            sec.check(statement(key), False, "evidence 1.23", lambda: text)
        else:
            paper = PaperValue("x", "5" if "5 %" in text else "45.4", "%", "Table 1")
            sec.compare("row 1 spread, 10-20 Hz", paper, 99.0, lambda: text)
    assert not sec.comparisons and not sec.checks


def test_what_an_explanation_must_hold():
    given = ("c, six sensors at 100 sps, 10-20 Hz", "141")
    assert explanation_problem("In 10-20 Hz at 100 sps it differs from 141.", given)
    assert explanation_problem("See Fig. 23 and Eq. 20, Table 1 row 5.", given)  # references
    assert explanation_problem("", given) == "it is empty"
    assert explanation_problem("Eq. 20 on the platform motion gives 139.9 m/s.", given) is None
    sec = SectionResult("s", "S")
    with pytest.raises(ExplanationError, match="repeats the evidence"):
        sec.check(statement("fig8.agreement"), False, "largest 0.42 Hz", lambda: "largest 0.42 Hz")
    with pytest.raises(TypeError, match="function"):
        sec.compare("q", PaperValue("x", "1", "Hz", "Table 1"), 2.0, "a text written in advance")


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """The quick report built on the real data, in this process, with every explanation
    function also called where its verdict does not need it (to check it builds too)."""
    from conftest import insight_path

    from seislvl.report import reproduce

    data = insight_path("sp_resp").parent
    forced = []
    compare, check = SectionResult.compare, SectionResult.check

    def forced_compare(self, quantity, paper, model, explanation=None):
        if explanation is not None:
            forced.append((quantity, explanation(), (quantity, paper.printed)))
        return compare(self, quantity, paper, model, explanation)

    def forced_check(self, stmt, holds, evidence, explanation=None):
        if explanation is not None:
            forced.append((stmt.key, explanation(), (stmt.text,)))
        return check(self, stmt, holds, evidence, explanation)

    mp = pytest.MonkeyPatch()
    mp.setattr(SectionResult, "compare", forced_compare)
    mp.setattr(SectionResult, "check", forced_check)
    try:
        rep = reproduce(
            tmp_path_factory.mktemp("explained"), quick=True, data=data, figure_workers=0
        )
    finally:
        mp.undo()
    return rep, forced


def test_no_two_differences_share_an_explanation(built):
    rep, _ = built
    res = json.loads((rep.out_dir / "results.json").read_text())
    assert res["unexplained"] == []
    texts = [c["explanation"] for c in res["comparisons"] if c["status"] == "differs"]
    texts += [c["explanation"] for c in res["checks"] if c["status"] == "does not hold"]
    assert len(texts) >= 10  # the quick report differs from the paper in many places
    assert all(texts) and len(set(texts)) == len(texts)
    for c in res["comparisons"]:
        assert (c["status"] == "agrees") == (c["explanation"] == "")


def test_every_explanation_builds_from_the_numbers(built):
    """Also those whose verdict held in this run: each builds, and states a computed quantity
    where it has anything to say (an explanation listing only failed criteria may be empty)."""
    _, forced = built
    assert len(forced) >= 25
    for what, text, given in forced:
        assert isinstance(text, str), what
        if text.strip():
            assert explanation_problem(text, given) is None, (what, text)
