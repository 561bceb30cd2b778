//! Paper-faithful against noise-aware checking on generated `paper-noise`
//! gas-bottle scenarios: success rate and observations per episode.
//!
//! `cargo run --release -p ferret-sim --example noise -- [EPISODES] [FIRST-SEED] [key=value ...]`
//! with keys `checks` (perfect|bayes), `strategy`, `accept`, `reject`,
//! `rho`, `readings`, `target` (independent|unique), `miss-object`.

use ferret_core::CheckMode;
use ferret_lang::model::TargetModel;
use ferret_sim::{
    EngineSettings, EpisodeOptions, GeneratorConfig, Outcome, TrueSensor, generate,
    run_episode_with,
};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let episodes: u64 = args.first().and_then(|a| a.parse().ok()).unwrap_or(2000);
    let first: u64 = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(0);
    let mut engine = EngineSettings::default();
    let mut sensors = TrueSensor::paper_noise();
    let mut strategy = "paper".to_owned();
    for kv in args.iter().skip(2) {
        let (k, v) = kv.split_once('=').expect("key=value");
        match k {
            "checks" => {
                engine.config.check_mode = match v {
                    "perfect" => CheckMode::Perfect,
                    _ => CheckMode::Bayes,
                }
            }
            "strategy" => strategy = v.to_owned(),
            "accept" => engine.config.accept = v.parse().unwrap(),
            "reject" => engine.config.reject = v.parse().unwrap(),
            "rho" => engine.config.repeat_correlation = v.parse().unwrap(),
            "readings" => engine.config.max_readings = v.parse().unwrap(),
            "undecided" => engine.config.max_undecided = v.parse().unwrap(),
            "target" => {
                engine.config.target = Some(match v {
                    "unique" => TargetModel::Unique,
                    _ => TargetModel::Independent,
                })
            }
            "miss-object" => sensors.camera.miss_object = v.parse().unwrap(),
            "explore-below" => engine.config.explore_below = v.parse().unwrap(),
            "fp" => sensors.camera.mark_false_positive = v.parse().unwrap(),
            "misclassify" => sensors.camera.misclassify = v.parse().unwrap(),
            other => panic!("unknown key {other}"),
        }
    }
    let config = GeneratorConfig {
        sensors,
        engine,
        ..GeneratorConfig::default()
    };
    let mut counts = [0u64; 4]; // success, wrong object, failed, other
    let (mut observations, mut path) = (0u64, 0.0);
    let mut why = std::collections::BTreeMap::new();
    let mut groups = std::collections::BTreeMap::new();
    for seed in first..first + episodes {
        let s = generate(&config, seed);
        let strategy = ferret_core::strategy::by_name(&strategy).expect("strategy");
        let r = run_episode_with(&s, seed, &EpisodeOptions::fast(), strategy);
        observations += u64::from(r.observations);
        if std::env::var_os("COMPARE").is_some() {
            let mut paper = config.clone();
            paper.engine.config.check_mode = CheckMode::Perfect;
            let ps = generate(&paper, seed);
            let pr = ferret_sim::run_episode(&ps, seed, &EpisodeOptions::fast());
            let ok = |o: &Outcome| matches!(o, Outcome::Found { correct: true, .. });
            let key = (ok(&pr.outcome), ok(&r.outcome));
            let e = groups.entry(key).or_insert((0u64, 0u64, 0u64));
            e.0 += 1;
            e.1 += u64::from(pr.observations);
            e.2 += u64::from(r.observations);
        }
        path += r.path_length;
        let k = match r.outcome {
            Outcome::Found { correct: true, .. } => 0,
            Outcome::Found { correct: false, .. } => 1,
            Outcome::Failed(f) => {
                let seen = r
                    .objects
                    .iter()
                    .any(|o| o.answer && o.perceived_at_decision.is_some());
                *why.entry(format!("{f:?} target-seen={seen}")).or_insert(0) += 1;
                2
            }
            _ => 3,
        };
        counts[k] += 1;
    }
    if let Some(seed) = std::env::var("TRACE")
        .ok()
        .and_then(|s| s.parse::<u64>().ok())
    {
        let s = generate(&config, seed);
        let strategy = ferret_core::strategy::by_name(&strategy).expect("strategy");
        let r = run_episode_with(&s, seed, &EpisodeOptions::default(), strategy);
        for o in &r.objects {
            println!(
                "object {} answer {} seen {:?}",
                o.id, o.answer, o.perceived_at_decision
            );
        }
        for t in r.trace() {
            if let ferret_core::TraceEvent::Checked {
                candidate,
                leaf,
                result,
                p,
                ..
            } = t
            {
                println!("  {candidate} {leaf} -> {result:?} P(c) = {p:.4}");
            }
        }
        println!("outcome {:?}", r.outcome);
    }
    let n = episodes as f64;
    println!(
        "success {:.2}% {counts:?} observations {:.3} path {:.1} m",
        100.0 * counts[0] as f64 / n,
        observations as f64 / n,
        path / n
    );
    for ((p, b), (n, po, bo)) in &groups {
        println!(
            "paper ok {p} bayes ok {b}: {n} episodes, paper {:.2} obs, bayes {:.2} obs",
            *po as f64 / *n as f64,
            *bo as f64 / *n as f64
        );
    }
    if std::env::var_os("WHY").is_some() {
        println!("failures: {why:?}");
    }
}
