"""The modules of the engine's `contact/` form layers: no import cycle among them (issue 19).

A module uses another when its code or its doc links name it (`super::x`, `crate::contact::x`),
outside its `#[cfg(test)] mod tests` (tests may use fixtures of any module).
"""
import re
from pathlib import Path

CONTACT = Path(__file__).resolve().parents[1] / "crates" / "rockfrag-core" / "src" / "contact"


def uses(source: str, modules: set[str]) -> set[str]:
    """The contact modules that `source` names outside its test module."""
    body = source.split("#[cfg(test)]\nmod tests", 1)[0]
    names = re.findall(r"(?:\bsuper|\bcrate::contact)::(\w+)", body)
    return {n for n in names if n in modules}


def module_graph() -> dict[str, set[str]]:
    files = {p.stem: p.read_text() for p in CONTACT.glob("*.rs") if p.stem != "mod"}
    return {name: uses(text, set(files)) - {name} for name, text in files.items()}


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """A cycle of `graph` as a list of modules (first repeated last), or None."""
    state: dict[str, int] = {}
    path: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = 1
        path.append(node)
        for nxt in sorted(graph[node]):
            if state.get(nxt) == 1:
                return path[path.index(nxt):] + [nxt]
            if nxt not in state and (cycle := visit(nxt)):
                return cycle
        state[node] = 2
        path.pop()
        return None

    for node in sorted(graph):
        if node not in state and (cycle := visit(node)):
            return cycle
    return None


def test_the_checker_finds_a_cycle():
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": set()}) == ["a", "b", "c", "a"]
    assert find_cycle({"a": {"b"}, "b": set()}) is None
    assert uses("use super::shape::X;\n/// [`super::facet`]\n#[cfg(test)]\nmod tests {\n use super::clip;\n}", {"shape", "facet", "clip"}) == {"shape", "facet"}


def test_contact_modules_have_no_import_cycle():
    graph = module_graph()
    assert {"narrow_phase", "polyhedron_contact", "feature_walk", "kept_facet", "shape"} <= set(graph)
    assert sum(len(v) for v in graph.values()) > 20, "the module references were not read"
    cycle = find_cycle(graph)
    assert cycle is None, "import cycle in contact/: " + " -> ".join(cycle)
