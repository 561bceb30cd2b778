//! The paper's Table 1 (truth-value evaluation of a complex feature), and
//! AND / OR over 2 and 3 sub-features for every combination of 0, 1 and u.

use Truth::{False as F, True as T, Undecided as U};
use ferret_core::{Junction, Truth, evaluate_truth, junction_truth};

#[test]
fn table_1_all_six_cases() {
    // (case, type, truth(f_ij), others, truth(f_i))
    let cases = [
        (1, Junction::Or, F, vec![F, F], F),
        (1, Junction::Or, F, vec![F, U], U),
        (2, Junction::Or, T, vec![U, F], T),
        (3, Junction::Or, U, vec![F, F], U),
        (4, Junction::And, F, vec![U, T], F),
        (5, Junction::And, T, vec![T, T], T),
        (5, Junction::And, T, vec![T, U], U),
        (6, Junction::And, U, vec![T, T], U),
    ];
    for (case, j, checked, others, expected) in cases {
        assert_eq!(
            evaluate_truth(j, checked, others.clone()),
            expected,
            "Table 1 case {case}: {j:?} with f_ij = {checked}, others {others:?}"
        );
    }
}

/// Three-valued AND / OR by definition: over the two-valued completions.
fn by_completions(j: Junction, values: &[Truth]) -> Truth {
    let unknown: Vec<usize> = (0..values.len()).filter(|&i| values[i] == U).collect();
    let mut results = std::collections::BTreeSet::new();
    for bits in 0..(1u32 << unknown.len()) {
        let mut v: Vec<bool> = values.iter().map(|&t| t == T).collect();
        for (k, &i) in unknown.iter().enumerate() {
            v[i] = bits & (1 << k) != 0;
        }
        results.insert(match j {
            Junction::And => v.iter().all(|&b| b),
            Junction::Or => v.iter().any(|&b| b),
        });
    }
    match (results.contains(&true), results.contains(&false)) {
        (true, false) => T,
        (false, true) => F,
        _ => U,
    }
}

fn all_combinations(n: usize) -> Vec<Vec<Truth>> {
    let mut out = vec![vec![]];
    for _ in 0..n {
        out = out
            .into_iter()
            .flat_map(|v| [F, T, U].map(|t| [v.clone(), vec![t]].concat()))
            .collect();
    }
    out
}

#[test]
fn and_or_over_two_and_three_sub_features_every_combination() {
    let mut checked = 0;
    for n in [2, 3] {
        for values in all_combinations(n) {
            for j in [Junction::And, Junction::Or] {
                let expected = by_completions(j, &values);
                assert_eq!(
                    junction_truth(j, values.clone()),
                    expected,
                    "{j:?} {values:?}"
                );
                // Table 1 with each sub-feature in turn as the checked one.
                for i in 0..n {
                    let others: Vec<Truth> =
                        (0..n).filter(|&k| k != i).map(|k| values[k]).collect();
                    assert_eq!(
                        evaluate_truth(j, values[i], others),
                        expected,
                        "{j:?} {values:?} checking {i}"
                    );
                }
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 2 * (9 + 27));
}
