//! Sensor mismatch: the true sensors made k times as error-prone as a
//! profile (or a scenario's `[sensors]`) says, while the engine keeps
//! believing the domain's `sensor` items. `ferret eval --mismatch` runs
//! the same seeds at several factors.
//!
//! Which rates are scaled, and why: the domain's `sensor` items declare the
//! rates of *check* templates only (`look-for-mark` tpr/fpr, `shape-of`,
//! `smell-of` with its undecided rate), so the error rates of those checks
//! are what a mismatch is relative to: `mark_miss`, `mark_false_positive`,
//! `misclassify` (a misread shape or `camera-equals` reading), the nose's
//! error `1 − accuracy` and its `undecided` rate. Object *detection*
//! (`detect_near`, `detect_far`, `miss_object`) is left as it is: the
//! domain declares nothing about it (the engine holds no belief about how
//! often an object goes unseen), so scaling it would not widen the gap
//! between what the engine believes and the truth; it would only make the
//! world harder to search, another experiment.

use crate::sensor::TrueSensor;

/// The largest factor [`TrueSensor::with_errors_scaled`] is meant for in a
/// sweep (`ferret eval --mismatch` refuses more): past 10 every paper-noise
/// error rate but the false marks is clamped to 1 or near it.
pub const MAX_MISMATCH: f64 = 10.0;

/// Why a mismatch factor was refused.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum MismatchError {
    /// The factor is below 0: an error rate cannot be negative.
    #[error("mismatch factor {0} is negative: error rates are scaled by k ≥ 0")]
    Negative(f64),
    /// The factor is NaN or infinite.
    #[error("mismatch factor {0} is not a finite number")]
    NotFinite(f64),
}

fn scaled(p: f64, k: f64) -> f64 {
    (p * k).clamp(0.0, 1.0)
}

impl TrueSensor {
    /// These sensors with every check error rate multiplied by `k` and
    /// clamped to [0, 1]: the camera's `mark_miss`, `mark_false_positive`
    /// and `misclassify`, the nose's error (`accuracy` becomes
    /// `1 − k·(1 − accuracy)`) and its `undecided` rate. Detection
    /// (`detect_near`, `detect_far`, `miss_object`), ranges and angles are
    /// unchanged (the module's documentation says why). `k = 1` gives the
    /// same sensors, `k = 0` perfect checks.
    ///
    /// ```
    /// use ferret_sim::TrueSensor;
    ///
    /// let twice = TrueSensor::paper_noise().with_errors_scaled(2.0)?;
    /// assert!((twice.camera.mark_miss - 0.30).abs() < 1e-12);
    /// assert!((twice.nose.accuracy - 0.8).abs() < 1e-12);
    /// assert_eq!(twice.camera.detect_far, 0.3);
    /// assert!(TrueSensor::paper_noise().with_errors_scaled(-1.0).is_err());
    /// # Ok::<(), ferret_sim::MismatchError>(())
    /// ```
    pub fn with_errors_scaled(&self, k: f64) -> Result<TrueSensor, MismatchError> {
        if !k.is_finite() {
            return Err(MismatchError::NotFinite(k));
        }
        if k < 0.0 {
            return Err(MismatchError::Negative(k));
        }
        let mut s = self.clone();
        if k == 1.0 {
            return Ok(s);
        }
        let c = &mut s.camera;
        c.mark_miss = scaled(c.mark_miss, k);
        c.mark_false_positive = scaled(c.mark_false_positive, k);
        c.misclassify = scaled(c.misclassify, k);
        let n = &mut s.nose;
        n.accuracy = 1.0 - scaled(1.0 - n.accuracy, k);
        n.undecided = scaled(n.undecided, k);
        Ok(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-12
    }

    #[test]
    fn paper_noise_at_twice_its_errors() {
        // paper-noise: mark-miss .15, false marks .002, misclassify .02,
        // nose accuracy .9 (error .1), undecided .1; all doubled.
        let s = TrueSensor::paper_noise().with_errors_scaled(2.0).unwrap();
        assert!(close(s.camera.mark_miss, 0.30));
        assert!(close(s.camera.mark_false_positive, 0.004));
        assert!(close(s.camera.misclassify, 0.04));
        assert!(close(s.nose.accuracy, 0.8));
        assert!(close(s.nose.undecided, 0.2));
        // Detection is not declared by the domain: unchanged.
        assert_eq!(s.camera.detect_near, 0.9);
        assert_eq!(s.camera.detect_far, 0.3);
        assert_eq!(s.camera.miss_object, 0.0);
        assert_eq!(s.camera.range, TrueSensor::paper_noise().camera.range);
    }

    #[test]
    fn one_and_a_half_times_the_harsh_profile() {
        // harsh: false marks .01, miss-object .05 (kept).
        let s = TrueSensor::paper_noise_harsh()
            .with_errors_scaled(1.5)
            .unwrap();
        assert!(close(s.camera.mark_miss, 0.225));
        assert!(close(s.camera.mark_false_positive, 0.015));
        assert!(close(s.camera.misclassify, 0.03));
        assert!(close(s.nose.accuracy, 0.85));
        assert!(close(s.nose.undecided, 0.15));
        assert_eq!(s.camera.miss_object, 0.05);
    }

    #[test]
    fn factor_one_is_the_same_sensors_and_zero_is_perfect_checks() {
        for s in [
            TrueSensor::perfect(),
            TrueSensor::paper_noise(),
            TrueSensor::paper_noise_harsh(),
        ] {
            assert_eq!(s.with_errors_scaled(1.0).unwrap(), s);
            let zero = s.with_errors_scaled(0.0).unwrap();
            assert_eq!(zero.camera.mark_miss, 0.0);
            assert_eq!(zero.camera.mark_false_positive, 0.0);
            assert_eq!(zero.camera.misclassify, 0.0);
            assert_eq!(zero.nose.accuracy, 1.0);
            assert_eq!(zero.nose.undecided, 0.0);
        }
        // Perfect sensors have no error to scale.
        let p = TrueSensor::perfect();
        assert_eq!(p.with_errors_scaled(2.0).unwrap(), p);
    }

    #[test]
    fn rates_clamp_at_one() {
        // mark-miss .15 × 10 = 1.5 → 1; nose error .1 × 10 = 1 → accuracy 0.
        let s = TrueSensor::paper_noise().with_errors_scaled(10.0).unwrap();
        assert_eq!(s.camera.mark_miss, 1.0);
        assert!(close(s.nose.accuracy, 0.0));
        assert!(close(s.camera.mark_false_positive, 0.02));
        let s = TrueSensor::paper_noise().with_errors_scaled(20.0).unwrap();
        assert_eq!(s.nose.accuracy, 0.0);
        assert_eq!(s.nose.undecided, 1.0);
    }

    #[test]
    fn bad_factors_are_refused() {
        let s = TrueSensor::paper_noise();
        assert_eq!(
            s.with_errors_scaled(-0.5),
            Err(MismatchError::Negative(-0.5))
        );
        assert!(matches!(
            s.with_errors_scaled(f64::NAN),
            Err(MismatchError::NotFinite(_))
        ));
        assert_eq!(
            s.with_errors_scaled(f64::INFINITY),
            Err(MismatchError::NotFinite(f64::INFINITY))
        );
        let msg = MismatchError::Negative(-0.5).to_string();
        assert!(msg.contains("-0.5") && msg.contains("negative"), "{msg}");
    }
}
