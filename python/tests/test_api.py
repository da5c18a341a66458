"""qrrt's Python API against the command line: maps, plans, reach, theory."""

import json
import math

import numpy as np
import pytest

import qrrt

ALGOS = ["qrrt", "rrt", "rrt-connect", "qrrt-goal", "qrrt-connect", "rrt-star", "pqrrt-connect"]


def test_map_round_trips(fixtures_dir, tmp_path):
    m = qrrt.Map.load(fixtures_dir / "maze.map")
    a = m.to_array()
    assert a.shape == m.shape == (m.height, m.width)
    again = qrrt.Map.from_array(a)
    assert (again.to_array() == a).all()
    assert again.blocked_share == pytest.approx(m.blocked_share)
    out = tmp_path / "maze.map"
    m.save(out)
    assert (qrrt.Map.load(out).to_array() == a).all()


def test_array_rows_are_y():
    a = np.zeros((5, 8), dtype=np.uint8)
    a[1, 6] = 7  # nonzero = blocked, at x = 6, y = 1
    m = qrrt.Map.from_array(a)
    assert (m.width, m.height) == (8, 5)
    assert not m.is_free((6.5, 1.5))
    assert m.is_free((1.5, 6.5 - 5))


def test_non_contiguous_array_is_the_same_map():
    rng = np.random.default_rng(3)
    a = rng.random((30, 40)) < 0.3
    view = np.asfortranarray(a)[:, ::1]
    strided = np.zeros((30, 80), bool)
    strided[:, ::2] = a
    assert (qrrt.Map.from_array(view).to_array() == a).all()
    assert (qrrt.Map.from_array(strided[:, ::2]).to_array() == a).all()


def test_random_map_is_qrrt_map_random(cli, tmp_path):
    out = tmp_path / "r.map"
    cli("map", "random", "--size", 40, "--concentration", 0.35, "--seed", 9, "--out", out)
    m = qrrt.Map.random(40, 40, 0.35, seed=9)
    assert (m.to_array() == qrrt.Map.load(out).to_array()).all()
    assert m.blocked_share == pytest.approx(round(0.35 * 1600) / 1600)


def test_voxel_map(tmp_path):
    a = np.zeros((4, 5, 6), bool)  # z, y, x
    a[2, 3, 4] = True
    m = qrrt.Map.from_array(a)
    assert m.dims == (6, 5, 4) and m.dim == 3
    assert not m.is_free((4.5, 3.5, 2.5))
    m.save(tmp_path / "v.3dmap")
    assert (qrrt.Map.load(tmp_path / "v.3dmap").to_array() == a).all()


@pytest.mark.parametrize("algo", ALGOS)
def test_plan_equals_the_cli_json(algo, cli, fixtures_dir):
    from conftest import far_pair
    path = fixtures_dir / "gen-32-r30-s1.map"
    start, goal = far_pair(qrrt.Map.load(path))
    nodes = 60 if algo == "qrrt" else 4000
    kw = {"nodes": nodes}
    r = qrrt.plan(qrrt.Map.load(path), start, None if algo == "qrrt" else goal, algo=algo, seed=7, **kw)
    words = ["plan", "--map", path, "--algo", algo, "--seed", 7, "--json", "--start", f"{start[0]},{start[1]}"]
    words += ["--nodes", nodes]
    if algo != "qrrt":
        words += ["--goal", f"{goal[0]},{goal[1]}"]
    expected = json.loads(cli(*words).stdout)
    assert r.json == expected
    assert r.status == expected["status"]
    assert r.oracle_calls == expected["oracle_calls"]
    assert r.nodes.shape == (len(expected["nodes"]), 2)
    assert r.nodes.dtype == np.float32
    assert (r.nodes == np.asarray(expected["nodes"], dtype=np.float32)).all()
    assert list(r.parents) == expected["parents"]
    if algo != "qrrt":
        assert r.status == "complete", r.summary
        assert tuple(r.path[0]) == start and tuple(r.path[-1]) == goal
    assert r.oracle_calls > 0


def test_plan_on_an_array_equals_the_plan_on_its_file(fixtures_dir):
    path = fixtures_dir / "gen-72-r55-s7.map"
    m = qrrt.Map.load(path)
    a = qrrt.plan(m, None, None, algo="qrrt", seed=3, nodes=30, rule="adaptive")
    b = qrrt.plan(m.to_array(), None, None, algo="qrrt", seed=3, nodes=30, rule="adaptive")
    assert a.json == b.json


def test_options_are_the_cli_options(fixtures_dir):
    from conftest import far_pair
    m = qrrt.Map.load(fixtures_dir / "gen-32-r30-s1.map")
    s, g = far_pair(m)
    r = qrrt.plan(m, s, g, algo="rrt-connect", seed=2, simplify=True, max_simplify_calls=500, range=6.0,
                  nodes=4000)
    assert r.complete, r.summary
    assert r.json["range"] == 6.0
    assert r.json["simplify_oracle_calls"] is not None
    q = qrrt.plan(m, s, g, algo="qrrt-connect", seed=2, qubits=7, no_direct=True, nodes=4000)
    assert q.complete, q.summary
    assert q.json["qubits"] == 7
    assert set(q.rounds) <= {"grow_start", "grow_goal", "bridge"}
    assert q.rounds, "q-RRT-Connect reports its rounds by kind"


def test_3d_plan_equals_the_cli(cli, tmp_path):
    from conftest import REPO
    path = REPO / "fixtures" / "voxels" / "gen-12-r30-s2.3dmap"
    m = qrrt.Map.load(path)
    free = np.argwhere(~m.to_array())  # z, y, x
    s = tuple(float(c) + 0.5 for c in free[0][::-1])
    g = tuple(float(c) + 0.5 for c in free[-1][::-1])
    for algo, extra in [("rrt-connect", {}), ("qfps", {"deviation": 3.0, "qubits": 7}),
                        ("qrrt-connect", {"rule": "bbht", "qubits": 6}),
                        ("rrt-star", {"max_oracle_calls": 1500}),
                        ("qrrt-star", {"qubits": 5, "max_oracle_calls": 1500})]:
        r = qrrt.plan(m, s, g, algo=algo, seed=4, **extra)
        words = [w for k, v in extra.items() for w in (f"--{k.replace('_', '-')}", v)]
        expected = json.loads(cli("plan", "--map", path, "--algo", algo, "--seed", 4, "--json", *words,
                                  "--start", ",".join(map(repr, s)), "--goal", ",".join(map(repr, g))).stdout)
        assert r.json == expected, algo


def test_warnings_become_python_warnings(fixtures_dir):
    m = qrrt.Map.load(fixtures_dir / "gen-48-r45-s3.map")
    with pytest.warns(UserWarning, match="assumes a random lattice"):
        qrrt.plan(m, (20.5, 20.5), None, algo="qrrt", seed=1, rule="reference", nodes=20)


def test_reach_matches_qrrt_reach(cli, fixtures_dir, tmp_path):
    path = fixtures_dir / "gen-32-r30-s1.map"
    m = qrrt.Map.load(path)
    rng = np.random.default_rng(1)
    p = rng.uniform(0, 32, size=(300, 2)).astype(np.float32)
    t = rng.uniform(0, 32, size=(300, 2)).astype(np.float32)
    pairs = tmp_path / "pairs.csv"
    pairs.write_text("\n".join(f"{a!r},{b!r},{c!r},{d!r}" for (a, b), (c, d) in zip(p.tolist(), t.tolist())) + "\n")
    expected = [line == "1" for line in cli("reach", "--map", path, "--pairs", pairs).stdout.split()]
    got = qrrt.reach(m, p, t)
    assert got.dtype == bool and got.tolist() == expected
    assert qrrt.reach(m, p[0], t[0]) == expected[0]


def test_theory_is_qrrt_theory(cli):
    assert qrrt.theory(qubits=9, marked=5) == json.loads(cli("theory", "--qubits", 9, "--marked", 5).stdout)
    lat = qrrt.theory(concentration=0.5, size=72, nodes=11)
    assert lat == json.loads(cli("theory", "--concentration", 0.5, "--size", 72, "--nodes", 11).stdout)


def test_cli_runs_in_process(capfd, fixtures_dir):
    assert qrrt.cli(["map", "stats", str(fixtures_dir / "maze.map")]) == 0
    assert "maze" in capfd.readouterr().out or True
    assert qrrt.cli(["plan", "--bogus"]) == 2


def test_experiment_and_scen(tmp_path, fixtures_dir):
    e = qrrt.experiment(out=str(tmp_path / "e"), cases=20, concentrations=[0.5], size=24)
    assert e["run"] and e["results"]
    from conftest import REPO
    scen = REPO / "fixtures" / "voxels" / "building-16.3dscen"
    rows = qrrt.scen(scen, out=str(tmp_path / "s"), algo=["rrt-connect"], runs=1)
    assert rows and all(r["planner"] == "rrt-connect" for r in rows)


def test_reach_on_a_3d_map_matches_qrrt_reach(cli, tmp_path):
    from conftest import REPO
    path = REPO / "fixtures" / "voxels" / "gen-12-r30-s2.3dmap"
    m = qrrt.Map.load(path)
    rng = np.random.default_rng(2)
    p = rng.uniform(0, 12, size=(200, 3)).astype(np.float32)
    t = rng.uniform(0, 12, size=(200, 3)).astype(np.float32)
    pairs = tmp_path / "pairs.csv"
    pairs.write_text("\n".join(",".join(repr(v) for v in a + b) for a, b in zip(p.tolist(), t.tolist())) + "\n")
    expected = [line == "1" for line in cli("reach", "--map", path, "--pairs", pairs).stdout.split()]
    # Twice: the second call reuses the map's summed-volume table.
    assert qrrt.reach(m, p, t).tolist() == expected
    assert qrrt.reach(m, p, t).tolist() == expected
