"""The shipped tasks: find an object category inside a closed container.

A task is a world (pyrobosim YAML), the category sought, and the judge of an
answer: an object of that category in a location that was closed when the
world was loaded. ``run_ferret`` drives the robot with ferret
(robosim_bridge.py); ``robosim_baseline.run_baseline`` does without.
"""

from __future__ import annotations

from dataclasses import dataclass

import ferret

import robosim_bridge as bridge


@dataclass(frozen=True)
class Task:
    """One search task."""

    name: str
    world: object  # the world's YAML path, or a function of the seed giving one
    category: str

    def world_path(self, seed: int) -> str:
        """The YAML of episode ``seed``'s world."""
        return self.world(seed) if callable(self.world) else self.world

    def judge(self, closed: set[str]):
        """The test of an answer: the category, inside a container closed at the start."""

        def is_target(obj) -> bool:
            return (
                obj is not None
                and obj.category == self.category
                and obj.parent.parent.name in closed
            )

        return is_target


def test_world_task() -> Task:
    """Task 1: the apple in the closed trash can of pyrobosim's test world.

    The test world has three apples: one on the kitchen table, one on the
    bedroom desk, and ``fuji`` inside the trash can, which is closed.
    """
    return Task("test-world-apple", bridge.test_world_path(), "apple")


def run_ferret(
    task: Task,
    seed: int,
    success_probability: float | None = None,
    container_prior: float | None = 0.9,
):
    """One ferret-driven episode of ``task``; returns a ``robosim_bridge.Outcome``.

    ``container_prior`` is the where-prior of the closed locations
    (``robosim_bridge.domain_text``); None drops it (nearest spawn first).
    """
    world = bridge.load_world(task.world_path(seed), seed, success_probability)
    domain = ferret.Domain.parse(bridge.domain_text(world, task.category, container_prior))
    robot = bridge.Bridge(world, domain, "enclosed", seed=seed)
    return robot.run(task.judge(bridge.closed_at_start(world)))
