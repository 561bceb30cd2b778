//! Decision time of the `planner` engine strategy against the number of
//! tests (6…14), and side by side in the same run `ratio`'s decision time
//! at 14 tests (the target: planner ≥ 1000× slower per decision).
//!
//! A decision is one `Engine::next_decision()` at the start of a search on
//! a bridged random depth-3 instance (seeded), with a fresh planner (no
//! cached plan: it plans from scratch, as when a new candidate appears).
//! Engine construction and percepts are outside the timing (batched set-up).
//!
//! `cargo bench -p ferret-eval --bench planner -- --warm-up-time 1 --measurement-time 2`

use std::hint::black_box;

use criterion::{BatchSize, BenchmarkId, Criterion, criterion_group, criterion_main};
use ferret_core::{Engine, Strategy};
use ferret_eval::bridge::Bridge;
use ferret_eval::generate::{Family, Shape};
use ferret_eval::planner::{Planner, PlannerConfig};
use ferret_eval::{Instance, State};
use rand::SeedableRng;
use rand::rngs::ChaCha8Rng;

fn instance(n: usize, travel: bool) -> Instance {
    let mut rng = ChaCha8Rng::seed_from_u64(1000 + n as u64);
    Family {
        tests: n,
        shape: Shape::Depth3,
        travel,
    }
    .draw(&mut rng)
    .unwrap()
}

fn engine(inst: &Instance, strategy: Box<dyn Strategy>) -> Engine {
    Bridge::new(inst)
        .expect("bridged")
        .engine(&State::initial(inst), strategy)
        .expect("an engine")
}

fn bench(c: &mut Criterion) {
    for travel in [false, true] {
        let label = if travel { "travel" } else { "fixed" };
        let mut group = c.benchmark_group(format!("decision/{label}"));
        group.sample_size(10);
        for n in [6, 8, 10, 12, 14] {
            let inst = instance(n, travel);
            group.bench_with_input(BenchmarkId::new("planner", n), &inst, |b, inst| {
                b.iter_batched_ref(
                    || engine(inst, Planner::new(PlannerConfig::default()).boxed()),
                    |e| black_box(e.next_decision()),
                    BatchSize::PerIteration,
                )
            });
        }
        let inst = instance(14, travel);
        group.bench_with_input(BenchmarkId::new("ratio", 14), &inst, |b, inst| {
            b.iter_batched_ref(
                || {
                    engine(
                        inst,
                        ferret_core::strategy::by_name("ratio").expect("core ratio"),
                    )
                },
                |e| black_box(e.next_decision()),
                BatchSize::PerIteration,
            )
        });
        group.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
