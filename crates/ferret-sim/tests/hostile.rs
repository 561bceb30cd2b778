//! Hostile or careless input is refused when the scenario loads, at the
//! line of the field at fault and with the reason (and the limit's name when
//! a limit is passed), instead of running and failing later or hanging.

use ferret_sim::map::Grid;
use ferret_sim::{
    MAX_FILE_BYTES, MAX_OBJECTS, Part, Scenario, ScenarioErrorKind as K, builtin, load, load_file,
};

use crate::common;
use common::{ROOM, parts_of};

/// `ROOM` with `from` replaced by `to` (which must occur).
fn edit(from: &str, to: &str) -> String {
    assert!(ROOM.contains(from), "{from}");
    ROOM.replacen(from, to, 1)
}

#[test]
fn hostile_scenarios_are_refused_at_the_line_of_the_field_with_the_reason() {
    let cases: Vec<(&str, String, K, usize, &str)> = vec![
        (
            "a misspelt shape",
            edit("shape = \"gas-bottle\"", "shape = \"gas-botle\""),
            K::Invalid,
            19,
            "object `gb-1` has shape = `gas-botle`, which is not a value of feature `shape` (did you mean `gas-bottle`? values: ",
        ),
        (
            "a value far from every one",
            edit("shape = \"gas-bottle\"", "shape = \"teapot\""),
            K::Invalid,
            19,
            "shape = `teapot`, which is not a value of feature `shape` (values: ",
        ),
        (
            "a property in the properties table",
            edit("mark = 0", "mark = 0\nproperties = { smell = \"ethanl\" }"),
            K::Invalid,
            21,
            "smell = `ethanl`, which is not a value of feature `smell` (did you mean `ethanol`?",
        ),
        (
            "a third coordinate of an object",
            edit("at = [4.5, 2.5]", "at = [4.5, 2.5, 9.0]"),
            K::Toml,
            18,
            "`at` takes two coordinates [x, y] in metres, given 3",
        ),
        (
            "one coordinate of the start",
            edit("start = [1.5, 1.5]", "start = [1.5]"),
            K::Toml,
            11,
            "`start` takes two coordinates [x, y] in metres, given 1",
        ),
        (
            "a third coordinate of a sector",
            edit("at = [3.5, 1.5]", "at = [3.5, 1.5, 0]"),
            K::Toml,
            14,
            "given 3",
        ),
        (
            "overlapping objects",
            format!(
                "{ROOM}[[object]]\nid = \"box-1\"\nclass = \"box\"\nat = [4.5, 1.5]\nradius = 0.9\nshape = \"box\"\n"
            ),
            K::Placement,
            24,
            "object `box-1` overlaps object `gb-1`: their centres are 1 m apart, less than their radii 0.9 m + 0.15 m",
        ),
        (
            "a 50 m object in a 7 m map",
            edit("mark = 0", "mark = 0\nradius = 50.0"),
            K::OutOfRange,
            21,
            "object `gb-1` of radius 50 m at (4.5, 2.5) reaches off the map (0..7 × 0..4 m)",
        ),
        (
            "an object over the robot's start",
            edit("at = [4.5, 2.5]", "at = [2.5, 1.5]")
                .replace("mark = 0", "mark = 0\nradius = 1.2"),
            K::Placement,
            18,
            "object `gb-1` of radius 1.2 m covers the robot's start",
        ),
        (
            // Found by fuzzing: the cell index overflowed before the check.
            "an object 3·10²⁵ m up",
            edit("at = [4.5, 2.5]", "at = [4.5, 3e25]"),
            K::Placement,
            18,
            "object `gb-1` at (4.5, 30000000000000000000000000) is off the map (0..7 × 0..4 m)",
        ),
        (
            "a field of view of 999°",
            format!("{ROOM}[sensors.camera]\nfov = 999\n"),
            K::OutOfRange,
            22,
            "camera.fov = 999° is outside (0, 360]°",
        ),
        (
            "a mark window past all around",
            format!("{ROOM}[sensors.camera]\nmark-window = 181\n"),
            K::OutOfRange,
            22,
            "camera.mark-window = 181° is outside (0, 180]°",
        ),
        (
            "a camera range of a billion metres",
            format!("{ROOM}[sensors.camera]\nrange = 1e9\n"),
            K::OutOfRange,
            22,
            "camera.range = 1000000000 m is outside (0, 1000] m (limit MAX_SENSOR_RANGE)",
        ),
        (
            "a negative nose reach",
            format!("{ROOM}[sensors.nose]\nreach = -1\n"),
            K::OutOfRange,
            22,
            "nose.reach = -1 m is outside (0, 1000] m",
        ),
        (
            "an empty scenario name",
            edit("name = \"t\"", "name = \"\""),
            K::Invalid,
            1,
            "the scenario's name is empty",
        ),
        (
            "an empty sector name",
            edit("name = \"room\"", "name = \"\""),
            K::Invalid,
            13,
            "sector name \"\" is empty",
        ),
        (
            "an empty object id",
            edit("id = \"gb-1\"", "id = \"\""),
            K::Invalid,
            16,
            "object id \"\" is empty",
        ),
        (
            "an id that fakes a narration line",
            edit("id = \"gb-1\"", "id = \"gb-1\\nfound gb-2\""),
            K::Invalid,
            16,
            "object id \"gb-1\\nfound gb-2\" contains the control character U+000A",
        ),
        (
            "a class with an escape sequence",
            edit("class = \"gas-bottle\"", "class = \"gas\\u001b[2J\""),
            K::Invalid,
            16,
            "contains the control character U+001B",
        ),
        (
            "a sector name with a bell",
            edit("name = \"room\"", "name = \"room\\u0007\""),
            K::Invalid,
            13,
            "contains the control character U+0007",
        ),
        (
            "a scenario name with a carriage return",
            edit("name = \"t\"", "name = \"t\\r\""),
            K::Invalid,
            1,
            "contains the control character U+000D",
        ),
    ];
    for (what, text, kind, line, message) in cases {
        let e = match load(&text, "bad.toml") {
            Ok(_) => panic!("{what}: accepted"),
            Err(e) => e,
        };
        assert_eq!((e.kind, e.line), (kind, line), "{what}: {e}");
        assert!(
            e.message.contains(message),
            "{what}: `{}` lacks `{message}`",
            e.message
        );
    }
}

/// A scenario that is not UTF-8 was reported at line 0: the error names the
/// line of the first bad byte.
#[test]
fn a_non_utf8_scenario_is_refused_at_the_line_of_the_first_bad_byte() {
    let dir = std::env::temp_dir().join(format!("ferret-sim-hostile-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (line, column) in [(1, 1), (13, 8), (20, 3)] {
        let mut bytes = Vec::new();
        for (i, l) in ROOM.lines().enumerate() {
            let mut l = l.as_bytes().to_vec();
            if i + 1 == line {
                l.insert(column - 1, 0xFF);
            }
            bytes.extend_from_slice(&l);
            bytes.push(b'\n');
        }
        let path = dir.join("latin1.toml");
        std::fs::write(&path, &bytes).unwrap();
        let e = load_file(&path).expect_err("not UTF-8");
        assert_eq!((e.kind, e.line), (K::Encoding, line), "{e}");
        assert!(
            e.message.contains(&format!("byte 0xFF at column {column}")),
            "{e}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// Reading `/dev/zero` as a scenario grew without bound: only
/// MAX_FILE_BYTES are read, then the file is refused naming the limit.
#[test]
fn an_endless_or_oversized_file_is_refused_naming_the_limit() {
    if std::path::Path::new("/dev/zero").exists() {
        let e = load_file(std::path::Path::new("/dev/zero")).expect_err("endless");
        assert_eq!(e.kind, K::Limit, "{e}");
        assert!(e.message.contains("MAX_FILE_BYTES = 1048576"), "{e}");
    }
    let padded = format!(
        "{ROOM}# {}\n",
        "x".repeat(usize::try_from(MAX_FILE_BYTES).unwrap())
    );
    let e = load(&padded, "big.toml").expect_err("too large");
    assert_eq!(e.kind, K::Limit, "{e}");
    assert!(e.message.contains("MAX_FILE_BYTES"), "{e}");
    // At the limit a file is read (and here refused for its content only).
    let mut at_limit = format!("{ROOM}# ");
    let fill = usize::try_from(MAX_FILE_BYTES).unwrap() - at_limit.len() - 1;
    at_limit.push_str(&"x".repeat(fill));
    at_limit.push('\n');
    assert_eq!(at_limit.len() as u64, MAX_FILE_BYTES);
    assert!(load(&at_limit, "limit.toml").is_ok());
}

/// A map of more than MAX_MAP_CELLS cells is refused at the map, naming the
/// limit; one at the limit parses.
#[test]
fn a_map_past_the_cell_limit_is_refused_naming_the_limit() {
    let limit = ferret_sim::map::MAX_MAP_CELLS;
    assert_eq!(limit, 250_000);
    let map = |w: usize, h: usize| {
        let row = format!("#{}#\n", ".".repeat(w - 2));
        row.repeat(h)
    };
    let text = edit("#######\n#.....#\n#.....#\n#######\n", &map(501, 500));
    let e = load(&text, "huge.toml").expect_err("past the limit");
    assert_eq!((e.kind, e.line), (K::Map, 5), "{e}");
    assert!(
        e.message
            .contains("501 × 500 cells, more than the limit MAX_MAP_CELLS = 250000"),
        "{e}"
    );
    assert!(Grid::parse(&map(500, 500), 0.1).is_ok());
    // A grid built in code is refused by Scenario::new the same way.
    let mut parts = parts_of(&builtin("gas-bottles").unwrap());
    parts.map = Grid::free(501, 500, 0.1);
    let e = Scenario::new(parts).expect_err("past the limit");
    assert_eq!((e.part, e.kind), (Part::Whole, K::Limit), "{}", e.message);
    assert!(
        e.message.contains("MAX_MAP_CELLS = 250000"),
        "{}",
        e.message
    );
}

#[test]
fn more_objects_than_the_limit_are_refused_naming_it() {
    let s = builtin("gas-bottles").unwrap();
    let mut parts = parts_of(&s);
    let first = parts.objects[0].clone();
    parts.objects = (0..=MAX_OBJECTS)
        .map(|k| ferret_sim::ObjectSpec {
            id: format!("o-{k}"),
            ..first.clone()
        })
        .collect();
    let e = Scenario::new(parts).expect_err("past the limit");
    assert_eq!((e.part, e.kind), (Part::Whole, K::Limit), "{}", e.message);
    assert!(
        e.message.contains(&format!(
            "{} objects, more than the limit MAX_OBJECTS = {MAX_OBJECTS}",
            MAX_OBJECTS + 1
        )),
        "{}",
        e.message
    );
}
