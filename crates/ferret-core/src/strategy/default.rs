//! The strategy of an engine built without one: the best measured
//! criterion for the search's situation (issue 14), or the paper's rule
//! where the settings ask for the paper.
//!
//! Why one rule serves every measured situation: `lookahead` decides as
//! `ratio` when costs are fixed (no robot position, so no travel), where
//! `ratio` is optimal on every depth-2 instance and within 0.06 % of the
//! optimum at depth 3, and looks two checks ahead when travel counts, where
//! `ratio` alone is up to 23 % above the optimum. The figures behind each
//! sentence of [`DefaultChoice::why`] are in docs/performance.md.

use ferret_lang::Domain;

use super::criterion::Strategy;
use crate::config::{CheckMode, DefaultStrategy, EngineConfig};

/// Which strategy an engine built without one uses, and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DefaultChoice {
    /// The strategy's name, as [`super::by_name`] knows it.
    pub name: &'static str,
    /// Why, in a sentence or two for a person: the situation and the
    /// measurement that makes this the choice.
    pub why: String,
}

/// The situation a default is chosen for, as far as it is known before
/// the search: whether readings are weighed as noisy.
fn noisy(domain: &Domain, config: &EngineConfig) -> bool {
    config.check_mode == CheckMode::Bayes
        && domain
            .templates()
            .iter()
            .any(|t| t.sensor().is_some_and(|m| !m.is_perfect()))
}

/// The default for `domain` under `config`: its name and why it is chosen.
pub fn default_choice(domain: &Domain, config: &EngineConfig) -> DefaultChoice {
    match config.default_strategy {
        DefaultStrategy::Paper => DefaultChoice {
            name: DefaultStrategy::Paper.name(),
            why: "the paper's rule, kept by the paper-faithful settings \
                  (EngineConfig::paper, the paper's scenarios)"
                .to_owned(),
        },
        DefaultStrategy::Measured => {
            let sensors = if noisy(domain, config) {
                "; with the domain's noisy sensors it needs fewer \
                 observations than the paper's rule on series 2 and the \
                 houses at the same success"
            } else {
                ""
            };
            DefaultChoice {
                name: DefaultStrategy::Measured.name(),
                why: format!(
                    "the best measured criterion: with travel (once the \
                     robot's position is known) it looks two checks ahead \
                     and stays within 0.1 % of the optimum on average; \
                     with fixed costs it decides as ratio, optimal at \
                     depth 2{sensors}"
                ),
            }
        }
    }
}

/// The strategy [`default_choice`] names, with its default settings.
pub fn default_strategy(domain: &Domain, config: &EngineConfig) -> Box<dyn Strategy> {
    let name = default_choice(domain, config).name;
    super::by_name(name).expect("a default is a core strategy")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper-faithful settings keep the paper's rule; the defaults
    /// take the measured one; the noise sentence follows the sensors.
    #[test]
    fn the_default_follows_the_settings_and_the_sensors() {
        let perfect = Domain::parse(
            "look(?o : object){ robot-actions: (look-at(?o)) }
             feature seen(?x : object) by look(?x);",
        )
        .unwrap();
        let noisy = Domain::parse(
            "look(?o : object){ robot-actions: (look-at(?o)) }
             feature seen(?x : object) by look(?x);
             sensor look { tpr: 0.9, fpr: 0.05 };",
        )
        .unwrap();
        let paper = default_choice(&perfect, &EngineConfig::paper());
        assert_eq!(paper.name, "paper");
        assert_eq!(
            default_strategy(&perfect, &EngineConfig::paper()).name(),
            "paper"
        );
        let measured = default_choice(&perfect, &EngineConfig::default());
        assert_eq!(measured.name, "lookahead");
        assert_eq!(
            default_strategy(&noisy, &EngineConfig::default()).name(),
            "lookahead"
        );
        assert!(!measured.why.contains("noisy"), "{}", measured.why);
        assert!(
            default_choice(&noisy, &EngineConfig::default())
                .why
                .contains("noisy")
        );
        // Perfect checks ignore the sensor models.
        let perfect_checks = EngineConfig {
            check_mode: CheckMode::Perfect,
            ..EngineConfig::default()
        };
        assert!(
            !default_choice(&noisy, &perfect_checks)
                .why
                .contains("noisy")
        );
    }
}
