//! Session logs of seeded episodes, read back with the `mcap` crate's reader
//! and foxglove's decoders, checked against the episode report (counts and
//! values derived from the report, not from the log writer).

use std::collections::BTreeMap;
use std::io::Cursor;

use ferret_core::TraceEvent;
use ferret_core::trace::DecisionRecord;
use ferret_mcap::{SessionLog, TOPICS, record_episode};
use ferret_sim::{EpisodeOptions, EpisodeReport, Outcome, Scenario};
use foxglove::Decode;
use foxglove::messages::{Log, SceneUpdate};

/// A message read back: topic, log time, bytes.
struct Read {
    topic: String,
    time: u64,
    data: Vec<u8>,
}

/// The episodes the tests replay: built-in, generated, noisy, and a
/// strategy other than the paper's.
const EPISODES: [(&str, u64, &str); 4] = [
    ("gas-bottles", 2, "paper"),
    ("ethanol", 3, "ratio"),
    ("gen-noise:15", 15, "paper"),
    ("houses-noise:4", 4, "blackwell"),
];

fn episode(name: &str, seed: u64, strategy: &str) -> (Scenario, EpisodeReport) {
    let scenario = ferret_eval::harness::named_scenario(name).expect("a known scenario");
    let make = ferret_eval::harness::engine_strategy(strategy).expect("a known strategy");
    let report =
        ferret_sim::run_episode_with(&scenario, seed, &EpisodeOptions::default(), (make.make)());
    (scenario, report)
}

fn write(scenario: &Scenario, report: &EpisodeReport) -> Vec<u8> {
    let mut log = SessionLog::new(Cursor::new(Vec::new()), BTreeMap::new()).expect("starts");
    record_episode(&mut log, scenario, report).expect("writes");
    log.finish().expect("finishes").into_inner()
}

fn read(bytes: &[u8]) -> Vec<Read> {
    mcap::MessageStream::new(bytes)
        .expect("an MCAP file")
        .map(|m| {
            let m = m.expect("a message");
            Read {
                topic: m.channel.topic.clone(),
                time: m.log_time,
                data: m.data.into_owned(),
            }
        })
        .collect()
}

fn on<'a>(messages: &'a [Read], topic: &'a str) -> impl Iterator<Item = &'a Read> + 'a {
    messages.iter().filter(move |m| m.topic == topic)
}

fn json(m: &Read) -> serde_json::Value {
    serde_json::from_slice(&m.data).expect("JSON")
}

/// The number at `key` of a flat JSON object, parsed by the standard
/// library (exact), not by serde_json's faster, inexact float parser.
fn number(m: &Read, key: &str) -> f64 {
    let text = std::str::from_utf8(&m.data).expect("UTF-8");
    let at = text.find(&format!("\"{key}\":")).expect("the key") + key.len() + 3;
    let end = text[at..].find([',', '}']).expect("an end") + at;
    text[at..end].parse().expect("a number")
}

/// Every channel is declared with its encoding and schema, so that Foxglove
/// knows each without configuration.
#[test]
fn channels_and_schemas() {
    let (s, r) = episode("gas-bottles", 2, "paper");
    let bytes = write(&s, &r);
    let summary = mcap::Summary::read(&bytes)
        .expect("reads")
        .expect("a summary");
    let mut got: Vec<(String, String, String, String)> = summary
        .channels
        .values()
        .map(|c| {
            let schema = c.schema.as_ref().expect("a schema");
            (
                c.topic.clone(),
                c.message_encoding.clone(),
                schema.name.clone(),
                schema.encoding.clone(),
            )
        })
        .collect();
    got.sort();
    let scene = ("protobuf", "foxglove.SceneUpdate", "protobuf");
    let mut want: Vec<(String, String, String, String)> = [
        ("/map", scene),
        ("/objects", scene),
        ("/robot/path", scene),
        ("/observations", scene),
        ("/decisions", ("protobuf", "foxglove.Log", "protobuf")),
        ("/candidates", ("json", "ferret.Candidate", "jsonschema")),
        (
            "/engine/records",
            ("json", "ferret.TraceEvent", "jsonschema"),
        ),
        ("/percepts", ("json", "ferret.Percepts", "jsonschema")),
    ]
    .into_iter()
    .map(|(t, (e, n, se))| (t.into(), e.into(), n.into(), se.into()))
    .collect();
    want.sort();
    assert_eq!(got, want);
    assert_eq!(TOPICS.len(), want.len());
}

/// One `/decisions` message per decision of the report (its checks and
/// explorations, plus the final answer or failure), in order, each at its
/// step's second.
#[test]
fn one_decision_message_per_decision() {
    for (name, seed, strategy) in EPISODES {
        let (s, r) = episode(name, seed, strategy);
        let messages = read(&write(&s, &r));
        let last = match r.outcome {
            Outcome::Found { .. } | Outcome::Accepted { .. } | Outcome::Failed(_) => 1,
            Outcome::DecisionLimit | Outcome::Refused(_) => 0,
        };
        let decisions: Vec<Log> = on(&messages, "/decisions")
            .map(|m| Log::decode(&m.data[..]).expect("a Log"))
            .collect();
        assert_eq!(decisions.len() as u32, r.decisions + last, "{name}");
        for (k, (log, m)) in decisions
            .iter()
            .zip(on(&messages, "/decisions"))
            .enumerate()
        {
            let step = k as u64 + 1;
            assert!(
                log.message.starts_with(&format!("Decision {step}")),
                "{name}: {}",
                log.message
            );
            assert_eq!(m.time / 1_000_000_000, step, "{name}");
        }
        if let Some(answer) = r.outcome.answer() {
            let text = &decisions.last().expect("a decision").message;
            assert!(text.contains(answer), "{name}: {text}");
        }
    }
}

/// `/engine/records` holds the engine's trace, record for record: the
/// trace.jsonl lines without the simulator's events.
#[test]
fn engine_records_are_the_trace() {
    for (name, seed, strategy) in EPISODES {
        let (s, r) = episode(name, seed, strategy);
        let messages = read(&write(&s, &r));
        let got: Vec<String> = on(&messages, "/engine/records")
            .map(|m| String::from_utf8(m.data.clone()).expect("UTF-8"))
            .collect();
        let want: Vec<String> = r.trace().map(TraceEvent::to_json_line).collect();
        assert_eq!(got, want, "{name}");
    }
}

/// Each `/candidates` message is a candidate's P(c) from the trace: those of
/// a `decided` event's list, of `perceived` (new or decided) and of each
/// `checked` candidate, in order; the last P of each candidate is the last
/// P the trace gives it.
#[test]
fn candidate_values_equal_the_trace() {
    for (name, seed, strategy) in EPISODES {
        let (s, r) = episode(name, seed, strategy);
        let messages = read(&write(&s, &r));
        let got: Vec<(String, f64, u64)> = on(&messages, "/candidates")
            .map(|m| {
                let v = json(m);
                (
                    v["object"].as_str().expect("object").to_owned(),
                    number(m, "p"),
                    v["step"].as_u64().expect("step"),
                )
            })
            .collect();
        let mut want = Vec::new();
        for e in r.trace() {
            match e {
                TraceEvent::Perceived {
                    step,
                    new_candidates,
                    decided,
                    ..
                } => want.extend(
                    new_candidates
                        .iter()
                        .chain(decided)
                        .map(|c| (c.object.clone(), c.p, u64::from(*step))),
                ),
                TraceEvent::Decided {
                    step, candidates, ..
                } => want.extend(
                    candidates
                        .iter()
                        .map(|c| (c.object.clone(), c.p, u64::from(*step))),
                ),
                TraceEvent::Checked {
                    step, candidate, p, ..
                } => want.push((candidate.clone(), *p, u64::from(*step))),
                TraceEvent::Explored { .. } | TraceEvent::Read { .. } => {}
            }
        }
        assert_eq!(got, want, "{name}");
        assert!(!got.is_empty(), "{name}: no candidate");
    }
}

/// The last `/robot/path` update draws the report's trajectory, point for
/// point, and the robot at its end.
#[test]
fn the_path_is_the_trajectory() {
    for (name, seed, strategy) in EPISODES {
        let (s, r) = episode(name, seed, strategy);
        let messages = read(&write(&s, &r));
        let last = on(&messages, "/robot/path").last().expect("a path");
        let update = SceneUpdate::decode(&last.data[..]).expect("a SceneUpdate");
        let path = update
            .entities
            .iter()
            .find(|e| e.id == "path")
            .expect("path");
        let points: Vec<(f32, f32)> = path.lines[0]
            .points
            .iter()
            .map(|p| (p.x as f32, p.y as f32))
            .collect();
        let want: Vec<(f32, f32)> = r.trajectory.iter().map(|p| (p.x, p.y)).collect();
        assert_eq!(points, want, "{name}");
        let robot = update
            .entities
            .iter()
            .find(|e| e.id == "robot")
            .expect("robot");
        let at = robot.spheres[0].pose.and_then(|p| p.position).expect("at");
        assert_eq!((at.x as f32, at.y as f32), *want.last().expect("a point"));
    }
}

/// Each object's last drawing on `/objects` carries its fate: the answer
/// found, never perceived ones unseen, and every scenario object is drawn.
#[test]
fn objects_end_with_their_fate() {
    for (name, seed, strategy) in EPISODES {
        let (s, r) = episode(name, seed, strategy);
        let messages = read(&write(&s, &r));
        let mut fate = BTreeMap::new();
        for m in on(&messages, "/objects") {
            for e in SceneUpdate::decode(&m.data[..])
                .expect("SceneUpdate")
                .entities
            {
                let f = e.metadata.iter().find(|kv| kv.key == "fate").expect("fate");
                fate.insert(e.id.clone(), f.value.clone());
            }
        }
        assert_eq!(fate.len(), s.objects().len(), "{name}");
        for o in &r.objects {
            let got = &fate[&format!("object/{}", o.id)];
            if r.outcome.answer() == Some(o.id.as_str()) {
                assert_eq!(got, "found", "{name}: {}", o.id);
            } else if o.perceived_at_decision.is_none() {
                assert_eq!(got, "unseen", "{name}: {}", o.id);
            } else {
                assert_ne!(got, "unseen", "{name}: {}", o.id);
            }
        }
    }
}

/// Every observation location the engine used is drawn, and those a check
/// was decided at end filled (`checked: true`).
#[test]
fn observation_locations_checked_where_checks_were_decided() {
    for (name, seed, strategy) in EPISODES {
        let (s, r) = episode(name, seed, strategy);
        let messages = read(&write(&s, &r));
        let mut checked = BTreeMap::new();
        for m in on(&messages, "/observations") {
            for e in SceneUpdate::decode(&m.data[..])
                .expect("SceneUpdate")
                .entities
            {
                let c = e
                    .metadata
                    .iter()
                    .find(|kv| kv.key == "checked")
                    .expect("checked");
                checked.insert(e.id.clone(), c.value == "true");
            }
        }
        let placed: usize = r
            .viewpoints
            .iter()
            .map(|(_, vs)| vs.iter().filter(|(_, at)| at.is_some()).count())
            .sum();
        assert_eq!(checked.len(), placed, "{name}");
        let decided_at: std::collections::BTreeSet<String> = r
            .trace()
            .filter_map(|e| match e {
                TraceEvent::Decided {
                    decision: DecisionRecord::Check { args, .. },
                    ..
                } => args.get(1).cloned(),
                _ => None,
            })
            .collect();
        for (id, is_checked) in &checked {
            let location = id.trim_start_matches("viewpoint/");
            assert_eq!(*is_checked, decided_at.contains(location), "{name}: {id}");
        }
    }
}

/// Log times never go back, in file order, on any channel.
#[test]
fn log_times_never_go_back() {
    for (name, seed, strategy) in EPISODES {
        let (s, r) = episode(name, seed, strategy);
        let messages = read(&write(&s, &r));
        assert!(
            messages.windows(2).all(|w| w[0].time <= w[1].time),
            "{name}"
        );
    }
}

/// The same episode gives the same bytes.
#[test]
fn the_same_episode_gives_the_same_file() {
    let (s, r) = episode("gen-noise:15", 15, "paper");
    assert_eq!(write(&s, &r), write(&s, &r));
}

/// Foxglove's 3D panel shows a topic's latest message (a seek skips the
/// others), so each scene message is the topic's whole scene: every
/// `/objects` message draws every scenario object, `/map` is drawn once
/// with the grid and every sector, and each `/observations` message draws
/// every location announced so far; and each topic is drawn at most once
/// per step.
#[test]
fn every_scene_message_is_the_whole_scene() {
    for (name, seed, strategy) in EPISODES {
        let (s, r) = episode(name, seed, strategy);
        let messages = read(&write(&s, &r));
        let entities = |topic| -> Vec<usize> {
            on(&messages, topic)
                .map(|m| {
                    SceneUpdate::decode(&m.data[..])
                        .expect("SceneUpdate")
                        .entities
                        .len()
                })
                .collect()
        };
        let objects = entities("/objects");
        assert!(!objects.is_empty(), "{name}");
        assert!(
            objects.iter().all(|n| *n == s.objects().len()),
            "{name}: {objects:?}"
        );
        // floor, walls, furniture, then one per sector.
        assert_eq!(entities("/map"), [3 + s.sectors().len()], "{name}");
        let seen = entities("/observations");
        assert!(seen.windows(2).all(|w| w[0] <= w[1]), "{name}: {seen:?}");
        // At most one message per step on each scene topic.
        for topic in ["/map", "/objects", "/robot/path", "/observations"] {
            let steps: Vec<u64> = on(&messages, topic)
                .map(|m| m.time / 1_000_000_000)
                .collect();
            assert!(
                steps.windows(2).all(|w| w[0] < w[1]),
                "{name} {topic}: {steps:?}"
            );
        }
    }
}
