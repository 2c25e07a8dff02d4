"""The layering rules of docs/architecture.md, checked on the source: no import cycles,
no package importing another's private module, no module over 400 lines, no function in
raytrace or analysis above cyclomatic complexity 15, none taking more than 16 parameters."""

import ast
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PACKAGES = ("samplers", "raytrace", "analysis")
# the layers, lowest first: a package may import only those before it
LAYERS = {"samplers": 0, "raytrace": 1, "analysis": 2}


def modules():
    """{dotted name: path} of every module of the three packages."""
    found = {}
    for package in PACKAGES:
        for path in sorted((ROOT / package).rglob("*.py")):
            parts = list(path.relative_to(ROOT).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            found[".".join(parts)] = path
    return found


def _dotted(node):
    """'a.b.c' of an attribute chain rooted at a name, else None."""
    parts = []
    while isinstance(node, ast.Attribute):
        parts.append(node.attr)
        node = node.value
    return ".".join([node.id, *reversed(parts)]) if isinstance(node, ast.Name) else None


def imports(name, path, known):
    """Every project module ``name`` imports, at module level or inside functions, and
    those it reaches lazily: ``lazy_loader.load("x")``, a package's ``lazy_loader.attach``
    of its submodules, and ``pkg.sub.name`` through a package it imported."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    tree = ast.parse(path.read_text())
    out, bound = set(), {}
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
            bound.update({alias.asname or alias.name.split(".")[0]:
                          alias.name if alias.asname else alias.name.split(".")[0]
                          for alias in node.names})
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[:len(base) - node.level + 1]
                stem = ".".join(base + ([node.module] if node.module else []))
            else:
                stem = node.module
            # 'from x import y' names the submodule x.y when there is one
            targets = [f"{stem}.{alias.name}" if f"{stem}.{alias.name}" in known else stem
                       for alias in node.names]
        elif isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and \
                node.func.attr in ("load", "attach") and _dotted(node.func.value) in ("lazy_loader", "_lazy"):
            targets = _lazy_targets(node, name)
        else:
            continue
        for target in targets:
            while target and target not in known:
                target = target.rpartition(".")[0]
            if target:
                out.add(target)
    for node in ast.walk(tree):             # `x = lazy_loader.load("pkg")` binds x to pkg
        if isinstance(node, ast.Assign) and isinstance(node.value, ast.Call) and \
                isinstance(node.value.func, ast.Attribute) and node.value.func.attr == "load":
            for target in node.targets:
                if isinstance(target, ast.Name) and node.value.args and \
                        isinstance(node.value.args[0], ast.Constant):
                    bound[target.id] = node.value.args[0].value
    for node in ast.walk(tree):
        dotted = _dotted(node) if isinstance(node, ast.Attribute) else None
        root = dotted and dotted.split(".")[0]
        if root in bound and bound[root].split(".")[0] in PACKAGES:
            target = bound[root] + dotted[len(root):]
            while target and target not in known:
                target = target.rpartition(".")[0]
            if target and target != name:
                out.add(target)
    return out


def _lazy_targets(call, name):
    """The modules a ``lazy_loader.load``/``attach`` call names."""
    if call.func.attr == "load":
        return [a.value for a in call.args[:1] if isinstance(a, ast.Constant)]
    keywords = {k.arg: k.value for k in call.keywords}
    subs = [e.value for e in getattr(keywords.get("submodules"), "elts", [])]
    attrs = [k.value for k in getattr(keywords.get("submod_attrs"), "keys", [])]
    return [f"{name}.{sub}" for sub in subs + attrs]


def graph():
    known = modules()
    edges = {}
    for name, path in known.items():
        # a module's own ancestors are initialised before it: not a cycle
        edges[name] = {t for t in imports(name, path, known)
                       if t != name and not name.startswith(t + ".")}
    return edges


def test_the_walk_sees_the_imports_it_must():
    edges = graph()
    assert "raytrace.samples" in edges["raytrace.renderer"]
    assert "samplers._validate" in edges["samplers.families.stratified"]
    assert "raytrace.renderer" in edges["raytrace.exact._estimate"]       # inside a function
    assert "samplers.kernels" in edges["raytrace.engine.kernel"]                 # from x import y
    assert "raytrace.renderer" in edges["raytrace"]                        # lazy_loader.attach
    assert "samplers" in edges["analysis.cli.scenes"]                      # lazy_loader.load
    assert "analysis.table" in edges["analysis.cli.table"]                 # analysis.table.f()


def find_cycles(edges):
    state, stack, cycles = {}, [], []

    def visit(node):
        state[node] = "open"
        stack.append(node)
        for nxt in sorted(edges[node]):
            if state.get(nxt) == "open":
                cycles.append(stack[stack.index(nxt):] + [nxt])
            elif nxt not in state:
                visit(nxt)
        stack.pop()
        state[node] = "done"

    for node in sorted(edges):
        if node not in state:
            visit(node)
    return cycles


def test_the_cycle_finder_finds_cycles():
    assert find_cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == [["a", "b", "c", "a"]]
    assert find_cycles({"a": {"b"}, "b": set()}) == []


def test_no_import_cycles():
    cycles = find_cycles(graph())
    assert not cycles, "import cycles: " + "; ".join(" -> ".join(c) for c in cycles)


def test_no_package_imports_another_packages_private_module_or_a_higher_layer():
    bad = []
    for name, targets in graph().items():
        own = name.split(".")[0]
        for target in targets:
            other = target.split(".")[0]
            if other == own:
                continue
            if any(part.startswith("_") for part in target.split(".")[1:]):
                bad.append(f"{name} imports private {target}")
            if LAYERS[other] > LAYERS[own]:
                bad.append(f"{name} imports {target} from a higher layer")
    assert not bad, "\n".join(bad)


def test_the_library_never_imports_the_command_line():
    bad = [f"{name} -> {t}" for name, targets in graph().items()
           if not name.startswith("analysis.cli") for t in targets if t.startswith("analysis.cli")]
    assert not bad


@pytest.mark.parametrize("name,path", sorted(modules().items()))
def test_no_module_over_400_lines(name, path):
    assert len(path.read_text().splitlines()) <= 400, name


# decision points as radon counts them (McCabe): each if, elif, for, while, except,
# with-less assert, ternary, comprehension 'for' and 'if', match case, and each extra
# operand of 'and' / 'or'; a nested function's own points count in its own total
_BRANCHES = (ast.If, ast.IfExp, ast.For, ast.AsyncFor, ast.While, ast.ExceptHandler, ast.Assert,
             ast.match_case)
_FUNCTIONS = (ast.FunctionDef, ast.AsyncFunctionDef)


def complexity(function):
    """McCabe's cyclomatic complexity of ``function`` (an ast node), nested functions
    and classes left to their own count."""
    total, todo = 1, list(ast.iter_child_nodes(function))
    while todo:
        node = todo.pop()
        if isinstance(node, (*_FUNCTIONS, ast.Lambda, ast.ClassDef)):
            continue
        if isinstance(node, _BRANCHES):
            total += 1
        elif isinstance(node, ast.BoolOp):
            total += len(node.values) - 1
        elif isinstance(node, ast.comprehension):
            total += 1 + len(node.ifs)
        todo.extend(ast.iter_child_nodes(node))
    return total


def functions(packages):
    for package in packages:
        for path in sorted((ROOT / package).rglob("*.py")):
            for node in ast.walk(ast.parse(path.read_text())):
                if isinstance(node, _FUNCTIONS):
                    yield f"{path.relative_to(ROOT)}:{node.lineno} {node.name}", node


def test_the_complexity_counter_counts_branches():
    source = "def f(a, b):\n    if a and b:\n        return [x for x in a if x]\n    while b:\n        b -= 1\n"
    assert complexity(ast.parse(source).body[0]) == 6


def test_no_function_in_raytrace_or_analysis_above_complexity_15():
    # samplers' compiled kernels (dart throwing, the screen samplers' and the Bose
    # array's inner loops) keep their branches in one loop for speed
    worst = sorted(((complexity(node), where) for where, node in functions(("raytrace", "analysis"))),
                   reverse=True)[:3]
    assert worst[0][0] <= 15, worst


def test_no_library_function_takes_more_than_16_parameters():
    def count(node):
        a = node.args
        return (len(a.posonlyargs) + len(a.args) + len(a.kwonlyargs) + bool(a.vararg)
                + bool(a.kwarg))
    worst = max((count(node), where) for where, node in functions(PACKAGES))
    assert worst[0] <= 16, worst


def _inner_imports(path):
    """(line, own?) of every import statement inside a function of ``path``."""
    found = []
    for fn in ast.walk(ast.parse(path.read_text())):
        if isinstance(fn, (ast.FunctionDef, ast.AsyncFunctionDef)):
            for node in ast.walk(fn):
                if isinstance(node, ast.Import):
                    own = any(a.name.split(".")[0] in PACKAGES for a in node.names)
                elif isinstance(node, ast.ImportFrom):
                    own = bool(node.level) or node.module.split(".")[0] in PACKAGES
                else:
                    continue
                found.append((node.lineno, own))
    return found


def test_analysis_imports_its_own_packages_at_module_level():
    """The packages load their submodules lazily, so a module's own imports sit at its
    top, where readers and tools see them; the others inside a function say why."""
    own, silent = [], []
    for name, path in modules().items():
        if not name.startswith("analysis"):
            continue
        lines = path.read_text().splitlines()
        for line, is_own in _inner_imports(path):
            if is_own:
                own.append(f"{name}:{line}")
            elif "#" not in lines[line - 1] and not lines[line - 2].strip().startswith("#"):
                silent.append(f"{name}:{line}: {lines[line - 1].strip()}")
    assert not own, "imports of samplers/raytrace/analysis inside functions: " + ", ".join(own)
    assert not silent, "an import inside a function says why:\n" + "\n".join(silent)


def test_the_walk_finds_imports_inside_functions():
    path = ROOT / "analysis" / "_io.py"
    assert any(not own for _, own in _inner_imports(path))


LAZY = ("raytrace", "analysis", "analysis.figures", "analysis.studies")


def test_lazy_packages_load_no_numpy_until_used_and_every_name_resolves():
    code = ("import sys, importlib\n"
            f"packages = [importlib.import_module(p) for p in {LAZY!r}]\n"
            "print('numpy' in sys.modules)\n"
            "for p in packages:\n"
            "    for name in p.__all__: getattr(p, name)\n"
            "print('numpy' in sys.modules)\n"
            "import raytrace; print(callable(raytrace.render))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.stdout.split() == ["False", "True", "True"], out.stderr
    # lazy_loader's EAGER_IMPORT loads every submodule at once: none fails to import
    eager = subprocess.run([sys.executable, "-c", "import raytrace, analysis, analysis.figures, "
                            "analysis.studies"], capture_output=True, text=True,
                           env={**os.environ, "EAGER_IMPORT": "1"})
    assert eager.returncode == 0, eager.stderr


def test_the_benchmarks_use_only_public_names():
    """A benchmark measures what a user can call: no private module or name of the
    three packages (the library makes public what a benchmark needs)."""
    bad = []
    for path in sorted((ROOT / "benchmarks").glob("*.py")):
        tree = ast.parse(path.read_text())
        bound = {}
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and not node.level and \
                    node.module.split(".")[0] in PACKAGES:
                parts = node.module.split(".")[1:] + [a.name for a in node.names]
                bad += [f"{path.name}:{node.lineno} {node.module}: {a.name}" for a in node.names
                        if any(p.startswith("_") for p in parts)]
                bound.update({a.asname or a.name: node.module for a in node.names})
            elif isinstance(node, ast.Import):
                for a in node.names:
                    if a.name.split(".")[0] in PACKAGES:
                        bound[a.asname or a.name.split(".")[0]] = a.name
                        if any(p.startswith("_") for p in a.name.split(".")):
                            bad.append(f"{path.name}:{node.lineno} {a.name}")
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute) and node.attr.startswith("_") and \
                    not node.attr.startswith("__"):
                root = _dotted(node)
                if root and root.split(".")[0] in bound:
                    bad.append(f"{path.name}:{node.lineno} {root}")
    assert not bad, "private names in benchmarks/: " + ", ".join(bad)
