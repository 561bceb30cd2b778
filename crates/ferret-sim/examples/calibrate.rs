//! The sweep that chose the `paper-noise` profile: success rate (found and
//! correct) of the paper-faithful engine (`CheckMode::Perfect`: every reading
//! taken as the truth) over seeded generated gas-bottle scenarios.
//!
//! `cargo run --release -p ferret-sim --example calibrate [EPISODES]`

use ferret_core::EngineConfig;
use ferret_sim::{
    EngineSettings, EpisodeOptions, GeneratorConfig, Outcome, TrueSensor, generate, run_episode,
};

fn rate(sensors: &TrueSensor, episodes: u64) -> (f64, [u64; 4]) {
    let config = GeneratorConfig {
        sensors: sensors.clone(),
        engine: EngineSettings {
            config: EngineConfig::paper(),
            ..EngineSettings::default()
        },
        ..GeneratorConfig::default()
    };
    let mut counts = [0u64; 4]; // success, wrong object, failed, limit/refused
    for seed in 0..episodes {
        let s = generate(&config, seed);
        let r = run_episode(&s, seed, &EpisodeOptions::fast());
        let k = match r.outcome {
            Outcome::Found { correct: true, .. } => 0,
            Outcome::Found { correct: false, .. } => 1,
            Outcome::Failed(_) => 2,
            _ => 3,
        };
        counts[k] += 1;
    }
    (counts[0] as f64 / episodes as f64, counts)
}

fn main() {
    let episodes: u64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(2000);
    let (p, c) = rate(&TrueSensor::perfect(), episodes);
    println!("perfect: success {:.1}% {c:?}", 100.0 * p);
    let (p, c) = rate(&TrueSensor::paper_noise(), episodes);
    println!("paper-noise: success {:.1}% {c:?}", 100.0 * p);
    let (p, c) = rate(&TrueSensor::paper_noise_harsh(), episodes);
    println!("paper-noise-harsh: success {:.1}% {c:?}", 100.0 * p);
    println!("sweep of the mark miss rate (other paper-noise figures fixed):");
    for miss in [0.0, 0.1, 0.15, 0.2, 0.3, 0.4] {
        let mut m = TrueSensor::paper_noise();
        m.camera.mark_miss = miss;
        let (p, c) = rate(&m, episodes);
        println!("  mark-miss {miss:.2}: success {:.1}% {c:?}", 100.0 * p);
    }
    println!("sweep of undetected objects (miss-object), other figures as in paper-noise:");
    for miss in [0.0, 0.05, 0.1, 0.2] {
        let mut m = TrueSensor::paper_noise();
        m.camera.miss_object = miss;
        let (p, c) = rate(&m, episodes);
        println!("  miss-object {miss:.2}: success {:.1}% {c:?}", 100.0 * p);
    }
    println!("sweep of false positives (mark-false-positive):");
    for fp in [0.0, 0.01, 0.03, 0.05] {
        let mut m = TrueSensor::paper_noise();
        m.camera.mark_false_positive = fp;
        let (p, c) = rate(&m, episodes);
        println!(
            "  mark-false-positive {fp:.2}: success {:.1}% {c:?}",
            100.0 * p
        );
    }
}
