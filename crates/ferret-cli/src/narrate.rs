//! A narrated trace a person can follow, written from an episode's log.
//! Every id, name and value from the scenario or the engine is [`shown`], so
//! none can break a line or fake one.

use std::fmt::Write as _;

use ferret_core::trace::{CandidateRecord, DecisionRecord};
use ferret_core::{TraceEvent, Truth};
use ferret_sim::{LogEvent, SimEvent};

use crate::shown::shown;

/// The whole narration, one line per event worth telling.
pub fn narrate(events: &[LogEvent]) -> String {
    let mut out = String::new();
    for e in events {
        match e {
            LogEvent::Sim(s) => sim(&mut out, s),
            LogEvent::Engine(t) => engine(&mut out, t),
        }
    }
    out
}

fn xy(p: [f32; 2]) -> String {
    format!("({:.1}, {:.1})", p[0], p[1])
}

fn sim(out: &mut String, e: &SimEvent) {
    let _ = match e {
        SimEvent::Start {
            at,
            heading,
            sectors,
        } => writeln!(
            out,
            "The robot starts at {} facing {heading:.0}°; map sectors: {}.",
            xy(*at),
            if sectors.is_empty() {
                "none".to_owned()
            } else {
                list(sectors)
            }
        ),
        SimEvent::Executed { primitive, .. } => {
            writeln!(out, "    robot: {}", shown(primitive))
        }
        SimEvent::Moved {
            to, length, time, ..
        } => {
            writeln!(
                out,
                "    robot: drove {length:.1} m in {time:.1} s to {}",
                xy(*to)
            )
        }
        SimEvent::Detected {
            object,
            class,
            at,
            distance,
            during,
            properties,
            ..
        } => {
            let props: Vec<String> = properties
                .iter()
                .map(|(f, v)| format!("{} = {}", shown(f), shown(v)))
                .collect();
            let props = if props.is_empty() {
                String::new()
            } else {
                format!(" ({})", props.join(", "))
            };
            writeln!(
                out,
                "    perceived {}, a {}{props}, at {}, {distance:.1} m away while {during}",
                shown(object),
                shown(class),
                xy(*at)
            )
        }
        SimEvent::Leg {
            sector,
            leg,
            viewpoints,
            coverage,
            ..
        } => writeln!(
            out,
            "    robot: explored {}, leg {leg} (plan of {viewpoints} viewpoints): {:.0}% of its visible floor seen",
            shown(sector),
            coverage * 100.0
        ),
        SimEvent::Reading {
            feature,
            args,
            value,
            why,
            ..
        } => writeln!(
            out,
            "    sensor: {}({}) = {} ({})",
            shown(feature),
            list(args),
            shown(value.as_deref().unwrap_or("undetermined")),
            shown(why)
        ),
        // The labels are for `ferret calibrate`, not for the narration.
        SimEvent::Truth { .. } => Ok(()),
    };
}

fn candidates(cs: &[CandidateRecord]) -> String {
    let live: Vec<String> = cs
        .iter()
        .filter(|c| !c.truth.is_decided())
        .map(|c| format!("{} {:.3}", shown(&c.object), c.p))
        .collect();
    if live.is_empty() {
        "none".to_owned()
    } else {
        live.join(", ")
    }
}

fn engine(out: &mut String, e: &TraceEvent) {
    let _ = match e {
        TraceEvent::Perceived {
            new_candidates,
            decided,
            ..
        } => {
            for c in new_candidates {
                let _ = match c.truth {
                    ferret_core::Truth::Undecided => {
                        writeln!(out, "  new candidate {}: P = {:.3}", shown(&c.object), c.p)
                    }
                    ferret_core::Truth::True => {
                        writeln!(out, "  {} matches completely", shown(&c.object))
                    }
                    ferret_core::Truth::False => {
                        writeln!(out, "  {} does not match", shown(&c.object))
                    }
                };
            }
            for c in decided
                .iter()
                .filter(|d| !new_candidates.iter().any(|n| n.object == d.object))
            {
                let now = if c.truth == ferret_core::Truth::True {
                    "a complete match"
                } else {
                    "eliminated"
                };
                let _ = writeln!(out, "  {} is now {now}", shown(&c.object));
            }
            Ok(())
        }
        TraceEvent::Decided {
            step,
            observation,
            candidates: cs,
            decision,
            reason,
        } => {
            let reason = shown(reason);
            match decision {
                DecisionRecord::Check {
                    candidate, path, ..
                } => writeln!(
                    out,
                    "\nDecision {step} (after {observation} observations). Candidates: {}.\n  Check {}: {}\n  why: {reason}",
                    candidates(cs),
                    shown(candidate),
                    shown(&path.join(" > "))
                ),
                DecisionRecord::Explore { sector, .. } => writeln!(
                    out,
                    "\nDecision {step}: no candidate left to check; explore sector {}.\n  why: {reason}",
                    shown(sector)
                ),
                DecisionRecord::Found { object, .. } => writeln!(
                    out,
                    "\nDecision {step} (after {observation} observations): {} is the answer. Candidates: {}.",
                    shown(object),
                    candidates(cs)
                ),
                DecisionRecord::Accepted { object, p } => writeln!(
                    out,
                    "\nDecision {step} (after {observation} observations): {} is accepted unverified (P = {p:.4}). Candidates: {}.\n  why: {reason}",
                    shown(object),
                    candidates(cs)
                ),
                DecisionRecord::Failed { reason: r } => {
                    writeln!(
                        out,
                        "\nDecision {step}: the search failed ({}).\n  why: {reason}",
                        shown(&r.to_string())
                    )
                }
            }
        }
        TraceEvent::Checked {
            observation,
            leaf,
            result,
            posterior,
            readings,
            folded,
            candidate,
            p,
            ..
        } => {
            // Under noisy checks a read leaf may stay undecided: say how likely.
            let belief = if *result == Truth::Undecided && *readings > 0 {
                let s = if *readings == 1 { "" } else { "s" };
                format!(" (P = {posterior:.3} after {readings} reading{s})")
            } else {
                String::new()
            };
            let folds: Vec<String> = folded
                .iter()
                .map(|f| format!("{} is {}", shown(&f.feature), f.truth))
                .collect();
            let folds = if folds.is_empty() {
                String::new()
            } else {
                format!("; by Table 1 {}", folds.join(", "))
            };
            writeln!(
                out,
                "  observation {observation}: {} is {result}{belief}{folds}; P({}) = {p:.3}",
                shown(leaf),
                shown(candidate)
            )
        }
        TraceEvent::Explored {
            sector, coverage, ..
        } if *coverage < 1.0 => writeln!(
            out,
            "  sector {} explored to {:.0}% of its visible floor",
            shown(sector),
            100.0 * coverage
        ),
        TraceEvent::Explored { sector, .. } => {
            writeln!(out, "  sector {} explored", shown(sector))
        }
        // The observation's line says what was read.
        TraceEvent::Read { .. } => Ok(()),
    };
}

/// `items`, each [`shown`], comma-separated.
fn list(items: &[String]) -> String {
    let shown: Vec<String> = items.iter().map(|i| shown(i).to_string()).collect();
    shown.join(", ")
}
