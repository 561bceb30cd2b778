//! A band of a sensor model as the language writes it, for the report and
//! the `sensor` items written.

use ferret_lang::model::{Band, SensorModel, Slot};

/// The band of `slot` as the language writes it (`otherwise` for the
/// `otherwise` rates, which are every distance of a model without bands).
pub(crate) fn band_text(model: &SensorModel, slot: Slot) -> String {
    match slot {
        Slot::Band(i) => model
            .bands()
            .get(i)
            .map_or_else(|| "otherwise".into(), band),
        Slot::Otherwise => "otherwise".into(),
    }
}

fn band(b: &Band) -> String {
    let lt = |inclusive: bool| if inclusive { "<=" } else { "<" };
    let gt = |inclusive: bool| if inclusive { ">=" } else { ">" };
    match (b.lower(), b.upper()) {
        (Some(l), Some(u)) => format!(
            "{} {} distance {} {}",
            l.metres(),
            lt(l.inclusive()),
            lt(u.inclusive()),
            u.metres()
        ),
        (Some(l), None) => format!("distance {} {}", gt(l.inclusive()), l.metres()),
        (None, Some(u)) => format!("distance {} {}", lt(u.inclusive()), u.metres()),
        (None, None) => "distance >= 0".into(),
    }
}
