//! The series-1 generator (`gen`, `gen-noise`) is unchanged by the split of
//! the generators into one module each: the scenarios of a few seeds,
//! recorded from the generator before the split, are generated again.

use ferret_sim::map::Grid;
use ferret_sim::{GeneratorConfig, Scenario, generate};

/// FNV-1a over the map's cells (row-major from the bottom), so the table
/// stays short while any moved wall or furniture cell changes it.
fn map_hash(map: &Grid) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for i in 0..map.len() {
        h ^= u64::from(map.cell(i).to_char() as u32);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// One line per scenario: the map's hash, start, heading, sectors, then
/// every object's id, position and mark direction (rounded to 1 mm / mrad).
fn fingerprint(s: &Scenario) -> String {
    let r = |x: f32| (x * 1000.0).round() as i64;
    let mut out = format!(
        "{:016x} start {},{} h {}",
        map_hash(s.map()),
        r(s.robot().start.x),
        r(s.robot().start.y),
        r(s.robot().heading)
    );
    for sector in s.sectors() {
        out += &format!(" | {} {},{}", sector.name, r(sector.at.x), r(sector.at.y));
    }
    for o in s.objects() {
        out += &format!(
            " | {} {},{} {}",
            o.id,
            r(o.at.x),
            r(o.at.y),
            o.mark.map_or("-".to_owned(), |m| r(m).to_string())
        );
    }
    out
}

/// Recorded from the generator of commit 826838a (before the split), with
/// `GeneratorConfig::default()`; the paper-noise config draws the same
/// layouts (only the sensors differ).
const RECORDED: &[(u64, &str)] = &[
    (
        0,
        "d78e0ac3d127b2af start 2750,7250 h 325 | room-a 2750,4250 | room-b 9750,4250 | gb-1 10750,5750 - | gb-2 8250,3250 - | gb-3 4250,3750 3530 | gb-4 2750,5250 - | cup-1 8750,6750 - | box-2 10250,3750 -",
    ),
    (
        1,
        "515e89059e360ac1 start 6250,6750 h 4591 | room-a 2250,4250 | room-b 8750,4250 | gb-1 8250,3750 - | gb-2 2250,5250 - | gb-3 8250,5750 581 | gb-4 6750,2250 - | box-1 10250,6250 -",
    ),
    (
        7,
        "ad1310ab8e96861f start 8250,5250 h 3415 | room-a 6250,1250 | room-b 6250,6250 | gb-1 2250,6250 - | gb-2 10750,6750 2414",
    ),
    (
        42,
        "3c4a9ec3ed3b0681 start 7250,2250 h 4074 | room 6250,4250 | gb-1 10750,6750 4396 | gb-2 10750,3750 - | box-1 9250,2250 - | cup-2 7750,4250 -",
    ),
    (
        1234,
        "3a529ebd31a7e4de start 10250,5250 h 5813 | room 6250,4250 | gb-1 2250,4250 - | gb-2 4750,2250 - | gb-3 2750,6250 468 | gb-4 8250,6750 - | cup-1 10250,2750 -",
    ),
    (
        70000,
        "3484961c2300f8e6 start 8250,4250 h 1511 | room 6250,4250 | gb-1 6250,5250 4620 | gb-2 10250,5750 - | gb-3 6750,2250 - | gb-4 4250,4250 - | cup-1 4250,6750 -",
    ),
];

#[test]
fn series_1_scenarios_are_those_recorded_before_the_split() {
    for config in [GeneratorConfig::default(), GeneratorConfig::paper_noise()] {
        for &(seed, expected) in RECORDED {
            let s = generate(&config, seed);
            assert_eq!(fingerprint(&s), expected, "seed {seed}");
            assert_eq!(s.name(), format!("generated-{seed}"));
        }
    }
}
