"""The architecture rules of docs/architecture.md, checked on the source (not by hand).

- ``micro`` imports neither ``macro`` nor ``coupling``; ``macro`` imports neither ``micro``
  nor ``coupling`` (module-level and function-level imports alike);
- no import cycle between project modules, function-level imports counted;
- no function in ``micro``, ``macro``, ``coupling`` takes more than 12 parameters.
"""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("micro", "macro", "coupling")
MAX_PARAMETERS = 12


def _modules():
    """{dotted module name: path} of every project source file."""
    out = {}
    for pkg in PACKAGES:
        for p in sorted((ROOT / pkg).rglob("*.py")):
            rel = p.relative_to(ROOT).with_suffix("")
            parts = list(rel.parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            out[".".join(parts)] = p
    return out


MODULES = _modules()


def _resolve(name: str) -> str | None:
    """The project module an imported name lives in (a module, or a name of one)."""
    while name:
        if name in MODULES:
            return name
        name = name.rpartition(".")[0]
    return None


def _imports(path: Path, module: str) -> set[str]:
    """Project modules imported anywhere in the file (any depth, any scope)."""
    tree = ast.parse(path.read_text())
    found = set()
    pkg = module if path.name == "__init__.py" else module.rpartition(".")[0]
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = pkg.split(".")[:len(pkg.split(".")) - node.level + 1]
                base = ".".join(anchor + ([base] if base else []))
            names = [f"{base}.{a.name}" for a in node.names] + [base]
        else:
            continue
        for n in names:
            target = _resolve(n)
            if target is not None and target != module:
                found.add(target)
    return found


GRAPH = {m: _imports(p, m) for m, p in MODULES.items()}


def test_micro_and_macro_import_no_other_project_package():
    for m, deps in GRAPH.items():
        top = m.split(".")[0]
        if top == "micro":
            assert not {d for d in deps if d.split(".")[0] in ("macro", "coupling")}, m
        if top == "macro":
            assert not {d for d in deps if d.split(".")[0] in ("micro", "coupling")}, m


def test_no_import_cycles_counting_function_level_imports():
    """Tarjan's strongly connected components of the import graph: all of size one."""
    index, low, on, stack, comps = {}, {}, set(), [], []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in GRAPH.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            comps.append(comp)

    for v in GRAPH:
        if v not in index:
            visit(v)
    cycles = [sorted(c) for c in comps if len(c) > 1]
    assert cycles == []


def test_no_function_takes_more_than_twelve_parameters():
    too_many = []
    for m, p in MODULES.items():
        for node in ast.walk(ast.parse(p.read_text())):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.Lambda):
                a = node.args
                n = len(a.posonlyargs) + len(a.args) + len(a.kwonlyargs)
                if a.args and a.args[0].arg in ("self", "cls"):
                    n -= 1
                if n > MAX_PARAMETERS:
                    name = getattr(node, "name", "<lambda>")
                    too_many.append(f"{m}.{name}: {n}")
    assert too_many == []
