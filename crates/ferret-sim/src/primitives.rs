//! The robot primitives the simulator executes, and the arguments each
//! accepts: what a domain's templates may ask of the simulated robot.

use ferret_lang::Domain;
use ferret_lang::model::Term;

/// The robot primitives the simulator executes.
pub const PRIMITIVES: &[&str] = &[
    "move-to",
    "look-at",
    "approach",
    "smell",
    "look-around",
    "look-from",
];

/// The first template action naming a primitive the simulator lacks.
pub(crate) fn unknown_primitive(domain: &Domain) -> Option<(String, String)> {
    domain.templates().iter().find_map(|t| {
        t.actions()
            .iter()
            .find(|a| !PRIMITIVES.contains(&a.name()))
            .map(|a| (t.name().to_owned(), a.name().to_owned()))
    })
}

/// The message for a template naming an unknown primitive.
pub(crate) fn primitive_message(template: &str, primitive: &str) -> String {
    format!(
        "template `{template}` names robot primitive `{primitive}`, which the simulator does not implement (known: {})",
        PRIMITIVES.join(", ")
    )
}

/// What an argument of a robot primitive may be.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Accepts {
    /// An object (a template variable of type `object`).
    Object,
    /// Where to drive: a location or an object (a variable of type
    /// `location` or `object`).
    Place,
}

impl Accepts {
    fn fits(self, ty: &str) -> bool {
        match self {
            Accepts::Object => ty == "object",
            Accepts::Place => ty == "object" || ty == "location",
        }
    }

    fn describe(self) -> &'static str {
        match self {
            Accepts::Object => "an object",
            Accepts::Place => "a location or an object",
        }
    }
}

/// The arguments each primitive of [`PRIMITIVES`] accepts, as `World`
/// executes them: the required ones, then up to `optional` more. No
/// primitive accepts a constant: a symbol or number names nothing the robot
/// can drive to, look at or smell.
const SIGNATURES: &[(&str, &[Accepts], usize, &str)] = &[
    (
        "move-to",
        &[Accepts::Place],
        0,
        "move-to(location or object)",
    ),
    ("look-at", &[Accepts::Object], 0, "look-at(object)"),
    ("approach", &[Accepts::Object], 0, "approach(object)"),
    ("smell", &[Accepts::Object], 0, "smell(object)"),
    ("look-around", &[], 0, "look-around()"),
    (
        "look-from",
        &[Accepts::Place, Accepts::Object],
        1,
        "look-from(location or object[, object])",
    ),
];

/// An argument of a template's robot action, for [`arguments_message`].
pub(crate) enum ArgView {
    /// A variable, by name without `?`.
    Var(String),
    /// A symbol or number, as written.
    Constant(String),
}

/// Why template `template` (its parameters: name, type) may not call
/// `primitive` with `args`; `None` when it may (or the primitive is not
/// one of the simulator's: [`primitive_message`] tells that).
pub(crate) fn arguments_message(
    template: &str,
    params: &[(&str, &str)],
    primitive: &str,
    args: &[ArgView],
) -> Option<String> {
    let &(_, accepts, optional, usage) = SIGNATURES.iter().find(|s| s.0 == primitive)?;
    let (min, max) = (accepts.len() - optional, accepts.len());
    let why = if !(min..=max).contains(&args.len()) {
        let takes = match (min, max) {
            (0, 0) => "no argument".to_owned(),
            (1, 1) => "1 argument".to_owned(),
            (a, b) if a == b => format!("{a} arguments"),
            (a, b) => format!("{a} or {b} arguments"),
        };
        Some(format!("`{primitive}` takes {takes}, given {}", args.len()))
    } else {
        args.iter()
            .zip(accepts)
            .enumerate()
            .find_map(|(i, (arg, want))| {
                let not = match arg {
                    ArgView::Constant(c) => format!("the constant `{c}`"),
                    ArgView::Var(v) => match params.iter().find(|(n, _)| n == v) {
                        Some((_, ty)) if want.fits(ty) => return None,
                        Some((_, ty)) => format!("`?{v}` of type {ty}"),
                        None => format!("`?{v}`, which is not a parameter"),
                    },
                };
                Some(format!(
                    "argument {} of `{primitive}` must be {}, not {not}",
                    i + 1,
                    want.describe()
                ))
            })
    }?;
    Some(format!(
        "template `{template}` calls a robot primitive wrongly: {why} (the simulator's primitive is {usage})"
    ))
}

/// The first template action whose arguments its primitive does not accept.
pub(crate) fn bad_arguments(domain: &Domain) -> Option<String> {
    domain.templates().iter().find_map(|t| {
        let params: Vec<(&str, &str)> = t.params().iter().map(|p| (p.name(), p.ty())).collect();
        t.actions().iter().find_map(|a| {
            let args: Vec<ArgView> = a
                .args()
                .iter()
                .map(|t| match t {
                    Term::Var(v) => ArgView::Var(v.clone()),
                    Term::Symbol(s) => ArgView::Constant(s.clone()),
                    Term::Number(x) => ArgView::Constant(x.to_string()),
                })
                .collect();
            arguments_message(t.name(), &params, a.name(), &args)
        })
    })
}
