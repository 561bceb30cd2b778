//! The registry of the core strategies, by name.

use super::blackwell::Blackwell;
use super::criterion::Strategy;
use super::infogain::InfoGain;
use super::lookahead::Lookahead;
use super::nearest::Nearest;
use super::paper::{PaperOrdered, Probability};
use super::ratio::Ratio;
use super::steer::Steer;
use super::utility::Utility;

/// The names of the core strategies, as [`by_name`] knows them.
pub const NAMES: &[&str] = &[
    "paper",
    "paper-ordered",
    "nearest",
    "ratio",
    "lookahead",
    "utility",
    "infogain",
    "blackwell",
];

/// The core strategy called `name` (one of [`NAMES`]), with default
/// settings (`utility`: [`Utility::default`], `lookahead`:
/// [`Lookahead::default`]); `None` for another name.
pub fn by_name(name: &str) -> Option<Box<dyn Strategy>> {
    Some(match name {
        "paper" => Box::new(Probability),
        "paper-ordered" => Box::new(Steer::new(PaperOrdered)),
        "nearest" => Box::new(Nearest),
        "ratio" => Box::new(Steer::new(Ratio)),
        "lookahead" => Box::new(Steer::new(Lookahead::default())),
        "utility" => Box::new(Steer::new(Utility::default())),
        "infogain" => Box::new(Steer::new(InfoGain)),
        "blackwell" => Box::new(Blackwell),
        _ => return None,
    })
}
