//! The issue's test vectors (issue 4, §2), tolerance 1e-9.

use crate::common;

use common::{and, close, inst, or, t};
use ferret_eval::{Instance, Optimum, evaluate, lower_bound, policy, solve};

fn opt(i: &Instance) -> f64 {
    Optimum::solve(i).unwrap().cost()
}
fn paper(i: &Instance) -> f64 {
    evaluate(i, &mut |s| policy::paper(s)).unwrap()
}

struct Vector {
    name: &'static str,
    inst: Instance,
    opt: f64,
    paper: Option<f64>,
    lower_bound: Option<f64>,
    static_ratio: Option<f64>,
}

fn vectors() -> Vec<Vector> {
    vec![
        // AND, p = (.9, .5, .2), cost = (1, 2, 3).
        // Optimum: ascending c/(1-p) = (10, 4, 3.75): x2, x1, x0:
        //   3 + .2·2 + .2·.5·1 = 3.5.
        // paper: most probable first, x0, x1, x2: 1 + .9·2 + .9·.5·3 = 4.15.
        Vector {
            name: "and3",
            inst: inst(
                &[0.9, 0.5, 0.2],
                &[1.0, 2.0, 3.0],
                vec![and(vec![t(0), t(1), t(2)])],
            ),
            opt: 3.5,
            paper: Some(4.15),
            lower_bound: None,
            static_ratio: Some(3.5),
        },
        // The same tests as an OR: ascending c/p = (1.11, 4, 15): x0, x1, x2:
        //   1 + .1·2 + .1·.5·3 = 1.35 (here the paper's order is the optimum).
        Vector {
            name: "or3",
            inst: inst(
                &[0.9, 0.5, 0.2],
                &[1.0, 2.0, 3.0],
                vec![or(vec![t(0), t(1), t(2)])],
            ),
            opt: 1.35,
            paper: Some(1.35),
            lower_bound: None,
            static_ratio: Some(1.35),
        },
        // K1 = f0(.6, 1) AND f1(.7, 2); K2 = f2(.9, 4) AND f3(.8, 3); K3 = f4(.5, 1).
        // paper: P = (.42, .72, .5) → K2, f2 (4); f2=1 (.9): K2 = .8 still first, f3 (3);
        //   f3=0 (.2): K3 (.5 > .42), f4 (1); f4=0 (.5): K1, f1 then f0: 2 + .7·1 = 2.7.
        //   After K2 out: 1 + .5·2.7 = 2.35. After f2=1: 3 + .2·2.35 = 3.47.
        //   Total: 4 + .9·3.47 + .1·2.35 = 7.358.
        Vector {
            name: "three candidates",
            inst: inst(
                &[0.6, 0.7, 0.9, 0.8, 0.5],
                &[1.0, 2.0, 4.0, 3.0, 1.0],
                vec![and(vec![t(0), t(1)]), and(vec![t(2), t(3)]), t(4)],
            ),
            opt: 3.898,
            paper: Some(7.358),
            lower_bound: Some(3.046),
            static_ratio: Some(3.898),
        },
        // (x0 AND x1) OR x2, p = (.9, .9, .8), cost = (3, 3, 1).
        // Optimum: x2 first: 1 + .2·(3 + .9·3) = 2.14.
        // paper: P(K1) = .81 > .8 → x0 (tie with x1, first declared):
        //   3 + .9·(3 + .1·1) + .1·1 = 5.89.
        Vector {
            name: "and-or",
            inst: inst(
                &[0.9, 0.9, 0.8],
                &[3.0, 3.0, 1.0],
                vec![and(vec![t(0), t(1)]), t(2)],
            ),
            opt: 2.14,
            paper: Some(5.89),
            lower_bound: None,
            static_ratio: Some(2.14),
        },
        // (x0 AND (x1 OR x2)) OR x3, p = (.9, .6, .1, .7), cost = (3, 1, 6, 7).
        // Static depth-first: OR(x1, x2) by c/p (1.67, 60): C = 1 + .4·6 = 3.4,
        //   P = .64; AND by C/(1-P): OR 3.4/.36 = 9.44 before x0 3/.1 = 30:
        //   C = 3.4 + .64·3 = 5.32, P = .576; top OR by C/P: AND 9.24 before
        //   x3 10: 5.32 + .424·7 = 8.288.
        Vector {
            name: "depth 3",
            inst: inst(
                &[0.9, 0.6, 0.1, 0.7],
                &[3.0, 1.0, 6.0, 7.0],
                vec![or(vec![and(vec![t(0), or(vec![t(1), t(2)])]), t(3)])],
            ),
            opt: 6.776,
            paper: None,
            lower_bound: Some(6.172),
            static_ratio: Some(8.288),
        },
    ]
}

#[test]
fn issue_vectors_reproduce() {
    for v in vectors() {
        let o = opt(&v.inst);
        assert!(
            close(o, v.opt),
            "{}: optimum {o}, expected {}",
            v.name,
            v.opt
        );
        if let Some(p) = v.paper {
            let got = paper(&v.inst);
            assert!(close(got, p), "{}: paper {got}, expected {p}", v.name);
        }
        if let Some(lb) = v.lower_bound {
            let got = lower_bound(&v.inst).unwrap();
            assert!(
                close(got, lb),
                "{}: lower bound {got}, expected {lb}",
                v.name
            );
        }
        if let Some(sr) = v.static_ratio {
            let plan = policy::StaticRatio::new(&v.inst);
            let got = evaluate(&v.inst, &mut |s| plan.choose(s)).unwrap();
            assert!(
                close(got, sr),
                "{}: static-ratio {got}, expected {sr}",
                v.name
            );
        }
        // The report agrees with the pieces and is ordered.
        let r = solve(&v.inst).unwrap();
        assert!(close(r.opt, v.opt), "{}", v.name);
        assert!(r.lower_bound <= r.opt + 1e-12, "{}", v.name);
        for (name, c) in &r.strategies {
            assert!(
                *c >= r.opt - 1e-12,
                "{}: {name} {c} below the optimum {}",
                v.name,
                r.opt
            );
        }
    }
}

#[test]
fn optimal_first_test_of_the_and_is_x2() {
    let i = inst(
        &[0.9, 0.5, 0.2],
        &[1.0, 2.0, 3.0],
        vec![and(vec![t(0), t(1), t(2)])],
    );
    let mut o = Optimum::solve(&i).unwrap();
    let s = ferret_eval::State::initial(&i);
    assert_eq!(o.best_test(&s).unwrap(), i.test_id("x2"));
    let s = s.after(i.test_id("x2").unwrap(), true);
    assert_eq!(o.best_test(&s).unwrap(), i.test_id("x1"));
    assert!(close(o.value(&s).unwrap(), 2.5));
}

#[test]
fn depth_three_static_order_is_x1_x2_x0_x3() {
    let v = vectors().into_iter().find(|v| v.name == "depth 3").unwrap();
    let names: Vec<&str> = policy::StaticRatio::new(&v.inst)
        .order()
        .iter()
        .map(|&t| v.inst.test(t).name())
        .collect();
    assert_eq!(names, ["x1", "x2", "x0", "x3"]);
}
