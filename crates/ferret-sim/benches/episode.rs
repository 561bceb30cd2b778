//! The cost of one episode, tracing off, as the evaluation harness runs them.

use criterion::{Criterion, criterion_group, criterion_main};
use ferret_sim::{EpisodeOptions, GeneratorConfig, TrueSensor, builtin, generate, run_episode};

fn episodes(c: &mut Criterion) {
    let options = EpisodeOptions::fast();
    let mut scenarios = Vec::new();
    for name in ["gas-bottles", "ethanol"] {
        if let Some(s) = builtin(name) {
            scenarios.push((name.to_owned(), s));
        }
    }
    if let Some(s) =
        builtin("gas-bottles").and_then(|s| s.with_sensors(TrueSensor::paper_noise()).ok())
    {
        scenarios.push(("gas-bottles-paper-noise".to_owned(), s));
    }
    scenarios.push((
        "generated".to_owned(),
        generate(&GeneratorConfig::default(), 7),
    ));
    for (name, s) in &scenarios {
        let mut seed = 0u64;
        c.bench_function(&format!("episode/{name}"), |b| {
            b.iter(|| {
                seed = seed.wrapping_add(1);
                run_episode(s, seed, &options)
            })
        });
    }
    let config = GeneratorConfig::paper_noise();
    let mut seed = 0u64;
    // Generation alone: it must stay well under the episode budget.
    let perfect = GeneratorConfig::default();
    let mut generated = 0u64;
    c.bench_function("generate", |b| {
        b.iter(|| {
            generated += 1;
            generate(&perfect, generated)
        })
    });
    c.bench_function("generate+episode/paper-noise", |b| {
        b.iter(|| {
            seed = seed.wrapping_add(1);
            run_episode(&generate(&config, seed), seed, &options)
        })
    });
}

criterion_group!(benches, episodes);
criterion_main!(benches);
