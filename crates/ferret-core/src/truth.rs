//! Three-valued truth and the paper's Table 1.

use serde::Serialize;
use std::fmt;

/// The result of evaluating a feature: holds (1), does not hold (0), or
/// undecided (u), e.g. because the observation was occluded.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Truth {
    /// 0: the feature does not hold.
    False,
    /// 1: the feature holds.
    True,
    /// u: not known yet.
    Undecided,
}

impl Truth {
    /// Whether the value is 0 or 1.
    pub fn is_decided(self) -> bool {
        self != Truth::Undecided
    }

    /// The paper's notation: `0`, `1` or `u`.
    pub fn symbol(self) -> &'static str {
        match self {
            Truth::False => "0",
            Truth::True => "1",
            Truth::Undecided => "u",
        }
    }
}

impl fmt::Display for Truth {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.symbol())
    }
}

impl From<bool> for Truth {
    fn from(b: bool) -> Truth {
        if b { Truth::True } else { Truth::False }
    }
}

pub use ferret_lang::model::Junction;

/// Table 1: the truth of complex feature `f_i` of type `junction` after its
/// sub-feature `f_ij` evaluated to `checked`, given the current truth of the
/// other sub-features `f_ik`, k ≠ j.
///
/// | case | type | truth(f_ij) | truth(f_i) |
/// |---|---|---|---|
/// | 1 | OR | 0 | 0 if every other is 0, u if another is u |
/// | 2 | OR | 1 | 1 |
/// | 3 | OR | u | u |
/// | 4 | AND | 0 | 0 |
/// | 5 | AND | 1 | 1 if every other is 1, u if another is u |
/// | 6 | AND | u | u |
///
/// Table 1 presumes the parent was undecided before the check, so no other
/// sub-feature is already 1 (OR) or 0 (AND). For completeness this function
/// answers the decided parent too (Kleene's logic): an OR with another 1 is 1
/// in cases 1 and 3, an AND with another 0 is 0 in cases 5 and 6.
///
/// ```
/// use ferret_core::{Junction, Truth, evaluate_truth};
/// let others = [Truth::Undecided, Truth::False];
/// assert_eq!(evaluate_truth(Junction::Or, Truth::False, others), Truth::Undecided); // case 1
/// assert_eq!(evaluate_truth(Junction::And, Truth::False, others), Truth::False); // case 4
/// ```
pub fn evaluate_truth(
    junction: Junction,
    checked: Truth,
    others: impl IntoIterator<Item = Truth>,
) -> Truth {
    let (absorbing, neutral) = match junction {
        Junction::Or => (Truth::True, Truth::False),
        Junction::And => (Truth::False, Truth::True),
    };
    if checked == absorbing {
        return absorbing; // cases 2 and 4
    }
    // Cases 1, 3, 5, 6: the rest decides.
    let mut all_neutral = checked == neutral;
    for other in others {
        if other == absorbing {
            return absorbing;
        }
        if other != neutral {
            all_neutral = false;
        }
    }
    if all_neutral {
        neutral
    } else {
        Truth::Undecided
    }
}

/// The truth of a junction of `children` (Kleene's three-valued AND / OR).
/// It agrees with [`evaluate_truth`] for every choice of checked child.
pub fn junction_truth(junction: Junction, children: impl IntoIterator<Item = Truth>) -> Truth {
    let mut iter = children.into_iter();
    match iter.next() {
        // An empty AND holds, an empty OR does not.
        None => match junction {
            Junction::And => Truth::True,
            Junction::Or => Truth::False,
        },
        Some(first) => evaluate_truth(junction, first, iter),
    }
}

/// The truth of a junction that may still grow (a generator over objects,
/// `for ?y in objects(CLASS)`) whose children so far give `truth`: an
/// object perceived later may still make the OR hold or the AND fail, so
/// neither is decided by the children so far.
pub(crate) fn growing_junction_truth(junction: Junction, truth: Truth) -> Truth {
    match (junction, truth) {
        (Junction::Or, Truth::False) | (Junction::And, Truth::True) => Truth::Undecided,
        (_, t) => t,
    }
}
