"""pyrobosim's robot actions as both drivers use them: counted, success or not.

Every navigation, open and detect asked of the robot is counted in
``counts``, whether pyrobosim reports a success or not, so ferret and the
baseline are compared on the same figures.
"""

from __future__ import annotations

#: The pyrobosim actions counted.
ACTIONS = ("navigate", "open", "detect")


class CountedRobot:
    """A pyrobosim robot whose navigate / open / detect are counted."""

    def __init__(self, robot):
        self.robot = robot
        self.counts = {name: 0 for name in ACTIONS}

    def navigate(self, spawn) -> bool:
        """Go to ``spawn`` (nothing to do, and not counted, if already there)."""
        if self.robot.location is spawn:
            return True
        self.counts["navigate"] += 1
        return self.robot.navigate(goal=spawn, realtime_factor=-1).is_success()

    def open(self, spawn) -> bool:
        """Open ``spawn``'s location if it is closed (the robot must be there)."""
        if spawn.parent.is_open:
            return True
        self.counts["open"] += 1
        return self.robot.open_location().is_success()

    def detect(self, target: str | None = None) -> list | None:
        """The objects detected here (matching ``target`` if given), None on failure."""
        self.counts["detect"] += 1
        result = self.robot.detect_objects(target)
        return list(self.robot.last_detected_objects) if result.is_success() else None

    def go_open_detect(self, spawn, target: str | None = None) -> list | None:
        """Navigate, open if closed, detect: what was detected, None if any step failed."""
        if not self.navigate(spawn) or not self.open(spawn):
            return None
        return self.detect(target)
