//! The strategy of an engine built without one: the best measured
//! criterion for the search's situation (issue 14), or the paper's rule
//! where the settings ask for the paper.
//!
//! Why these two: with perfect checks (or a domain whose sensors are all
//! perfect) `lookahead` is the best measured rule: with fixed costs the
//! optimum over the last 10 leaves and `ratio` before (the optimum at 8
//! tests on the depth-3 family, where `ratio` is not); on the travel
//! family the optimum at 8 tests and within 0.06 % at 12, where `ratio`
//! is 2 % above it; and it drives less than `ratio` in the houses.
//! When readings are weighed as noisy (`CheckMode::Bayes` with imperfect
//! sensor models) `ratio` is: `lookahead` values a check as if it decided
//! its fact, once and independently of the others, and takes 0.3–1.0 more
//! observations per episode for the same cost (series 2, the houses), with
//! a few more wrong answers. The figures are in docs/performance.md, "The
//! default strategy".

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

/// The name of the measured default: `ratio` when readings are weighed as
/// noisy, `lookahead` otherwise (an abstract instance's tests are perfect).
pub fn measured_default(noisy: bool) -> &'static str {
    if noisy { "ratio" } else { "lookahead" }
}

/// The default for `domain` under `config`: its name and why it is chosen.
pub fn default_choice(domain: &Domain, config: &EngineConfig) -> DefaultChoice {
    match config.default_strategy {
        DefaultStrategy::Paper => DefaultChoice {
            name: "paper",
            why: "the paper's rule, kept by the paper-faithful settings \
                  (EngineConfig::paper, the paper's scenarios)"
                .to_owned(),
        },
        DefaultStrategy::Measured if noisy(domain, config) => DefaultChoice {
            name: measured_default(true),
            why: "the best measured criterion with noisy sensors: the \
                  domain declares imperfect sensor models and readings are \
                  weighed by them, where ratio takes the fewest observations \
                  for the same cost (lookahead, best with perfect checks, \
                  takes 0.3 to 1.0 more per episode on series 2 and the \
                  houses)"
                .to_owned(),
        },
        DefaultStrategy::Measured => DefaultChoice {
            name: measured_default(false),
            why: "the best measured criterion with perfect checks: with \
                  travel (once the robot's position is known) it looks two \
                  checks ahead and plays the optimal policy over the last \
                  10 leaves: the optimum on 8-test instances, within 0.1 % \
                  on average at 12 where ratio is 2 % above it; with fixed \
                  costs it decides as ratio, optimal at depth 2, and plays \
                  the optimal policy over the last 10 leaves"
                .to_owned(),
        },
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
    /// take the measured one: `ratio` with noisy sensors weighed as noisy,
    /// `lookahead` otherwise.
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
        assert!(measured.why.contains("perfect checks"), "{}", measured.why);
        // Noisy sensors weighed as such: ratio.
        let with_noise = default_choice(&noisy, &EngineConfig::default());
        assert_eq!(with_noise.name, "ratio");
        assert!(
            with_noise.why.contains("noisy sensors"),
            "{}",
            with_noise.why
        );
        let strategy = default_strategy(&noisy, &EngineConfig::default());
        assert_eq!(strategy.name(), "ratio");
        // Perfect checks ignore the sensor models.
        let perfect_checks = EngineConfig {
            check_mode: CheckMode::Perfect,
            ..EngineConfig::default()
        };
        assert_eq!(default_choice(&noisy, &perfect_checks).name, "lookahead");
    }
}
