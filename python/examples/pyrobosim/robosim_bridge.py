"""pyrobosim as ferret's robot: world -> percepts, decisions -> pyrobosim actions.

The bridge owns one pyrobosim world and one ferret engine. What ferret may
know comes from pyrobosim alone:

* sectors are pyrobosim's object spawns (a table top, a counter's left half,
  the inside of a trash can), placed at their first navigation pose; the map
  is the robot's, so they are known from the start;
* candidates come only from ``Robot.detect_objects``: the id is pyrobosim's
  object name, the class its category, nothing more;
* an ``Explore`` of a spawn is go to it, open its location if it is closed,
  detect; a ``Check`` of ``enclosed(x)`` is go to where ``x`` was detected,
  open, detect ``x``; its value is whether ``x`` is there and the location is
  one that opens (a trash can, a cupboard: map knowledge, not object truth);
* any pyrobosim action whose result is not a success makes the reading
  ``ferret.UNDECIDED`` (a check); an explore retries, then reports the spawn
  unseen (coverage 0).

Every navigation, open and detect the robot is asked to do is counted in
``Bridge.counts`` (see robosim_actions.py), successful or not.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field

import numpy as np

import ferret
from pyrobosim.core import WorldYamlLoader
from pyrobosim.planning.actions import ExecutionOptions
from pyrobosim.utils.general import get_data_folder

from robosim_actions import ACTIONS, CountedRobot

#: Decisions after which an episode is given up (a search that cannot end).
MAX_DECISIONS = 200

#: Attempts at one spawn (go, open, detect) before it is given up.
MAX_VISITS = 4


def test_world_path() -> str:
    """Where pyrobosim's bundled test world is: the first task's world."""
    return os.path.join(get_data_folder(), "test_world.yaml")


def load_world(path: str, seed: int, success_probability: float | None = None):
    """Load a pyrobosim world headless, seeded, with optional action failures.

    The seed also picks the room the robot starts in (``seed % rooms``).
    ``success_probability`` (e.g. 0.9) is given to pyrobosim's own
    ``ExecutionOptions`` for navigate, open and detect, each with its own
    seeded RNG so an episode is reproducible.
    """
    np.random.seed(seed)  # pyrobosim's RRT draws from numpy's global RNG
    world = WorldYamlLoader().from_file(path)
    robot = world.robots[0]
    robot.partial_obs_objects = True
    # RRT stops at 2 s of wall clock by default, which makes a loaded machine
    # fail navigations: stop by its node count only, so a seed is a run.
    robot.path_planner.max_time = float("inf")
    # The seed picks the room the robot starts in (at its first nav pose).
    room = world.rooms[seed % len(world.rooms)]
    robot.set_pose(room.nav_poses[0])
    robot.location = room
    if success_probability is not None:
        robot.action_execution_options = {
            name: ExecutionOptions(
                success_probability=success_probability, rng_seed=seed * 7 + i
            )
            for i, name in enumerate(ACTIONS)
        }
    return world


def spawns(world):
    """The world's object spawns in the map's order: the sectors."""
    return [spawn for loc in world.locations for spawn in loc.children]


def closed_at_start(world) -> set[str]:
    """Names of the locations closed when the world was loaded (containers)."""
    return {loc.name for loc in world.locations if not loc.is_open}


def domain_text(world, category: str, container_prior: float | None = 0.9) -> str:
    """The ferret domain of the task "find the CATEGORY inside a closed container".

    The where-prior says the sought object is in one of the locations closed
    at the start with probability ``container_prior``, shared equally between
    their spawns; the other spawns share the rest (the engine's default).
    With ``container_prior=None`` there is no where-prior: the engine then
    explores the nearest spawn first, as the paper does.
    """
    closed = closed_at_start(world)
    inside = [s.name for s in spawns(world) if s.parent.name in closed]
    if container_prior is None:
        inside = []
    lines = [
        "domain pyrobosim;",
        "cost go-to = 1;",
        "cost open = 1;",
        "cost detect = 1;",
        "look-inside(?obj : object){ robot-actions: (go-to(?obj);open(?obj);detect(?obj)) }",
        "feature enclosed(?x : object) by look-inside(?x);",
        "prior enclosed(?x) : 0.2;",
    ]
    for name in inside:  # no where-prior at all when nothing is closed
        lines.append(f"prior in-sector(?x, {name}) : {container_prior / len(inside):.6f};")
    lines.append(f"query enclosed = find({category}(?x)):(<enclosed(?x)>).")
    return "\n".join(lines) + "\n"


@dataclass
class Outcome:
    """How one episode ended, and what the robot did."""

    found: str | None
    success: bool
    counts: dict[str, int] = field(default_factory=dict)
    decisions: int = 0
    reason: str = ""

    @property
    def actions(self) -> int:
        """Navigations + opens + detects."""
        return sum(self.counts.values())


class Bridge:
    """Drives one pyrobosim robot with one ferret engine."""

    def __init__(self, world, domain: ferret.Domain, query: str, *, seed: int = 0):
        self.world = world
        self.robot = world.robots[0]
        self.actions = CountedRobot(self.robot)
        self.counts = self.actions.counts
        self.engine = ferret.Engine(domain, query, seed=seed)
        self.closed = closed_at_start(world)
        self.where: dict[str, str] = {}  # object name -> spawn it was detected at

    # -- percepts -----------------------------------------------------------
    def _pose(self) -> ferret.RobotPose:
        pose = self.robot.get_pose()
        return ferret.RobotPose(float(pose.x), float(pose.y))

    def sectors(self) -> list:
        """Every spawn as a sector, at its first navigation pose."""
        out = []
        for spawn in spawns(self.world):
            nav = spawn.nav_poses[0] if spawn.nav_poses else spawn.pose
            out.append(ferret.Sector(spawn.name, (float(nav.x), float(nav.y))))
        return out

    def _percepts(self, spawn, objects) -> list:
        percepts = [self._pose()]
        for obj in objects:
            self.where[obj.name] = spawn.name
            percepts.append(
                ferret.ObjectPercept(
                    obj.name, obj.category, at=(float(obj.pose.x), float(obj.pose.y))
                )
            )
        return percepts

    # -- decisions ----------------------------------------------------------
    def explore(self, decision: ferret.Explore) -> list:
        """Go to the spawn, open it if closed, detect: the percepts to report.

        The engine takes an explored sector as visited whatever its coverage,
        so a failed action is retried here, at most ``MAX_VISITS`` attempts
        (as the baseline does); a spawn still unseen is reported at coverage 0.
        """
        spawn = self.world.get_entity_by_name(decision.sector)
        for _ in range(MAX_VISITS):
            objects = self.actions.go_open_detect(spawn)
            if objects is not None:
                return self._percepts(spawn, objects) + [ferret.Coverage(spawn.name, 1.0)]
        return [self._pose(), ferret.Coverage(spawn.name, 0.0)]

    def check(self, decision: ferret.Check) -> list:
        """Read ``enclosed(x)`` by executing the template's robot actions.

        ``go-to(x)`` goes to the spawn ``x`` was detected at, ``open(x)`` opens
        it if closed, ``detect(x)`` detects there; the first failed action ends
        the check ``UNDECIDED``. The value is whether ``x`` was detected, at a
        location closed when the world was loaded.
        """
        if decision.simple_feature != "enclosed":
            raise ValueError(f"the bridge cannot check {decision.simple_feature!r}")
        spawn = self.world.get_entity_by_name(self.where[decision.candidate])
        steps = {
            "go-to": lambda: self.actions.navigate(spawn),
            "open": lambda: self.actions.open(spawn),
            # Detect everything and look for x: a detect for x alone fails
            # when x is absent, which would read as undecided, not false.
            "detect": lambda: self.actions.detect(),
        }
        seen = None
        for action in decision.robot_actions:
            if action.name not in steps:
                raise ValueError(f"the bridge has no robot action {action.name!r}")
            result = steps[action.name]()
            if result is False or result is None:  # pyrobosim reported no success
                return [self._pose(), decision.answer(ferret.UNDECIDED)]
            if action.name == "detect":
                seen = any(obj.name == decision.candidate for obj in result)
        if seen is None:
            return [self._pose(), decision.answer(ferret.UNDECIDED)]
        return [self._pose(), decision.answer(seen and spawn.parent.name in self.closed)]

    def run(self, is_target) -> Outcome:
        """Search until ferret ends; ``is_target(obj)`` judges the answer."""
        self.engine.perceive([self._pose(), *self.sectors()])
        for step in range(MAX_DECISIONS):
            decision = self.engine.next_decision()
            if decision.kind == "explore":
                self.engine.report(decision, self.explore(decision))
            elif decision.kind == "check":
                self.engine.report(decision, self.check(decision))
            else:
                found = getattr(decision, "object", None)
                ok = found is not None and is_target(self.world.get_object_by_name(found))
                reason = getattr(decision, "reason", decision.kind)
                return Outcome(found, ok, dict(self.counts), step, reason)
        return Outcome(None, False, dict(self.counts), MAX_DECISIONS, "decision budget")
