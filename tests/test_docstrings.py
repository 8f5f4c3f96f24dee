"""The public API's map and its entry points' docstrings.

The map is the "Map of the public API" section of ``seislvl.__doc__`` (task -> entry point).
Every entry point it names must exist, run its Examples as doctests without a failure, and pass
a chosen set of ``numpydoc.validate`` checks, with References (the paper) and Raises sections.
"""

import builtins
import doctest
import importlib
import inspect
import re

import pytest
from conftest import require

import seislvl
from seislvl import errors

# numpydoc is in the test extra: missing under CI fails, elsewhere skips (conftest.require)
validate_module = require("numpydoc.validate")
docscrape = require("numpydoc.docscrape")

#: The numpydoc checks every entry point passes: a docstring (GL08), its layout (GL02, GL03,
#: GL06, GL07), a one-line summary (SS01-SS04, SS06), every parameter documented with a type
#: and a description, in order, and none that does not exist (PR01-PR04, PR07, PR10), a Returns
#: (or Yields) section with a description where something is returned (RT01, RT03, YD01) and an
#: Examples section (EX01).  Left out, as the package does not follow them: GL01 (summary on
#: the line after the quotes), SS05 (infinitive verb), ES01, PR05, PR06, PR08, PR09, RT02,
#: RT04, RT05 (capitals and full stops), SA01-SA04 (See Also).
CHECKS = frozenset(
    {"GL02", "GL03", "GL06", "GL07", "GL08", "SS01", "SS02", "SS03", "SS04", "SS06",
     "PR01", "PR02", "PR03", "PR04", "PR07", "PR10", "RT01", "RT03", "YD01", "EX01"}
)  # fmt: skip

#: Exceptions a Raises section may name: the package's own and the built-in ones.
ERROR_NAMES = frozenset(errors.__all__) | {
    name
    for name, obj in vars(builtins).items()
    if isinstance(obj, type) and issubclass(obj, BaseException)
}

#: Fewest entry points the map names (one per task of the brief).
MIN_ENTRY_POINTS = 12
MAP_TITLE = "Map of the public API"


def map_section(doc: str) -> str:
    """The text of the map section of a package docstring (empty when absent)."""
    start = doc.find(MAP_TITLE)
    if start < 0:
        return ""
    rest = doc[start:].split("\n", 2)[-1]  # past the title and its underline
    end = re.search(r"\n\S[^\n]*\n-{3,}\n", rest)
    return rest[: end.start()] if end else rest


def entry_point_names(doc: str) -> list[str]:
    """Dotted names after ``->`` in the map, in order."""
    return re.findall(r"->\s*:(?:func|class):`(seislvl(?:\.\w+)+)`", map_section(doc))


def resolve(dotted: str):
    """The object of a dotted name, as ``from a.b import c`` finds it: an attribute of the
    package first (``seislvl.ground.monte_carlo`` is the function, not its module)."""
    head, *rest = dotted.split(".")
    obj = importlib.import_module(head)
    for part in rest:
        if not hasattr(obj, part):
            importlib.import_module(f"{obj.__name__}.{part}")
        obj = getattr(obj, part)
    return obj


def run_doctests(obj, name: str) -> doctest.TestResults:
    """Run the examples of ``obj``'s own docstring (not its members'); failures are printed."""
    finder = doctest.DocTestFinder(recurse=False)
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    for test in finder.find(obj, name, globs={}):
        runner.run(test)
    return runner.summarize(verbose=False)


def numpydoc_problems(obj) -> list[str]:
    """The enforced numpydoc errors of ``obj``, plus missing References/Raises sections and
    exception names that are neither the package's nor built-in."""
    result = validate_module.validate(validate_module.get_doc_object(obj))
    found = [f"{code} {message}" for code, message in result["errors"] if code in CHECKS]
    doc = docscrape.NumpyDocString(inspect.getdoc(obj) or "")
    references = "\n".join(doc["References"])
    if not ("Fayon" in references and "214:119" in references):
        found.append("References: no citation of Fayon et al. (2018), Space Sci. Rev. 214:119")
    if not doc["Raises"]:
        found.append("Raises: no section (the package's ConfigError/DataError/SolverError)")
    for item in doc["Raises"]:
        for name in (item.type or item.name).replace(" ", "").split(","):
            if name.rpartition(".")[2] not in ERROR_NAMES:
                found.append(f"Raises: {name!r} is not an exception of seislvl or Python")
    return found


ENTRY_POINTS = entry_point_names(seislvl.__doc__ or "")


def test_the_map_names_one_entry_point_per_task():
    assert len(ENTRY_POINTS) >= MIN_ENTRY_POINTS, ENTRY_POINTS
    assert len(set(ENTRY_POINTS)) == len(ENTRY_POINTS), "an entry point is named twice"
    for name in ENTRY_POINTS:
        assert callable(resolve(name)), name


def test_the_map_keeps_the_top_level_exports():
    for name in seislvl.__all__:
        assert hasattr(seislvl, name), name


@pytest.mark.parametrize("name", ENTRY_POINTS)
def test_entry_point_examples_run(name):
    result = run_doctests(resolve(name), name)
    assert result.attempted > 0, f"{name}: no example"
    assert result.failed == 0, f"{name}: {result.failed} of {result.attempted} examples failed"


@pytest.mark.parametrize("name", ENTRY_POINTS)
def test_entry_point_docstring_is_complete_numpydoc(name):
    problems = numpydoc_problems(resolve(name))
    assert not problems, f"{name}:\n" + "\n".join(problems)


def _documented(config, freq_hz, *, q=1.0):
    """Give the gain of a configuration.

    Parameters
    ----------
    config : LVLConfig
        The configuration.
    freq_hz : float
        The frequency [Hz].

    Returns
    -------
    float
        The gain.

    Raises
    ------
    ConfigError
        Never.

    References
    ----------
    .. [1] Fayon, L. et al. (2018), Space Sci. Rev. 214:119.

    Examples
    --------
    >>> 1 + 1
    3
    """
    return q


def test_the_checks_catch_an_undocumented_parameter_and_a_wrong_example():
    problems = numpydoc_problems(_documented)
    assert any(p.startswith("PR01") and "'q'" in p for p in problems), problems
    assert run_doctests(_documented, "_documented").failed == 1
    assert not [p for p in numpydoc_problems(_documented) if not p.startswith("PR01")]


def test_the_map_parser_reads_entries_and_stops_at_the_next_section():
    doc = f"""Title.

{MAP_TITLE}
---------------------
* a task -> :func:`seislvl.eigenmodes`
* a long task
  -> :class:`seislvl.LVLConfig`

Other
-----
* not this -> :func:`seislvl.mass_matrix`
"""
    assert entry_point_names(doc) == ["seislvl.eigenmodes", "seislvl.LVLConfig"]
