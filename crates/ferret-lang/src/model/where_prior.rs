//! Where-priors: how likely the object sought is in a map sector.

use super::ids::FeatureId;

/// `prior in-sector(?x, kitchen) given shape(?x) { cup: 0.6, otherwise: 0.2 };`
/// (or `: 0.3;`), checked: P(the object sought is in sector `kitchen`),
/// possibly given the value of one unary simple feature of it.
///
/// The checker guarantees that every probability is in `[0, 1]`, that a
/// sector has at most one where-prior, that every where-prior of a domain is
/// conditioned on the same feature (or none), and that, for each value of
/// that feature, the probabilities of all sectors sum to at most 1: what is
/// left belongs to the sectors no where-prior names.
///
/// ```
/// let d = ferret_lang::Domain::parse(r#"
///     look(?o : object){ robot-actions: (look-at(?o)) }
///     feature shape(?x : object) : {cup, box} by look(?x);
///     prior shape(?x) = cup : 0.25;
///     prior in-sector(?x, kitchen) given shape(?x) { cup: 0.6, otherwise: 0.2 };
///     prior in-sector(?x, hall) : 0.1;
/// "#).unwrap();
/// let [kitchen, hall] = d.where_priors() else { panic!() };
/// assert_eq!(kitchen.sector(), "kitchen");
/// assert_eq!(kitchen.on(), d.feature_id("shape"));
/// assert_eq!(kitchen.probability(Some(0)), 0.6); // a cup
/// assert_eq!(kitchen.probability(Some(1)), 0.2); // a box: `otherwise`
/// // Not knowing the shape: .25 · .6 + .75 · .2.
/// assert!((kitchen.probability(None) - 0.3).abs() < 1e-12);
/// assert_eq!(hall.probability(Some(0)), 0.1);
/// assert_eq!(hall.probability(None), 0.1);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct WherePrior {
    /// The sector's name, as the robot's percepts name it.
    pub(crate) sector: String,
    /// The conditioning feature, if any.
    pub(crate) on: Option<FeatureId>,
    /// The probability for each value of `on` (`otherwise` already spread
    /// over the missing ones); one entry when unconditional.
    pub(crate) cases: Vec<f64>,
    /// The probability when the value of `on` is unknown: the cases
    /// weighted by that feature's own (unconditional) priors.
    pub(crate) marginal: f64,
}

impl WherePrior {
    /// The sector's name.
    pub fn sector(&self) -> &str {
        &self.sector
    }

    /// The feature the probability is conditioned on; `None` for `: P`.
    pub fn on(&self) -> Option<FeatureId> {
        self.on
    }

    /// P(in the sector | the conditioning feature takes value index
    /// `value`); with `None` (value unknown), the marginal over that
    /// feature's priors. An unconditional where-prior gives its one
    /// probability whatever `value`; an index out of range counts as
    /// unknown.
    pub fn probability(&self, value: Option<usize>) -> f64 {
        match (self.on, value.and_then(|v| self.cases.get(v))) {
            (Some(_), Some(p)) => *p,
            (Some(_), None) => self.marginal,
            (None, _) => self.marginal,
        }
    }
}
