//! The mismatch axis of a sweep (`--mismatch 1,1.5,2`): the same seeds with
//! the simulator's true sensors at k times the error rates of each
//! scenario's own sensors ([`ferret_sim::TrueSensor::with_errors_scaled`]),
//! while the engine keeps believing the domain's `sensor` items. For the
//! built-in workloads those equal the paper-noise profile's rates, so k is
//! the true error rate over the declared one.

use ferret_sim::MAX_MISMATCH;

use super::error::{HarnessError, HarnessErrorKind};

/// The factor of a sweep without `--mismatch`: the scenarios' own sensors.
pub const NO_MISMATCH: f64 = 1.0;

/// Whether `k` is the factor 1 (the records leave it out of their JSON).
pub(crate) fn is_unscaled(k: &f64) -> bool {
    *k == NO_MISMATCH
}

/// The default factor of a record read from an older shard: 1.
pub(crate) fn unscaled() -> f64 {
    NO_MISMATCH
}

/// A factor as the sort key orders it: for the factors a sweep accepts
/// (finite, ≥ 0, never −0) the bits of an `f64` order as the numbers do.
pub(crate) fn order(k: f64) -> u64 {
    k.to_bits()
}

fn bad(message: String) -> HarnessError {
    HarnessError::new(HarnessErrorKind::BadMismatch, message)
}

/// One factor, checked: a finite number in [0, [`MAX_MISMATCH`]].
pub fn check_mismatch(k: f64) -> Result<f64, HarnessError> {
    if !k.is_finite() || !(0.0..=MAX_MISMATCH).contains(&k) {
        return Err(bad(format!(
            "--mismatch {k}: a factor must be a number from 0 to {MAX_MISMATCH} (MAX_MISMATCH): the true error rates are k times the scenario's"
        )));
    }
    // -0 is 0.
    Ok(k + 0.0)
}

/// The factors of `--mismatch`, comma-separated (e.g. `1,1.5,2`): each a
/// number from 0 to [`MAX_MISMATCH`], none twice; the error names the
/// value and why.
///
/// ```
/// use ferret_eval::harness::parse_mismatch;
///
/// assert_eq!(parse_mismatch("1, 1.5,2").unwrap(), vec![1.0, 1.5, 2.0]);
/// assert!(parse_mismatch("1,x").unwrap_err().message().contains("`x`"));
/// ```
pub fn parse_mismatch(list: &str) -> Result<Vec<f64>, HarnessError> {
    if list.trim().is_empty() {
        return Err(bad(
            "--mismatch is empty: give one factor or more, e.g. 1,1.5,2".to_owned(),
        ));
    }
    let mut out: Vec<f64> = vec![];
    for item in list.split(',') {
        let item = item.trim();
        if item.is_empty() {
            return Err(bad(format!(
                "--mismatch {list:?}: an empty factor between commas"
            )));
        }
        let k: f64 = item.parse().map_err(|_| {
            bad(format!(
                "--mismatch: `{item}` is not a number (factors are numbers from 0 to {MAX_MISMATCH}, e.g. 1,1.5,2)"
            ))
        })?;
        let k = check_mismatch(k).map_err(|_| {
            bad(format!(
                "--mismatch: `{item}` is outside [0, {MAX_MISMATCH}] (MAX_MISMATCH): the true error rates are k times the scenario's"
            ))
        })?;
        if out.contains(&k) {
            return Err(bad(format!("--mismatch: `{item}` is given twice")));
        }
        out.push(k);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn factor_lists() {
        let ok: &[(&str, &[f64])] = &[
            ("1", &[1.0]),
            ("1,1.5,2", &[1.0, 1.5, 2.0]),
            (" 2 , 1 ", &[2.0, 1.0]),
            ("0,10", &[0.0, 10.0]),
            ("-0", &[0.0]),
            ("1e0,0.5", &[1.0, 0.5]),
        ];
        for (text, want) in ok {
            assert_eq!(parse_mismatch(text).unwrap(), *want, "{text}");
        }
    }

    #[test]
    fn bad_factor_lists_name_the_value_and_why() {
        let bad: &[(&str, &str)] = &[
            ("", "empty"),
            ("  ", "empty"),
            ("0.5,x", "`x` is not a number"),
            ("1,,2", "empty factor"),
            ("1,", "empty factor"),
            ("-1", "`-1` is outside [0, 10]"),
            ("10.5", "`10.5` is outside [0, 10]"),
            ("nan", "`nan` is outside"),
            ("inf", "`inf` is outside"),
            ("1,2,1.0", "`1.0` is given twice"),
        ];
        for (text, why) in bad {
            let e = parse_mismatch(text).unwrap_err();
            assert_eq!(e.kind(), HarnessErrorKind::BadMismatch, "{text}");
            assert!(e.kind().is_bad_input());
            assert!(e.message().contains(why), "{text}: {}", e.message());
        }
    }

    #[test]
    fn one_factor_checked() {
        assert_eq!(check_mismatch(2.0).unwrap(), 2.0);
        assert!(check_mismatch(-0.1).is_err());
        assert!(check_mismatch(f64::NAN).is_err());
        assert!(check_mismatch(10.0 + 1e-9).is_err());
        assert!(check_mismatch(-0.0).unwrap().is_sign_positive());
    }

    #[test]
    fn the_order_of_factors_is_numeric() {
        let mut ks = [2.0, 0.0, 1.5, 10.0, 1.0, 0.25];
        ks.sort_by_key(|&k| order(k));
        assert_eq!(ks, [0.0, 0.25, 1.0, 1.5, 2.0, 10.0]);
    }
}
