//! Engine benchmarks (issue 4 §4): decision latency against the number of
//! candidates, for `paper` and `ratio`, with fixed costs (no positions:
//! the incremental index) and with travel (positions and a robot: `ratio`
//! scans); percept ingestion throughput.
//!
//! A decision is timed as one `next_decision` + `report` cycle on a
//! pre-built engine whose candidate set does not change: the report is an
//! undecided outcome and `max_undecided` is unbounded, so every iteration
//! makes the same choice from the same state (the reported candidate is
//! touched and re-keyed, as after a real check).
//!
//! Why that state is steady although the engine is never rebuilt: an
//! undecided report adds only to counters (the fact's tries, the action and
//! decision numbers); the places the fact was tried from, which every check
//! carries (`Check::tried_from`), stay one because the robot never moves
//! and a place tried again is listed once. Before that was so, the list
//! grew by one per iteration and `decision/travel` measured how long the
//! benchmark had run (issue 14: about 225 µs whatever the candidates), so
//! `cycle` checks that it stays at most one place, and
//! `tests/steady.rs` holds the check and the work per cycle constant.
//!
//! `decision/default-config` times the same cycle at 100 000 candidates
//! with the default settings (trace on, draining it as a driver would)
//! beside the trace-off one: the default trace lists only the candidates
//! that changed, so it must stay within 2x; and with travel and the
//! default strategy (issue 14's target, ≤ 10 µs).
//!
//! `decision/few-leaves` times `lookahead` with travel at 3 to 6
//! candidates (6 to 12 open leaves): up to `Lookahead::exact` it solves
//! the rest of the search exactly, and the same with that off.
//!
//! `perceive/first-decision` times the first decision after a batch of
//! objects with travel: every candidate keyed and placed in the grid.
//!
//! `decision/relations` times it at 1 000 cups whose query goes through
//! `objects(table)` with 100 tables perceived (issue 13: under 100 µs):
//! each cup's tree has one branch per table, and a table's facts are
//! shared by every cup.
//!
//! `CARGO_TARGET_DIR=target-c cargo bench -p ferret-core --bench engine -- --warm-up-time 1 --measurement-time 2`

use std::hint::black_box;

use criterion::{BatchSize, BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use ferret_core::{
    Decision, Engine, EngineConfig, ObjectPercept, Observed, Percept, Vec2, strategy,
};
use ferret_lang::Domain;

const DOMAIN: &str = r#"
t0(?o : object){ robot-actions: (a0(?o)) }
t1(?o : object){ robot-actions: (a1(?o)) }
feature x0(?x : object) by t0(?x);
feature x1(?x : object) by t1(?x);
prior x0(?x) : 0.5;
prior x1(?x) : 0.7;
cost a0 = 1;
cost a1 = 2;
query q = find(object(?x)):(and <x0(?x)>, <x1(?x)>).
"#;

fn domain() -> Domain {
    Domain::parse(DOMAIN).expect("the bench domain checks")
}

/// `n` objects, each a candidate with a distinct P(x0) (so that keys do not
/// tie), at a position when `travel`.
fn percepts(n: usize, travel: bool) -> Vec<Percept> {
    let mut out = Vec::with_capacity(2 * n + 1);
    if travel {
        out.push(Percept::Robot { at: Vec2::ZERO });
    }
    for i in 0..n {
        let id = format!("o{i}");
        let mut o = ObjectPercept::new(id.clone(), "thing");
        if travel {
            let (x, y) = ((i % 317) as f32, (i / 317) as f32);
            o = o.at(Vec2::new(x, y));
        }
        out.push(o.into());
        out.push(Percept::Belief {
            feature: "x0".into(),
            args: vec![id],
            value: "true".into(),
            p: 0.05 + 0.9 * (i as f64 + 0.5) / n as f64,
        });
    }
    out
}

/// The default settings with the trace off.
fn trace_off() -> EngineConfig {
    EngineConfig {
        record_trace: false,
        ..EngineConfig::default()
    }
}

/// An engine for query `q` that has perceived nothing yet, with `strategy`
/// (the default's when `None`).
fn fresh(d: &Domain, strategy: Option<&str>, config: EngineConfig) -> Engine {
    let b = Engine::builder(d.clone(), d.query("q").unwrap().clone()).config(config);
    match strategy {
        Some(s) => b.boxed_strategy(strategy::by_name(s).unwrap()).build(),
        None => b.build(),
    }
}

fn engine(d: &Domain, strategy: &str, n: usize, travel: bool) -> Engine {
    engine_with(d, strategy, n, travel, trace_off())
}

/// The bench engine with `config`, whatever its `max_undecided`.
fn engine_with(d: &Domain, strategy: &str, n: usize, travel: bool, config: EngineConfig) -> Engine {
    let config = EngineConfig {
        max_undecided: u32::MAX,
        ..config
    };
    let mut e = fresh(d, Some(strategy), config);
    e.perceive(percepts(n, travel)).unwrap();
    e
}

/// One decision and its (undecided) report.
fn cycle(e: &mut Engine) {
    match e.next_decision() {
        Decision::Check(c) => {
            // Why here: a list that grows makes the figure the iteration
            // count's (see the module doc); this costs one comparison.
            assert!(c.tried_from.len() <= 1, "the bench state grows");
            e.report(c.action, [c.answer(Observed::Undecided)]).unwrap();
            black_box(c);
        }
        other => panic!("expected a check, got {other:?}"),
    }
}

fn decision_latency(c: &mut Criterion) {
    let d = domain();
    for (travel, label) in [(false, "fixed-costs"), (true, "travel")] {
        let mut group = c.benchmark_group(format!("decision/{label}"));
        group.sample_size(10);
        for strategy in ["paper", "ratio", "lookahead"] {
            for n in [10, 100, 1_000, 10_000, 100_000] {
                // Why built on first use: only a bench that runs builds its
                // engine, so a filtered run measures one engine on a heap
                // that the others' did not fragment (at 100 000 candidates
                // with travel `lookahead` and `ratio` run the same
                // instructions per cycle, yet measured 18 and 9 µs each
                // after the other benches' engines).
                let mut built: Option<Engine> = None;
                group.bench_with_input(BenchmarkId::new(strategy, n), &n, |b, &n| {
                    let e = built.get_or_insert_with(|| {
                        let mut e = engine(&d, strategy, n, travel);
                        cycle(&mut e);
                        e
                    });
                    b.iter(|| cycle(e))
                });
            }
        }
        group.finish();
    }
}

/// The default settings (trace on) beside trace-off, at 100 000 candidates;
/// and the whole default with travel: the default strategy (issue 14's
/// "with travel (default config)").
fn default_config(c: &mut Criterion) {
    let d = domain();
    let n = 100_000;
    let mut group = c.benchmark_group("decision/default-config");
    group.sample_size(10);
    let runs = [
        ("trace-off", false, Some("paper"), false),
        ("default", true, Some("paper"), false),
        ("travel-default-strategy", true, None, true),
    ];
    for (label, record_trace, strategy, travel) in runs {
        let config = EngineConfig {
            record_trace,
            max_undecided: u32::MAX,
            ..EngineConfig::default()
        };
        let mut e = fresh(&d, strategy, config);
        e.perceive(percepts(n, travel)).unwrap();
        cycle(&mut e);
        group.bench_with_input(BenchmarkId::new(label, n), &n, |b, _| {
            b.iter(|| {
                cycle(&mut e);
                black_box(e.take_trace());
            })
        });
    }
    group.finish();
}

/// `lookahead` with travel over a few leaves: the exact programme (the
/// default, up to `Lookahead::exact` leaves) beside the two-step rule.
fn few_leaves(c: &mut Criterion) {
    let d = domain();
    let mut group = c.benchmark_group("decision/few-leaves");
    group.sample_size(10);
    let two_step = strategy::Lookahead {
        exact: 0,
        ..strategy::Lookahead::default()
    };
    for (label, rule) in [
        ("exact", strategy::Lookahead::default()),
        ("two-step", two_step),
    ] {
        for n in [3, 4, 5, 6] {
            let config = EngineConfig {
                max_undecided: u32::MAX,
                ..trace_off()
            };
            let mut e = Engine::builder(d.clone(), d.query("q").unwrap().clone())
                .config(config)
                .strategy(strategy::Steer::new(rule))
                .build();
            e.perceive(percepts(n, true)).unwrap();
            cycle(&mut e);
            group.bench_with_input(BenchmarkId::new(label, 2 * n), &n, |b, _| {
                b.iter(|| cycle(&mut e))
            });
        }
    }
    group.finish();
}

fn ingestion(c: &mut Criterion) {
    let d = domain();
    let mut group = c.benchmark_group("perceive");
    group.sample_size(10);
    for n in [1_000, 10_000] {
        let batch = percepts(n, true);
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::new("objects", n), &n, |b, _| {
            b.iter_batched(
                || (fresh(&d, None, trace_off()), batch.clone()),
                |(mut e, batch)| {
                    e.perceive(batch).unwrap();
                    e
                },
                BatchSize::LargeInput,
            )
        });
    }
    // The first decision after a batch: every candidate keyed and put in
    // the bound grid (travel), which until issue 14's fix filled one
    // sorted bucket at a quadratic cost.
    for n in [10_000, 100_000] {
        let batch = percepts(n, true);
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::new("first-decision", n), &n, |b, _| {
            b.iter_batched(
                || {
                    let mut e = fresh(&d, Some("ratio"), trace_off());
                    e.perceive(batch.clone()).unwrap();
                    e
                },
                |mut e| {
                    black_box(e.next_decision());
                    e
                },
                BatchSize::LargeInput,
            )
        });
    }
    group.finish();
}

const RELATIONS: &str = r#"
t0(?o : object){ robot-actions: (a0(?o)) }
on-of(?o : object, ?s : object){ robot-actions: (a1(?o, ?s)) }
room-of(?s : object){ robot-actions: (a2(?s)) }
feature x0(?x : object) by t0(?x);
feature on(?x : object, ?y : object) by on-of(?x, ?y);
feature in-kitchen(?y : object) by room-of(?y);
prior x0(?x) : 0.5;
prior on(?x, ?y) : 0.05;
prior in-kitchen(?y) : 0.3;
cost a0 = 1;
cost a1 = 2;
cost a2 = 1;
query q = find(cup(?x)):(and <x0(?x)>,
    (or for ?y in objects(table) : (and <on(?x, ?y)>, <in-kitchen(?y)>))).
"#;

/// 1 000 cups (distinct P(x0), as in `percepts`) and 100 tables.
fn relations(c: &mut Criterion) {
    let d = Domain::parse(RELATIONS).expect("the relations bench domain checks");
    let mut group = c.benchmark_group("decision/relations");
    group.sample_size(10);
    let (cups, tables) = (1_000, 100);
    for strategy in ["paper", "ratio"] {
        let config = EngineConfig {
            max_undecided: u32::MAX,
            ..trace_off()
        };
        let mut e = fresh(&d, Some(strategy), config);
        let mut ps: Vec<Percept> = (0..tables)
            .map(|t| ObjectPercept::new(format!("table-{t}"), "table").into())
            .collect();
        for i in 0..cups {
            let id = format!("cup-{i}");
            ps.push(ObjectPercept::new(id.clone(), "cup").into());
            ps.push(Percept::Belief {
                feature: "x0".into(),
                args: vec![id],
                value: "true".into(),
                p: 0.05 + 0.9 * (i as f64 + 0.5) / cups as f64,
            });
        }
        e.perceive(ps).unwrap();
        cycle(&mut e);
        group.bench_with_input(BenchmarkId::new(strategy, cups), &cups, |b, _| {
            b.iter(|| cycle(&mut e))
        });
    }
    group.finish();
}

criterion_group!(
    benches,
    decision_latency,
    default_config,
    few_leaves,
    ingestion,
    relations
);
criterion_main!(benches);
