"""The baseline without ferret: every location in a fixed order, open, detect.

The robot visits the world's object spawns in the map's order (the YAML's
order of locations, then of each location's spawns), opens a closed
location, detects, and stops at the first detected object that the task's
judge accepts (the category, in a location closed at the start: the baseline
is told the same as ferret's query). A failed action is retried, at most
``robosim_bridge.MAX_VISITS`` attempts per spawn, as the bridge does.
"""

from __future__ import annotations

import robosim_bridge as bridge
from robosim_actions import CountedRobot


def run_baseline(task, seed: int, success_probability: float | None = None):
    """One baseline episode of ``task``; returns a ``robosim_bridge.Outcome``."""
    world = bridge.load_world(task.world_path(seed), seed, success_probability)
    robot = CountedRobot(world.robots[0])
    is_target = task.judge(bridge.closed_at_start(world))
    for spawn in bridge.spawns(world):
        for _ in range(bridge.MAX_VISITS):
            objects = robot.go_open_detect(spawn)
            if objects is not None:
                break
        for obj in objects or []:
            if is_target(obj):
                return bridge.Outcome(obj.name, True, dict(robot.counts), 0, "found")
    return bridge.Outcome(None, False, dict(robot.counts), 0, "not found")
