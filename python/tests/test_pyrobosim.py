"""pyrobosim as ferret's robot (python/examples/pyrobosim): the two tasks.

Expected counts are derived by hand from the worlds (pyrobosim's bundled
test world, and the generated home's description), not read off a run.
"""

import logging
import pathlib
import sys

import pytest

pytest.importorskip(
    "pyrobosim", reason="pyrobosim is not installed: pip install pyrobosim to run these tests"
)

import ferret  # noqa: E402

EXAMPLE = pathlib.Path(__file__).resolve().parents[1] / "examples" / "pyrobosim"
sys.path.insert(0, str(EXAMPLE))

import robosim_baseline as baseline  # noqa: E402
import robosim_bridge as bridge  # noqa: E402
import robosim_homes as homes  # noqa: E402
import robosim_tasks as tasks  # noqa: E402

from pyrobosim.planning.actions import ExecutionOptions  # noqa: E402

logging.disable(logging.WARNING)  # pyrobosim logs every action

TEST_WORLD = tasks.test_world_task()
HOME = homes.home_task()


@pytest.mark.parametrize("seed", [0, 1, 2])  # the robot starts in each of the 3 rooms
def test_test_world_apple_is_found_in_the_trash_can(seed):
    # The where-prior puts 0.9 on trash_top (the only closed location), so the
    # first explore is trash_top: 1 navigation, 1 open, 1 detect (fuji and
    # nothing else). fuji, the only candidate, is then checked where the
    # robot stands, the trash can already open: 1 more detect.
    out = tasks.run_ferret(TEST_WORLD, seed)
    assert (out.found, out.success) == ("fuji", True)
    assert out.counts == {"navigate": 1, "open": 1, "detect": 2}


def test_test_world_baseline_visits_every_spawn_in_map_order():
    # table0_tabletop, my_desk_desktop, counter0_left, counter0_right,
    # trash_top: fuji is in the last, the only one to open.
    out = baseline.run_baseline(TEST_WORLD, 0)
    assert (out.found, out.success) == ("fuji", True)
    assert out.counts == {"navigate": 5, "open": 1, "detect": 5}


@pytest.mark.parametrize("seed", [3, 4, 5, 6])
def test_test_world_with_failing_actions_still_finds_fuji(seed):
    # Every action succeeds with p 0.9; a failed one is repeated (explore) or
    # read as undecided and the check asked again, so the bounds are the
    # failure-free counts up to MAX_VISITS attempts of each of the 2 decisions.
    out = tasks.run_ferret(TEST_WORLD, seed, success_probability=0.9)
    assert (out.found, out.success) == ("fuji", True)
    assert 1 <= out.counts["navigate"] <= 2 * bridge.MAX_VISITS
    assert 1 <= out.counts["open"] <= 2 * bridge.MAX_VISITS
    assert 2 <= out.counts["detect"] <= 2 * bridge.MAX_VISITS


def _bridge(seed=0, task=TEST_WORLD):
    world = bridge.load_world(task.world_path(seed), seed)
    domain = ferret.Domain.parse(bridge.domain_text(world, task.category))
    return bridge.Bridge(world, domain, "enclosed", seed=seed)


def test_candidates_come_only_from_detect():
    robot = _bridge()
    robot.engine.perceive([robot._pose(), *robot.sectors()])
    assert robot.engine.candidates() == []
    explore = robot.engine.next_decision()
    assert (explore.kind, explore.sector) == ("explore", "trash_top")
    robot.engine.report(explore, robot.explore(explore))
    assert [c.id for c in robot.engine.candidates()] == ["fuji"]


def _at_check():
    # The test world after its first explore: the check of fuji is next.
    robot = _bridge()
    robot.engine.perceive([robot._pose(), *robot.sectors()])
    explore = robot.engine.next_decision()
    robot.engine.report(explore, robot.explore(explore))
    return robot, robot.engine.next_decision()


def test_a_failed_detect_is_reported_undecided():
    robot, check = _at_check()
    assert (check.kind, check.candidate, check.simple_feature) == ("check", "fuji", "enclosed")
    robot.robot.action_execution_options = {"detect": ExecutionOptions(success_probability=0.0)}
    reading = robot.check(check)[-1]
    assert reading.value is ferret.UNDECIDED
    assert robot.counts["detect"] == 2


def test_a_failed_explore_is_retried_then_reported_unseen():
    robot = _bridge()
    robot.robot.action_execution_options = {"open": ExecutionOptions(success_probability=0.0)}
    robot.engine.perceive([robot._pose(), *robot.sectors()])
    explore = robot.engine.next_decision()
    percepts = robot.explore(explore)
    assert [p.coverage for p in percepts if isinstance(p, ferret.Coverage)] == [0.0]
    assert robot.counts == {"navigate": 1, "open": bridge.MAX_VISITS, "detect": 0}


@pytest.mark.parametrize("seed", range(4))
def test_generated_home_has_one_enclosed_apple_and_distractors(seed):
    home = homes.home_dict(seed)
    closed = {loc["name"] for loc in home["locations"] if not loc["is_open"]}
    apples = [o["parent"] for o in home["objects"] if o["category"] == "apple"]
    assert len(closed) == homes.CONTAINER_ROOMS
    assert len(home["rooms"]) == len(homes.ROOMS)
    # 3 x 2 grid: 2 hallways in each of the 2 rows, 3 between the rows.
    assert len(home["hallways"]) == 7
    assert sum(parent in closed for parent in apples) == 1
    assert len(apples) == 1 + homes.DISTRACTORS


def _spawn_order(home):
    # Spawns in map order: one per location (tables, desks, trash cans and
    # cupboards have one; a counter has a left and a right half).
    order = []
    for loc in home["locations"]:
        halves = ("left", "right") if loc["category"] == "counter" else (None,)
        order += [(loc["name"], half) for half in halves]
    return order


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_generated_home_baseline_counts(seed):
    # Independently of the bridge: the baseline stops at the target's spawn,
    # navigating to and detecting at every spawn up to it, opening each
    # closed location on the way once. (A counter's target half is taken
    # from the loaded world, the only fact the description leaves open.)
    home = homes.home_dict(seed)
    target = next(o for o in home["objects"] if o["name"] == "apple-target")["parent"]
    order = _spawn_order(home)
    k = [name for name, _ in order].index(target) + 1
    closed = {loc["name"] for loc in home["locations"] if not loc["is_open"]}
    out = baseline.run_baseline(HOME, seed)
    assert (out.found, out.success) == ("apple-target", True)
    opened = len({name for name, _ in order[:k] if name in closed})
    assert out.counts == {"navigate": k, "open": opened, "detect": k}


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_generated_home_ferret_opens_containers_first(seed):
    # The where-prior (0.9 over the 4 container spawns, 0.1 over the 12+
    # others) outweighs any distance in the 13 m x 6.5 m home, so ferret
    # explores only containers until the target: at most 4 navigations and
    # 4 opens, and a detect per explore plus one for the check of the target.
    out = tasks.run_ferret(HOME, seed)
    assert (out.found, out.success) == ("apple-target", True)
    assert 1 <= out.counts["navigate"] <= homes.CONTAINER_ROOMS
    assert out.counts["open"] == out.counts["navigate"]
    assert out.counts["detect"] == out.counts["navigate"] + 1


def test_a_check_that_does_not_see_the_candidate_reads_false():
    # The detect succeeds but fuji is gone: false, not undecided (a detect
    # for fuji alone would fail, which the bridge must not read as undecided).
    robot, check = _at_check()
    assert robot.world.remove_object("fuji")
    reading = robot.check(check)[-1]
    assert reading.value is False


@pytest.mark.parametrize(
    "container_prior, where_priors",
    [
        (0.9, ["prior in-sector(?x, trash_top) : 0.900000;"]),  # the one closed spawn
        (None, []),  # ferret-nearest: no where-prior
    ],
)
def test_domain_where_priors(container_prior, where_priors):
    world = bridge.load_world(TEST_WORLD.world_path(0), 0)
    text = bridge.domain_text(world, "apple", container_prior)
    assert [line for line in text.splitlines() if "in-sector" in line] == where_priors
    assert ferret.Domain.parse(text).queries() == ["enclosed"]


def test_home_where_prior_is_shared_by_the_container_spawns():
    # 4 containers of one spawn each (trash can top, cupboard inside): 0.225.
    world = bridge.load_world(HOME.world_path(0), 0)
    text = bridge.domain_text(world, "apple")
    lines = [line for line in text.splitlines() if "in-sector" in line]
    assert len(lines) == homes.CONTAINER_ROOMS
    assert all(line.endswith(": 0.225000;") for line in lines)


def test_a_stale_home_file_is_rewritten(tmp_path):
    path = homes.home_yaml(1, str(tmp_path))
    fresh = pathlib.Path(path).read_text()
    pathlib.Path(path).write_text("stale: true\n")
    assert homes.home_yaml(1, str(tmp_path)) == path
    assert pathlib.Path(path).read_text() == fresh
