//! What an instance may hold: the format's limits, as named constants,
//! and the checks of numbers and nesting that hold them at load, so that
//! nothing refused here can fail later inside the solver or the bridge.

use crate::error::{InstanceError, InstanceErrorKind as K};
use crate::wire::Point;

/// The most tests an instance may have: the solver represents
/// assignments as 64-bit masks. What the exact optimum can solve is
/// less: [`crate::MAX_SOLVE_STATES`].
pub(crate) const MAX_TESTS: usize = 64;

/// The largest instance text [`crate::Instance::from_json`] and
/// [`crate::Instance::from_file`] read, in bytes (1 MiB): 64 tests and their
/// candidates take a few kilobytes, so this leaves room for long
/// names while a runaway input (`/dev/zero`) is refused at once.
pub const MAX_JSON_BYTES: usize = 1 << 20;

/// The deepest a feature may nest `and`/`or` nodes as written (a
/// `{"test": ...}` directly under a candidate is depth 0). Deeper
/// text would hit the JSON reader's own recursion limit (128 levels
/// of `{`/`[`, two per feature level); 32 is far more than a
/// read-once formula over 64 tests needs after flattening, and keeps
/// the engine's encoding of it within the domain language's nesting.
pub const MAX_FEATURE_DEPTH: usize = 32;

/// The largest cost a test may have. Every sum the solver forms (at
/// most [`crate::Instance::MAX_TESTS`] costs plus as many legs of travel)
/// stays below 1e14, finite, with ratios between them meaningful.
pub const MAX_COST: f64 = 1e12;

/// The largest absolute value of a coordinate of `start` or `at`. The
/// engine holds positions as `f32`, whose step at 1e6 is 1/16: beyond
/// it the strategies would see travel rounded to metres, and the
/// engine's choices would drift from the instance's exact distances.
pub const MAX_COORDINATE: f64 = 1e6;

/// `field` names the JSON field (`tests.x0.p`).
pub(crate) fn check_probability(p: f64, field: &str) -> Result<(), InstanceError> {
    let reason = if p.is_nan() {
        "is not a number"
    } else if p == 0.0 && p.is_sign_negative() {
        "is negative zero (write 0)"
    } else if !(0.0..=1.0).contains(&p) {
        "is outside [0, 1]"
    } else {
        return Ok(());
    };
    Err(InstanceError::at(
        K::ProbabilityOutOfRange,
        field,
        format!("p = {p} {reason}: a probability is in [0, 1]"),
    ))
}

pub(crate) fn check_cost(cost: f64, field: &str) -> Result<(), InstanceError> {
    let max = MAX_COST;
    let reason = if !cost.is_finite() {
        "is not a finite number"
    } else if cost == 0.0 && cost.is_sign_negative() {
        "is negative zero (write 0)"
    } else if cost < 0.0 {
        "is negative"
    } else if cost > max {
        "is above the largest cost (MAX_COST), so that every sum of costs stays finite"
    } else {
        return Ok(());
    };
    Err(InstanceError::at(
        K::InvalidCost,
        field,
        format!("cost = {cost} {reason}: a cost is in [0, {max:e}]"),
    ))
}

pub(crate) fn check_point(p: Point, field: &str) -> Result<(), InstanceError> {
    let max = MAX_COORDINATE;
    let reason = if !p.iter().all(|c| c.is_finite()) {
        "is not a finite point"
    } else if p.iter().any(|c| c.abs() > max) {
        "is outside the plane the engine represents (MAX_COORDINATE)"
    } else {
        return Ok(());
    };
    Err(InstanceError::at(
        K::InvalidPosition,
        field,
        format!("{p:?} {reason}: each coordinate is within ±{max:e}"),
    ))
}

/// The JSON field of a test's attribute: `tests.NAME.FIELD`, the name
/// quoted when it is not a plain word.
pub(crate) fn test_field(name: &str, field: &str) -> String {
    let plain = !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_');
    if plain {
        format!("tests.{name}.{field}")
    } else {
        format!("tests.{name:?}.{field}")
    }
}

/// Refuses text longer than [`MAX_JSON_BYTES`], or nested deeper
/// than the format allows, before the JSON reader sees it (its own limit
/// would say only "recursion limit exceeded").
pub(crate) fn check_text(json: &str) -> Result<(), InstanceError> {
    if json.len() > MAX_JSON_BYTES {
        return Err(InstanceError::new(
            K::TooLarge,
            format!(
                "{} bytes; an instance is at most {} bytes (MAX_JSON_BYTES)",
                json.len(),
                MAX_JSON_BYTES
            ),
        ));
    }
    // The root object, `candidates`, a candidate and its feature node
    // are 4 levels; each and/or adds its object and its list.
    let max = 4 + 2 * MAX_FEATURE_DEPTH;
    let (mut depth, mut in_string, mut escaped) = (0usize, false, false);
    let (mut line, mut column) = (1usize, 0usize);
    for c in json.chars() {
        column += 1;
        if in_string {
            match c {
                _ if escaped => escaped = false,
                '\\' => escaped = true,
                '"' => in_string = false,
                _ => {}
            }
            continue;
        }
        match c {
            '"' => in_string = true,
            '{' | '[' => {
                depth += 1;
                if depth > max {
                    return Err(InstanceError::new(
                        K::TooDeep,
                        format!(
                            "line {line} column {column}: nested deeper than the format allows: a feature nests at most {} `and`/`or` levels (MAX_FEATURE_DEPTH)",
                            MAX_FEATURE_DEPTH
                        ),
                    ));
                }
            }
            '}' | ']' => depth = depth.saturating_sub(1),
            '\n' => (line, column) = (line + 1, 0),
            _ => {}
        }
    }
    Ok(())
}

/// Refuses an and/or nested past [`MAX_FEATURE_DEPTH`] in wire
/// form (built in code rather than read), before recursing into it.
pub(crate) fn check_depth(depth: usize, candidate: &str) -> Result<(), InstanceError> {
    if depth > MAX_FEATURE_DEPTH {
        return Err(InstanceError::new(
            K::TooDeep,
            format!(
                "candidate `{candidate}`: its feature nests more than {} `and`/`or` levels (MAX_FEATURE_DEPTH)",
                MAX_FEATURE_DEPTH
            ),
        ));
    }
    Ok(())
}

/// The most tests an instance with shared tests may have for its states
/// to be keyed (`State::key` packs σ, known and values, into 64 bits).
pub(crate) const MAX_SHARED_KEY_TESTS: usize = 32;

/// The most leaves the candidates' features may have in all. A read-once
/// instance has at most [`crate::Instance::MAX_TESTS`]; shared tests allow
/// more, and every search state evaluates each leaf, so this keeps the
/// work per state small (the text limit alone would allow ~10^5 leaves).
pub const MAX_LEAVES: usize = 256;
