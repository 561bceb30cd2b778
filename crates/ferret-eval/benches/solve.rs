//! `solve` time against N: random depth-2 and depth-3 instances (seeded),
//! fixed costs and with travel. Small samples, so that it runs in a minute
//! or two: `cargo bench -p ferret-eval --bench solve`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use ferret_eval::generate::{Family, Shape};
use ferret_eval::{Optimum, solve};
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

criterion_group!(benches, bench);
criterion_main!(benches);
