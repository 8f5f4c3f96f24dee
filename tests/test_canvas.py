"""Figures: pyplot for the user, a canvas of their own for the report's files; the package
never switches the global Matplotlib backend (a notebook's inline figures keep working)."""

import os
import subprocess
import sys
import textwrap

import matplotlib.pyplot as plt

from seislvl.canvas import detached_figures, new_figure


def test_user_figures_are_pyplot_figures_and_report_figures_are_not(tmp_path):
    before = set(plt.get_fignums())
    fig = new_figure((3.0, 2.0))
    assert fig.number in plt.get_fignums()
    plt.close(fig)
    with detached_figures():
        fig = new_figure((3.0, 2.0))
        fig.subplots().plot([0, 1], [1, 0])
    assert set(plt.get_fignums()) == before  # pyplot never saw it
    fig.savefig(tmp_path / "a.png", dpi=50)
    assert (tmp_path / "a.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert tuple(fig.get_size_inches()) == (3.0, 2.0)


def test_result_plots_inside_the_report_context_are_detached(fig13):
    from seislvl.model import eigenmodes

    before = set(plt.get_fignums())
    with detached_figures():
        ax = eigenmodes(fig13).horizontal_resonances().plot().ax
    assert set(plt.get_fignums()) == before and ax.figure.canvas is not None
    ax = eigenmodes(fig13).horizontal_resonances().plot().ax
    assert ax.figure.number in plt.get_fignums()
    plt.close(ax.figure)


def test_importing_and_drawing_the_report_leaves_the_backend_alone(tmp_path):
    """In a fresh interpreter on the SVG backend (not Agg): importing seislvl.report and
    drawing one of its figures keeps the backend and leaves pyplot with no figure."""
    script = textwrap.dedent(
        f"""
        import matplotlib
        import matplotlib.pyplot as plt
        import seislvl.report
        from seislvl.report.render import draw_figure
        from seislvl.report.results import FigureSpec
        from seislvl.report.figures import condition_figure
        import numpy as np
        f = np.linspace(1, 50, 20)
        spec = FigureSpec("c.png", "", condition_figure, (f, {{"default": f}}, {{}}), {{}})
        draw_figure(spec, {str(tmp_path / "c.png")!r})
        print(matplotlib.get_backend().lower(), len(plt.get_fignums()))
        """
    )
    env = {**os.environ, "MPLBACKEND": "svg"}
    out = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, env=env, check=True
    )
    assert out.stdout.strip().splitlines()[-1] == "svg 0", out.stdout + out.stderr


def test_no_module_calls_matplotlib_use():
    from pathlib import Path

    import seislvl

    root = Path(seislvl.__file__).parent
    offenders = [
        str(p.relative_to(root))
        for p in root.rglob("*.py")
        if "matplotlib.use(" in p.read_text() or "plt.switch_backend" in p.read_text()
    ]
    assert offenders == []


def test_every_plot_returns_one_kind_of_object_with_or_without_ax(fig13):
    """``plot()`` returns a :class:`Plot` (figure, axes drawn on, lines) whether it makes
    its own figure or draws on the ``ax`` given, and for one panel or several (the measured
    transfer function draws three panels alone, one on a given ``ax``)."""
    import warnings

    from seislvl.canvas import Plot
    from seislvl.model import eigenmodes
    from seislvl.records import relative_transfer, synthetic_lab_record

    drawn = eigenmodes(fig13).plot()
    assert isinstance(drawn, Plot) and drawn.ax is drawn.axes[0]
    assert drawn.figure is drawn.ax.figure and len(drawn.lines) == len(drawn.ax.get_lines())
    fig, ax = plt.subplots()
    given = eigenmodes(fig13).plot(ax=ax)
    assert isinstance(given, Plot) and given.ax is ax and given.figure is fig
    rec = synthetic_lab_record(fig13, hours=0.05, seed=3)
    tf = relative_transfer(rec.test, rec.reference, segment_s=10.0)
    alone, on_ax = tf.plot(), tf.plot(ax)
    assert isinstance(alone, Plot) and len(alone.axes) == 3
    assert isinstance(on_ax, Plot) and on_ax.axes == (ax,) and on_ax.figure is fig
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        label = given.get_xlabel()  # the Axes it used to return: still answers, and warns
    assert label == ax.get_xlabel()
    assert any("use .ax.get_xlabel" in str(w.message) for w in caught)
    for f in (drawn.figure, fig, alone.figure):
        plt.close(f)


def test_display_hooks_do_not_warn(fig13):
    """A notebook asks a displayed object for ``_repr_html_`` and the like: a Plot answers
    that it has none, without the deprecation warning meant for Axes methods."""
    import warnings

    from seislvl.model import eigenmodes

    drawn = eigenmodes(fig13).plot()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert not hasattr(drawn, "_repr_html_") and not hasattr(drawn, "_ipython_display_")
    plt.close(drawn.figure)
