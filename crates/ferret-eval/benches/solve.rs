//! `solve` time against N: random depth-2 and depth-3 instances (seeded),
//! fixed costs and with travel. Small samples, so that it runs in a minute
//! or two: `cargo bench -p ferret-eval --bench solve`.
//!
//! `solve-limit`: the exact optimum and the whole report at
//! `MAX_SOLVE_STATES`, on the instance that reaches every state the bound
//! counts (an OR of single tests: every set of failed tests is a state):
//! 22 tests without travel, 17 located tests with travel.
//! `cargo bench -p ferret-eval --bench solve -- solve-limit`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use ferret_eval::generate::{Family, Shape};
use ferret_eval::wire::{CandidateJson, FeatureJson, InstanceJson, TestJson, TestsJson};
use ferret_eval::{Instance, MAX_SOLVE_STATES, Optimum, solve, state_bound};
use rand::SeedableRng;
use rand::rngs::ChaCha8Rng;

fn bench(c: &mut Criterion) {
    let families = [
        ("depth2", Shape::OrOfAnds, false),
        ("depth3", Shape::Depth3, false),
        ("depth3-travel", Shape::Depth3, true),
    ];
    for (label, shape, travel) in families {
        let mut group = c.benchmark_group(format!("solve/{label}"));
        group
            .sample_size(10)
            .warm_up_time(Duration::from_millis(300))
            .measurement_time(Duration::from_secs(1));
        for n in [6, 8, 10, 12, 14, 16] {
            let mut rng = ChaCha8Rng::seed_from_u64(n as u64);
            let inst = Family {
                tests: n,
                shape,
                travel,
            }
            .draw(&mut rng)
            .unwrap();
            let states = Optimum::solve(&inst).expect("fits").states();
            eprintln!("{label} N={n}: {states} states explored");
            group.bench_with_input(BenchmarkId::from_parameter(n), &inst, |b, inst| {
                b.iter(|| solve(black_box(inst)).expect("solves"))
            });
        }
        group.finish();
    }
}

/// An OR of `n` single tests (p = .2, costs 1..), located on a circle of
/// radius 5 around the start when `travel`.
fn or_of_singles(n: usize, travel: bool) -> Instance {
    let tests = (0..n)
        .map(|i| {
            let a = i as f64 * std::f64::consts::TAU / n as f64;
            let test = TestJson {
                p: 0.2,
                cost: 1.0 + (i % 5) as f64,
                at: travel.then(|| [5.0 * a.cos(), 5.0 * a.sin()]),
            };
            (format!("x{i}"), test)
        })
        .collect();
    let any = FeatureJson::Or((0..n).map(|i| FeatureJson::test(format!("x{i}"))).collect());
    Instance::from_wire(InstanceJson {
        start: travel.then_some([0.0, 0.0]),
        distances: None,
        tests: TestsJson(tests),
        candidates: CandidateJson::numbered(vec![any]),
    })
    .expect("valid")
}

fn at_the_limit(c: &mut Criterion) {
    let mut group = c.benchmark_group("solve-limit");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(100))
        .measurement_time(Duration::from_secs(1));
    for (label, n, travel) in [("fixed-22", 22, false), ("travel-17", 17, true)] {
        let inst = or_of_singles(n, travel);
        assert!(state_bound(&inst) <= MAX_SOLVE_STATES);
        let states = Optimum::solve(&inst).expect("fits").states();
        eprintln!(
            "{label}: {states} states explored (bound {})",
            state_bound(&inst)
        );
        group.bench_with_input(BenchmarkId::new("optimum", label), &inst, |b, inst| {
            b.iter(|| Optimum::solve(black_box(inst)).expect("solves").cost())
        });
        group.bench_with_input(BenchmarkId::new("solve", label), &inst, |b, inst| {
            b.iter(|| solve(black_box(inst)).expect("solves"))
        });
    }
    group.finish();
}

criterion_group!(benches, bench, at_the_limit);
criterion_main!(benches);
