//! A margin on the declared sensor rates: the engine may believe its
//! sensors `m` times as error-prone as the domain's `sensor` items say, so
//! that its answers stay right when the true rates are worse than declared
//! (docs/noise.md, "Answers under mismatch").

use ferret_lang::model::Rates;

/// The rates the engine believes for a check whose template declares
/// `declared`, with margin `m` ([`crate::EngineConfig::sensor_margin`]):
/// the error rates are multiplied by `m`, so
/// `tpr' = 1 − m·(1 − tpr)` and `fpr' = m·fpr`, each clamped to [0, 1];
/// `undecided` is unchanged (an undecided reading carries no information
/// whatever its rate). `m = 1` gives the declared rates exactly, and a
/// perfect sensor (tpr 1, fpr 0) stays perfect whatever `m`.
///
/// When `m` would make the sensor no better than chance (`tpr' ≤ fpr'`),
/// both become their mean: a reading of it then tells nothing (each value
/// is equally likely to give it), the fact stays undecided and is read
/// again only within `max_readings`, so the search still ends.
///
/// ```
/// use ferret_core::believed_rates;
/// use ferret_lang::model::Rates;
///
/// let mark = Rates { tpr: 0.85, fpr: 0.002, undecided: 0.0 };
/// let b = believed_rates(mark, 2.0);
/// assert!((b.tpr - 0.70).abs() < 1e-12 && (b.fpr - 0.004).abs() < 1e-12);
/// assert_eq!(believed_rates(mark, 1.0), mark);
/// assert_eq!(believed_rates(Rates::PERFECT, 3.0), Rates::PERFECT);
/// ```
pub fn believed_rates(declared: Rates, m: f64) -> Rates {
    if m == 1.0 {
        return declared;
    }
    let tpr = (1.0 - m * (1.0 - declared.tpr)).clamp(0.0, 1.0);
    let fpr = (m * declared.fpr).clamp(0.0, 1.0);
    let (tpr, fpr) = if tpr > fpr {
        (tpr, fpr)
    } else {
        let mean = 0.5 * (tpr + fpr);
        (mean, mean)
    };
    Rates {
        tpr,
        fpr,
        undecided: declared.undecided,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rates(tpr: f64, fpr: f64, undecided: f64) -> Rates {
        Rates {
            tpr,
            fpr,
            undecided,
        }
    }

    fn close(a: Rates, b: Rates) -> bool {
        (a.tpr - b.tpr).abs() < 1e-12
            && (a.fpr - b.fpr).abs() < 1e-12
            && (a.undecided - b.undecided).abs() < 1e-12
    }

    #[test]
    fn the_paper_domains_sensors_with_a_margin_of_two() {
        // look-for-mark .85/.002, shape-of .98/.005, smell-of .9/.05/u .1.
        let cases = [
            (rates(0.85, 0.002, 0.0), rates(0.70, 0.004, 0.0)),
            (rates(0.98, 0.005, 0.0), rates(0.96, 0.010, 0.0)),
            (rates(0.9, 0.05, 0.1), rates(0.8, 0.10, 0.1)),
        ];
        for (declared, want) in cases {
            let got = believed_rates(declared, 2.0);
            assert!(close(got, want), "{declared:?}: {got:?}");
        }
    }

    #[test]
    fn one_is_the_declared_rates_and_perfect_stays_perfect() {
        let r = rates(0.9, 0.05, 0.1);
        assert_eq!(believed_rates(r, 1.0), r);
        for m in [0.5, 1.5, 2.0, 10.0, 100.0] {
            assert_eq!(believed_rates(Rates::PERFECT, m), Rates::PERFECT);
        }
    }

    #[test]
    fn a_margin_that_leaves_no_information_makes_the_reading_tell_nothing() {
        // smell-of at m = 6: tpr' = 1 − .6 = .4, fpr' = .3: still informative.
        let smell = rates(0.9, 0.05, 0.1);
        assert!(close(believed_rates(smell, 6.0), rates(0.4, 0.3, 0.1)));
        // At m = 8: tpr' = .2, fpr' = .4, no better than chance: both .3.
        assert!(close(believed_rates(smell, 8.0), rates(0.3, 0.3, 0.1)));
        // At m = 20: tpr' = 0 (clamped), fpr' = 1 (clamped): both .5.
        assert!(close(believed_rates(smell, 20.0), rates(0.5, 0.5, 0.1)));
    }
}
