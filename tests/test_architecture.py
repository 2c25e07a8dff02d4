"""The layering rules of docs/architecture.md, checked on the source: no import cycles,
no package importing another's private module, no module over 400 lines, no function in
raytrace or analysis above cyclomatic complexity 15, none taking more than 16 parameters."""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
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


def imports(name, path, known):
    """Every project module ``name`` imports, at module level or inside functions."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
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
        else:
            continue
        for target in targets:
            while target and target not in known:
                target = target.rpartition(".")[0]
            if target:
                out.add(target)
    return out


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
    assert "raytrace.samples" in edges["raytrace.render"]
    assert "samplers._validate" in edges["samplers.families.stratified"]
    assert "raytrace.render" in edges["raytrace.exact._estimate"]       # inside a function
    assert "samplers.kernels" in edges["raytrace.engine.kernel"]                 # from x import y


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
