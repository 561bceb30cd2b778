"""ferret.Client: a served session behaves as the in-process Engine.

The second method every served result is checked against is an
in-process ``ferret.Engine`` given the same inputs, decision by decision.
Servers are ``target/debug/ferret`` of this checkout (or ``$FERRET_BIN``),
over stdio or TCP on an ephemeral loopback port; nothing leaves loopback.
"""

from __future__ import annotations

import json
import os
import pathlib
import random
import re
import signal
import socket
import subprocess
import threading

import pytest

import ferret
from ferret.client import Session

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def binary():
    path = os.environ.get("FERRET_BIN") or str(ROOT / "target" / "debug" / "ferret")
    if not os.access(path, os.X_OK):
        pytest.fail(f"no ferret binary at {path}: `cargo build -p ferret-cli` (or set FERRET_BIN)")
    return path


@pytest.fixture
def client(binary):
    with ferret.Client.spawn(binary, timeout=20.0) as c:
        yield c


class Listening:
    """A `ferret serve --listen 127.0.0.1:0`, its port read from stderr."""

    def __init__(self, binary, *args):
        self.process = subprocess.Popen(
            [binary, "serve", "--listen", "127.0.0.1:0", *args],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
        )
        line = self.process.stderr.readline().decode()
        m = re.search(r"listening on 127\.0\.0\.1:(\d+)", line)
        assert m, f"ferret serve said {line!r}"
        self.port = int(m.group(1))

    def stop(self):
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGTERM)
            self.process.wait(timeout=20)
        self.process.stderr.close()


@pytest.fixture
def listening(binary):
    servers = []

    def start(*args):
        s = Listening(binary, *args)
        servers.append(s)
        return s

    yield start
    for s in servers:
        s.stop()


# --- one line switches the engine --------------------------------------------


def readme_example(make):
    """The README's Python example, its Engine made by `make`."""
    domain = ferret.paper_domain()
    engine = make(domain, "marked", seed=1, checks="perfect")
    engine.perceive([ferret.ObjectPercept("gb-1", "gas-bottle")])
    check = engine.next_decision()
    reading = engine.report(check, [check.answer(True)])
    found = engine.next_decision()
    return check, reading, found, engine.trace()


def test_the_readme_example_runs_the_same_through_the_client(client):
    here = readme_example(ferret.Engine)
    served = readme_example(client.open)
    assert type(served[0]) is ferret.Check and served[0].kind == "check"
    assert attributes(served[0]) == attributes(here[0])
    assert served[1] is here[1] is True
    assert type(served[2]) is ferret.Found and served[2].object == here[2].object == "gb-1"
    assert served[3] == here[3]


# --- a world that answers checks, driving both engines -----------------------

VALUES = {
    "shape": ["gas-bottle", "box", "cup", "garbage-can", "bottle"],
    "smell": ["ethanol", "garbage", "none"],
    "content": ["tea", "coffee", "water", "ethanol"],
}


class World:
    """Seeded objects and readings: truths drawn once per fact, each look
    undecided with p 0.15 and wrong with p 0.1, an object appearing late."""

    def __init__(self, seed):
        self.rng = random.Random(seed)
        classes = ["gas-bottle", "cup", "garbage-can", "box"]
        self.objects = [
            ferret.ObjectPercept(
                f"o-{i}",
                self.rng.choice(classes),
                at=(self.rng.uniform(-5, 5), self.rng.uniform(-5, 5)),
                properties={"shape": "cup"} if i == 1 else None,
            )
            for i in range(self.rng.randint(2, 4))
        ]
        self.late = ferret.ObjectPercept("late", "cup", at=(3.0, -1.0))
        self.sectors = [ferret.Sector("kitchen", at=(2.0, 2.0)), ferret.Sector("hall", (-3.0, 0.5))]
        self.truth = {}

    def start(self):
        # Probabilities of 17 digits: they must cross the wire to the bit.
        o = self.objects[0].id
        belief = ferret.Belief("observed-mark", [o, f"{o}/l1"], True, self.rng.uniform(0.6, 0.9))
        return [*self.objects, *self.sectors, ferret.RobotPose(0.0, 0.0), belief]

    def read(self, check):
        fact = (check.simple_feature, tuple(check.args))
        values = VALUES.get(check.simple_feature, [True, False])
        if fact not in self.truth:
            self.truth[fact] = self.rng.choice(values)
        roll = self.rng.random()
        if roll < 0.15:
            return ferret.UNDECIDED
        if roll < 0.25:
            return self.rng.choice([v for v in values if v != self.truth[fact]])
        return self.truth[fact]

    def answer(self, decision, step):
        """The percepts that report `decision` (the in-process one)."""
        if decision.kind == "check":
            out = [decision.answer(self.read(decision))]
            first = decision.robot_actions[0].at if decision.robot_actions else []
            if first and first[0]:
                out.append(ferret.RobotPose(*first[0]))
        else:
            seen = self.rng.choice([self.rng.uniform(0.3, 0.7), 1.0])
            out = [ferret.Coverage(decision.sector, seen), ferret.RobotPose(*decision.at)]
        if step == 3:
            out.append(self.late)
        return out


def attributes(obj):
    """Every public attribute of a native object, nested ones as dicts."""
    if isinstance(obj, list):
        return [attributes(x) for x in obj]
    if isinstance(obj, tuple):
        return tuple(attributes(x) for x in obj)
    if obj is None or isinstance(obj, (bool, int, float, str)) or obj is ferret.UNDECIDED:
        return obj
    return {
        n: attributes(getattr(obj, n))
        for n in dir(obj)
        if not n.startswith("_") and not callable(getattr(obj, n))
    }


def lockstep(here, served, world, limit=120):
    """Drives both engines with one world, comparing at every step; returns
    the steps taken and the final decision."""
    start = world.start()
    assert here.perceive(start) is None and served.perceive(start) is None
    for step in range(limit):
        d, s = here.next_decision(), served.next_decision()
        assert type(s) is type(d) and attributes(s) == attributes(d), f"step {step}"
        assert attributes(served.pending()) == attributes(here.pending())
        if d.kind not in ("check", "explore"):
            return step, d
        percepts = world.answer(d, step)
        # Report with the served decision object on one side, the id on the
        # other: both are accepted.
        r_here, r_served = here.report(d, percepts), served.report(s.action, percepts)
        assert r_served is r_here or r_served == r_here, f"step {step}"
        assert attributes(served.candidates()) == attributes(here.candidates()), f"step {step}"
    raise AssertionError(f"no end in {limit} steps")


CASES = [
    (seed, query, strategy)
    for seed in range(4)
    for query, strategy in [
        ("marked", "paper"),
        ("marked-gas-bottle", "ratio"),
        ("ethanol-container", "paper"),
        ("tea-cup", "nearest"),
    ]
]


@pytest.mark.parametrize("seed,query,strategy", CASES)
def test_a_served_search_is_the_in_process_one_decision_by_decision(client, seed, query, strategy):
    domain = ferret.paper_domain()
    here = ferret.Engine(domain, query, seed=seed, strategy=strategy, max_undecided=2)
    with client.open(domain, query, seed=seed, strategy=strategy, max_undecided=2) as served:
        steps, last = lockstep(here, served, World(seed))
        assert steps >= 1
        assert served.strategy == here.strategy
        assert (served.observations, served.evaluations) == (here.observations, here.evaluations)
        assert served.trace() == here.trace()
        # The same records, as JSON lines (keys sorted by the server).
        lines = [json.loads(x) for x in served.trace_json_lines().splitlines()]
        assert lines == [json.loads(x) for x in here.trace_json_lines().splitlines()]
        assert served.trace_json_lines().endswith("\n")


def test_a_trace_fetched_often_enough_is_whole_and_a_gap_is_warned(binary):
    """With ``--max-trace-records 3``, fetching after every call keeps the
    whole trace (no call makes more than 3 records here); fetching once at
    the end gives the in-process trace's last 3 records and a warning that
    names the records dropped."""
    domain = ferret.paper_domain()
    here = ferret.Engine(domain, "ethanol-container", seed=1, max_undecided=2)
    with ferret.Client.spawn(binary, args=["--max-trace-records", "3"]) as c:
        often = c.open(domain, "ethanol-container", seed=1, max_undecided=2)
        late = c.open(domain, "ethanol-container", seed=1, max_undecided=2)
        world = World(1)
        start = world.start()
        for e in (here, often, late):
            e.perceive(start)
        often.trace()
        for step in range(40):
            d = here.next_decision()
            for e in (often, late):
                e.next_decision()
            often.trace()
            if d.kind not in ("check", "explore"):
                break
            percepts = world.answer(d, step)
            for e in (here, often, late):
                e.report(d.action, percepts)
            often.trace()
        whole = here.trace()
        assert len(whole) > 3
        assert often.trace() == whole
        with pytest.warns(RuntimeWarning, match=rf"dropped trace records 0\.\.{len(whole) - 4} "):
            assert late.trace() == whole[-3:]


def test_the_in_process_trace_dicts_are_its_json_lines_to_the_bit():
    """The reference the served traces are compared with: Engine.trace()
    once parsed its lines with serde_json's default float parsing, one unit
    off json.loads now and then (0.9408 for 0.9407999999999999)."""
    for seed in range(4):
        engine = ferret.Engine(ferret.paper_domain(), "ethanol-container", seed=seed)
        world = World(seed)
        engine.perceive(world.start())
        for step in range(30):
            d = engine.next_decision()
            if d.kind not in ("check", "explore"):
                break
            engine.report(d, world.answer(d, step))
        assert engine.trace() == [json.loads(x) for x in engine.trace_json_lines().splitlines()]


def test_the_decision_kinds_explore_undecided_and_failed_come_through(client):
    """A hand-written search: no candidate yet (explore, reported None),
    an object whose every look is undecided (UNDECIDED, not None), until
    the search fails."""
    domain = ferret.paper_domain()
    logs = []
    for make in (ferret.Engine, client.open):
        engine = make(domain, "marked", seed=3, target="unique", max_undecided=1)
        engine.perceive([ferret.Sector("room", at=(1.0, 1.0))])
        log = []
        for step in range(40):
            d = engine.next_decision()
            if d.kind == "explore":
                r = engine.report(d, [ferret.Coverage(d.sector, 1.0)])
                if step == 0:
                    engine.perceive([ferret.ObjectPercept("a", "thing", at=(1.0, 0.0))])
            elif d.kind == "check":
                r = engine.report(d, [d.answer(ferret.UNDECIDED)])
            else:
                log.append((attributes(d), "end"))
                break
            log.append((attributes(d), r))
        logs.append(log)
    assert logs[1] == logs[0]
    kinds = [d["kind"] for d, _ in logs[0]]
    assert kinds[0] == "explore" and "check" in kinds and kinds[-1] == "failed"
    readings = {d["kind"]: r for d, r in logs[1][:-1]}
    assert readings["explore"] is None and readings["check"] is ferret.UNDECIDED


def test_a_session_has_the_engine_interface():
    engine = {n for n in dir(ferret.Engine) if not n.startswith("_")}
    # `viewpoints` has no method in the protocol (v1).
    assert engine - {"viewpoints"} <= set(dir(Session))
    assert {"close", "explain", "session"} <= set(dir(Session))


# --- errors: the in-process classes, and ServerError for the protocol's ------


def raised(f):
    with pytest.raises(ferret.FerretError) as info:
        f()
    return info.value


def test_engine_errors_are_the_in_process_ones(client):
    domain = ferret.paper_domain()
    here = ferret.Engine(domain, "marked")
    served = client.open(domain, "marked")
    bad = [
        lambda e: e.report(99),
        lambda e: e.perceive([ferret.Sector("s"), ferret.Observation("no-such", ["x"], True)]),
        lambda e: e.perceive([ferret.Belief("observed-mark", ["o", "o/l1"], True, 1.5)]),
        lambda e: e.perceive([ferret.PathCosts((0.0, 0.0), objects={"nobody": 1.0})]),
    ]
    for f in bad:
        a, b = raised(lambda: f(here)), raised(lambda: f(served))
        assert type(b) is ferret.EngineError
        fields = ("kind", "percept_index", "action")
        assert [getattr(b, f) for f in fields] == [getattr(a, f) for f in fields]
        assert str(b) == str(a)
        assert b.code == -32001 and b.data["engine_kind"] == a.kind
    # The session goes on unchanged.
    served.perceive([ferret.ObjectPercept("gb-1", "gas-bottle")])
    assert served.next_decision().kind == "check"


def test_path_costs_reach_a_served_engine(client):
    # A wall makes the can 2 m away a 30 m drive: `nearest` turns to the
    # cup, served as in process.
    domain = ferret.paper_domain()
    here = ferret.Engine(domain, "ethanol-container", strategy="nearest")
    served = client.open(domain, "ethanol-container", strategy="nearest")
    percepts = [
        ferret.RobotPose(0.0, 0.0),
        ferret.ObjectPercept("gc-near", "garbage-can", at=(2.0, 0.0), properties={"shape": "garbage-can"}),
        ferret.ObjectPercept("cup-far", "cup", at=(0.0, 20.0), properties={"shape": "cup"}),
        ferret.PathCosts((0.0, 0.0), objects={"gc-near": 30.0, "cup-far": 20.0}),
    ]
    for engine in (here, served):
        engine.perceive(percepts)
    assert served.next_decision().candidate == here.next_decision().candidate == "cup-far"


def test_legs_reach_a_served_engine(client):
    # The same legs, in process and served: the same first check, which the
    # legs changed (tests/test_engine.py).
    domain = ferret.paper_domain()
    here = ferret.Engine(domain, "marked", strategy="lookahead", seed=1)
    served = client.open(domain, "marked", strategy="lookahead", seed=1)
    percepts = [
        ferret.RobotPose(0.0, 0.0),
        ferret.ObjectPercept("gb-1", "gas-bottle", at=(5.0, 0.0), viewpoints=[(4.0, 0.0), (6.0, 0.0)]),
        ferret.ObjectPercept("gb-2", "gas-bottle", at=(-5.0, 0.0), viewpoints=[(-4.0, 0.0), (-6.0, 0.0)]),
        ferret.Legs([(("location", "gb-1/l1"), ("location", "gb-1/l2"), 40.0)]),
    ]
    for engine in (here, served):
        engine.perceive(percepts)
    a, b = here.next_decision(), served.next_decision()
    assert (b.candidate, b.args) == (a.candidate, a.args)


def test_config_errors_name_their_setting(client):
    domain = ferret.paper_domain()
    for kwargs, setting in [
        ({"query": "nope"}, "query"),
        ({"strategy": "nope"}, "strategy"),
        ({"checks": "nope"}, "checks"),
        ({"target": "nope"}, "target"),
    ]:
        args = {"query": "marked", **kwargs}
        query = args.pop("query")
        a = raised(lambda: ferret.Engine(domain, query, **args))
        b = raised(lambda: client.open(domain, query, **args))
        assert type(a) is type(b) is ferret.ConfigError
        assert a.setting == b.setting == setting
        assert b.code == -32006


def test_max_undecided_is_read_as_the_engine_key(client):
    """A served `max_undecided` is `ferret run --engine max-undecided=N`:
    out of 1..=100000 it is a ConfigError naming `engine` (in-process, 0
    is an EngineError `invalid-config` and 10**9 is taken)."""
    domain = ferret.paper_domain()
    for n in (0, 10**9):
        e = raised(lambda: client.open(domain, "marked", max_undecided=n))
        assert (type(e), e.setting, e.code) == (ferret.ConfigError, "engine", -32006)
    opened = client.open(domain, "marked", max_undecided=100000)
    # No strategy named: the engine's default, as in-process (the paper
    # domain declares noisy sensors and readings are weighed by them:
    # ratio; with perfect checks, lookahead).
    assert opened.strategy == ferret.Engine(domain, "marked").strategy == "ratio"
    assert opened.default_why == ferret.Engine(domain, "marked").default_why
    assert opened.default_why.startswith("the best measured criterion with noisy sensors")
    perfect = client.open(domain, "marked", checks="perfect")
    assert perfect.strategy == ferret.Engine(domain, "marked", checks="perfect").strategy
    assert perfect.strategy == "lookahead"
    assert client.open(domain, "marked", strategy="ratio").default_why is None


@pytest.mark.parametrize(
    "code,data,cls,attrs",
    [
        (-32001,
         {"kind": "engine", "engine_kind": "unknown-action", "percept_index": None, "action": 7},
         ferret.EngineError, {"kind": "unknown-action", "action": 7, "percept_index": None}),
        (-32006, {"kind": "config", "setting": "engine", "engine_kind": "invalid-config"},
         ferret.EngineError, {"kind": "invalid-config"}),
        (-32006, {"kind": "config", "setting": "checks"}, ferret.ConfigError,
         {"setting": "checks"}),
        (-32002, {"kind": "domain", "diagnostics": [], "rendered": "R"}, ferret.DomainError,
         {"diagnostics": []}),
        (-32603, {"kind": "internal"}, ferret.InternalError, {}),
        (-32003, {"kind": "session", "session": "s4"}, ferret.ServerError, {}),
        (-32004, {"kind": "limit", "limit": "sessions", "max": 2}, ferret.ServerError, {}),
        (-32005, {"kind": "auth"}, ferret.ServerError, {}),
        (-32700, {"kind": "parse"}, ferret.ServerError, {}),
        (-32600, {"kind": "invalid-request"}, ferret.ServerError, {}),
    ],
)
def test_each_error_reply_becomes_its_class(code, data, cls, attrs):
    e = ferret.client._from_reply({"code": code, "message": "m", "data": data})
    assert type(e) is cls and isinstance(e, ferret.FerretError)
    assert (e.code, e.data) == (code, data)
    assert {k: getattr(e, k) for k in attrs} == attrs
    assert str(e) == ("R" if code == -32002 else "m")


def test_domain_errors_carry_the_same_diagnostics(client):
    text = "feature f(?x : object) by nowhere(?x);\nquery q = find(object(?x)):(<g(?x)>)."
    a = raised(lambda: ferret.Domain.parse(text))
    b = raised(lambda: client.call("open", {"domain": {"text": text}, "query": "q"}))
    assert type(b) is ferret.DomainError and b.code == -32002
    assert b.diagnostics and all(type(d) is ferret.Diagnostic for d in b.diagnostics)
    assert attributes(b.diagnostics) == attributes(a.diagnostics)
    assert "nowhere" in str(b)


def test_protocol_errors_are_server_errors(binary):
    limits = ["--max-sessions-per-connection", "1", "--max-candidates", "2"]
    with ferret.Client.spawn(binary, args=limits) as c:
        s = c.open(ferret.paper_domain(), "marked")
        e = raised(lambda: c.open(ferret.paper_domain(), "marked"))
        assert type(e) is ferret.ServerError and isinstance(e, ferret.FerretError)
        assert (e.code, e.data["limit"], e.data["max"]) == (-32004, "sessions_per_connection", 1)
        objects = [ferret.ObjectPercept(f"o{i}", "box") for i in range(3)]
        e = raised(lambda: s.perceive(objects))
        assert (e.code, e.data["limit"]) == (-32004, "candidates")
        assert s.candidates() == []  # refused whole
        e = raised(lambda: c.call("no_such_method", {}))
        assert (type(e), e.code, e.data["method"]) == (ferret.ServerError, -32601, "no_such_method")
        e = raised(lambda: c.call("open", {"query": "marked", "colour": 1}))
        assert (e.code, e.data["field"]) == (-32602, "colour")
        e = raised(lambda: s.perceive([ferret.RobotPose(float("nan"), 0.0)]))
        assert (type(e), e.code, e.data["kind"]) == (ferret.ServerError, None, "encode")
        s.close()
        s.close()  # again: nothing
        e = raised(s.next_decision)
        assert (type(e), e.code) == (ferret.ServerError, -32003)
        assert c.status()["sessions"] == 0  # the client goes on


def test_a_message_over_the_limit_is_refused_and_the_client_goes_on(binary):
    """The server answers a line over max_message_bytes with id null: the
    client takes it as its request's reply, not as a broken stream."""
    # The paper's domain text (about 8 kB) passes, 1000 objects do not.
    with ferret.Client.spawn(binary, args=["--max-message-bytes", "20000"]) as c:
        s = c.open(ferret.paper_domain(), "marked")
        many = [ferret.ObjectPercept(f"object-{i}", "gas-bottle") for i in range(1000)]
        e = raised(lambda: s.perceive(many))
        assert (type(e), e.code, e.data["limit"], e.data["max"]) == (
            ferret.ServerError, -32004, "message_bytes", 20000)
        assert not c.closed
        s.perceive(many[:2])
        assert [x.id for x in s.candidates()] == ["object-0", "object-1"]


def test_wrong_argument_types_are_type_errors_as_in_process(client):
    domain = ferret.paper_domain()
    here, served = ferret.Engine(domain, "marked"), client.open(domain, "marked")
    for call in [
        lambda e: e.perceive(ferret.Sector("s")),
        lambda e: e.perceive("abc"),
        lambda e: e.perceive(3),
        lambda e: e.perceive([ferret.Sector("s"), "x"]),
        lambda e: e.report("x"),
        lambda e: e.report(-1),
    ]:
        with pytest.raises(TypeError) as a:
            call(here)
        with pytest.raises(TypeError) as b:
            call(served)
        assert str(b.value) == str(a.value)


# --- transports, status, a server that dies -----------------------------------


def test_status_over_tcp_and_stdio(client, listening):
    server = listening()
    with ferret.Client.connect("127.0.0.1", server.port) as tcp:
        for c in (client, tcp):
            st = c.status()
            assert (st["protocol"], st["version"], st["sessions"]) == (1, ferret.__version__, 0)
            s = c.open(ferret.paper_domain(), "marked")
            assert c.status()["sessions"] == 1
            s.close()
            assert c.status()["sessions"] == 0
    assert tcp.closed


def test_a_token_is_sent_first(binary, listening, tmp_path):
    token = tmp_path / "token"
    token.write_text("s3cret\n")
    server = listening("--token-file", str(token))
    with ferret.Client.connect("127.0.0.1", server.port) as c:
        e = raised(c.status)
        assert (type(e), e.code) == (ferret.ServerError, -32005)
    e = raised(lambda: ferret.Client.connect("127.0.0.1", server.port, token="wrong"))
    assert e.code == -32005
    with ferret.Client.connect("127.0.0.1", server.port, token="s3cret") as c:
        assert c.status()["protocol"] == 1


def test_a_killed_server_raises_server_error_not_a_hang(binary, listening):
    c = ferret.Client.spawn(binary, timeout=20.0)
    s = c.open(ferret.paper_domain(), "marked")
    c.process.kill()
    c.process.wait()
    e = raised(s.next_decision)
    assert type(e) is ferret.ServerError and e.data["kind"] == "transport"
    assert "ended" in str(e)
    assert c.closed
    e = raised(c.status)  # and stays closed
    assert type(e) is ferret.ServerError
    c.close()

    server = listening()
    c = ferret.Client.connect("127.0.0.1", server.port, timeout=20.0)
    s = c.open(ferret.paper_domain(), "marked")
    server.process.kill()
    server.process.wait()
    e = raised(s.next_decision)
    assert type(e) is ferret.ServerError and e.data["kind"] == "transport"
    c.close()


def test_a_silent_server_times_out():
    """A peer that accepts and never answers: the call raises after the
    timeout (0.2 s here) instead of waiting forever."""
    with socket.socket() as listener:
        listener.bind(("127.0.0.1", 0))
        listener.listen(1)
        port = listener.getsockname()[1]
        accepted = []
        t = threading.Thread(target=lambda: accepted.append(listener.accept()[0]))
        t.start()
        c = ferret.Client.connect("127.0.0.1", port, timeout=0.2)
        e = raised(c.status)
        assert (type(e), e.code, e.data["kind"]) == (ferret.ServerError, None, "timeout")
        assert c.closed
        t.join()
        accepted[0].close()


def test_spawn_finds_the_binary_by_env_and_says_when_it_cannot(binary, monkeypatch):
    monkeypatch.setenv("FERRET_BIN", binary)
    with ferret.Client.spawn() as c:
        assert c.status()["protocol"] == 1
    monkeypatch.setenv("FERRET_BIN", "")
    monkeypatch.setenv("PATH", "")
    e = raised(ferret.Client.spawn)
    assert type(e) is ferret.ServerError and "FERRET_BIN" in str(e)
    e = raised(lambda: ferret.Client.spawn("/nonexistent/ferret"))
    assert type(e) is ferret.ServerError and "/nonexistent/ferret" in str(e)


def test_a_refused_connection_is_a_server_error():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]  # bound, not listening: refused
        e = raised(lambda: ferret.Client.connect("127.0.0.1", port, timeout=5.0))
    assert type(e) is ferret.ServerError and str(port) in str(e)


# --- the docs' examples -----------------------------------------------------

PROTOCOL = ROOT / "docs" / "protocol.md"


def clients_section():
    text = PROTOCOL.read_text()
    return text[text.index("\n## Clients") :]


def test_the_python_example_of_the_docs_runs(binary, monkeypatch, capsys):
    monkeypatch.setenv("FERRET_BIN", binary)
    blocks = re.findall(r"```python\n(.*?)```", clients_section(), re.S)
    assert blocks == [(ROOT / "python" / "examples" / "client" / "search.py").read_text()]
    exec(compile(blocks[0], "docs/protocol.md ## Clients", "exec"), {})
    assert "found gb-1" in capsys.readouterr().out


SHELL = ROOT / "python" / "examples" / "client" / "search.sh"


def test_the_shell_client_of_the_docs_is_the_example_and_runs(binary):
    blocks = re.findall(r"```sh\n(.*?)```", clients_section(), re.S)
    assert SHELL.read_text() in blocks
    out = subprocess.run(
        ["bash", str(SHELL)],
        env={**os.environ, "FERRET_BIN": binary},
        capture_output=True,
        text=True,
        timeout=60,
        check=True,
    ).stdout
    assert out.splitlines()[-1] == "found gb-1"
