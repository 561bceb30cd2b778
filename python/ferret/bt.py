"""A py_trees behaviour that runs a ferret search: ``FindObject``.

The paper's engine ran inside a behaviour-based robot architecture; this
module puts it in a py_trees tree. ``FindObject`` asks the engine for its
next decision and hands each robot action of a ``Check`` (``move-to``,
``look-at``, ``smell``...) and each ``Explore`` to the robot's own
behaviours, its children, one at a time. It is

* RUNNING while the search goes on,
* SUCCESS once the engine answers: ``answer`` on the blackboard holds an
  :class:`Answer` (object id, confidence),
* FAILURE once the search fails: ``reason`` holds the engine's reason
  (``no-candidate``...) or why the tree could not go on, ``left`` the
  candidates left.

The blackboard keys live under one namespace (``/find`` unless told), so
two ``FindObject`` nodes can share a tree:

=============  ===========  ================================================
key            written by   holds
=============  ===========  ================================================
``action``     FindObject   the :class:`Step` the child is asked to execute
``reading``    child        the value read (``True``, ``False``, a string
                            or ``ferret.UNDECIDED``)
``percepts``   child        a list; append what was seen while acting
                            (``ObjectPercept``, ``Coverage``, ``RobotPose``)
``answer``     FindObject   an :class:`Answer`, on SUCCESS
``reason``     FindObject   a string, on FAILURE
``left``       FindObject   the ``ferret.LeftCandidate`` list, on FAILURE
=============  ===========  ================================================

A child's outcome is the reading: when every robot action of a check
succeeded, the value the children wrote on ``reading`` (none written counts
as undecided); when one failed, ``ferret.UNDECIDED`` and the check's later
actions are skipped, so the engine may try the feature from elsewhere.
Percepts go to ``engine.report`` with the reading, and anything found on
``percepts`` between decisions goes to ``engine.perceive``.

Children are given as a mapping from the primitive's name (``"explore"``
for an exploration) to a behaviour; one behaviour may serve several names
and read ``action.name`` (a composite that dispatches itself). Subclass
:class:`RobotBehaviour` to get the blackboard keys registered.

Importing this module needs py_trees (``pip install "./python[bt]"``).
A search for a marked object, the robot's moves being py_trees' own
``Success`` and its look a behaviour that sees the mark:

>>> import py_trees, ferret
>>> from ferret.bt import FindObject, RobotBehaviour
>>> class Look(RobotBehaviour):
...     def update(self):
...         self.read(True)  # the mark is seen from here
...         return py_trees.common.Status.SUCCESS
>>> domain = ferret.Domain.parse(
...     "look(?o : object){ robot-actions: (move-to(?o);look-at(?o)) }"
...     "feature marked(?x : object) by look(?x);"
...     "query marked = find(object(?x)):(<marked(?x)>).")
>>> def engine():
...     e = ferret.Engine(domain, "marked", checks="perfect")
...     e.perceive([ferret.ObjectPercept("gb-1", "gas-bottle")])
...     return e
>>> find = FindObject("find", engine, {
...     "move-to": py_trees.behaviours.Success("move"), "look-at": Look("look")})
>>> for _ in range(4):
...     find.tick_once()
...     print(find.status.name, find.feedback_message)
RUNNING move-to(gb-1)
RUNNING look-at(gb-1)
RUNNING look-at(gb-1)
SUCCESS found gb-1
>>> py_trees.blackboard.Blackboard.get("/find/answer")
Answer(object='gb-1', confidence=1.0, accepted=False)
"""

from __future__ import annotations

import dataclasses
from typing import Callable, Mapping, Optional, Union

import py_trees
from py_trees.common import Access, Status

import ferret

__all__ = ["Answer", "FindObject", "RobotBehaviour", "Step", "EXPLORE", "DEFAULT_NAMESPACE"]

#: The name under which the behaviour executing an ``Explore`` is mapped.
EXPLORE = "explore"

#: The blackboard namespace of a ``FindObject`` unless told otherwise.
DEFAULT_NAMESPACE = "/find"

Decision = Union[ferret.Check, ferret.Explore]


@dataclasses.dataclass(frozen=True)
class Step:
    """One robot action for a child to execute, as written on ``action``.

    ``name`` and ``args`` are the primitive's (``move-to``, ``["gb-1/l1"]``),
    ``at`` the known position of each argument (or ``None``); for an
    exploration ``name`` is ``"explore"``, ``args`` the sector and ``at``
    where to go. ``decision`` is the engine's ``Check`` or ``Explore``, so a
    child can tell which feature it is reading (``decision.simple_feature``).
    """

    name: str
    args: tuple[str, ...]
    at: tuple[Optional[tuple[float, float]], ...]
    decision: Decision
    index: int


@dataclasses.dataclass(frozen=True)
class Answer:
    """The object found, as written on ``answer`` when the search succeeds.

    ``accepted`` tells an answer accepted unverified (``ferret.Accepted``)
    from a verified one (``ferret.Found``).
    """

    object: str
    confidence: float
    accepted: bool = False


def _steps(decision: Decision) -> list[Step]:
    """The robot actions of a decision, in the order to execute them."""
    if isinstance(decision, ferret.Explore):
        return [Step(EXPLORE, (decision.sector,), (decision.at,), decision, 0)]
    return [
        Step(a.name, tuple(a.args), tuple(a.at), decision, i)
        for i, a in enumerate(decision.robot_actions)
    ]


class _Unset:
    """The reading before any child wrote one (told apart from ``None``)."""

    def __repr__(self) -> str:
        return "<unset>"


_UNSET = _Unset()


class _BadReading(Exception):
    """A reading that is no value at all (an int, a list)."""


class RobotBehaviour(py_trees.behaviour.Behaviour):
    """A base for the behaviours ``FindObject`` hands robot actions to.

    It registers the namespace's keys (``action`` to read, ``reading`` and
    ``percepts`` to write) so a subclass only writes ``update``, using
    :attr:`step`, :meth:`read` and :meth:`perceive`.
    """

    def __init__(self, name: str, namespace: str = DEFAULT_NAMESPACE) -> None:
        super().__init__(name)
        self.board = self.attach_blackboard_client(namespace=namespace)
        self.board.register_key("action", access=Access.READ)
        self.board.register_key("reading", access=Access.WRITE)
        self.board.register_key("percepts", access=Access.WRITE)

    @property
    def step(self) -> Step:
        """The robot action to execute now."""
        return self.board.action

    def read(self, value: object) -> None:
        """Write the value read for the check (the last action's job)."""
        self.board.reading = value

    def perceive(self, *percepts: object) -> None:
        """Hand percepts seen while acting to the engine."""
        self.board.percepts.extend(percepts)


class FindObject(py_trees.behaviour.Behaviour):
    """Find an object with a ferret engine, the robot's behaviours acting.

    ``engine`` makes a fresh engine for each run (each ``initialise``), with
    what the robot knows beforehand perceived (its pose, the sectors):
    re-running the behaviour starts a new search. ``actions`` maps a
    primitive's name, or ``"explore"``, to the behaviour executing it; these
    behaviours are this node's children. After a run, :attr:`engine` is the
    engine used (its ``trace()`` tells what happened).

    The engine has no undecided exploration (a sector reported with no new
    coverage counts as done), so an ``Explore`` whose child fails is tried
    again, up to ``explore_retries`` times, before it is reported with the
    coverage it had.

    Each tick either asks the engine for a decision or ticks the child of
    the current robot action once. Interrupted (``terminate`` with
    ``INVALID``) in the middle of a decision, it stops the running child and
    reports the decision as undecided, so the engine is left with no
    pending action; :attr:`interrupted` then names that decision.
    """

    def __init__(
        self,
        name: str,
        engine: Callable[[], ferret.Engine],
        actions: Mapping[str, py_trees.behaviour.Behaviour],
        *,
        namespace: str = DEFAULT_NAMESPACE,
        explore_retries: int = 2,
    ) -> None:
        super().__init__(name)
        if explore_retries < 0:
            raise ValueError(f"explore_retries must be >= 0, got {explore_retries}")
        self._explore_retries = explore_retries
        self._retries_left = explore_retries
        self._make_engine = engine
        self._actions = dict(actions)
        unique: dict[int, py_trees.behaviour.Behaviour] = {}
        for child in self._actions.values():
            unique.setdefault(id(child), child)
        self.children = list(unique.values())
        for child in self.children:
            child.parent = self
        self.board = self.attach_blackboard_client(name=name, namespace=namespace)
        for key in ("action", "reading", "percepts", "answer", "reason", "left"):
            self.board.register_key(key, access=Access.WRITE)
        self.engine: Optional[ferret.Engine] = None
        self.interrupted: Optional[Decision] = None
        self._decision: Optional[Decision] = None
        self._steps: list[Step] = []

    # py_trees hooks -------------------------------------------------------

    def initialise(self) -> None:
        """Start a new search: a fresh engine, the outcome keys cleared."""
        self.engine = self._make_engine()
        self.interrupted = None
        self._clear_decision()
        self.board.percepts = []
        self.board.answer = None
        self.board.reason = None
        self.board.left = []

    def update(self) -> Status:
        """Ask for a decision, or tick the child of the current robot action."""
        assert self.engine is not None, "py_trees calls initialise before update"
        try:
            if self._decision is None:
                return self._decide()
            return self._act()
        except (ferret.FerretError, _BadReading) as err:
            # Bad data from a child (a malformed percept or reading): the
            # engine kept its state, the decision pending; close it
            # undecided, then give up.
            self._clear_decision()
            pending = self.engine.pending()
            if pending is not None:
                self._close_undecided(pending, [])
            return self._fail(f"engine refused the report: {err}")

    def terminate(self, new_status: Status) -> None:
        """On interruption, stop the running child and close the decision."""
        if self._decision is None or self.engine is None:
            return
        for child in self.children:
            if child.status == Status.RUNNING:
                child.stop(Status.INVALID)
        self.interrupted = self._decision
        self._close_undecided(self._decision, self._take_percepts())
        self._clear_decision()
        self.feedback_message = "interrupted; the pending action reported undecided"

    # the search -----------------------------------------------------------

    def _decide(self) -> Status:
        """Perceive what arrived, then take the engine's next decision."""
        assert self.engine is not None
        percepts = self._take_percepts()
        if percepts:
            self.engine.perceive(percepts)
        decision = self.engine.next_decision()
        if isinstance(decision, (ferret.Found, ferret.Accepted)):
            accepted = isinstance(decision, ferret.Accepted)
            self.board.answer = Answer(decision.object, decision.confidence, accepted)
            self.feedback_message = f"{decision.kind} {decision.object}"
            return Status.SUCCESS
        if isinstance(decision, ferret.Failed):
            self.board.left = list(decision.left)
            return self._fail(decision.reason)
        steps = _steps(decision)
        missing = [s.name for s in steps if s.name not in self._actions]
        if missing:
            # Answer it undecided so the engine holds no pending action.
            self._close_undecided(decision, [])
            return self._fail(f"no behaviour for robot action '{missing[0]}'")
        self._decision = decision
        self._steps = steps
        self._retries_left = self._explore_retries
        self.board.reading = _UNSET
        self._start(steps[0])
        return Status.RUNNING

    def _act(self) -> Status:
        """Tick the current child once; report the decision when it is done."""
        step = self._steps[0]
        child = self._actions[step.name]
        for _ in child.tick():
            pass
        if child.status == Status.RUNNING:
            return Status.RUNNING
        if child.status == Status.SUCCESS and len(self._steps) > 1:
            self._steps.pop(0)
            self._start(self._steps[0])
            return Status.RUNNING
        decision = self._decision
        assert decision is not None
        failed = child.status != Status.SUCCESS
        if failed and isinstance(decision, ferret.Explore) and self._retries_left > 0:
            # The engine has no undecided exploration: reported now, the
            # sector would count as stalled (done). Try it again instead.
            self._retries_left -= 1
            self._start(step)
            return Status.RUNNING
        reading = _UNSET if failed else self.board.reading
        self._clear_decision()
        self._report(decision, self._take_percepts(), reading, failed=failed)
        return Status.RUNNING

    def _start(self, step: Step) -> None:
        """Put the next robot action on the blackboard."""
        self.board.action = step
        self.feedback_message = f"{step.name}({', '.join(step.args)})"

    def _report(self, decision: Decision, percepts: list, reading: object, *, failed: bool) -> None:
        """Close a decision with the engine: percepts plus the reading."""
        assert self.engine is not None
        if isinstance(decision, ferret.Check):
            value = ferret.UNDECIDED if reading is _UNSET or reading is None else reading
            try:
                observation = decision.answer(value)
            except TypeError as err:
                raise _BadReading(f"the reading of {decision.leaf}: {err}") from err
            percepts = percepts + [observation]
        elif failed and not any(
            isinstance(p, ferret.Coverage) and p.sector == decision.sector for p in percepts
        ):
            # An exploration that failed saw nothing more of its sector;
            # without a coverage the engine would count it as seen whole.
            percepts = percepts + [ferret.Coverage(decision.sector, decision.coverage)]
        self.engine.report(decision, percepts)

    def _close_undecided(self, decision: Decision, percepts: list) -> None:
        """Close a decision that could not be carried out, leaving none pending.

        Percepts the engine refuses are dropped rather than leaving the
        decision open.
        """
        try:
            self._report(decision, percepts, _UNSET, failed=True)
        except ferret.FerretError:
            self._report(decision, [], _UNSET, failed=True)

    def _take_percepts(self) -> list:
        """Drain the ``percepts`` key."""
        percepts = list(self.board.percepts or [])
        self.board.percepts = []
        return percepts

    def _clear_decision(self) -> None:
        """Forget the current decision (it was reported or given up)."""
        self._decision = None
        self._steps = []

    def _fail(self, reason: str) -> Status:
        """End the run with FAILURE, the reason on the blackboard."""
        self.board.reason = reason
        self.feedback_message = f"failed: {reason}"
        return Status.FAILURE
