//! A template calling a robot primitive with arguments it does not accept
//! (wrong count, a variable of the wrong type, a constant) is refused when
//! the scenario loads, at the line of the call.

use std::sync::Arc;

use ferret_lang::Domain;
use ferret_sim::{Part, Scenario, ScenarioErrorKind as K, ScenarioParts, builtin, load};

/// A scenario whose domain has template `t` with `ACTIONS` in it.
fn scenario(actions: &str) -> String {
    format!(
        r#"name = "t"
query = "q"
cell = 0.5
domain-source = """
s(?o : object){{ robot-actions: (look-at(?o)) }}
t(?o : object, ?l : location){{ robot-actions: ({actions}) }}
feature shape(?x : object) : {{a, b}} by s(?x);
feature seen(?x : object, ?l : location) by t(?x, ?l);
query q = find(object(?x)):(and <shape(?x) = a>, (or for ?l in locations(?x) : <seen(?x, ?l)>)).
"""
map = """
##########
#........#
#........#
##########
"""
[robot]
start = [1.25, 1.25]
[[object]]
id = "o-1"
class = "box"
at = [3.25, 0.75]
shape = "a"
"#
    )
}

const GOOD: &[&str] = &[
    "move-to(?l); look-at(?o)",
    "move-to(?o)",
    "approach(?o); smell(?o)",
    "look-around()",
    "look-from(?l)",
    "look-from(?l, ?o)",
    "look-from(?o)",
];

#[test]
fn templates_calling_primitives_as_defined_load() {
    for actions in GOOD {
        load(&scenario(actions), "good.toml").unwrap_or_else(|e| panic!("{actions}: {e}"));
    }
}

#[test]
fn templates_calling_primitives_with_bad_arguments_are_refused_at_the_call() {
    // (actions, what the message must say)
    let cases: &[(&str, &str)] = &[
        ("move-to()", "`move-to` takes 1 argument, given 0"),
        (
            "approach(kitchen)",
            "argument 1 of `approach` must be an object, not the constant `kitchen`",
        ),
        (
            "approach(3)",
            "argument 1 of `approach` must be an object, not the constant `3`",
        ),
        ("smell(?o, ?o)", "`smell` takes 1 argument, given 2"),
        (
            "look-around(?o)",
            "`look-around` takes no argument, given 1",
        ),
        (
            "look-at(?l)",
            "argument 1 of `look-at` must be an object, not `?l` of type location",
        ),
        (
            "approach(?l)",
            "argument 1 of `approach` must be an object, not `?l` of type location",
        ),
        (
            "move-to(here)",
            "argument 1 of `move-to` must be a location or an object, not the constant `here`",
        ),
        ("look-from()", "`look-from` takes 1 or 2 arguments, given 0"),
        (
            "look-from(?l, ?l)",
            "argument 2 of `look-from` must be an object, not `?l` of type location",
        ),
        (
            "look-from(?l, ?o, ?o)",
            "`look-from` takes 1 or 2 arguments, given 3",
        ),
        (
            "look-at(?o); smell(?o, ?o)",
            "`smell` takes 1 argument, given 2",
        ),
    ];
    for (actions, message) in cases {
        let text = scenario(actions);
        let line = 1 + text.lines().position(|l| l.starts_with("t(")).unwrap();
        let e = match load(&text, "bad.toml") {
            Ok(_) => panic!("{actions}: accepted"),
            Err(e) => e,
        };
        assert_eq!(
            (e.kind, e.line),
            (K::PrimitiveArguments, line),
            "{actions}: {e}"
        );
        assert!(
            e.message.contains("template `t`") && e.message.contains(message),
            "{actions}: `{}` lacks `{message}`",
            e.message
        );
    }
}

/// The same refusal for a domain given to `Scenario::new` directly.
#[test]
fn scenario_parts_with_bad_primitive_arguments_are_refused() {
    let s = builtin("gas-bottles").unwrap();
    let text = "t(?o : object){ robot-actions: (move-to(); approach(kitchen)) }\n\
                feature shape(?x : object) : {gas-bottle, box} by t(?x);\n\
                query q = find(object(?x)):(<shape(?x) = gas-bottle>).\n";
    let domain = Domain::parse(text).expect("checks");
    let parts = ScenarioParts {
        name: s.name().to_owned(),
        description: String::new(),
        query: domain.query("q").unwrap().clone(),
        domain: Arc::new(domain),
        map: s.map().clone(),
        sectors: s.sectors().to_vec(),
        objects: s.objects().to_vec(),
        relations: s.relations().to_vec(),
        robot: s.robot().clone(),
        sensors: s.sensors().clone(),
        sensing: Default::default(),
        engine: s.engine_settings().clone(),
    };
    let e = Scenario::new(parts).expect_err("move-to() is refused");
    assert_eq!((e.part, e.kind), (Part::Whole, K::PrimitiveArguments));
    assert!(
        e.message.contains("template `t`")
            && e.message.contains("`move-to` takes 1 argument, given 0"),
        "{}",
        e.message
    );
}
