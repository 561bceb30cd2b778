//! The cost of one episode, tracing off, as the evaluation harness runs them.

use criterion::{Criterion, criterion_group, criterion_main};
use ferret_sim::{
    EpisodeOptions, GeneratorConfig, HouseConfig, Scenario, TrueSensor, builtin, generate,
    generate_house, generate2, run_episode,
};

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

/// Homes of 32 seeds, generated before timing: each iteration runs the
/// next one's episode, so the figure is a mean over layouts and series.
fn homes(config: &HouseConfig) -> Vec<Scenario> {
    (0..32).map(|seed| generate_house(config, seed)).collect()
}

/// One episode of `houses` and `houses-noise` (the target: under 1 ms),
/// one of `gen2-noise`, and generation plus episode of `houses-noise`.
fn houses(c: &mut Criterion) {
    let options = EpisodeOptions::fast();
    for (name, config) in [
        ("houses", HouseConfig::default()),
        ("houses-noise", HouseConfig::paper_noise()),
    ] {
        let scenarios = homes(&config);
        let mut seed = 0u64;
        c.bench_function(&format!("episode/{name}"), |b| {
            b.iter(|| {
                seed = seed.wrapping_add(1);
                let s = &scenarios[seed as usize % scenarios.len()];
                run_episode(s, seed, &options)
            })
        });
    }
    let gen2: Vec<Scenario> = (0..32)
        .map(|seed| generate2(&GeneratorConfig::paper_noise(), seed))
        .collect();
    let mut seed = 0u64;
    c.bench_function("episode/gen2-noise", |b| {
        b.iter(|| {
            seed = seed.wrapping_add(1);
            run_episode(&gen2[seed as usize % gen2.len()], seed, &options)
        })
    });
    let config = HouseConfig::paper_noise();
    let mut generated = 0u64;
    // Generation alone: the harness generates a seed's home once for all
    // the (strategy, checks) pairs it runs there.
    c.bench_function("generate/houses", |b| {
        b.iter(|| {
            generated += 1;
            generate_house(&config, generated)
        })
    });
    let mut seed = 0u64;
    c.bench_function("generate+episode/houses-noise", |b| {
        b.iter(|| {
            seed = seed.wrapping_add(1);
            run_episode(&generate_house(&config, seed), seed, &options)
        })
    });
}

criterion_group!(benches, episodes, houses);
criterion_main!(benches);
