"""The package's shape: subpackages by stage, small modules, no import cycle, no module
importing another's private names."""

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "seislvl"
STAGES = ("model", "frequency", "response", "ground", "records", "rotation", "plotting",
          "report", "cli")  # fmt: skip
#: Longest module allowed [lines].
MAX_LINES = 500


def _modules():
    for path in sorted(SRC.rglob("*.py")):
        rel = path.relative_to(SRC.parent).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        yield ".".join(parts), path


def _imports(name, path):
    """(module imported, names) for every ``from seislvl... import`` at any depth."""
    tree = ast.parse(path.read_text())
    pkg = name if path.name == "__init__.py" else name.rpartition(".")[0]
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            mod = node.module or ""
            if node.level:
                base = pkg.split(".")
                base = base[: len(base) - node.level + 1]
                mod = ".".join([*base, mod] if mod else base)
            if mod.startswith("seislvl"):
                yield mod, [a.name for a in node.names], node
        elif isinstance(node, ast.Import):
            for a in node.names:
                if a.name.startswith("seislvl"):
                    yield a.name, [], node


def test_the_tree_shows_the_stages():
    for stage in STAGES:
        assert (SRC / stage / "__init__.py").is_file(), stage


@pytest.mark.parametrize(("name", "path"), list(_modules()), ids=lambda x: str(x))
def test_no_module_is_too_long(name, path):
    n = len(path.read_text().splitlines())
    assert n <= MAX_LINES, f"{name}: {n} lines"


def test_no_private_name_is_imported_from_another_module():
    bad = []
    for name, path in _modules():
        for mod, names, _ in _imports(name, path):
            if mod != name:
                bad += [
                    f"{name} imports {mod}.{n}"
                    for n in names
                    if n.startswith("_") and not n.startswith("__")
                ]
    assert not bad, bad


def _graph(*, lazy: bool):
    known = dict(_modules())
    graph = {}
    for name, path in known.items():
        tree = ast.parse(path.read_text())
        nodes = ast.walk(tree) if lazy else iter(tree.body)
        top = set()
        for node in nodes:
            if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("seislvl"):
                for a in node.names:
                    sub = f"{node.module}.{a.name}"
                    top.add(sub if sub in known else node.module)
            elif isinstance(node, ast.Import):
                top |= {a.name for a in node.names if a.name.startswith("seislvl")}
        deps = set()
        for m in top:
            # importing a module first imports its parent packages
            deps |= {m.rsplit(".", k)[0] for k in range(m.count(".") + 1)}
        graph[name] = {
            m
            for m in deps
            if m in known and m not in ("seislvl", name) and not name.startswith(m + ".")
        }
        if lazy and not name.startswith("seislvl.plotting"):
            # result objects draw themselves with seislvl.plotting, imported inside plot()
            graph[name] = {m for m in graph[name] if not m.startswith("seislvl.plotting")}
    return graph


def _cycles(graph):
    state, stack, found = {}, [], []

    def visit(n):
        state[n] = 1
        stack.append(n)
        for m in sorted(graph.get(n, ())):
            if state.get(m) == 1:
                found.append(" -> ".join(stack[stack.index(m) :] + [m]))
            elif m not in state:
                visit(m)
        stack.pop()
        state[n] = 2

    for n in sorted(graph):
        if n not in state:
            visit(n)
    return found


def _package_graph(graph):
    def pkg(m):
        parts = m.split(".")
        return ".".join(parts[:2])

    out = {}
    for n, deps in graph.items():
        out.setdefault(pkg(n), set()).update(pkg(m) for m in deps if pkg(m) != pkg(n))
    return out


def test_no_import_cycle():
    """No cycle among modules, counting imports inside functions too (a lazy import only
    hides a cycle), except the lazy import of seislvl.plotting inside ``plot()`` methods."""
    assert not _cycles(_graph(lazy=True))


def test_stages_depend_one_way():
    """Between subpackages too: model <- frequency <- ... <- report <- cli, no way back."""
    assert not _cycles(_package_graph(_graph(lazy=True)))
