"""The step API, driven as ferret-core's doc examples drive the Rust engine."""

import threading

import pytest

import ferret


def test_gb1_marked_step_by_step(marked):
    # ferret-core's Engine example: one gas bottle, three generated
    # locations around it; the mark is seen from the first look.
    engine = ferret.Engine(marked, "marked", seed=1)
    engine.perceive([ferret.ObjectPercept("gb-1", "gas-bottle")])

    check = engine.next_decision()
    assert isinstance(check, ferret.Check)
    assert check.kind == "check"
    assert check.candidate == "gb-1"
    assert check.template == "look-for-mark"
    assert check.simple_feature == "observed-mark"
    assert check.feature == "marked(gb-1)"
    assert check.args[0] == "gb-1"
    assert check.args[1] in {"gb-1/l1", "gb-1/l2", "gb-1/l3"}
    assert check.leaf == f"observed-mark(gb-1, {check.args[1]})"
    names = [a.name for a in check.robot_actions]
    assert names == ["move-to", "look-at"]
    assert check.robot_actions[0].args == [check.args[1]]
    assert check.robot_actions[1].args == ["gb-1"]
    assert str(check.robot_actions[0]).startswith("move-to(gb-1/l")
    # Asking again before the report returns the same decision.
    again = engine.next_decision()
    assert (again.action, again.leaf) == (check.action, check.leaf)
    assert engine.pending().action == check.action

    assert engine.report(check.action, [check.answer(True)]) is True
    with pytest.raises(ferret.EngineError) as e:
        engine.report(check.action, [check.answer(True)])
    assert e.value.kind == "unknown-action"
    assert e.value.action == check.action

    found = engine.next_decision()
    assert isinstance(found, ferret.Found)
    assert (found.kind, found.object, found.confidence) == ("found", "gb-1", 1.0)
    assert engine.pending() is None
    assert [(c.id, c.state) for c in engine.candidates()] == [("gb-1", "matched")]


def test_example2_probabilities(example2):
    # The paper's Example 2 (ferret-core's crate example): each location's
    # mark has prior 1/2, so P(marked) = 1 - (1/2)^n with n locations.
    engine = ferret.Engine(example2, "marked", seed=42)
    around = lambda n: [(float(k), 1.0) for k in range(n)]  # noqa: E731
    engine.perceive(
        [
            ferret.ObjectPercept("box-1", "box", viewpoints=around(4)),
            ferret.ObjectPercept("gb-1", "gas-bottle", viewpoints=around(2)),
        ]
    )
    assert [(c.id, c.p) for c in engine.candidates()] == [
        ("box-1", 15 / 16),
        ("gb-1", 3 / 4),
    ]
    assert engine.viewpoints("gb-1") == [("gb-1/l1", (0.0, 1.0)), ("gb-1/l2", (1.0, 1.0))]

    check = engine.next_decision()
    assert check.candidate == "box-1"
    assert engine.report(check, [check.answer(False)]) is False  # no mark there
    # Three locations left: 1 - (1/2)^3.
    assert engine.candidates()[0].p == 7 / 8
    assert engine.observations == 1


def test_undecided_reading_keeps_the_candidate(example2):
    engine = ferret.Engine(example2, "marked", seed=42)
    engine.perceive([ferret.ObjectPercept("gb-1", "gas-bottle", viewpoints=[(0.0, 1.0)])])
    check = engine.next_decision()
    assert engine.report(check, [check.answer(ferret.UNDECIDED)]) is ferret.UNDECIDED
    assert engine.candidates()[0].p == 1 / 2


def test_explore_then_fail_without_candidates(marked):
    # No object yet: the engine explores the one sector; reported without
    # coverage it counts as seen whole, and then nothing is left.
    engine = ferret.Engine(marked, "marked", checks="perfect")
    engine.perceive([ferret.RobotPose(0.0, 0.0), ferret.Sector("kitchen", at=(3.0, 4.0))])
    explore = engine.next_decision()
    assert isinstance(explore, ferret.Explore)
    assert (explore.kind, explore.sector, explore.at) == ("explore", "kitchen", (3.0, 4.0))
    assert (explore.coverage, explore.visits) == (0.0, 0)
    assert engine.report(explore.action, []) is None
    failed = engine.next_decision()
    assert isinstance(failed, ferret.Failed)
    assert (failed.kind, failed.reason, failed.left) == ("failed", "no-candidate", [])


def test_partial_coverage_explores_again(marked):
    # A sector seen to 40 % (below the default explore_coverage .95) is
    # explored again, its coverage and visit count carried.
    engine = ferret.Engine(marked, "marked")
    engine.perceive([ferret.Sector("hall", at=(1.0, 1.0))])
    first = engine.next_decision()
    engine.report(first, [ferret.Coverage("hall", 0.4)])
    second = engine.next_decision()
    assert isinstance(second, ferret.Explore)
    assert (second.sector, second.coverage, second.visits) == ("hall", 0.4, 1)


def test_properties_decide_a_candidate_at_once():
    # A detection that brings the only feature's value completes the match
    # on perception: the answer comes without a check.
    d = ferret.Domain.parse(
        """
        look-at-shape(?o : object){ robot-actions: (look-at(?o)) }
        feature shape(?x : object) : {gas-bottle, box} by look-at-shape(?x);
        query bottle = find(object(?x)):(<shape(?x) = gas-bottle>).
        """
    )
    engine = ferret.Engine(d, "bottle", checks="perfect")
    engine.perceive(
        [
            ferret.ObjectPercept("b", "thing", properties={"shape": "box"}),
            ferret.ObjectPercept("g", "thing", properties=[("shape", "gas-bottle")]),
        ]
    )
    found = engine.next_decision()
    assert (found.kind, found.object) == ("found", "g")
    # The box's shape rules it out on perception; it stays listed, eliminated.
    assert [(c.id, c.state) for c in engine.candidates()] == [
        ("b", "eliminated"),
        ("g", "matched"),
    ]


def test_engine_moves_between_threads(marked):
    # The engine is Send: built here, driven from another thread.
    engine = ferret.Engine(marked, "marked", seed=1)
    out = []

    def drive():
        engine.perceive([ferret.ObjectPercept("gb-1", "gas-bottle")])
        c = engine.next_decision()
        engine.report(c, [c.answer(True)])
        out.append(engine.next_decision().object)

    t = threading.Thread(target=drive)
    t.start()
    t.join()
    assert out == ["gb-1"]


def test_help_and_version():
    assert ferret.__version__ == "0.1.0"
    for obj in (ferret.Engine, ferret.Domain, ferret.Check, ferret.sim.run, ferret.ObjectPercept):
        assert obj.__doc__ and len(obj.__doc__) > 20, obj


def test_failed_lists_the_candidates_left(example2):
    # Perfect checks: one location, no mark there, so gb-1 is out for good
    # (P = 0, decisive) and, with no sector to explore, the search fails.
    engine = ferret.Engine(example2, "marked", checks="perfect")
    engine.perceive([ferret.ObjectPercept("gb-1", "gas-bottle", viewpoints=[(0.0, 1.0)])])
    check = engine.next_decision()
    engine.report(check, [check.answer(False)])
    failed = engine.next_decision()
    assert (failed.kind, failed.reason) == ("failed", "no-candidate")
    assert [(l.object, l.p, l.why) for l in failed.left] == [("gb-1", 0.0, "decisive")]


def test_path_costs_turn_nearest_to_the_object_cheapest_to_reach():
    # ferret-core's tests/paths.rs: a garbage can 2 m away that a wall makes
    # a 30 m drive, a cup 20 m away in the open; `nearest` weighs travel
    # plus the same smell check for both, so the wall decides.
    domain = ferret.paper_domain()

    def first(*extra):
        engine = ferret.Engine(domain, "ethanol-container", strategy="nearest")
        engine.perceive(
            [
                ferret.RobotPose(0.0, 0.0),
                ferret.ObjectPercept("gc-near", "garbage-can", at=(2.0, 0.0), properties={"shape": "garbage-can"}),
                ferret.ObjectPercept("cup-far", "cup", at=(0.0, 20.0), properties={"shape": "cup"}),
                *extra,
            ]
        )
        return engine.next_decision().candidate

    wall = ferret.PathCosts((0.0, 0.0), objects={"gc-near": 30.0, "cup-far": 20.0})
    assert (wall.from_, wall.objects, wall.locations) == ((0.0, 0.0), {"gc-near": 30.0, "cup-far": 20.0}, {})
    assert first() == "gc-near"
    assert first(wall) == "cup-far"
    # Measured elsewhere: not the robot's, straight lines again.
    assert first(ferret.PathCosts((1.0, 0.0), objects={"gc-near": 30.0})) == "gc-near"
    with pytest.raises(ferret.EngineError) as e:
        first(ferret.PathCosts((0.0, 0.0), objects={"gc-near": -1.0}))
    assert e.value.kind == "invalid-cost"
    with pytest.raises(ferret.EngineError) as e:
        first(ferret.PathCosts((0.0, 0.0), sectors={"attic": 1.0}))
    assert e.value.kind == "invalid"


def _two_bottles():
    # Two gas bottles either side of the robot, two locations each.
    return [
        ferret.RobotPose(0.0, 0.0),
        ferret.ObjectPercept(
            "gb-1", "gas-bottle", at=(5.0, 0.0), properties={"shape": "gas-bottle"}, viewpoints=[(4.0, 0.0), (6.0, 0.0)]
        ),
        ferret.ObjectPercept(
            "gb-2", "gas-bottle", at=(-5.0, 0.0), properties={"shape": "gas-bottle"}, viewpoints=[(-4.0, 0.0), (-6.0, 0.0)]
        ),
    ]


def test_legs_between_places_reach_the_engine():
    domain = ferret.paper_domain()

    def first(*extra, seed=1):
        engine = ferret.Engine(domain, "marked", strategy="lookahead", seed=seed)
        engine.perceive([*_two_bottles(), *extra])
        d = engine.next_decision()
        return d.args[1]

    # Four marks to look for, P = .5 each, equal look costs: the search
    # stops at the first mark seen, so an order's travel counts its legs
    # at weights 1, .5, .25, .125. Robot to A1 = gb-1/l1 or B1 = gb-2/l1
    # 4 m, to A2 or B2 6 m; A1-A2 and B1-B2 2 m, A1-B1 8 m, A1-B2 and
    # A2-B1 10 m, A2-B2 12 m. Without legs A1, A2, B1, B2 and B1, B2, A1, A2
    # tie (4 + 1 + 2.5 + .25 = 7.75): the seed breaks the tie. With a wall
    # making A1-A2 40 m, A1, B1, B2, A2 is best (4 + 4 + .5 + 1.5 = 10;
    # B1, B2, A1, A2 12.5, B1, A1, B2, A2 12, A1, B2, B1, A2 10.75,
    # A1 then A2 over 24), whatever the seed.
    wall = ferret.Legs([(("location", "gb-1/l1"), ("location", "gb-1/l2"), 40.0)])
    assert wall.legs == [(("location", "gb-1/l1"), ("location", "gb-1/l2"), 40.0)]
    seeds = range(1, 9)
    assert {first(seed=s) for s in seeds} == {"gb-1/l1", "gb-2/l1"}
    assert {first(wall, seed=s) for s in seeds} == {"gb-1/l1"}
    with pytest.raises(ValueError, match=r"leg 0: to is a place \(kind, name\) with kind 'location', 'object' or 'sector', not \"planet\""):
        ferret.Legs([(("object", "gb-1"), ("planet", "mars"), 1.0)])
    with pytest.raises(ferret.EngineError, match=r"leg 0 \(from object `gb-1` to object `gb-2`\): -1 is not a cost") as e:
        first(ferret.Legs([(("object", "gb-1"), ("object", "gb-2"), -1.0)]))
    assert (e.value.kind, e.value.percept_index) == ("invalid-cost", 3)
    with pytest.raises(ferret.EngineError) as e:
        first(ferret.Legs([(("object", "gb-1"), ("sector", "attic"), 1.0)]))
    assert e.value.kind == "invalid"


def test_bad_legs_are_refused_naming_the_leg():
    ok = (("object", "a"), ("object", "b"), 1.0)
    cases = [
        ("gb-1", TypeError, "legs is an iterable of legs (from_, to, cost), not a str"),
        (3, TypeError, "legs is an iterable of legs (from_, to, cost), not int"),
        # One leg not wrapped in a list: its first item is not a leg.
        (ok, TypeError, "leg 0: a leg is (from_, to, cost), not tuple ('object', 'a')"),
        ([ok, (("object", "a"), 1.0)], TypeError, "leg 1: a leg is (from_, to, cost)"),
        ([ok, (("object", 7), ("object", "b"), 1.0)], TypeError, "leg 1: from_ is a place (kind, name) of two str, not ('object', 7)"),
        ([("object", ("object", "b"), 1.0)], TypeError, "leg 0: from_ is a place (kind, name) of two str, not 'object'"),
        ([(("object", "a"), ("room", "b"), 1.0)], ValueError, "leg 0: to is a place (kind, name) with kind"),
        ([(("object", "a"), ("object", "b"), True)], TypeError, "leg 0: cost is a number of metres, not bool"),
        ([(("object", "a"), ("object", "b"), "1")], TypeError, "leg 0: cost is a number of metres, not str"),
    ]
    for legs, error, message in cases:
        with pytest.raises(error) as e:
            ferret.Legs(legs)
        assert str(e.value).startswith(message), (legs, str(e.value))
    # Any iterable of legs will do; an int cost is a float.
    made = ferret.Legs(leg for leg in [(("object", "a"), ("sector", "s"), 2)])
    assert made.legs == [(("object", "a"), ("sector", "s"), 2.0)]
