"""Hostile input: each raises its typed exception, the engine's state is
left unchanged, and nothing crashes the interpreter."""

import math

import pytest

import ferret


@pytest.fixture
def engine(marked):
    e = ferret.Engine(marked, "marked", seed=1)
    e.perceive([ferret.ObjectPercept("gb-1", "gas-bottle")])
    return e


def state(e):
    return [(c.id, c.p, c.state) for c in e.candidates()]


# (percept, the EngineError kind the engine refuses it with)
BAD_PERCEPTS = [
    (ferret.Observation("colour", ["gb-1"], True), "unknown-feature"),
    (ferret.Observation("marked", ["gb-1"], True), "unknown-feature"),  # complex
    (ferret.Observation("observed-mark", ["gb-1"], True), "wrong-arity"),
    (ferret.Observation("observed-mark", ["gb-1", "gb-1/l1"], "purple"), "unknown-value"),
    (ferret.Observation("observed-mark", ["nobody", "nobody/l1"], True), "unknown-object"),
    (ferret.Belief("observed-mark", ["gb-1", "gb-1/l1"], True, 1.5), "probability-out-of-range"),
    (ferret.Belief("observed-mark", ["gb-1", "gb-1/l1"], True, math.nan), "probability-out-of-range"),
    (ferret.ObjectPercept("gb-2", "gas-bottle", at=(math.nan, 0.0)), "invalid-position"),
    (ferret.ObjectPercept("gb-2", "gas-bottle", at=(math.inf, 0.0)), "invalid-position"),
    (ferret.ObjectPercept("gb-2", "gas-bottle", at=(1e39, 0.0)), "invalid-position"),  # past f32
    (ferret.RobotPose(math.nan, 1.0), "invalid-position"),
    (ferret.Sector("hall", at=(0.0, math.inf)), "invalid-position"),
    (ferret.ObjectPercept("", "gas-bottle"), "invalid"),
]


@pytest.mark.parametrize("percept,kind", BAD_PERCEPTS)
def test_bad_percept_is_refused_whole(engine, percept, kind):
    before = state(engine)
    ok = ferret.ObjectPercept("gb-9", "gas-bottle")
    with pytest.raises(ferret.EngineError) as e:
        engine.perceive([ok, percept])
    assert e.value.kind == kind
    assert e.value.percept_index == 1
    assert isinstance(e.value, ferret.FerretError)
    # Validated as a whole: gb-9 was not added either.
    assert state(engine) == before


def test_unknown_action(engine):
    with pytest.raises(ferret.EngineError) as e:
        engine.report(999, [])
    assert e.value.kind == "unknown-action"
    assert e.value.action == 999
    assert "999" in str(e.value)


def test_report_must_answer_the_check(engine):
    check = engine.next_decision()
    other = "gb-1/l1" if check.args[1] != "gb-1/l1" else "gb-1/l2"
    with pytest.raises(ferret.EngineError) as e:
        engine.report(check, [ferret.Observation("observed-mark", ["gb-1", other], True)])
    assert e.value.kind == "unanswered"
    # Still pending: the right answer is taken.
    assert engine.report(check, [check.answer(True)]) is True


def test_cancelled_action(marked):
    # A percept completes the match while a check is in flight: the check
    # is cancelled, and its report is refused as such.
    e = ferret.Engine(marked, "marked", seed=1)
    e.perceive([ferret.ObjectPercept("gb-1", "gas-bottle")])
    check = e.next_decision()
    e.perceive([ferret.Observation("observed-mark", ["gb-1", check.args[1]], True)])
    assert e.next_decision().kind == "found"
    with pytest.raises(ferret.EngineError) as err:
        e.report(check, [check.answer(True)])
    assert err.value.kind == "cancelled"


@pytest.mark.parametrize(
    "call",
    [
        lambda e: e.perceive([42]),
        lambda e: e.perceive([None]),
        lambda e: e.perceive(ferret.ObjectPercept("x", "y")),  # not in a list
        lambda e: e.perceive("gb-1"),
        lambda e: e.perceive(7),
        lambda e: e.report("one", []),
        lambda e: e.report(-1, []),
        lambda e: e.report(e.next_decision(), [ferret.Domain]),
    ],
)
def test_wrong_types_raise_type_error(engine, call):
    before = state(engine)
    with pytest.raises(TypeError):
        call(engine)
    assert state(engine) == before


@pytest.mark.parametrize(
    "make,error",
    [
        (lambda: ferret.Observation("f", ["a"], 1), TypeError),
        (lambda: ferret.Observation("f", ["a"], None), TypeError),
        (lambda: ferret.Observation("f", "a", True), TypeError),  # a str is not a list of args
        (lambda: ferret.Belief("f", ["a"], ferret.UNDECIDED, 0.5), TypeError),
        (lambda: ferret.ObjectPercept("a", "b", at=(1.0,)), ValueError),  # a pair of the wrong length
        (lambda: ferret.ObjectPercept("a", "b", at="here"), TypeError),
        (lambda: ferret.ObjectPercept("a", "b", properties={"shape": 3}), TypeError),
        (lambda: ferret.ObjectPercept("a", "b", properties=5), TypeError),
        (lambda: ferret.RobotPose("x", 0.0), TypeError),
        (lambda: ferret.Coverage("hall", "half"), TypeError),
        (lambda: ferret.Engine("not a domain", "q"), TypeError),
    ],
)
def test_bad_construction_raises(make, error):
    with pytest.raises(error):
        make()


def test_check_answer_refuses_a_bad_value(engine):
    check = engine.next_decision()
    with pytest.raises(TypeError):
        check.answer(3)


@pytest.mark.parametrize(
    "kwargs,setting",
    [
        ({"query": "nope"}, "query"),
        ({"strategy": "nope"}, "strategy"),
        ({"checks": "sometimes"}, "checks"),
        ({"target": "several"}, "target"),
    ],
)
def test_bad_settings_raise_config_error(marked, kwargs, setting):
    query = kwargs.pop("query", "marked")
    with pytest.raises(ferret.ConfigError) as e:
        ferret.Engine(marked, query, **kwargs)
    assert e.value.setting == setting
    assert isinstance(e.value, ferret.FerretError)


def test_bad_engine_setting_is_an_engine_error(marked):
    with pytest.raises(ferret.EngineError) as e:
        ferret.Engine(marked, "marked", max_undecided=0)
    assert e.value.kind == "invalid-config"


def test_a_panic_becomes_internal_error():
    with pytest.raises(ferret.InternalError) as e:
        ferret._native._panic_for_test()
    assert "deliberate panic" in str(e.value)
    assert isinstance(e.value, ferret.FerretError)
