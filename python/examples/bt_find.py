"""A behaviour tree that finds a marked gas bottle with ferret.FindObject.

A simulated robot made of simple py_trees behaviours (move-to, look-at,
approach, smell, explore) acts in a small world given below as a dict;
``FindObject`` runs the paper's query ``marked-gas-bottle`` over it. Run

    python python/examples/bt_find.py            # every action succeeds
    python python/examples/bt_find.py --fail 0.3 --seed 1   # 30 % of drives fail

It ticks the tree until the search is done and prints the outcome. Needs the
package with its ``bt`` extra: ``pip install ./python[bt]``.
"""

from __future__ import annotations

import argparse
import math
import random
from typing import Optional

import py_trees
from py_trees.common import Status

import ferret
from ferret.bt import FindObject, RobotBehaviour

#: The world: sectors (where to stand to look around) and objects. A mark is
#: on one side of its object, seen from where (location - object) points the
#: way ``mark`` does; ``None`` is no mark.
WORLD = {
    "start": (0.0, 0.0),
    "sectors": {"kitchen": (6.0, 0.0), "lab": (0.0, 9.0)},
    "objects": {
        "box-1": {"cls": "box", "sector": "kitchen", "at": (6.0, 1.0), "mark": (0.0, 1.0)},
        "gb-1": {"cls": "gas-bottle", "sector": "kitchen", "at": (7.0, -1.0), "mark": None},
        "gb-2": {"cls": "gas-bottle", "sector": "lab", "at": (1.0, 10.0), "mark": (1.0, 0.0)},
        "cup-1": {"cls": "cup", "sector": "lab", "at": (-1.0, 9.0), "mark": None, "smell": "ethanol"},
    },
}

#: Metres the robot drives per tick.
SPEED = 2.0


class Robot:
    """The simulated robot's state, shared by its behaviours."""

    def __init__(self, world: dict, fail: float = 0.0, seed: int = 0) -> None:
        self.world = world
        self.pose = world["start"]
        self.fail = fail
        self.rng = random.Random(seed)
        #: Every robot action begun, as ``look-at(gb-1)``.
        self.log: list[str] = []

    def begin(self, step) -> None:
        self.log.append(f"{step.name}({', '.join(step.args)})")

    def counts(self) -> dict[str, int]:
        names = [entry.split("(")[0] for entry in self.log]
        return {n: names.count(n) for n in sorted(set(names))}

    def object(self, oid: str) -> dict:
        return self.world["objects"][oid]


class Drive(RobotBehaviour):
    """Drive to a point, ``SPEED`` metres a tick; a drive may fail."""

    def __init__(self, name: str, robot: Robot) -> None:
        super().__init__(name)
        self.robot = robot
        self.ticks_left = 0
        self.goal: Optional[tuple[float, float]] = None

    def goal_of(self) -> Optional[tuple[float, float]]:
        return self.step.at[0]

    def initialise(self) -> None:
        self.robot.begin(self.step)
        self.goal = self.goal_of()
        if self.goal is None:
            self.ticks_left = 0
            return
        x, y = self.robot.pose
        self.ticks_left = math.ceil(math.dist((x, y), self.goal) / SPEED)

    def update(self) -> Status:
        if self.goal is None:
            return Status.FAILURE
        if self.ticks_left > 0:
            self.ticks_left -= 1
            return Status.RUNNING
        if self.robot.rng.random() < self.robot.fail:
            self.feedback_message = "blocked"
            return Status.FAILURE
        self.robot.pose = self.goal
        self.perceive(ferret.RobotPose(*self.goal))
        return self.arrived()

    def arrived(self) -> Status:
        return Status.SUCCESS


class Approach(Drive):
    """Drive next to an object (for the nose or a look into it)."""

    def goal_of(self) -> Optional[tuple[float, float]]:
        x, y = self.robot.object(self.step.args[0])["at"]
        return (x - 0.5, y)


class Explore(Drive):
    """Drive to a sector and look around: report the objects there."""

    def arrived(self) -> Status:
        sector = self.step.args[0]
        for oid, o in self.robot.world["objects"].items():
            if o["sector"] == sector:
                self.perceive(
                    ferret.ObjectPercept(oid, o["cls"], at=o["at"], properties={"shape": o["cls"]})
                )
        self.perceive(ferret.Coverage(sector, 1.0))
        return Status.SUCCESS


class LookAt(RobotBehaviour):
    """Point the camera at an object and read the feature being checked."""

    def __init__(self, name: str, robot: Robot) -> None:
        super().__init__(name)
        self.robot = robot

    def update(self) -> Status:
        self.robot.begin(self.step)
        o = self.robot.object(self.step.args[0])
        feature = self.step.decision.simple_feature
        if feature == "shape":
            self.read(o["cls"])
        elif feature in ("observed-mark", "empty"):
            self.read(self.mark_seen(o) if feature == "observed-mark" else False)
        else:
            return Status.FAILURE
        return Status.SUCCESS

    def mark_seen(self, o: dict) -> bool:
        if o["mark"] is None:
            return False
        (rx, ry), (ox, oy) = self.robot.pose, o["at"]
        return (rx - ox) * o["mark"][0] + (ry - oy) * o["mark"][1] > 0


class Smell(RobotBehaviour):
    """Sample the air next to an object with the electronic nose."""

    def __init__(self, name: str, robot: Robot) -> None:
        super().__init__(name)
        self.robot = robot

    def update(self) -> Status:
        self.robot.begin(self.step)
        self.read(self.robot.object(self.step.args[0]).get("smell", "none"))
        return Status.SUCCESS


def build(robot: Robot, query: str = "marked-gas-bottle", seed: int = 0) -> FindObject:
    """The tree: FindObject over the robot's behaviours."""

    def engine() -> ferret.Engine:
        e = ferret.Engine(ferret.paper_domain(), query, seed=seed, checks="perfect")
        e.perceive(
            [ferret.RobotPose(*robot.pose)]
            + [ferret.Sector(name, at=at) for name, at in robot.world["sectors"].items()]
        )
        return e

    actions = {
        "move-to": Drive("move-to", robot),
        "approach": Approach("approach", robot),
        "look-at": LookAt("look-at", robot),
        "smell": Smell("smell", robot),
        "explore": Explore("explore", robot),
    }
    return FindObject("find " + query, engine, actions)


def run(fail: float = 0.0, seed: int = 0, max_ticks: int = 1000) -> tuple[FindObject, Robot, int]:
    """Tick the tree until the search ends; the root, the robot, the ticks."""
    py_trees.blackboard.Blackboard.clear()
    robot = Robot(WORLD, fail=fail, seed=seed)
    root = build(robot, seed=seed)
    tree = py_trees.trees.BehaviourTree(root)
    tree.setup()
    ticks = 0
    while ticks < max_ticks:
        tree.tick()
        ticks += 1
        if root.status != Status.RUNNING:
            break
    return root, robot, ticks


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fail", type=float, default=0.0, help="probability a drive fails")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    root, robot, ticks = run(args.fail, args.seed)
    board = py_trees.blackboard.Blackboard
    if root.status == Status.SUCCESS:
        answer = board.get("/find/answer")
        print(f"SUCCESS: {answer.object} (confidence {answer.confidence:.2f})")
    else:
        print(f"{root.status.name}: {board.get('/find/reason')}")
    print(f"after {ticks} ticks; robot actions: {robot.counts()}")


if __name__ == "__main__":
    main()
