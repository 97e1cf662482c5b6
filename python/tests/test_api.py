"""The rest of the API: pictures, the theorem, the mesher, and the GIL released while
Rust works."""

import threading
import time

import numpy as np
import pytest

import orphanfree as of
from conftest import EXAMPLES


def test_render_writes_png_and_svg_and_vtk(tmp_path):
    d = of.Diagram.read(EXAMPLES / "crossing_ls.json")
    c = of.certify(d)
    w, h = of.render(d, tmp_path / "c.png", c, size=150, vtk=tmp_path / "c.vtu")
    assert (tmp_path / "c.png").read_bytes()[:4] == b"\x89PNG" and w == 150 and h > 150
    assert (tmp_path / "c.vtu").read_text().startswith("<VTKFile")
    of.render(d, tmp_path / "r.png", size=60, vtk=[str(tmp_path / "r.vti")])
    vti = (tmp_path / "r.vti").read_text()
    assert 'type="ImageData"' in vti and 'Name="owner"' in vti
    of.render(d, tmp_path / "c.svg", size=80, legend=False)
    svg = (tmp_path / "c.svg").read_text()
    assert svg.rstrip().endswith("</svg>") and svg.count('class="site"') == 2


def test_render_draws_the_dual_and_the_labels(tmp_path):
    d = of.Diagram.read(EXAMPLES / "uniform.json")
    du = of.dual(d)
    of.render(d, tmp_path / "d.svg", dual=du, labels=True, size=200)
    svg = (tmp_path / "d.svg").read_text()
    assert svg.count('class="dual-edge"') == len(du.edges)
    assert f">dual: {du.verdict}" in svg
    assert 0 < svg.count('<text class="label"') <= len(d.sites)


def test_certify_without_the_orphan_search_stops_at_the_witness():
    d = of.Diagram.read(EXAMPLES / "crossing_ls.json")
    full = of.certify(d)
    quick = of.certify(d, orphan_search=False)
    assert full.verdict == "orphans" and len(full.orphans) > 0
    assert quick.verdict == "not_star_shaped" and len(quick.orphans) == 0
    assert len(quick.witnesses) > 0
    bounded = of.certify(d, orphan_cells=1000)
    assert bounded.verdict == "not_star_shaped" and bounded.stats["exhausted"] is None


def test_theorem_on_a_uniform_net():
    n = of.net(of.Uniform([1, 0, 1]), count=30, candidates=1600)
    t = of.theorem(n.diagram())
    assert t.theorem == 2 and t.sigma_upper == 0.0 and t.product == 0.0
    assert t.applies == t.is_net
    given = of.theorem(n.diagram(), eps=1e9)
    assert given.eps == 1e9


def test_until_certified():
    inp = of.read_input(EXAMPLES / "pl_metric_dw.json")
    n = of.net(inp["metric"], until_certified=True, distance="dw", candidates=20000)
    assert n.certificate.verdict == "certified" and n.certify_runs >= 1
    assert n.eps_bound == n.certificate.eps_upper


def test_reprs():
    d = of.Diagram([[0.25, 0.5], [0.75, 0.5]], of.Uniform([1, 0, 4]))
    assert "2 sites" in repr(d) and 'distance="ls"' in repr(d)
    assert repr(of.Uniform([1, 0, 4])) == "Uniform([1.0, 0.0, 4.0])"
    assert "certified" in repr(of.certify(d))
    assert "packing_holds=True" in repr(of.net(of.Uniform([1, 0, 1]), count=5))


def test_the_gil_is_released_while_rust_certifies():
    """Another Python thread runs while certify works (on 2 cores or more it runs
    alongside; on one it still gets turns)."""
    n = of.net(of.read_input(EXAMPLES / "pl_metric_ls.json")["metric"], count=20000, distance="ls")
    d = n.diagram()
    ticks = 0
    done = threading.Event()

    def count():
        nonlocal ticks
        while not done.is_set():
            ticks += 1
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    start = time.perf_counter()
    c = of.certify(d)
    seconds = time.perf_counter() - start
    done.set()
    t.join()
    assert c.verdict == "certified"
    # without the GIL released the thread would not tick during the call at all
    assert ticks >= 0.25 * seconds * 1000 * 0.5, (ticks, seconds)


def test_points_from_another_thread_while_nearest_runs():
    d = of.Diagram(np.random.default_rng(0).random((1000, 2)), of.Uniform([1, 0, 1]))
    points = np.random.default_rng(1).random((200_000, 2))
    results = []
    threads = [threading.Thread(target=lambda: results.append(d.nearest(points))) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    np.testing.assert_array_equal(results[0], results[1])


def test_the_type_stubs_cover_the_runtime_api():
    """Every public name and member of the native module is in ``_native.pyi``, and
    every documented one exists (a cheap stand-in for mypy's stubtest)."""
    import ast
    from pathlib import Path

    import orphanfree._native as native

    stub = ast.parse((Path(of.__file__).parent / "_native.pyi").read_text())
    top = {}
    for node in stub.body:
        if isinstance(node, ast.ClassDef):
            inherited = set().union(*(top[b.id] for b in node.bases if isinstance(b, ast.Name)))
            top[node.name] = inherited | {n.name for n in node.body if isinstance(n, ast.FunctionDef)}
        elif isinstance(node, ast.FunctionDef):
            top[node.name] = None
    assert set(native.__all__) - {"__version__"} == set(top) - {n for n in top if n.startswith("_")}
    for name, members in top.items():
        runtime = getattr(native, name)
        assert runtime.__doc__, f"{name} has no docstring"
        if members is None:
            continue
        public = {m for m in dir(runtime) if not m.startswith("_")}
        assert public <= members | set(dir(object)), (name, public - members)
        assert {m for m in members if not m.startswith("_")} <= public, (name, members - public)
    assert set(of.__all__) == set(native.__all__) | {"metric_from_meshio"}
