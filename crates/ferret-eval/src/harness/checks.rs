//! The engine axis of a sweep: how the engine weighs a reading
//! (`--checks`, [`CheckMode`]) and which target model it assumes
//! (`--target`, [`TargetModel`]).

use ferret_core::CheckMode;
use ferret_lang::model::TargetModel;

use super::error::{HarnessError, HarnessErrorKind};

/// The names of the [`CheckMode`] values, in report order: `perfect` (the
/// paper-faithful engine, every reading taken as the truth) and `bayes`
/// (posteriors per leaf with the domain's sensor models).
pub const CHECKS_NAMES: &[&str] = &["perfect", "bayes"];

/// The names `--target` accepts: `independent`, `unique`, and `domain`
/// (the domain's own `target` declaration).
pub const TARGET_NAMES: &[&str] = &["independent", "unique", "domain"];

/// `perfect` or `bayes`.
pub fn checks_name(checks: CheckMode) -> &'static str {
    match checks {
        CheckMode::Perfect => "perfect",
        CheckMode::Bayes => "bayes",
    }
}

/// The [`CheckMode`] called `name`, or an error naming the allowed words.
pub fn parse_checks(name: &str) -> Result<CheckMode, HarnessError> {
    match name.trim() {
        "perfect" => Ok(CheckMode::Perfect),
        "bayes" => Ok(CheckMode::Bayes),
        other => Err(HarnessError::new(
            HarnessErrorKind::BadSetting,
            format!(
                "unknown checks `{other}`; known: {}",
                CHECKS_NAMES.join(", ")
            ),
        )),
    }
}

/// The target model called `name`: `Some` for `independent` and `unique`,
/// `None` for `domain` (keep the scenario's setting, by default the
/// domain's); an error naming the allowed words otherwise.
pub fn parse_target(name: &str) -> Result<Option<TargetModel>, HarnessError> {
    match name.trim() {
        "independent" => Ok(Some(TargetModel::Independent)),
        "unique" => Ok(Some(TargetModel::Unique)),
        "domain" => Ok(None),
        other => Err(HarnessError::new(
            HarnessErrorKind::BadSetting,
            format!(
                "unknown target `{other}`; known: {}",
                TARGET_NAMES.join(", ")
            ),
        )),
    }
}

/// The position of checks `name` in report order (unknown names last).
pub(crate) fn order(name: &str) -> usize {
    CHECKS_NAMES
        .iter()
        .position(|&n| n == name)
        .unwrap_or(usize::MAX)
}
