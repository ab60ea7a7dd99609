"""uge-mpc worlds generate: seeded, feasible, concave traps, all-or-nothing output, clear errors."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from uge_mpc_ros import cli, world_gen
from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.world import World, resolve_world_path
from uge_mpc_ros.world_check import shortest_feasible_path


def gen(tmp_path, name, *args):
    out = tmp_path / name
    code = cli.main(["worlds", "generate", *args, "--out", str(out)])
    return code, out


@pytest.fixture(scope="module")
def mpc_dir(tmp_path_factory):
    code, out = gen(tmp_path_factory.mktemp("g"), "mpc", "--family", "mpc", "--count", "4", "--seed", "11")
    assert code == 0
    return out


@pytest.fixture(scope="module")
def to_dir(tmp_path_factory):
    code, out = gen(tmp_path_factory.mktemp("g"), "to", "--family", "to_cluttered", "--count", "3",
                    "--seed", "11")
    assert code == 0
    return out


def yamls(folder):
    return sorted(folder.glob("*.yaml"))


def test_same_seed_gives_identical_files_and_a_longer_run_extends_a_shorter(mpc_dir, tmp_path):
    code, again = gen(tmp_path, "again", "--family", "mpc", "--count", "4", "--seed", "11")
    assert code == 0
    assert [p.name for p in yamls(again)] == [p.name for p in yamls(mpc_dir)] == [
        f"gen_mpc_{s}.yaml" for s in range(11, 15)]
    for a, b in zip(yamls(again), yamls(mpc_dir)):
        assert a.read_bytes() == b.read_bytes()
    # world k depends on seed + k only: --seed 12 --count 1 is the second world of --seed 11
    code, one = gen(tmp_path, "one", "--family", "mpc", "--count", "1", "--seed", "12")
    assert code == 0 and (one / "gen_mpc_12.yaml").read_bytes() == (mpc_dir / "gen_mpc_12.yaml").read_bytes()


def test_different_seeds_give_different_worlds(mpc_dir, to_dir):
    for folder in (mpc_dir, to_dir):
        worlds = [World.load(p) for p in yamls(folder)]
        shapes = [(w.circles.tobytes(), tuple(p.tobytes() for p in w.polygons)) for w in worlds]
        assert len(set(shapes)) == len(worlds)


@pytest.mark.parametrize("which", ["mpc", "to"])
def test_every_written_world_loads_and_passes_the_feasibility_search(which, mpc_dir, to_dir):
    folder = mpc_dir if which == "mpc" else to_dir
    margin, reach = (0.3, 60.0) if which == "mpc" else (0.1, 16.0)  # test_worlds_feasible's criteria
    for path in yamls(folder):
        world = World.load(path)
        record = world_gen.read_generator(path)
        assert record["seed"] == int(path.stem.rsplit("_", 1)[1]) and record["draw"] >= 1
        assert record["params"]["feasible_margin"] == margin
        assert len(record["path_lengths"]) == len(world.goals)
        for goal in range(len(world.goals)):
            found = shortest_feasible_path(world, VehicleConfig(), goal, margin=margin, max_length=reach)
            assert found is not None, f"{path.name}: goal {goal}"
            assert found.length == pytest.approx(record["path_lengths"][goal], abs=0.01)
            assert not world.footprint_collides(found.states, VehicleConfig()).any()
    assert "uge-mpc worlds generate" in (folder / "README.md").read_text()


def test_mpc_worlds_have_the_paper_frame_and_a_concave_trap_across_the_straight_line(mpc_dir):
    kinds_seen = set()
    for path in yamls(mpc_dir):
        world = World.load(path)
        assert world.bounds == (0.0, 0.0, 20.0, 20.0)
        np.testing.assert_allclose(world.start, [2, 2, math.pi / 2], atol=1e-6)
        np.testing.assert_array_equal(world.goals, [[18, 18]])
        kinds = world_gen.read_generator(path)["polygon_kinds"]
        traps = [p for p, k in zip(world.polygons, kinds) if k in world_gen.TRAP_KINDS]
        assert len(traps) == 3 and all(world_gen.is_concave(p) for p in traps)
        kinds_seen |= set(kinds)
        line = shapely.LineString([world.start[:2], world.goals[0]])
        assert line.intersects(shapely.Polygon(world.polygons[0]))  # the first trap is in the way
    assert kinds_seen & set(world_gen.TRAP_KINDS)


@pytest.mark.parametrize("kind", world_gen.TRAP_KINDS)
def test_every_trap_kind_is_a_valid_non_convex_polygon(kind):
    rng = np.random.default_rng(3)
    for _ in range(20):
        pts = world_gen.trap_outline(kind, rng, 0.5)
        poly = shapely.Polygon(pts)
        assert poly.is_valid
        assert poly.area < 0.9 * poly.convex_hull.area  # a pocket, not a bump
        assert world_gen.is_concave(pts)
    assert not world_gen.is_concave([[0, 0], [2, 0], [2, 1], [0, 1]])  # the check can say no


def test_to_cluttered_worlds_block_every_straight_route_and_keep_table_one_frame(to_dir):
    shipped = World.load(resolve_world_path("to_open"))
    for path in yamls(to_dir):
        world = World.load(path)
        assert world.bounds == shipped.bounds
        np.testing.assert_array_equal(world.start, shipped.start)
        np.testing.assert_array_equal(world.goals, shipped.goals)
        obstacles = [shapely.Point(c[:2]).buffer(c[2]) for c in world.circles]
        obstacles += [shapely.Polygon(p) for p in world.polygons]
        for goal in world.goals:
            line = shapely.LineString([world.start[:2], goal])
            assert any(line.intersects(o) for o in obstacles), f"{path.name}: straight to {goal} is free"
        # the straight warm start (2 m ahead) stays free
        assert not world.footprint_collides(np.array([[x, 0.0, 0.0] for x in np.linspace(0, 2, 21)]),
                                            VehicleConfig()).any()


@pytest.mark.parametrize("args, words", [
    (["--family", "mpc", "--count", "0", "--seed", "1"], "count"),
    (["--family", "mpc", "--count", "1001", "--seed", "1"], "count"),
    (["--family", "mpc", "--count", "1", "--seed", "-1"], "seed"),
    (["--family", "mpc", "--count", "1", "--seed", "1", "--obstacles", "7"], "obstacles"),
    (["--family", "to_cluttered", "--count", "1", "--seed", "1", "--obstacles", "-1"], "obstacles"),
    (["--family", "to_cluttered", "--count", "1", "--seed", "1", "--posts", "2"], "posts"),
    (["--family", "mpc", "--count", "1", "--seed", "1", "--max-draws", "0"], "max_draws"),
    (["--family", "maze", "--count", "1", "--seed", "1"], "family"),
])
def test_out_of_range_parameters_one_error_line_exit_2_nothing_written(args, words, tmp_path, capsys):
    code, out = gen(tmp_path, "out", *args)
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1 and words in err
    assert list(tmp_path.iterdir()) == []  # no folder, no temporary left behind


def test_no_feasible_world_within_the_draws_is_an_error_and_writes_nothing(tmp_path, capsys, monkeypatch):
    calls = []

    def never(world, params, vehicle=None):
        calls.append(world.name)
        return "blocked (planted)"

    monkeypatch.setattr(world_gen, "feasible_lengths", never)
    code, out = gen(tmp_path, "out", "--family", "mpc", "--count", "3", "--seed", "1", "--max-draws", "4")
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1
    assert "no feasible world for seed 1 after 4 draws" in err and "planted" in err
    assert len(calls) == 4  # bounded: the fourth failure ends it
    assert list(tmp_path.iterdir()) == []


def test_a_write_that_fails_half_way_leaves_nothing(tmp_path, capsys, monkeypatch):
    real = world_gen.Generated.to_yaml
    written = []

    def flaky(self):
        if written:
            raise OSError("disk full (planted)")
        written.append(self.seed)
        return real(self)

    monkeypatch.setattr(world_gen.Generated, "to_yaml", flaky)
    code, out = gen(tmp_path, "out", "--family", "mpc", "--count", "2", "--seed", "1")
    assert code == 2 and "disk full" in capsys.readouterr().err and written == [1]
    assert list(tmp_path.iterdir()) == []


def test_a_non_empty_out_is_refused_unless_forced(mpc_dir, tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    (out / "keep.txt").write_text("mine")
    code, _ = gen(tmp_path, "out", "--family", "mpc", "--count", "1", "--seed", "11")
    assert code == 2 and "not empty" in capsys.readouterr().err
    assert [p.name for p in out.iterdir()] == ["keep.txt"]
    code, _ = gen(tmp_path, "out", "--family", "mpc", "--count", "1", "--seed", "11", "--force")
    assert code == 0
    assert sorted(p.name for p in out.iterdir()) == ["README.md", "gen_mpc_11.yaml"]
    assert (out / "gen_mpc_11.yaml").read_bytes() == (mpc_dir / "gen_mpc_11.yaml").read_bytes()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


@pytest.mark.parametrize("family, folder_name, first", [("mpc", "mpc", 1000), ("to_cluttered", "to_cluttered", 1000),
                                                          ("mpc", "mpc_fresh", 3000)])
def test_committed_generated_worlds_rebuild_byte_for_byte_from_their_record(family, folder_name, first):
    """config/worlds/generated: 20 test-set worlds per family (and the fresh report-only set),
    each reproduced by its seed (and so feasible: the generator keeps nothing else)."""
    folder = resolve_world_path("mpc_1").parent / "generated" / folder_name
    files = sorted(folder.glob("*.yaml"))
    assert [p.stem for p in files] == [f"gen_{family}_{s}" for s in range(first, first + 20)]
    for path in files:
        record = world_gen.read_generator(path)
        p = record["params"]
        params = world_gen.family_params(family, p["obstacles"], p["posts"] if family == "mpc" else None,
                                         p["max_draws"])
        assert world_gen._plain(world_gen.asdict(params)) == p
        assert world_gen.generate_one(params, record["seed"]).to_yaml() == path.read_text(), path.name
