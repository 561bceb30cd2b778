//! Labelled calibration: where the truth of a fact is known, each of its
//! readings is counted as what it was (a true or a false positive, a miss,
//! a right or a wrong value).
//!
//! Why counting is right although the engine chose what to read, and when
//! to stop, from earlier readings: each reading's outcome given the truth
//! does not depend on why it was taken, so the counts are those of
//! independent trials.

use crate::data::Data;
use crate::tally::Tally;

/// One tally per key. The undecided rate counts every reading, labelled or
/// not (an undecided reading does not depend on the truth); the others
/// only the labelled ones.
pub(crate) fn labelled(data: &Data) -> Vec<Tally> {
    let mut t = vec![Tally::default(); data.keys.len()];
    for f in &data.facts {
        let info = &data.features[f.feature];
        for o in &f.readings {
            let tally = &mut t[o.key];
            tally.tries += 1.0;
            let Some(read) = o.read else {
                tally.undecided += 1.0;
                continue;
            };
            let Some(truth) = f.truth else {
                continue;
            };
            match info.true_index {
                Some(yes) => tally.boolean(f64::from(u8::from(truth == yes)), read == yes),
                None => tally.valued(f64::from(u8::from(truth == read)), info.values),
            }
        }
    }
    t
}

/// Readings of facts with a label.
pub(crate) fn labelled_readings(data: &Data) -> usize {
    data.facts
        .iter()
        .filter(|f| f.truth.is_some())
        .map(|f| f.readings.len())
        .sum()
}
