"""ferret.sim.run, and the trace as dicts equal to the Rust JSON lines."""

import json
import os
import pathlib
import subprocess
import threading

import pytest

import ferret

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_gas_bottles_seed_7_finds_gb3():
    # ferret-sim's crate doctest: the same scenario and seed find gb-3.
    r = ferret.sim.run("gas-bottles", seed=7)
    assert (r.outcome, r.answer, r.success) == ("found", "gb-3", True)
    assert r.reason is None
    assert r.scenario == "gas-bottles"
    assert len(r.records) > 10


def test_records_equal_the_json_lines():
    r = ferret.sim.run("gas-bottles", seed=7)
    lines = r.json_lines.splitlines()
    assert r.records == [json.loads(line) for line in lines]
    assert r.records[0]["event"] == "start"


def test_engine_trace_equals_its_json_lines(example2):
    e = ferret.Engine(example2, "marked", seed=42)
    e.perceive([ferret.ObjectPercept("box-1", "box", viewpoints=[(0.0, 1.0), (1.0, 1.0)])])
    check = e.next_decision()
    e.report(check, [check.answer(False)])
    records = e.trace()
    assert records == [json.loads(line) for line in e.trace_json_lines().splitlines()]
    assert len(records) >= 3
    assert {"perceived", "decided", "checked"} <= {r["event"] for r in records}


def ferret_binary():
    for profile in ("debug", "release"):
        path = ROOT / "target" / profile / "ferret"
        if path.exists():
            return path
    return None


@pytest.mark.skipif(ferret_binary() is None, reason="the ferret CLI is not built")
def test_records_equal_ferret_run_trace(tmp_path):
    # A second, independent path: the CLI's trace.jsonl of the same run.
    subprocess.run(
        [ferret_binary(), "run", "gas-bottles", "--seed", "7", "--quiet", "--out", tmp_path],
        check=True,
        capture_output=True,
    )
    lines = (tmp_path / "trace.jsonl").read_text().splitlines()
    assert ferret.sim.run("gas-bottles", seed=7).records == [json.loads(x) for x in lines]


def test_generated_scenario_and_settings():
    r = ferret.sim.run("gen-noise:15", seed=3, strategy="ratio", checks="bayes", target="unique")
    assert r.outcome in {"found", "wrong", "accepted", "accepted-wrong", "failed"}
    again = ferret.sim.run("gen-noise:15", seed=3, strategy="ratio", checks="bayes", target="unique")
    assert again.json_lines == r.json_lines  # deterministic


def test_builtin_scenarios():
    assert {"gas-bottles", "ethanol"} <= set(ferret.sim.builtin_scenarios())


def test_scenario_toml_path_runs_as_the_builtin():
    # The built-in gas-bottles is this file, embedded: the same run.
    path = ROOT / "crates" / "ferret-sim" / "scenarios" / "gas-bottles.toml"
    from_file = ferret.sim.run(str(path), seed=7)
    assert (from_file.outcome, from_file.answer) == ("found", "gb-3")
    assert from_file.json_lines == ferret.sim.run("gas-bottles", seed=7).json_lines


def test_scenario_file(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text('name = "x"\nmap = [\n')
    with pytest.raises(ferret.ScenarioError) as e:
        ferret.sim.run(str(path))
    assert e.value.kind == "toml"
    assert e.value.line >= 1
    assert isinstance(e.value, ferret.FerretError)


@pytest.mark.parametrize(
    "scenario,kind",
    [("no-such-scenario", "unknown-scenario"), ("gen-noise:abc", "bad-seed")],
)
def test_unknown_scenarios(scenario, kind):
    with pytest.raises(ferret.ScenarioError) as e:
        ferret.sim.run(scenario)
    assert e.value.kind == kind


@pytest.mark.parametrize("kwargs", [{"strategy": "nope"}, {"checks": "x"}, {"target": "y"}])
def test_bad_sim_settings(kwargs):
    with pytest.raises(ferret.ConfigError):
        ferret.sim.run("gas-bottles", **kwargs)


def test_runs_in_threads_concurrently():
    # sim.run releases the GIL: four threads at once give each its own,
    # deterministic result.
    results = {}

    def one(seed):
        results[seed] = ferret.sim.run("gas-bottles", seed=seed).json_lines

    threads = [threading.Thread(target=one, args=(s,)) for s in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert all(results[s] == ferret.sim.run("gas-bottles", seed=s).json_lines for s in range(4))
