//! Core's `lookahead`, evaluated exactly through the bridge: `ratio` with
//! fixed costs, never below the optimum, and closer to it than `ratio`
//! with travel.

use crate::common;

use ferret_core::strategy::by_name;
use ferret_eval::generate::{Family, Shape};
use ferret_eval::{Optimum, engine_cost};
use rand::SeedableRng;
use rand::rngs::ChaCha8Rng;

fn cost(inst: &ferret_eval::Instance, name: &str) -> f64 {
    engine_cost(inst, &|| by_name(name).expect("a core strategy")).unwrap()
}

/// Without travel every decision is `ratio`'s, so the costs agree bit for
/// bit.
#[test]
fn with_fixed_costs_lookahead_is_ratio() {
    let mut rng = ChaCha8Rng::seed_from_u64(31);
    for fam in common::small_families(false) {
        for _ in 0..2 {
            let i = fam.draw(&mut rng).unwrap();
            assert_eq!(
                cost(&i, "lookahead").to_bits(),
                cost(&i, "ratio").to_bits(),
                "{}",
                i.to_json()
            );
        }
    }
}

/// With travel: a real policy (never below the optimum), deterministic,
/// and on the travel family's first 40 instances of 8 tests (as the
/// harness draws them) closer to the optimum than `ratio` on average.
#[test]
fn with_travel_lookahead_is_near_the_optimum() {
    let fam = Family {
        tests: 8,
        shape: Shape::OrOfAnds,
        travel: true,
    };
    let (mut sum_ratio, mut sum_look, mut worst) = (0.0, 0.0, 0.0f64);
    let n = 40;
    for seed in 0..n {
        let i = ferret_eval::harness::draw_instance(&fam, seed).unwrap();
        let opt = Optimum::solve(&i).unwrap().cost();
        let look = cost(&i, "lookahead");
        assert_eq!(look.to_bits(), cost(&i, "lookahead").to_bits());
        // The engine's positions are f32.
        assert!(look >= opt - 1e-6 * opt, "seed {seed}: {look} < {opt}");
        sum_look += look / opt;
        sum_ratio += cost(&i, "ratio") / opt;
        worst = worst.max(look / opt);
    }
    let (look, ratio) = (sum_look / n as f64, sum_ratio / n as f64);
    assert!(look < ratio, "lookahead {look} vs ratio {ratio}");
    assert!(
        look < 1.005 && worst < 1.05,
        "lookahead {look}, worst {worst}"
    );
}
