"""`ferret run --mcap`: the session log read back with the Python `mcap` reader.

Counts and values are checked against the run's own trace.jsonl (a second,
independent output of the same run), not against the log writer.
Needs the `mcap` package (and `mcap-protobuf-support` for the protobuf
channels) and a built `ferret` binary (`cargo build -p ferret-cli`).
"""

import json
import pathlib
import subprocess

import pytest

mcap_reader = pytest.importorskip("mcap.reader", reason="the `mcap` package is not installed")

ROOT = pathlib.Path(__file__).resolve().parents[2]

SCENE = ("protobuf", "foxglove.SceneUpdate", "protobuf")
CHANNELS = {
    "/map": SCENE,
    "/objects": SCENE,
    "/robot/path": SCENE,
    "/observations": SCENE,
    "/decisions": ("protobuf", "foxglove.Log", "protobuf"),
    "/candidates": ("json", "ferret.Candidate", "jsonschema"),
    "/engine/records": ("json", "ferret.TraceEvent", "jsonschema"),
    "/percepts": ("json", "ferret.Percepts", "jsonschema"),
}
ENGINE_EVENTS = {"perceived", "decided", "checked", "explored", "read"}
RUNS = [("gas-bottles", 2), ("gen-noise:15", 15), ("houses-noise:4", 4)]


def ferret_binary():
    for profile in ("debug", "release"):
        path = ROOT / "target" / profile / "ferret"
        if path.exists():
            return path
    return None


pytestmark = pytest.mark.skipif(
    ferret_binary() is None, reason="the ferret CLI is not built (cargo build -p ferret-cli)"
)


def run(tmp_path, scenario, seed):
    """Runs `ferret run --mcap`; returns (messages, summary, metadata, trace records)."""
    log = tmp_path / "log.mcap"
    subprocess.run(
        [ferret_binary(), "run", scenario, "--seed", str(seed), "--quiet",
         "--out", tmp_path, "--mcap", log],
        check=True,
        capture_output=True,
    )
    trace = [json.loads(x) for x in (tmp_path / "trace.jsonl").read_text().splitlines()]
    with open(log, "rb") as f:
        reader = mcap_reader.make_reader(f)
        summary = reader.get_summary()
        metadata = {m.name: m.metadata for m in reader.iter_metadata()}
        messages = [(ch.topic, msg) for _, ch, msg in reader.iter_messages(log_time_order=False)]
    return messages, summary, metadata, trace


def on(messages, topic):
    return [m for t, m in messages if t == topic]


@pytest.mark.parametrize("scenario,seed", RUNS)
def test_channels_schemas_and_metadata(tmp_path, scenario, seed):
    _, summary, metadata, _ = run(tmp_path, scenario, seed)
    got = {
        c.topic: (c.message_encoding, summary.schemas[c.schema_id].name,
                  summary.schemas[c.schema_id].encoding)
        for c in summary.channels.values()
    }
    assert got == CHANNELS
    session = metadata["ferret.session"]
    assert (session["scenario"], session["seed"]) == (scenario, str(seed))


@pytest.mark.parametrize("scenario,seed", RUNS)
def test_records_and_decisions_match_the_trace(tmp_path, scenario, seed):
    messages, summary, _, trace = run(tmp_path, scenario, seed)
    engine = [r for r in trace if r["event"] in ENGINE_EVENTS]
    records = [json.loads(m.data) for m in on(messages, "/engine/records")]
    assert records == engine
    decided = [r for r in engine if r["event"] == "decided"]
    decisions = on(messages, "/decisions")
    assert len(decisions) == len(decided)
    # Decision k is logged in its step's second.
    assert [m.log_time // 10**9 for m in decisions] == [r["step"] for r in decided]
    # The summary's statistics agree with the messages read.
    counts = {c.topic: summary.statistics.channel_message_counts.get(c.id, 0)
              for c in summary.channels.values()}
    assert counts["/decisions"] == len(decided)
    assert counts["/engine/records"] == len(engine)
    assert counts["/percepts"] == 0  # `ferret run` logs the world, not the percepts


@pytest.mark.parametrize("scenario,seed", RUNS)
def test_candidate_values_equal_the_trace(tmp_path, scenario, seed):
    messages, _, _, trace = run(tmp_path, scenario, seed)
    want = []
    for r in trace:
        if r["event"] == "perceived":
            want += [(c["object"], c["p"]) for c in r["new_candidates"] + r["decided"]]
        elif r["event"] == "decided":
            want += [(c["object"], c["p"]) for c in r["candidates"]]
        elif r["event"] == "checked":
            want.append((r["candidate"], r["p"]))
    got = [(s["object"], s["p"]) for s in map(json.loads, (m.data for m in on(messages, "/candidates")))]
    assert got == want
    assert got


def test_decisions_decode_as_foxglove_logs(tmp_path):
    decoder = pytest.importorskip(
        "mcap_protobuf.decoder", reason="the `mcap-protobuf-support` package is not installed"
    )
    log = tmp_path / "log.mcap"
    subprocess.run(
        [ferret_binary(), "run", "--quiet", "--out", tmp_path, "--mcap", log],
        check=True,
        capture_output=True,
    )
    with open(log, "rb") as f:
        reader = mcap_reader.make_reader(f, decoder_factories=[decoder.DecoderFactory()])
        texts = [d.message for _, _, _, d in reader.iter_decoded_messages(topics=["/decisions"])]
        f.seek(0)
        reader = mcap_reader.make_reader(f, decoder_factories=[decoder.DecoderFactory()])
        last = {}
        for _, _, _, update in reader.iter_decoded_messages(topics=["/objects"]):
            for e in update.entities:
                last[e.id] = {kv.key: kv.value for kv in e.metadata}["fate"]
    # The default run is the paper's Figure 3: five checks, gb-3 the answer.
    assert [t.split(" ")[1] for t in texts] == ["1", "2", "3", "4", "5", "6"]
    assert "gb-3 is the answer" in texts[-1]
    assert last["object/gb-3"] == "found"
