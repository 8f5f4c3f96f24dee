"""Every difference's explanation is built from the numbers it explains: only where the model
differs, stating a computed quantity, and different from every other difference's
(seislvl.report.results, the report's sections)."""

import json

import pytest

from seislvl.report import PaperValue, SectionResult, statement
from seislvl.report.results import ExplanationError, explanation_problem, restated_values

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


#: Explanations the report once gave that state only the model's own value and its difference
#: (the paper's printed value, the model value and the gap, each to the precision written).
RESTATED_MODEL = (
    ("kh_g / C_g", "1548", "Sect. 5.1.1, Eq. 17 (a = 3 cm, nu = 0.22)", 1600.04,
     "Eq. 17 with a = 3 cm and nu = 0.22 gives 1600.0 rad/m^2."),
    ("kh_g range", "8e5-2e6", "Sect. 5.1.1, Eq. 17", (8.97e5, 2.07e6),
     "Eq. 17 with the model's E range gives kh_g = 8.97e+05-2.07e+06 N/m."),
    ("fig15 peak of SP3", "40.1", "Table 1 row 6", 40.213,
     "The gain of SP3 peaks at 40.21 Hz, +0.11 Hz from the measured 40.1 Hz on the SP axes."),
    ("fig15 peak of SP3", "40.1", "Table 1 row 6", 40.213,
     "The peak is 0.3 % above the measured value."),
)  # fmt: skip


@pytest.mark.parametrize(("quantity", "printed", "source", "model", "text"), RESTATED_MODEL)
def test_an_explanation_that_restates_the_model_value_is_rejected(
    quantity, printed, source, model, text
):
    sec = SectionResult("s", "S")
    with pytest.raises(ExplanationError, match="model value"):
        sec.compare(quantity, PaperValue("x", printed, "", source), model, lambda: text)
    # one computed cause beyond them is enough
    sec.compare(
        quantity,
        PaperValue("x", printed, "", source),
        model,
        lambda: text + " The softest leg is 4.27 times softer.",
    )
    assert sec.comparisons[0].explanation.endswith("4.27 times softer.")


def test_written_precision_decides_what_restates():
    """A written number restates a model value when it rounds to it at its own last digit."""
    from seislvl.report.results import written_numbers

    assert written_numbers("27.99 Hz, 1.3e+05 N/m, -8.11, 2,000") == [
        (27.99, pytest.approx(0.005)),
        (1.3e5, pytest.approx(5e3)),
        (8.11, pytest.approx(0.005)),
        (2000.0, 0.5),
    ]
    given = ("q", "36.1")
    assert explanation_problem("at 27.99 Hz", given, model_values=(27.993,))
    assert explanation_problem("at 28 Hz", given, model_values=(27.993,))  # 28 +- 0.5
    assert explanation_problem("at 27.9 Hz", given, model_values=(27.993,)) is None
    assert explanation_problem("at 27.99 Hz", given, model_values=(27.98,)) is None


def test_what_an_explanation_must_hold():
    given = ("c, six sensors at 100 sps, 10-20 Hz", "141")
    assert explanation_problem("In 10-20 Hz at 100 sps it differs from 141.", given)
    assert explanation_problem("See Fig. 23 and Eq. 20, Table 1 row 5.", given)  # references
    assert explanation_problem("", given) == "it is empty"
    assert explanation_problem("Eq. 20 on the platform motion gives 139.9 m/s.", given) is None
    sec = SectionResult("s", "S")
    with pytest.raises(ExplanationError, match="repeats the evidence"):
        sec.check(statement("fig8.agreement"), False, "largest 0.42 Hz", lambda: "largest 0.42 Hz")
    with pytest.raises(TypeError, match="function"):  # a text written in advance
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
            m = tuple(model) if isinstance(model, tuple | list) else float(model)
            forced.append(
                (quantity, explanation(), (quantity, paper.printed, paper.source))
                + (restated_values(paper, m),)
            )
        return compare(self, quantity, paper, model, explanation)

    def forced_check(self, stmt, holds, evidence, explanation=None):
        if explanation is not None:
            forced.append((stmt.key, explanation(), (stmt.text,), ()))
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
    for what, text, given, model_values in forced:
        assert isinstance(text, str), what
        if text.strip():
            assert explanation_problem(text, given, model_values=model_values) is None, (
                what,
                text,
            )
