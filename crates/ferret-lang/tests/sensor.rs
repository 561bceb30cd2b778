//! Sensor models: parsing, resolution, `SensorModel::at` and the Bayes
//! updates of selection-theory §6.

use ferret_lang::model::{Rates, SensorModel};
use ferret_lang::{DiagnosticKind as K, Domain, parse, print};

const BASE: &str = "\
look(?o : object){ robot-actions: (look-at(?o)) }
sniff(?o : object){ robot-actions: (approach(?o);smell(?o)) }
feature shape(?x : object) : {cup, box, garbage-can} by look(?x);
feature smell(?x : object) : {ethanol, none} by sniff(?x);
";

fn domain(extra: &str) -> Domain {
    Domain::parse(&format!("{BASE}{extra}")).unwrap_or_else(|d| panic!("{d:#?}"))
}

#[test]
fn the_issue_vector() {
    let r = Rates {
        tpr: 0.9,
        fpr: 0.1,
        undecided: 0.0,
    };
    assert!((r.posterior_positive(0.3) - 0.794118).abs() < 1e-6);
    assert!((r.posterior_negative(0.3) - 0.045455).abs() < 1e-6);
}

#[test]
fn the_perfect_sensor_is_the_papers_rule() {
    let r = Rates::PERFECT;
    for p in [0.01, 0.3, 0.5, 0.99] {
        assert_eq!(r.posterior_positive(p), 1.0);
        assert_eq!(r.posterior_negative(p), 0.0);
    }
    // Impossible readings leave the prior alone rather than giving NaN.
    assert_eq!(r.posterior_positive(0.0), 0.0);
    assert_eq!(r.posterior_negative(1.0), 1.0);
}

#[test]
fn multi_valued_update_uses_the_value_read() {
    let r = Rates {
        tpr: 0.8,
        fpr: 0.1,
        undecided: 0.0,
    };
    let post = r.posterior_values(&[0.5, 0.3, 0.2], 1);
    let z = 0.5 * 0.1 + 0.3 * 0.8 + 0.2 * 0.1;
    for (got, want) in post.iter().zip([0.05 / z, 0.24 / z, 0.02 / z]) {
        assert!((got - want).abs() < 1e-12);
    }
    // With tpr + (n-1)·fpr = 1, the atom <f = v0> on "read another value"
    // updates exactly as a boolean reading with the same TPR and FPR.
    let priors = [0.5, 0.25, 0.25];
    let read = |v: usize, truth: usize| if v == truth { r.tpr } else { r.fpr };
    let p_neg = |truth: usize| read(1, truth) + read(2, truth);
    let joint_v0 = priors[0] * p_neg(0);
    let total: f64 = (0..3).map(|t| priors[t] * p_neg(t)).sum();
    assert!((joint_v0 / total - r.posterior_negative(0.5)).abs() < 1e-12);
    // And the value-wise update agrees with it, weighted by the reading's odds.
    let by_value: f64 = [1, 2]
        .iter()
        .map(|&v| {
            let pv: f64 = (0..3).map(|t| priors[t] * read(v, t)).sum();
            r.posterior_values(&priors, v)[0] * pv
        })
        .sum::<f64>()
        / total;
    assert!((by_value - r.posterior_negative(0.5)).abs() < 1e-12);
}

#[test]
fn templates_without_a_sensor_are_perfect() {
    let d = domain("");
    let look = d.template_id("look").unwrap();
    assert!(d.template(look).sensor().is_none());
    assert_eq!(d.sensor(look), &SensorModel::PERFECT);
    assert_eq!(d.sensor(look).at(Some(3.0)), Rates::PERFECT);
    assert!(d.sensor(look).is_perfect());
}

#[test]
fn fixed_rates_resolve() {
    let d = domain(
        "sensor look { tpr: 0.85, fpr: 0.01, undecided: 0.05 };\nsensor sniff { fpr: 0.1, tpr: 0.9 };",
    );
    let look = d.sensor(d.template_id("look").unwrap());
    let want = Rates {
        tpr: 0.85,
        fpr: 0.01,
        undecided: 0.05,
    };
    assert_eq!(look.at(None), want);
    assert_eq!(look.at(Some(100.0)), want);
    let sniff = d.sensor(d.template_id("sniff").unwrap());
    assert_eq!(sniff.at(Some(0.0)).undecided, 0.0);
    assert_eq!(sniff.at(Some(0.0)).tpr, 0.9);
}

#[test]
fn bands_pick_the_rates_by_distance() {
    let d = domain(
        "sensor sniff { when distance <= 0.6 { tpr: 0.9, fpr: 0.05, undecided: 0.1 },\n\
         when 0.6 < distance < 2 { tpr: 0.7, fpr: 0.1 },\n\
         when distance >= 2 { tpr: 0.55, fpr: 0.3, undecided: 0.4 } };",
    );
    let s = d.sensor(d.template_id("sniff").unwrap());
    assert_eq!(s.otherwise(), None);
    assert_eq!(s.at(Some(0.0)).tpr, 0.9);
    assert_eq!(s.at(Some(-1.0)).tpr, 0.9);
    assert_eq!(s.at(Some(0.6)).tpr, 0.9);
    assert_eq!(s.at(Some(0.600001)).tpr, 0.7);
    assert_eq!(s.at(Some(2.0)).tpr, 0.55);
    assert_eq!(s.at(Some(1e9)).tpr, 0.55);
    // Unknown distance: the least informative band.
    assert_eq!(s.at(None).tpr, 0.55);
    assert_eq!(s.at(Some(f64::NAN)).tpr, 0.55);
}

#[test]
fn otherwise_covers_the_rest_and_unknown_distances() {
    let d = domain(
        "sensor sniff { when distance <= 0.6 { tpr: 0.9, fpr: 0.05, undecided: 0.1 }, otherwise { tpr: 0.6, fpr: 0.2, undecided: 0.3 } };",
    );
    let s = d.sensor(d.template_id("sniff").unwrap());
    assert_eq!(s.at(Some(0.3)).tpr, 0.9);
    assert_eq!(s.at(Some(0.7)).tpr, 0.6);
    assert_eq!(s.at(None).tpr, 0.6);
}

#[test]
fn sensors_print_canonically_and_round_trip() {
    let src = "sensor look {fpr:0.01,tpr:0.85};\n\
               sensor sniff { when distance<=0.6 {tpr: 0.9, fpr: 0.05, undecided: 0.1}, when 0.6 < distance <= 2 { tpr: 0.7, fpr: 0.1 }, when distance > 2 { tpr: 0.6, fpr: 0.2 }, otherwise { tpr: 0.5, fpr: 0.25, }, };\n";
    let file = parse(src).unwrap();
    let printed = print(&file);
    assert_eq!(
        printed,
        "sensor look { tpr: 0.85, fpr: 0.01 };\n\
         sensor sniff { when distance <= 0.6 { tpr: 0.9, fpr: 0.05, undecided: 0.1 }, when 0.6 < distance <= 2 { tpr: 0.7, fpr: 0.1 }, when distance > 2 { tpr: 0.6, fpr: 0.2 }, otherwise { tpr: 0.5, fpr: 0.25 } };\n"
    );
    assert_eq!(parse(&printed), Ok(file));
}

#[test]
fn a_template_may_still_be_called_sensor() {
    let src = "sensor(?o : object){ robot-actions: (look-at(?o)) }\n\
               feature f(?x : object) by sensor(?x);\n\
               sensor sensor { tpr: 0.9, fpr: 0.1 };";
    let d = Domain::parse(src).unwrap();
    assert_eq!(d.sensor(d.template_id("sensor").unwrap()).at(None).tpr, 0.9);
}

#[test]
fn checking_reports_every_sensor_problem() {
    let src = format!(
        "{BASE}sensor look {{ tpr: 1.5, fpr: 0.1 }};\n\
         sensor sniff {{ when distance <= 1 {{ tpr: 0.9, fpr: 0.1 }}, when 1 <= distance <= 2 {{ tpr: 0.8, fpr: 0.1 }}, when 3 < distance {{ tpr: 0.7, fpr: 0.1 }} }};\n"
    );
    let errs = Domain::parse(&src).unwrap_err();
    let kinds: Vec<K> = errs.iter().map(|d| d.kind).collect();
    assert_eq!(
        kinds,
        [
            K::ProbabilityOutOfRange,
            K::UncoveredDistance,
            K::OverlappingBands
        ],
        "{errs:#?}"
    );
    assert_eq!(
        errs[1].message,
        "sensor `sniff` gives no rates for distances `2 < distance <= 3`"
    );
}
