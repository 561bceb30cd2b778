"""ferret.bt.FindObject: a py_trees behaviour driving the engine.

The robot here is scripted: each test's world says which robot actions
fail and what each look reads, so every expected outcome follows from the
query's semantics (``marked`` is the OR of the mark seen from each of the
object's locations) and perfect checks, by hand.
"""

import importlib.util
import sys
from pathlib import Path

import py_trees
import pytest
from py_trees.common import Status

import ferret
from ferret.bt import Answer, FindObject, RobotBehaviour

# Three viewpoints, so gb-1's locations are gb-1/l1, gb-1/l2, gb-1/l3.
AROUND = [(0.0, 1.0), (1.0, 1.0), (2.0, 1.0)]
LOCATIONS = {"gb-1/l1", "gb-1/l2", "gb-1/l3"}


@pytest.fixture(autouse=True)
def fresh_blackboard():
    py_trees.blackboard.Blackboard.clear()
    yield
    py_trees.blackboard.Blackboard.clear()


class Scripted(RobotBehaviour):
    """A robot action whose outcome a test's function decides.

    ``script(step, robot)`` returns ``(status, reading, percepts)``; a
    reading of ``None`` writes none. It is RUNNING for ``ticks`` ticks
    first. ``robot`` is a dict of shared state (where the robot stands).
    """

    def __init__(self, name, script, robot, ticks=0):
        super().__init__(name)
        self.script, self.robot, self.ticks = script, robot, ticks
        self.started = []
        self.terminated = []

    def initialise(self):
        self.started.append(f"{self.step.name}({', '.join(self.step.args)})")
        self.left = self.ticks

    def update(self):
        if self.left > 0:
            self.left -= 1
            return Status.RUNNING
        status, reading, percepts = self.script(self.step, self.robot)
        if reading is not None:
            self.read(reading)
        self.perceive(*percepts)
        return status

    def terminate(self, new_status):
        self.terminated.append(new_status)


def move(step, robot):
    robot["at"] = step.args[0]
    return Status.SUCCESS, None, []


def look_for(marked_from):
    """A look that sees gb-1's mark from the locations in ``marked_from``."""

    def look(step, robot):
        return Status.SUCCESS, robot.get("at") in marked_from, []

    return look


def engine_of(domain, percepts):
    def make():
        # The paper's rule, which these tests' seeds were chosen for.
        e = ferret.Engine(domain, "marked", seed=3, strategy="paper", checks="perfect")
        e.perceive(percepts)
        return e

    return make


def find_gb1(domain, move_script, look_script, **kw):
    robot = {}
    actions = {
        "move-to": Scripted("move-to", move_script, robot, **kw),
        "look-at": Scripted("look-at", look_script, robot),
    }
    percepts = [ferret.ObjectPercept("gb-1", "gas-bottle", viewpoints=AROUND)]
    return FindObject("find", engine_of(domain, percepts), actions), actions


def tick_until_done(root, limit=200):
    """Tick; the statuses seen, ending with the first one not RUNNING."""
    seen = []
    for _ in range(limit):
        root.tick_once()
        seen.append(root.status)
        if root.status != Status.RUNNING:
            return seen
    raise AssertionError(f"still running after {limit} ticks")


def board():
    return py_trees.blackboard.Blackboard


def checked(engine):
    """The engine's (leaf, result) of every check, from its trace."""
    return [(r["leaf"], r["result"]) for r in engine.trace() if r["event"] == "checked"]


def test_success_puts_the_answer_on_the_blackboard(marked):
    # The mark shows from l3 only: the search goes on (RUNNING) until l3 is
    # looked from, every look elsewhere reading false.
    root, actions = find_gb1(marked, move, look_for({"gb-1/l3"}))
    seen = tick_until_done(root)
    assert seen[-1] == Status.SUCCESS and set(seen[:-1]) == {Status.RUNNING}
    assert board().get("/find/answer") == Answer("gb-1", 1.0, accepted=False)
    assert board().get("/find/reason") is None
    results = checked(root.engine)
    assert results[-1] == ("observed-mark(gb-1, gb-1/l3)", "true")
    assert all(r == "false" for _, r in results[:-1])
    # One tick decides, one per robot action: 3 ticks a check, one to answer.
    assert len(seen) == 3 * len(results) + 1
    assert actions["look-at"].started == ["look-at(gb-1)"] * len(results)


def test_failure_puts_the_reason_on_the_blackboard(marked):
    # No mark anywhere: false from all three locations rules gb-1 out and,
    # with no sector to explore, the engine gives up.
    root, actions = find_gb1(marked, move, look_for(set()))
    assert tick_until_done(root)[-1] == Status.FAILURE
    assert board().get("/find/reason") == "no-candidate"
    assert [(c.object, c.p, c.why) for c in board().get("/find/left")] == [
        ("gb-1", 0.0, "decisive")
    ]
    assert board().get("/find/answer") is None
    assert sorted(leaf for leaf, _ in checked(root.engine)) == [
        f"observed-mark(gb-1, {loc})" for loc in sorted(LOCATIONS)
    ]


def test_a_failed_action_reads_undecided_and_the_engine_looks_elsewhere(marked):
    # The first move fails whichever location it is; the mark shows from
    # everywhere. That check is undecided, its look skipped, and the next
    # check (another location) sees the mark.
    moves = []

    def first_move_fails(step, robot):
        moves.append(step.args[0])
        if len(moves) == 1:
            return Status.FAILURE, None, []
        return move(step, robot)

    root, actions = find_gb1(marked, first_move_fails, look_for(LOCATIONS))
    assert tick_until_done(root)[-1] == Status.SUCCESS
    first, second = moves
    assert first != second
    assert checked(root.engine) == [
        (f"observed-mark(gb-1, {first})", "undecided"),
        (f"observed-mark(gb-1, {second})", "true"),
    ]
    assert actions["look-at"].started == ["look-at(gb-1)"]
    assert board().get("/find/answer").object == "gb-1"


def test_success_without_a_reading_is_undecided(marked):
    # A look that succeeds but writes no value has read nothing.
    root, _ = find_gb1(marked, move, lambda step, robot: (Status.SUCCESS, None, []))
    root.tick_once()  # decide
    root.tick_once()  # move
    root.tick_once()  # look, then report
    assert [r for _, r in checked(root.engine)] == ["undecided"]


def test_percepts_from_children_reach_the_engine(marked):
    # Nothing is known at first but a sector: exploring it reports gb-1;
    # the look at gb-1 (no mark) sees gb-2 behind it, whose mark shows.
    robot = {}

    def explore(step, robot):
        seen = [ferret.ObjectPercept("gb-1", "gas-bottle", viewpoints=AROUND)]
        return Status.SUCCESS, None, seen + [ferret.Coverage(step.args[0], 1.0)]

    def look(step, robot):
        if step.args[0] == "gb-1":
            behind = ferret.ObjectPercept("gb-2", "gas-bottle", viewpoints=[(5.0, 5.0)])
            return Status.SUCCESS, False, [behind]
        return Status.SUCCESS, True, []

    actions = {
        "explore": Scripted("explore", explore, robot),
        "move-to": Scripted("move-to", move, robot),
        "look-at": Scripted("look-at", look, robot),
    }
    sector = [ferret.Sector("hall", at=(1.0, 0.0))]
    root = FindObject("find", engine_of(marked, sector), actions)
    assert tick_until_done(root)[-1] == Status.SUCCESS
    assert board().get("/find/answer").object == "gb-2"
    assert actions["explore"].started == ["explore(hall)"]
    assert {c.id for c in root.engine.candidates()} == {"gb-1", "gb-2"}
    assert checked(root.engine)[-1] == ("observed-mark(gb-2, gb-2/l1)", "true")


def test_percepts_left_between_decisions_are_perceived(marked):
    # Another behaviour of the tree (a perception loop) may append percepts
    # while no action runs; the next decision perceives them first.
    root, _ = find_gb1(marked, move, look_for(set()))
    for _ in range(3):  # decide, move, look and report: no decision open
        root.tick_once()
    writer = py_trees.blackboard.Client(name="perception")
    writer.register_key("/find/percepts", access=py_trees.common.Access.WRITE)
    writer.set("/find/percepts", [ferret.ObjectPercept("gb-2", "gas-bottle")])
    assert {c.id for c in root.engine.candidates()} == {"gb-1"}
    root.tick_once()
    assert {c.id for c in root.engine.candidates()} == {"gb-1", "gb-2"}
    assert writer.get("/find/percepts") == []


def test_a_second_run_starts_a_new_search(marked):
    root, _ = find_gb1(marked, move, look_for(LOCATIONS))
    first = tick_until_done(root)
    engine = root.engine
    assert first[-1] == Status.SUCCESS
    root.tick_once()  # re-initialised: a new engine, the answer cleared
    assert root.status == Status.RUNNING and root.engine is not engine
    assert board().get("/find/answer") is None
    second = [Status.RUNNING] + tick_until_done(root)
    assert second == first
    assert board().get("/find/answer") == Answer("gb-1", 1.0)


def test_interruption_leaves_no_pending_action(marked):
    # Stopped (a higher-priority branch took over) while move-to runs: the
    # child is stopped and the check reported undecided.
    root, actions = find_gb1(marked, move, look_for(LOCATIONS), ticks=5)
    root.tick_once()  # decide
    root.tick_once()  # move-to starts, RUNNING
    mover = actions["move-to"]
    assert mover.status == Status.RUNNING
    pending = root.engine.pending()
    assert pending is not None
    root.stop(Status.INVALID)
    assert mover.status == Status.INVALID and mover.terminated[-1] == Status.INVALID
    assert root.engine.pending() is None
    assert root.interrupted.action == pending.action
    assert [r for _, r in checked(root.engine)] == ["undecided"]
    # Ticked again, it starts over.
    assert tick_until_done(root)[-1] == Status.SUCCESS


def test_a_robot_action_without_a_behaviour_fails_with_its_name(marked):
    root = FindObject(
        "find",
        engine_of(marked, [ferret.ObjectPercept("gb-1", "gas-bottle")]),
        {"move-to": Scripted("move-to", move, {})},
    )
    assert tick_until_done(root) == [Status.FAILURE]
    assert board().get("/find/reason") == "no behaviour for robot action 'look-at'"
    assert root.engine.pending() is None


def test_a_bad_percept_fails_with_the_engines_words(marked):
    def look(step, robot):
        return Status.SUCCESS, True, [ferret.Coverage("nowhere", 1.0)]

    root, _ = find_gb1(marked, move, look)
    assert tick_until_done(root)[-1] == Status.FAILURE
    reason = board().get("/find/reason")
    assert reason.startswith("engine refused the report: ")
    assert "nowhere" in reason and "never perceived" in reason
    assert root.engine.pending() is None


@pytest.mark.parametrize(
    "reading, why",
    [
        (3, "an observed value is True, False, a string or ferret.UNDECIDED, not int"),
        ("red", "`red` is not a value of `observed-mark`"),
    ],
)
def test_a_bad_reading_fails_with_the_check_named(marked, reading, why):
    root, _ = find_gb1(marked, move, lambda step, robot: (Status.SUCCESS, reading, []))
    assert tick_until_done(root)[-1] == Status.FAILURE
    reason = board().get("/find/reason")
    assert reason.startswith("engine refused the report: ")
    assert why in reason
    assert root.engine.pending() is None


def test_a_higher_priority_branch_preempts_the_search(marked):
    # py_trees' own preemption: in a reactive Selector, a branch before the
    # search that starts succeeding stops it (INVALID) mid-move.
    root, actions = find_gb1(marked, move, look_for(LOCATIONS), ticks=5)
    alarm = py_trees.behaviours.StatusQueue(
        "alarm", queue=[Status.FAILURE, Status.FAILURE], eventually=Status.SUCCESS
    )
    top = py_trees.composites.Selector("top", memory=False, children=[alarm, root])
    tree = py_trees.trees.BehaviourTree(top)
    tree.tick()  # alarm fails; the search decides
    tree.tick()  # alarm fails; move-to starts
    assert actions["move-to"].status == Status.RUNNING
    tree.tick()  # the alarm succeeds: the search is stopped
    assert root.status == Status.INVALID
    assert actions["move-to"].status == Status.INVALID
    assert root.engine.pending() is None
    assert [r for _, r in checked(root.engine)] == ["undecided"]


def test_interrupted_with_bad_percepts_still_closes_the_action(marked):
    # A percept the engine refuses is dropped so the decision still closes.
    bad = [ferret.Coverage("nowhere", 1.0)]
    root, actions = find_gb1(marked, lambda s, r: (Status.SUCCESS, None, bad), look_for(set()))
    actions["look-at"].ticks = 3
    for _ in range(3):  # decide, move (the bad percept waits), look RUNNING
        root.tick_once()
    assert actions["look-at"].status == Status.RUNNING
    root.stop(Status.INVALID)
    assert root.engine.pending() is None
    assert [r for _, r in checked(root.engine)] == ["undecided"]


@pytest.mark.parametrize(
    "failures, retries, outcome",
    [
        # Two failed tries, two retries: the third try sees gb-1.
        (2, 2, Status.SUCCESS),
        # No retry: reported with no new coverage, the hall counts as done
        # and nothing was seen in it.
        (1, 0, Status.FAILURE),
        (3, 2, Status.FAILURE),
    ],
)
def test_a_failed_exploration_is_tried_again(marked, failures, retries, outcome):
    tries = []

    def explore(step, robot):
        tries.append(step.args[0])
        if len(tries) <= failures:
            return Status.FAILURE, None, []
        seen = [ferret.ObjectPercept("gb-1", "gas-bottle", viewpoints=AROUND)]
        return Status.SUCCESS, None, seen + [ferret.Coverage("hall", 1.0)]

    robot = {}
    actions = {
        "explore": Scripted("explore", explore, robot),
        "move-to": Scripted("move-to", move, robot),
        "look-at": Scripted("look-at", look_for(LOCATIONS), robot),
    }
    sector = [ferret.Sector("hall", at=(1.0, 0.0))]
    root = FindObject("find", engine_of(marked, sector), actions, explore_retries=retries)
    assert tick_until_done(root)[-1] == outcome
    assert tries == ["hall"] * min(failures + 1, retries + 1)
    if outcome == Status.FAILURE:
        assert board().get("/find/reason") == "no-candidate"


def test_negative_retries_are_refused(marked):
    with pytest.raises(ValueError, match="explore_retries must be >= 0, got -1"):
        FindObject("find", engine_of(marked, []), {}, explore_retries=-1)


@pytest.fixture
def example():
    path = Path(__file__).resolve().parents[1] / "examples" / "bt_find.py"
    spec = importlib.util.spec_from_file_location("bt_find", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules["bt_find"] = module
    spec.loader.exec_module(module)
    yield module
    del sys.modules["bt_find"]


def test_the_example_tree_finds_the_marked_bottle(example):
    root, robot, ticks = example.run()
    assert root.status == Status.SUCCESS
    assert board().get("/find/answer") == Answer("gb-2", 1.0)
    log = robot.log
    # The kitchen is nearer (6 m against 9): explored first. Its box is ruled
    # out by its shape, gb-1 (no mark) only after all three looks; then the
    # lab, where the last look sees gb-2's mark; the cup is never looked at.
    assert log[0] == "explore(kitchen)"
    lab = log.index("explore(lab)")
    assert log[:lab].count("look-at(gb-1)") == 3
    assert "look-at(box-1)" not in log and "look-at(cup-1)" not in log
    assert log[-1] == "look-at(gb-2)"
    assert all(entry.startswith(("move-to(gb-2/", "look-at(gb-2)")) for entry in log[lab + 1 :])
    assert ticks < 1000


def test_the_example_prints_its_outcome(example, monkeypatch, capsys):
    monkeypatch.setattr(sys, "argv", ["bt_find.py"])
    example.main()
    first = capsys.readouterr().out.splitlines()[0]
    assert first == "SUCCESS: gb-2 (confidence 1.00)"


@pytest.mark.parametrize("seed", range(8))
def test_failing_drives_never_yield_a_wrong_answer(example, seed):
    # Looks never lie and a failed drive reads undecided, so whatever the
    # failures, the answer is gb-2 (the only marked gas bottle) or none.
    root, robot, _ = example.run(fail=0.3, seed=seed)
    answer = board().get("/find/answer")
    if root.status == Status.SUCCESS:
        assert answer == Answer("gb-2", 1.0)
    else:
        assert root.status == Status.FAILURE and answer is None
        assert board().get("/find/reason") in {"no-candidate", "undecidable"}


def test_the_module_docstring_example_runs():
    import doctest

    import ferret.bt

    result = doctest.testmod(ferret.bt, verbose=False)
    assert result.attempted == 8
    assert result.failed == 0
