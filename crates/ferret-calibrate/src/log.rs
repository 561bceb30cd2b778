//! Logged runs as calibration reads them: the engine's `read` records (one
//! per reading, with its template, fact, value and distance), its
//! `perceived` records (the objects that became candidates, which
//! `--unique` weighs as possible holders though some were never read) and,
//! in a labelled run, a `truth` record (the true value of facts read).
//! Every other record is passed over, so a whole `trace.jsonl` of `ferret run`,
//! a served session's `trace` records or an episode log of `ferret eval
//! --logs` can be given as it is.

use std::collections::BTreeMap;

use serde_json::Value;

use crate::error::{CalibrateError, CalibrateErrorKind};

/// One reading, as logged.
#[derive(Clone, Debug, PartialEq)]
pub struct Reading {
    /// The observation-action template whose sensor took it.
    pub template: String,
    /// The fact read, `feature(arg, ...)`.
    pub fact: String,
    /// The value read; `None` for undecided.
    pub value: Option<String>,
    /// Metres from the robot to the object, when known.
    pub distance: Option<f64>,
    /// Where it was logged: `log:line`.
    pub at: String,
}

/// One search: its readings in order and the labels known for its facts.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Episode {
    /// Where it was logged (the log's name, with the episode's number when
    /// the log holds several).
    pub name: String,
    /// The readings.
    pub readings: Vec<Reading>,
    /// The true value of facts, by fact (empty for an unlabelled run).
    pub truths: BTreeMap<String, String>,
    /// The objects that became candidates, in the order they did (from
    /// the `new_candidates` of `perceived` records; a name given twice is
    /// one object): under `--unique`, each is as likely to be the holder
    /// as an object read.
    pub candidates: Vec<String>,
}

/// The episodes of one log's JSON lines, `name` naming the log in errors.
/// A simulator `start` record begins a new episode, so that logs written
/// one after the other can be given as one; without one the log is one
/// episode. Blank lines are skipped.
///
/// ```
/// let log = r#"{"event":"read","step":0,"template":"look-for-mark","fact":"observed-mark(b, b/l1)","value":"true","distance":1.5,"passing":false}
/// {"event":"truth","facts":[{"fact":"observed-mark(b, b/l1)","value":"true"}]}"#;
/// let episodes = ferret_calibrate::episodes("run.jsonl", log)?;
/// assert_eq!(episodes.len(), 1);
/// assert_eq!(episodes[0].readings[0].distance, Some(1.5));
/// assert_eq!(episodes[0].truths["observed-mark(b, b/l1)"], "true");
/// # Ok::<(), ferret_calibrate::CalibrateError>(())
/// ```
pub fn episodes(name: &str, text: &str) -> Result<Vec<Episode>, CalibrateError> {
    let mut out: Vec<Episode> = Vec::new();
    let mut current = Episode::default();
    for (i, line) in text.lines().enumerate() {
        let at = format!("{name}:{}", i + 1);
        if line.trim().is_empty() {
            continue;
        }
        let record: Value =
            serde_json::from_str(line).map_err(|e| bad(&at, format!("not a JSON record ({e})")))?;
        let Some(event) = record.get("event").and_then(Value::as_str) else {
            return Err(bad(&at, "a record without an `event` name".into()));
        };
        match event {
            "start" if !current.is_empty() => {
                out.push(std::mem::take(&mut current));
            }
            "read" => current.readings.push(reading(&record, at)?),
            "perceived" => candidates(&record, &at, &mut current.candidates)?,
            "truth" => truths(&record, &at, &mut current.truths)?,
            _ => {}
        }
    }
    if !current.is_empty() {
        out.push(current);
    }
    let many = out.len() > 1;
    for (k, e) in out.iter_mut().enumerate() {
        e.name = if many {
            format!("{name} (episode {})", k + 1)
        } else {
            name.to_owned()
        };
    }
    Ok(out)
}

fn reading(record: &Value, at: String) -> Result<Reading, CalibrateError> {
    let text = |field: &str| {
        record
            .get(field)
            .and_then(Value::as_str)
            .map(str::to_owned)
            .ok_or_else(|| {
                bad(
                    &at,
                    format!("a `read` record without its `{field}` (a string)"),
                )
            })
    };
    let template = text("template")?;
    let fact = text("fact")?;
    let value = match record.get("value") {
        None | Some(Value::Null) => None,
        Some(Value::String(s)) => Some(s.clone()),
        Some(_) => {
            return Err(bad(
                &at,
                "a `read` record whose `value` is not a string or null".into(),
            ));
        }
    };
    let distance = match record.get("distance") {
        None | Some(Value::Null) => None,
        Some(v) => match v.as_f64() {
            Some(d) if d.is_finite() && d >= 0.0 => Some(d),
            _ => {
                return Err(bad(
                    &at,
                    format!("a `read` record whose `distance` ({v}) is not a distance in metres"),
                ));
            }
        },
    };
    Ok(Reading {
        template,
        fact,
        value,
        distance,
        at,
    })
}

fn truths(
    record: &Value,
    at: &str,
    into: &mut BTreeMap<String, String>,
) -> Result<(), CalibrateError> {
    let Some(facts) = record.get("facts").and_then(Value::as_array) else {
        return Err(bad(
            at,
            "a `truth` record without its `facts` (a list)".into(),
        ));
    };
    for f in facts {
        let (Some(fact), Some(value)) = (
            f.get("fact").and_then(Value::as_str),
            f.get("value").and_then(Value::as_str),
        ) else {
            return Err(bad(
                at,
                "a `truth` record whose facts are not {\"fact\": ..., \"value\": ...}".into(),
            ));
        };
        if let Some(before) = into.insert(fact.to_owned(), value.to_owned())
            && before != value
        {
            return Err(bad(
                at,
                format!("`{fact}` is labelled both `{before}` and `{value}`"),
            ));
        }
    }
    Ok(())
}

/// The objects of a `perceived` record's `new_candidates`, when it has
/// them (a record without the list is one of another tool's, passed
/// over); an object named twice is one candidate (`Data::resolve`).
fn candidates(record: &Value, at: &str, into: &mut Vec<String>) -> Result<(), CalibrateError> {
    let Some(list) = record.get("new_candidates") else {
        return Ok(());
    };
    let objects = list.as_array().and_then(|l| {
        l.iter()
            .map(|c| c.get("object").and_then(Value::as_str))
            .collect::<Option<Vec<&str>>>()
    });
    let Some(objects) = objects else {
        return Err(bad(
            at,
            "a `perceived` record whose `new_candidates` are not [{\"object\": ...}, ...]".into(),
        ));
    };
    into.extend(objects.into_iter().map(str::to_owned));
    Ok(())
}

impl Episode {
    fn is_empty(&self) -> bool {
        self.readings.is_empty() && self.truths.is_empty() && self.candidates.is_empty()
    }
}

fn bad(at: &str, why: String) -> CalibrateError {
    CalibrateError::new(CalibrateErrorKind::Log, format!("{at}: {why}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// (log, the error's kind and a part of its message), derived by hand.
    #[test]
    fn bad_lines_are_named() {
        let table: &[(&str, &str)] = &[
            ("{", "x:1: not a JSON record"),
            ("\n[1]", "x:2: a record without an `event`"),
            (
                r#"{"event":"read","fact":"f(a)"}"#,
                "x:1: a `read` record without its `template`",
            ),
            (
                r#"{"event":"read","template":"t","fact":"f(a)","value":3}"#,
                "`value` is not a string or null",
            ),
            (
                r#"{"event":"read","template":"t","fact":"f(a)","value":null,"distance":-1}"#,
                "`distance` (-1) is not a distance",
            ),
            (r#"{"event":"truth"}"#, "without its `facts`"),
            (
                r#"{"event":"perceived","new_candidates":[{"p":0.5}]}"#,
                "x:1: a `perceived` record whose `new_candidates` are not",
            ),
            (
                r#"{"event":"perceived","new_candidates":"gb-1"}"#,
                "whose `new_candidates` are not",
            ),
            (
                r#"{"event":"truth","facts":[{"fact":"f(a)","value":"x"},{"fact":"f(a)","value":"y"}]}"#,
                "`f(a)` is labelled both `x` and `y`",
            ),
        ];
        for (log, want) in table {
            let e = episodes("x", log).unwrap_err();
            assert_eq!(e.kind, CalibrateErrorKind::Log, "{log}");
            assert!(e.message.contains(want), "{log}: {}", e.message);
        }
    }

    #[test]
    fn a_start_record_begins_an_episode_and_other_records_are_passed_over() {
        let read = r#"{"event":"read","template":"t","fact":"f(a)","value":null}"#;
        let log = format!(
            "{{\"event\":\"start\"}}\n{read}\n{{\"event\":\"decided\",\"step\":1}}\n\n{{\"event\":\"start\"}}\n{read}\n{read}"
        );
        let e = episodes("x", &log).unwrap();
        assert_eq!(
            e.iter().map(|e| e.readings.len()).collect::<Vec<_>>(),
            [1, 2]
        );
        assert_eq!(e[1].name, "x (episode 2)");
        assert_eq!(e[1].readings[1].at, "x:7");
        assert_eq!(e[0].readings[0].value, None);
    }

    #[test]
    fn candidates_come_from_perceived_records() {
        let log = r#"{"event":"perceived","step":0,"new_objects":["a","b","c"],"new_candidates":[{"object":"a","p":0.8},{"object":"c","p":0.8}]}
{"event":"perceived","step":1,"new_objects":[]}
{"event":"perceived","step":2,"new_candidates":[{"object":"d"},{"object":"a"}]}"#;
        let e = episodes("x", log).unwrap();
        assert_eq!(e.len(), 1);
        assert_eq!(e[0].candidates, ["a", "c", "d", "a"]);
    }
}
