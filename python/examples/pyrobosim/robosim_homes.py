"""Generated homes in pyrobosim's YAML world format, and the second task.

``home_yaml(seed)`` writes a home of ``ROOMS`` box rooms on a 3 x 2 grid,
each joined by hallways to its grid neighbours. Every room has two open
pieces of furniture (tables, desks, counters) and, in ``CONTAINER_ROOMS`` of
them, one closed container (a trash can or a cupboard, see cupboard.yaml).
Exactly one apple is inside a closed container; ``DISTRACTORS`` more apples
lie on open furniture, and other objects (bananas, water, coke) are
scattered everywhere, containers included. Everything is drawn from
``random.Random(seed)``, so a seed is a home.
"""

from __future__ import annotations

import os
import random
import tempfile

import yaml

import robosim_tasks as tasks

#: Rooms of a generated home, in grid order.
ROOMS = ("kitchen", "living", "bedroom", "office", "bathroom", "hall")
#: Rooms holding one closed container each.
CONTAINER_ROOMS = 4
#: Apples on open furniture besides the one sought.
DISTRACTORS = 3
#: Other objects per home.
OTHERS = 8

ROOM_SIZE = 5.0
SPACING = 6.5
COLUMNS = 3
#: Where furniture stands in a room, relative to its centre.
SLOTS = ((-1.3, -1.3), (1.3, -1.3), (-1.3, 1.3), (1.3, 1.3))
OPEN_FURNITURE = ("table", "desk", "counter")
CONTAINERS = ("trash_can", "cupboard")
HERE = os.path.dirname(os.path.abspath(__file__))


def home_dict(seed: int) -> dict:
    """The world description of home ``seed``, as pyrobosim's YAML loader reads it."""
    rng = random.Random(seed)
    centres = {
        name: ((i % COLUMNS) * SPACING, (i // COLUMNS) * SPACING)
        for i, name in enumerate(ROOMS)
    }
    rooms = [
        {
            "name": name,
            "footprint": {"type": "box", "dims": [ROOM_SIZE, ROOM_SIZE]},
            "pose": {"position": {"x": x, "y": y}},
            "nav_poses": [{"position": {"x": x, "y": y}}],
            "wall_width": 0.2,
        }
        for name, (x, y) in centres.items()
    ]
    hallways = []
    for i, a in enumerate(ROOMS):
        for j in (i + 1, i + COLUMNS):  # right and upper neighbours
            if j < len(ROOMS) and (j == i + COLUMNS or j % COLUMNS):
                hallways.append(
                    {"room_start": a, "room_end": ROOMS[j], "width": 0.8, "conn_method": "auto"}
                )
    locations, open_spots, containers = [], [], []
    with_container = set(rng.sample(ROOMS, CONTAINER_ROOMS))
    for room in ROOMS:
        cx, cy = centres[room]
        slots = rng.sample(SLOTS, 3 if room in with_container else 2)
        for k, (dx, dy) in enumerate(slots):
            closed = room in with_container and k == 0
            category = rng.choice(CONTAINERS if closed else OPEN_FURNITURE)
            name = f"{room}-{category.replace('_', '-')}-{k}"
            locations.append(
                {
                    "name": name,
                    "category": category,
                    "parent": room,
                    "pose": {"position": {"x": cx + dx, "y": cy + dy}},
                    "is_open": not closed,
                    "is_locked": False,
                }
            )
            (containers if closed else open_spots).append(name)
    objects = [{"name": "apple-target", "category": "apple", "parent": rng.choice(containers)}]
    for i in range(DISTRACTORS):
        parent = rng.choice(open_spots)
        objects.append({"name": f"apple-{i}", "category": "apple", "parent": parent})
    for i in range(OTHERS):
        category = rng.choice(("banana", "water", "coke"))
        parent = rng.choice(open_spots + containers)
        objects.append({"name": f"{category}-{i}", "category": category, "parent": parent})
    data = os.path.join(os.path.dirname(tasks.bridge.test_world_path()))
    return {
        "params": {"name": f"home-{seed}", "object_radius": 0.0375, "wall_height": 2.0},
        "metadata": {
            "locations": [
                os.path.join(data, "example_location_data_furniture.yaml"),
                os.path.join(data, "example_location_data_accessories.yaml"),
                os.path.join(HERE, "cupboard.yaml"),
            ],
            "objects": [
                os.path.join(data, "example_object_data_food.yaml"),
                os.path.join(data, "example_object_data_drink.yaml"),
            ],
        },
        "robots": [
            {
                "name": "robot",
                "radius": 0.1,
                "location": ROOMS[0],
                "pose": {"position": {"x": 0.0, "y": 0.0}},
                "max_linear_velocity": 1.0,
                "path_planner": {
                    "type": "rrt",
                    "collision_check_step_dist": 0.025,
                    "max_connection_dist": 1.0,
                    "bidirectional": True,
                    "rrt_star": False,
                },
                "path_executor": {"type": "constant_velocity", "linear_velocity": 1.0, "dt": 0.1},
            }
        ],
        "rooms": rooms,
        "hallways": hallways,
        "locations": locations,
        "objects": objects,
    }


def home_yaml(seed: int, folder: str | None = None) -> str:
    """Write home ``seed`` as YAML and return its path.

    The file is rewritten unless it already holds exactly this home, so a
    changed generator never leaves a stale home behind; the write is atomic,
    so runs in parallel may share the folder.
    """
    folder = folder or os.path.join(tempfile.gettempdir(), "ferret-pyrobosim-homes")
    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, f"home-{seed}.yaml")
    text = yaml.safe_dump(home_dict(seed), sort_keys=False)
    if os.path.exists(path):
        with open(path, encoding="utf-8") as current:
            if current.read() == text:
                return path
    fd, tmp = tempfile.mkstemp(dir=folder, suffix=".yaml")
    with os.fdopen(fd, "w", encoding="utf-8") as out:
        out.write(text)
    os.replace(tmp, path)
    return path


def home_task() -> tasks.Task:
    """Task 2: the apple inside a closed container of a generated home (one per seed)."""
    return tasks.Task("home-apple", home_yaml, "apple")
