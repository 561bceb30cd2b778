//! The home generator (`houses`, `houses-noise`): every home is a valid
//! scenario whose objects can be seen and reached, the same seed gives the
//! same home, and over many seeds the drawn counts fall in range.

use crate::generate_support;

use ferret_sim::map::{Cell, Grid};
use ferret_sim::{
    HouseConfig, Part, Scenario, ScenarioErrorKind, TrueSensor, generate_house, try_generate_house,
};
use generate_support::{art, sees};
use glam::Vec2;
use proptest::prelude::*;

/// The cells the robot reaches from its start, stepping between
/// side-adjacent free cells not holding an object (a subset of what the
/// simulator's navigation reaches, which also moves diagonally).
fn reachable(s: &Scenario) -> Vec<bool> {
    let m = s.map();
    let w = m.width();
    let blocked: Vec<usize> = s
        .objects()
        .iter()
        .filter_map(|o| m.index_of(o.at))
        .collect();
    let open = |i: usize| m.cell(i) == Cell::Free && !blocked.contains(&i);
    let mut seen = vec![false; m.len()];
    let Some(start) = m.index_of(s.robot().start) else {
        return seen;
    };
    let mut stack = vec![start];
    seen[start] = true;
    while let Some(i) = stack.pop() {
        let (x, y) = (i % w, i / w);
        for (nx, ny) in [
            (x.wrapping_sub(1), y),
            (x + 1, y),
            (x, y.wrapping_sub(1)),
            (x, y + 1),
        ] {
            if nx < w && ny < m.height() {
                let j = ny * w + nx;
                if !seen[j] && open(j) {
                    seen[j] = true;
                    stack.push(j);
                }
            }
        }
    }
    seen
}

/// The index of the sector whose area holds `p`.
fn room_of(s: &Scenario, p: Vec2) -> Option<usize> {
    s.sectors()
        .iter()
        .position(|k| k.area.iter().any(|a| a.contains(p)))
}

/// Whether object `k` is hidden from its room's sector point.
fn hidden_from_its_point(s: &Scenario, k: usize) -> bool {
    let room = room_of(s, s.objects()[k].at).expect("in a room");
    !sees(s, s.sectors()[room].at, k)
}

/// Everything a valid home guarantees, beyond `Scenario::new`.
fn check_home(s: &Scenario, seed: u64) {
    let m: &Grid = s.map();
    let why = || format!("seed {seed}:\n{}", art(s));
    let rooms = s.sectors().len();
    assert!((2..=6).contains(&rooms), "{rooms} rooms; {}", why());
    let series = if s.name() == format!("houses-s1-{seed}") {
        assert_eq!(s.query().name(), "marked-gas-bottle", "{}", why());
        1
    } else {
        assert_eq!(s.name(), format!("houses-s2-{seed}"));
        assert_eq!(s.query().name(), "ethanol-container", "{}", why());
        2
    };
    let answers = s.answers();
    assert_eq!(answers.len(), 1, "series {series}: {answers:?}; {}", why());
    let reach = reachable(s);
    for (i, k) in s.sectors().iter().enumerate() {
        assert_eq!(k.area.len(), 1, "{}", why());
        assert!(
            k.area[0].contains(k.at),
            "sector {} outside its room",
            k.name
        );
        assert_eq!(room_of(s, k.at), Some(i), "rooms overlap: {}", why());
        let c = m.index_of(k.at).expect("on the map");
        assert!(reach[c], "sector {} unreachable; {}", k.name, why());
    }
    let w = m.width();
    for (k, o) in s.objects().iter().enumerate() {
        let room = room_of(s, o.at).unwrap_or_else(|| panic!("{} in no room; {}", o.id, why()));
        let area = s.sectors()[room].area[0];
        // Some free cell of its room, reachable, sees it; and the robot
        // can stand next to it.
        let seen = (0..m.len()).any(|i| {
            let p = m.centre(i);
            reach[i] && area.contains(p) && sees(s, p, k)
        });
        assert!(
            seen,
            "{} seen from no reachable cell of its room; {}",
            o.id,
            why()
        );
        let c = m.index_of(o.at).expect("on the map");
        let (x, y) = (c % w, c / w);
        let beside = [(x - 1, y), (x + 1, y), (x, y - 1), (x, y + 1)]
            .iter()
            .any(|&(nx, ny)| reach[ny * w + nx]);
        assert!(beside, "{} cannot be approached; {}", o.id, why());
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn every_home_is_valid_reachable_and_in_sight(seed in any::<u64>()) {
        let s = try_generate_house(&HouseConfig::default(), seed)
            .unwrap_or_else(|e| panic!("seed {seed}: {}", e.message));
        check_home(&s, seed);
    }

    #[test]
    fn the_same_seed_gives_the_same_home(seed in any::<u64>()) {
        let config = HouseConfig::paper_noise();
        let (a, b) = (generate_house(&config, seed), generate_house(&config, seed));
        prop_assert_eq!(a.name(), b.name());
        prop_assert_eq!(a.description(), b.description());
        prop_assert_eq!(a.map(), b.map());
        prop_assert_eq!(a.sectors(), b.sectors());
        prop_assert_eq!(a.objects(), b.objects());
        prop_assert_eq!(a.robot(), b.robot());
        prop_assert_eq!(a.sensors(), &TrueSensor::paper_noise());
        let c = generate_house(&config, seed.wrapping_add(1));
        prop_assert!(a.objects() != c.objects() || a.map() != c.map());
    }
}

/// Over 200 seeds: every room count of 2..=6 drawn (uniform: 40 each
/// expected, at least 20 asked), both series about half the time (±3
/// standard errors of a share of 200 draws: 0.39..=0.61), some homes with
/// a corridor, and a good share of the objects hidden from their room's
/// sector point (60 % are drawn among hidden spots when there are any
/// left; 18 % of the 883 objects of these seeds end up hidden: at least
/// 15 % asked).
#[test]
fn drawn_counts_fall_in_range_over_200_seeds() {
    const SEEDS: u64 = 200;
    let mut rooms = [0u32; 8];
    let (mut series2, mut corridors, mut objects, mut hidden) = (0u32, 0u32, 0u32, 0u32);
    for seed in 0..SEEDS {
        let s = generate_house(&HouseConfig::default(), seed);
        rooms[s.sectors().len()] += 1;
        series2 += u32::from(s.name().starts_with("houses-s2-"));
        corridors += u32::from(s.sectors().iter().any(|k| k.name == "corridor"));
        for k in 0..s.objects().len() {
            objects += 1;
            hidden += u32::from(hidden_from_its_point(&s, k));
        }
    }
    assert_eq!(rooms[0] + rooms[1] + rooms[7], 0, "{rooms:?}");
    for n in 2..=6 {
        assert!(rooms[n] >= 20, "{n} rooms in {} homes: {rooms:?}", rooms[n]);
    }
    let share = f64::from(series2) / SEEDS as f64;
    assert!((0.39..=0.61).contains(&share), "series 2 in {share}");
    assert!(corridors >= 20, "{corridors} homes with a corridor");
    let hidden_share = f64::from(hidden) / f64::from(objects);
    assert!(hidden_share >= 0.15, "{hidden} of {objects} objects hidden");
}

#[test]
fn an_invalid_config_is_refused_naming_the_setting() {
    let mut config = HouseConfig::default();
    config.sensors.camera.mark_miss = 2.0;
    let e = try_generate_house(&config, 1).expect_err("a probability of 2 is refused");
    assert_eq!(e.part, Part::Sensor("camera.mark-miss"));
    assert_eq!(e.kind, ScenarioErrorKind::OutOfRange);
}

/// The smallest sizes allowed still give homes, or an error saying what
/// did not fit: never a panic.
#[test]
fn the_smallest_homes_are_made_or_refused_with_a_reason() {
    let config = HouseConfig {
        min_rooms: 6,
        max_rooms: 9,
        max_width: 0,
        max_height: 0,
        max_candidates: 8,
        min_candidates: 8,
        ..HouseConfig::default()
    };
    for seed in 0..5 {
        match try_generate_house(&config, seed) {
            Ok(s) => check_home(&s, seed),
            Err(e) => assert!(e.message.contains("fits in 24 × 18 cells"), "{}", e.message),
        }
    }
}
