"""Third review, offline evaluation: a lab's own world files in ``bench mpc``, ``bench to``,
``tune`` (all through ``runner.world_entries``) and ``trajopt``. The world file checks the start
point; the truck's footprint at the start, and a ``--goal`` given on the command line, were not
checked: the runs were scored as collisions / failures of the methods."""

from __future__ import annotations

import math

import pytest

from uge_mpc_ros.bench.runner import world_entries
from uge_mpc_ros.cli import main
from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.world import World, WorldError

WORLD = """name: {name}
bounds: [0.0, 0.0, 10.0, 10.0]
start: [{sx}, 5.0, 0.0]
goals: [[8.0, 5.0]]
obstacles:
  circles: [[{cx}, 5.0, 0.2]]
  polygons:
    - [[4, 8], [4, 9], [6, 9], [6, 8], [4, 8]]   # clockwise, first point repeated: fine
"""


def _world(tmp_path, name="lab", sx=2.0, cx=5.0):
    path = tmp_path / f"{name}.yaml"
    path.write_text(WORLD.format(name=name, sx=sx, cx=cx))
    return path


def test_a_start_whose_footprint_touches_an_obstacle_is_refused_before_any_run(tmp_path, capsys):
    """The circle is 0.6 m ahead of the start point (outside it), inside the footprint's front
    (0.65 m): before, every trial of every method was a 'collision' at t = 0 in the table."""
    path = _world(tmp_path, sx=2.0, cx=2.6)
    assert not World.load(path).is_occupied_xy(2.0, 5.0)  # the file's own check passes
    with pytest.raises(WorldError, match=r"lab.yaml: start: the footprint .* touches an obstacle"):
        world_entries([str(path)])
    out = tmp_path / "out"
    assert main(["bench", "mpc", "--worlds", str(tmp_path), "--methods", "mppi", "--runs", "1", "--budget", "32",
                 "--jobs", "1", "--time-limit", "0.5", "--no-figures", "--out", str(out)]) == 2
    assert "every run would be a collision at t = 0" in capsys.readouterr().err
    assert not out.exists()


def test_a_start_against_the_bounds_is_refused_and_a_clear_one_accepted(tmp_path):
    wall = _world(tmp_path, "wall", sx=0.1)  # the rear of the footprint is 0.05 m beyond xmin
    assert "touches an obstacle or the bounds" in World.load(wall).start_problem(VehicleConfig())
    fine = _world(tmp_path, "fine", sx=2.0, cx=5.0)
    assert World.load(fine).start_problem(VehicleConfig()) is None
    assert [p.name for p, _ in world_entries([str(fine)])] == ["fine.yaml"]


def test_trajopt_refuses_a_goal_outside_the_world_or_in_an_obstacle(tmp_path, capsys):
    """The default --goal is to_open's (-6, 0): in another world it lay outside the bounds, and
    trajopt optimised towards it for every iteration, then said 'did not reach' (exit 1)."""
    path = _world(tmp_path)
    png = tmp_path / "t.png"
    common = ["--world", str(path), "--method", "mppi", "--budget", "32", "--max-iters", "1", "--out", str(png)]
    assert main(["trajopt", *common]) == 2
    err = capsys.readouterr().err
    assert "goal (-6, 0) is outside the bounds [0.0, 0.0, 10.0, 10.0] of lab" in err and "(8, 5)" in err, err
    assert main(["trajopt", *common, "--goal", "5", "8.5"]) == 2
    assert "goal (5, 8.5) is inside an obstacle of lab" in capsys.readouterr().err
    assert not png.exists()


def test_goal_problem_names_non_finite_goals():
    world = World.from_dict({"name": "w", "bounds": [0, 0, 10, 10], "start": [1, 1, 0], "goals": [[9, 9]]})
    assert "not finite" in world.goal_problem((math.nan, 1.0))
    assert world.goal_problem((9.0, 9.0)) is None


def test_replay_checks_its_world_before_replaying_and_writes_nothing(tmp_path, monkeypatch, capsys):
    """A misspelt --world was found after the whole replay, leaving OUT/cycles.csv without a summary."""
    import uge_mpc_ros.ros.replay as replay

    calls = []
    monkeypatch.setattr(replay, "replay_bag", lambda *a, **k: calls.append(a) or pytest.fail("replayed"))
    bag = tmp_path / "bag"
    bag.mkdir()
    out = tmp_path / "out"
    assert main(["replay", str(bag), "--world", "mpc_l", "--out", str(out)]) == 2
    assert "mpc_l: no such file and no shipped world" in capsys.readouterr().err
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\nbounds: [0, 0, 1]\nstart: [0.5, 0.5, 0]\ngoals: [[0.6, 0.6]]\n")
    assert main(["replay", str(bag), "--world", str(bad), "--out", str(out)]) == 2
    assert "bounds: expected a list of 4 numbers" in capsys.readouterr().err
    assert not calls and not out.exists()


BOXED = """name: boxed
bounds: [0.0, 0.0, 10.0, 10.0]
start: [1.0, 5.0, 0.0]
goals: [[7.0, 5.0]]
obstacles:
  polygons:  # four walls round the goal: the goal point is free, nothing reaches it
    - [[5, 3], [9, 3], [9, 3.3], [5, 3.3]]
    - [[5, 6.7], [9, 6.7], [9, 7], [5, 7]]
    - [[5, 3], [5.3, 3], [5.3, 7], [5, 7]]
    - [[8.7, 3], [9, 3], [9, 7], [8.7, 7]]
"""


def test_bench_mpc_warns_of_a_world_without_a_feasible_path_before_scoring_it(tmp_path, capsys):
    """The runs are still made (the search's "no path" is only as good as its lattice), but a
    lab's 0/N is no longer silently the methods' failure."""
    (tmp_path / "boxed.yaml").write_text(BOXED)
    _world(tmp_path, "fine")
    out = tmp_path / "out"
    assert main(["bench", "mpc", "--worlds", str(tmp_path), "--methods", "mppi", "--runs", "1", "--budget", "32",
                 "--jobs", "1", "--time-limit", "0.3", "--no-figures", "--out", str(out)]) == 0
    warnings = [line for line in capsys.readouterr().err.splitlines() if "warning" in line]
    assert len(warnings) == 1 and "boxed" in warnings[0] and "finds no forward path" in warnings[0], warnings
    assert (out / "results.json").exists()


def test_bench_to_refuses_a_goal_index_no_world_has(tmp_path, capsys):
    """A lab's world with one goal and --goals 1 (counted from 1): no trial, exit 0, an empty table."""
    path = _world(tmp_path)  # one goal: index 0
    out = tmp_path / "out"
    args = ["bench", "to", "--worlds", str(path), "--methods", "mppi", "--trials", "1", "--budget", "32",
            "--max-iters", "1", "--jobs", "1", "--no-figures", "--out", str(out)]
    assert main([*args, "--goals", "1"]) == 2
    assert "--goals 1: no world has such a goal (0-based indices: lab 0-0)" in capsys.readouterr().err
    assert not out.exists()
    assert main([*args, "--goals", "0"]) == 0 and (out / "results.json").exists()


def test_the_simulator_node_refuses_a_world_whose_start_collides(tmp_path):
    """fake_lidar_node (and so `uge-mpc demo --world`) on such a world reported 'collided' at
    once; now it cannot start, with the reason (exit 2 through the node's startup)."""
    from uge_mpc_ros.sim.fake_lidar_config import setup

    with pytest.raises(ValueError, match=r"lab.yaml: start: the footprint .* touches an obstacle"):
        setup({"world": str(_world(tmp_path, sx=2.0, cx=2.6))})
    with pytest.raises(ValueError, match="touches"):  # the plant's own footprint decides: a longer truck
        setup({"world": str(_world(tmp_path, "long", sx=2.0, cx=3.1)), "vehicle.length": 1.6})
    assert setup({"world": str(_world(tmp_path, "long2", sx=2.0, cx=3.1))}).world.name == "long2"
