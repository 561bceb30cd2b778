//! Core's `lookahead`, evaluated exactly through the bridge: the optimum
//! over few tests with fixed costs and with travel, never below the
//! optimum, and closer to it than `ratio` with travel.

use crate::common;
use ferret_core::strategy::by_name;
use ferret_eval::generate::{Family, Shape};
use ferret_eval::{Optimum, engine_cost};
use rand::SeedableRng;
use rand::rngs::ChaCha8Rng;

fn cost(inst: &ferret_eval::Instance, name: &str) -> f64 {
    engine_cost(inst, &|| by_name(name).expect("a core strategy")).unwrap()
}

/// Without travel: up to 10 tests (the exact tail's limit, every leaf
/// open at the start) the optimum, by ferret-eval's programme; at 11 and
/// 12, `ratio`'s first checks and then the optimal tail, so never above
/// `ratio` (the optimal continuation from any state costs at most
/// `ratio`'s). And `ratio` is above the optimum on some (depth 3, where
/// its rule is not optimal).
#[test]
fn with_fixed_costs_lookahead_is_the_optimum_over_few_tests_and_never_above_ratio() {
    let shapes = common::SHAPES;
    let mut rng = ChaCha8Rng::seed_from_u64(31);
    let (mut checked, mut ratio_above) = (0, 0);
    for shape in shapes {
        for tests in 1..=12 {
            let fam = Family {
                tests,
                shape,
                travel: false,
            };
            for _ in 0..5 {
                let i = fam.draw(&mut rng).unwrap();
                let opt = Optimum::solve(&i).unwrap().cost();
                let (look, ratio) = (cost(&i, "lookahead"), cost(&i, "ratio"));
                if tests <= 10 {
                    assert!(
                        (look - opt).abs() <= 1e-9 * (1.0 + opt),
                        "{shape:?}, {tests} tests: lookahead {look}, optimum {opt}\n{}",
                        i.to_json()
                    );
                }
                assert!(
                    look <= ratio * (1.0 + 1e-12) && look >= opt * (1.0 - 1e-12),
                    "{shape:?}, {tests} tests: lookahead {look}, ratio {ratio}, optimum {opt}\n{}",
                    i.to_json()
                );
                if ratio > opt * (1.0 + 1e-9) {
                    ratio_above += 1;
                }
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 240);
    assert!(ratio_above > 0, "ratio was optimal everywhere");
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

/// Up to [`ferret_core::strategy::Lookahead::exact`] open leaves (10) with
/// travel, `lookahead` plays the optimal policy: its exact cost through
/// the engine is ferret-eval's optimum (a second programme, over
/// ferret-eval's own states), on every shape, from 1 to 10 tests, with
/// and without sites on every test; and with the exact programme off it
/// is not, on some of the same instances.
#[test]
fn with_travel_and_few_leaves_lookahead_is_the_optimum() {
    use ferret_core::strategy::{Lookahead, Steer};
    let two_step = || -> Box<dyn ferret_core::Strategy> {
        Box::new(Steer::new(Lookahead {
            exact: 0,
            ..Lookahead::default()
        }))
    };
    let shapes = common::SHAPES;
    let mut rng = ChaCha8Rng::seed_from_u64(20_261_218);
    let (mut checked, mut two_step_above) = (0, 0);
    for shape in shapes {
        for tests in 1..=10 {
            let fam = Family {
                tests,
                shape,
                travel: true,
            };
            for _ in 0..6 {
                let i = fam.draw(&mut rng).unwrap();
                let opt = Optimum::solve(&i).unwrap().cost();
                let look = cost(&i, "lookahead");
                // The engine's positions are f32.
                assert!(
                    (look - opt).abs() <= 1e-5 * (1.0 + opt),
                    "{shape:?}, {tests} tests: lookahead {look}, optimum {opt}\n{}",
                    i.to_json()
                );
                checked += 1;
                if engine_cost(&i, &two_step).unwrap() > opt * (1.0 + 1e-4) {
                    two_step_above += 1;
                }
            }
        }
    }
    assert_eq!(checked, 240);
    assert!(
        two_step_above > 0,
        "the two-step rule was optimal everywhere"
    );
}
