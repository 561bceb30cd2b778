//! Scenario fixtures shared by the simulator's tests.

use ferret_sim::{Scenario, ScenarioParts};

/// The parts `s` was made of (so a test can change one and validate again).
pub fn parts_of(s: &Scenario) -> ScenarioParts {
    ScenarioParts {
        name: s.name().to_owned(),
        description: s.description().to_owned(),
        domain: s.domain().clone(),
        query: s.query().clone(),
        map: s.map().clone(),
        sectors: s.sectors().to_vec(),
        objects: s.objects().to_vec(),
        relations: s.relations().to_vec(),
        robot: s.robot().clone(),
        sensors: s.sensors().clone(),
        sensing: s.sensing().clone(),
        engine: s.engine_settings().clone(),
    }
}

/// A 5 m × 2 m room of 1 m cells: the robot at (1.5, 1.5), one sector, and
/// one marked gas bottle (`gb-1`, its mark facing +x) at (4.5, 2.5). The
/// paper query `marked-gas-bottle` has the single answer `gb-1`. Tests edit
/// it by replacing its lines, so its line numbers are part of it: line 3
/// `cell`, 11 `start`, 12–14 the sector, 15–20 the object; appended text
/// starts at line 21.
pub const ROOM: &str = r#"name = "t"
query = "marked-gas-bottle"
cell = 1.0
map = """
#######
#.....#
#.....#
#######
"""
[robot]
start = [1.5, 1.5]
[[sector]]
name = "room"
at = [3.5, 1.5]
[[object]]
id = "gb-1"
class = "gas-bottle"
at = [4.5, 2.5]
shape = "gas-bottle"
mark = 0
"#;

/// One cup with ethanol in a room of 1 m cells: the nearest free cell centre
/// next to the cup is 1 m from it, beyond the nose's 0.8 m + 0.15 m.
pub const BIG_CELLS: &str = r#"name = "big-cells"
query = "ethanol-container"
cell = 1.0
map = """
########
#......#
#......#
#......#
########
"""
[robot]
start = [1.5, 1.5]
[[object]]
id = "cup-1"
class = "cup"
at = [4.5, 2.5]
shape = "cup"
smell = "ethanol"
"#;

/// Gas bottles 1 m above, below and 2 m beside the centre of a 5 × 3 block of furniture: observation
/// locations on the 1 m circle fall inside the block, so the robot drives
/// to the reachable cell nearest each of them.
pub const BLOCKED_VIEWPOINTS: &str = r#"name = "blocked-viewpoints"
query = "marked-gas-bottle"
cell = 0.5
map = """
####################
#..................#
#..................#
#..................#
#..................#
#..................#
#..................#
#......xxxxx.......#
#......xxxxx.......#
#......xxxxx.......#
#..................#
####################
"""
[robot]
start = [1.25, 4.75]
heading = 0
[[sector]]
name = "room"
at = [8.75, 2.75]
[[object]]
id = "gb-1"
class = "gas-bottle"
at = [4.75, 2.75]
shape = "gas-bottle"
[[object]]
id = "gb-2"
class = "gas-bottle"
at = [4.75, 0.75]
shape = "gas-bottle"
mark = 300
[[object]]
id = "gb-3"
class = "gas-bottle"
at = [2.75, 1.75]
shape = "gas-bottle"
[[object]]
id = "gb-4"
class = "gas-bottle"
at = [6.75, 1.75]
shape = "gas-bottle"
mark = 90
[sensors]
profile = "paper-noise"
"#;

pub const TWO_ROOMS: &str = r#"
name = "two-rooms"
query = "marked-gas-bottle"
cell = 0.5
map = """
#################
#.......#.......#
#.......#.......#
#.......#.......#
#...............#
#...............#
#.......#.......#
#.......#.......#
#################
"""
[robot]
start = [1.25, 3.75]
[[sector]]
name = "west"
at = [2.25, 2.25]
[[sector]]
name = "east"
at = [6.25, 1.25]
[[object]]
id = "gb-1"
class = "gas-bottle"
at = [6.75, 3.75]
shape = "gas-bottle"
mark = 0
"#;
