"""The layering rules of docs/architecture.md, checked on the source: no import cycles,
no package importing another's private module, no module over 400 lines."""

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
