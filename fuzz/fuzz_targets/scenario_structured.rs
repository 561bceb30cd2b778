//! Structure-aware scenarios: an `Arbitrary` description becomes a valid
//! scenario TOML (walls around, the robot on a free cell, sectors and
//! objects on cells reachable from it), which is loaded and run as one
//! episode with one of the engine's strategies. Why: byte mutations of
//! scenario files mostly fail to load and never reach the engine.
//!
//! Invariants: nothing panics; the engine never refuses the world's
//! report; with perfect sensors and the paper's perfect checks, a `Found`
//! answer is right (the paper's readings are the truth).
#![no_main]

use std::collections::VecDeque;
use std::fmt::Write;

use arbitrary::Arbitrary;
use ferret_core::strategy;
use ferret_fuzz::Tally;
use ferret_sim::{EpisodeOptions, Outcome, load, run_episode_with};
use libfuzzer_sys::fuzz_target;

static TALLY: Tally = Tally::new("scenario_structured", "loaded and reached the engine");

const QUERIES: &[&str] = &[
    "marked",
    "marked-gas-bottle",
    "ethanol-container",
    "tea-cup",
];
const SHAPES: &[&str] = &["gas-bottle", "box", "cup", "garbage-can", "bottle"];
const SMELLS: &[&str] = &["ethanol", "garbage", "none"];
const CONTENTS: &[&str] = &["tea", "coffee", "water", "ethanol", "none"];
const COLOURS: &[&str] = &["blue", "red", "brown"];
const PROFILES: &[&str] = &["perfect", "paper-noise", "paper-noise-harsh"];

#[derive(Arbitrary, Debug)]
struct Desc {
    width: u8,
    height: u8,
    cells: Vec<u8>,
    fine_cells: bool,
    robot: u16,
    heading: u16,
    speed: u8,
    sectors: Vec<SectorDesc>,
    objects: Vec<ObjectDesc>,
    query: u8,
    profile: u8,
    point_exploration: bool,
    engine: Option<EngineDesc>,
    /// A domain of its own (the paper's features with where-priors on the
    /// sectors) instead of the bundled one.
    where_priors: Option<(u8, u8)>,
    strategy: u8,
    seed: u64,
}

#[derive(Arbitrary, Debug)]
struct SectorDesc {
    at: u16,
    /// Cells the area reaches beyond `at` (left, bottom, right, top).
    area: Option<[u8; 4]>,
}

#[derive(Arbitrary, Debug)]
struct ObjectDesc {
    at: u16,
    class: u8,
    shape: Option<u8>,
    colour: u8,
    mark: Option<u16>,
    smell: Option<u8>,
    content: Option<u8>,
    radius: u8,
}

#[derive(Arbitrary, Debug)]
struct EngineDesc {
    perfect: bool,
    unique: Option<bool>,
    accept: u8,
    reject: u8,
    max_readings: u8,
    max_undecided: u8,
    repeat_correlation: u8,
    explore_coverage: u8,
    max_sector_visits: u8,
    accept_answer: u8,
    recover_floor: u8,
    max_decisions: u8,
}

/// `v` scaled from 0..=255 into `lo..=hi`.
fn scale(v: u8, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * f64::from(v) / 255.0
}

/// The map: `#` around, the inside from the description's bytes (mostly
/// free floor). Row 0 is the bottom row.
struct Art {
    w: usize,
    h: usize,
    cells: Vec<char>,
}

impl Art {
    fn new(d: &Desc) -> Art {
        let w = 5 + usize::from(d.width % 16);
        let h = 4 + usize::from(d.height % 10);
        let mut cells = vec!['#'; w * h];
        let mut bytes = d.cells.iter().copied().cycle();
        let empty = d.cells.is_empty();
        for y in 1..h - 1 {
            for x in 1..w - 1 {
                let b = if empty { 0 } else { bytes.next().unwrap_or(0) };
                cells[y * w + x] = match b {
                    0..=199 => '.',
                    200..=234 => '#',
                    _ => 'x',
                };
            }
        }
        Art { w, h, cells }
    }

    /// Cells reachable from `start` by the robot: 8-connected over free
    /// cells, a diagonal step only with both orthogonal cells free.
    fn reachable(&self, start: usize, blocked: &[usize]) -> Vec<bool> {
        let free = |i: usize| self.cells[i] == '.' && !blocked.contains(&i);
        let mut seen = vec![false; self.cells.len()];
        let mut queue = VecDeque::from([start]);
        seen[start] = true;
        while let Some(c) = queue.pop_front() {
            let (x, y) = ((c % self.w) as i64, (c / self.w) as i64);
            for dy in -1..=1i64 {
                for dx in -1..=1i64 {
                    let (nx, ny) = (x + dx, y + dy);
                    if (dx, dy) == (0, 0) || nx < 0 || ny < 0 {
                        continue;
                    }
                    let (nx, ny) = (nx as usize, ny as usize);
                    if nx >= self.w || ny >= self.h {
                        continue;
                    }
                    let n = ny * self.w + nx;
                    let side_a = y as usize * self.w + nx;
                    let side_b = ny * self.w + x as usize;
                    if seen[n]
                        || !free(n)
                        || (dx != 0 && dy != 0 && !(free(side_a) && free(side_b)))
                    {
                        continue;
                    }
                    seen[n] = true;
                    queue.push_back(n);
                }
            }
        }
        seen
    }

    /// Whether cell `c` has a reachable neighbour.
    fn approachable(&self, c: usize, reach: &[bool]) -> bool {
        let (x, y) = ((c % self.w) as i64, (c / self.w) as i64);
        (-1..=1i64).any(|dy| {
            (-1..=1i64).any(|dx| {
                let (nx, ny) = (x + dx, y + dy);
                (dx, dy) != (0, 0)
                    && nx >= 0
                    && ny >= 0
                    && (nx as usize) < self.w
                    && (ny as usize) < self.h
                    && reach[ny as usize * self.w + nx as usize]
            })
        })
    }

    fn text(&self) -> String {
        let mut s = String::new();
        for y in (0..self.h).rev() {
            s.extend(&self.cells[y * self.w..(y + 1) * self.w]);
            s.push('\n');
        }
        s
    }
}

/// A scenario TOML that should load (`None` would be a bug of this
/// generator: the robot always has a free cell beside it).
fn scenario_toml(d: &Desc) -> Option<String> {
    let mut art = Art::new(d);
    let cell = if d.fine_cells { 0.4 } else { 0.5 };
    // The robot stands on an inside cell, cleared, with a free neighbour
    // (the one on its right, or on its left at the right wall).
    let (iw, ih) = (art.w - 2, art.h - 2);
    let k = usize::from(d.robot) % (iw * ih);
    let (sx, sy) = (1 + k % iw, 1 + k / iw);
    let start = sy * art.w + sx;
    let beside = if sx + 1 < art.w - 1 {
        start + 1
    } else {
        start - 1
    };
    art.cells[start] = '.';
    art.cells[beside] = '.';
    let reach = art.reachable(start, &[]);
    let reached: Vec<usize> = (0..art.cells.len())
        .filter(|&i| reach[i] && i != start)
        .collect();
    if reached.is_empty() {
        return None;
    }
    let centre = |i: usize| {
        (
            (i % art.w) as f64 * cell + cell / 2.0,
            (i / art.w) as f64 * cell + cell / 2.0,
        )
    };
    let mut sectors: Vec<usize> = Vec::new();
    for s in d.sectors.iter().take(3) {
        let c = reached[usize::from(s.at) % reached.len()];
        if !sectors.contains(&c) {
            sectors.push(c);
        }
    }
    // Objects block their cells: each is placed only where it leaves every
    // sector and every earlier object approachable.
    let mut objects: Vec<(usize, &ObjectDesc)> = Vec::new();
    for o in d.objects.iter().take(6) {
        let c = reached[usize::from(o.at) % reached.len()];
        if sectors.contains(&c) || objects.iter().any(|(k, _)| *k == c) {
            continue;
        }
        let mut blocked: Vec<usize> = objects.iter().map(|(k, _)| *k).collect();
        blocked.push(c);
        let r = art.reachable(start, &blocked);
        let fine =
            sectors.iter().all(|s| r[*s]) && blocked.iter().all(|b| art.approachable(*b, &r));
        if fine {
            objects.push((c, o));
        }
    }

    let mut t = String::new();
    let query = QUERIES[usize::from(d.query) % QUERIES.len()];
    let _ = writeln!(
        t,
        "name = \"structured\"\nquery = \"{query}\"\ncell = {cell}"
    );
    if let Some((on, p)) = d.where_priors.filter(|_| !sectors.is_empty()) {
        let sector = usize::from(on) % sectors.len();
        let p = scale(p, 0.0, 1.0);
        let domain = ferret_sim::PAPER_DOMAIN.replace(
            "feature observed-mark",
            &format!(
                "prior in-sector(?x, s{sector}) given shape(?x) {{ cup: {p:.3}, otherwise: 0.2 }};\nfeature observed-mark"
            ),
        );
        let _ = writeln!(t, "domain-source = '''\n{domain}'''");
    }
    let _ = writeln!(t, "map = \"\"\"\n{}\"\"\"", art.text());
    let (x, y) = centre(start);
    let _ = writeln!(
        t,
        "[robot]\nstart = [{x}, {y}]\nheading = {}\nspeed = {:.2}",
        d.heading % 360,
        scale(d.speed, 0.1, 2.0)
    );
    for (i, (&c, s)) in sectors.iter().zip(&d.sectors).enumerate() {
        let (x, y) = centre(c);
        let _ = writeln!(t, "[[sector]]\nname = \"s{i}\"\nat = [{x}, {y}]");
        if let Some([l, b, r, u]) = s.area {
            let (cx, cy) = (c % art.w, c / art.w);
            let x0 = cx.saturating_sub(usize::from(l % 4)) as f64 * cell;
            let y0 = cy.saturating_sub(usize::from(b % 4)) as f64 * cell;
            let x1 = (cx + 1 + usize::from(r % 4)).min(art.w) as f64 * cell;
            let y1 = (cy + 1 + usize::from(u % 4)).min(art.h) as f64 * cell;
            let _ = writeln!(t, "area = [[{x0}, {y0}, {x1}, {y1}]]");
        }
    }
    for (i, (c, o)) in objects.iter().enumerate() {
        let (x, y) = centre(*c);
        let class = SHAPES[usize::from(o.class) % SHAPES.len()];
        let radius = scale(o.radius, 0.05, 0.18);
        let _ = writeln!(
            t,
            "[[object]]\nid = \"o-{i}\"\nclass = \"{class}\"\nat = [{x}, {y}]\nradius = {radius:.3}\ncolour = \"{}\"",
            COLOURS[usize::from(o.colour) % COLOURS.len()]
        );
        if let Some(s) = o.shape {
            let _ = writeln!(t, "shape = \"{}\"", SHAPES[usize::from(s) % SHAPES.len()]);
        }
        if let Some(m) = o.mark {
            let _ = writeln!(t, "mark = {}", m % 360);
        }
        if let Some(s) = o.smell {
            let _ = writeln!(t, "smell = \"{}\"", SMELLS[usize::from(s) % SMELLS.len()]);
        }
        // `content = "none"` is not a value of `content`: it is given as
        // another property, which `empty` (camera-equals none) reads.
        if let Some(s) = o.content {
            let _ = writeln!(t, "content = \"{}\"", CONTENTS[usize::from(s) % 4]);
        }
    }
    let profile = PROFILES[usize::from(d.profile) % PROFILES.len()];
    let _ = writeln!(t, "[sensors]\nprofile = \"{profile}\"");
    if d.point_exploration {
        let _ = writeln!(t, "[exploration]\nmode = \"point\"");
    }
    if let Some(e) = &d.engine {
        let _ = writeln!(
            t,
            "[engine]\nchecks = \"{}\"\naccept = {:.3}\nreject = {:.3}\nmax-readings = {}\nmax-undecided = {}\nrepeat-correlation = {:.3}\nexplore-coverage = {:.3}\nmax-sector-visits = {}\naccept-answer = {:.3}\nrecover-floor = {:.3}\nmax-decisions = {}",
            if e.perfect { "perfect" } else { "bayes" },
            scale(e.accept, 0.51, 1.0),
            scale(e.reject, 0.0, 0.49),
            1 + e.max_readings % 12,
            1 + e.max_undecided % 5,
            scale(e.repeat_correlation, 0.0, 0.95),
            scale(e.explore_coverage, 0.05, 1.0),
            1 + e.max_sector_visits % 10,
            scale(e.accept_answer, 0.0, 1.0),
            scale(e.recover_floor, 0.01, 1.0),
            1 + u32::from(e.max_decisions) % 200,
        );
        if let Some(unique) = e.unique {
            let _ = writeln!(
                t,
                "target = \"{}\"",
                if unique { "unique" } else { "independent" }
            );
        }
    }
    Some(t)
}

fuzz_target!(|d: Desc| {
    let Some(text) = scenario_toml(&d) else {
        TALLY.count(false);
        return;
    };
    let scenario = match load(&text, "/nonexistent-ferret-fuzz/structured.toml") {
        Ok(s) => s,
        Err(e) => {
            if std::env::var_os("FERRET_FUZZ_SHOW_REFUSED").is_some() {
                eprintln!("refused: {e}\n{text}");
            }
            TALLY.count(false);
            return;
        }
    };
    TALLY.count(true);
    let names = strategy::NAMES;
    let name = names[usize::from(d.strategy) % names.len()];
    let strategy = strategy::by_name(name).expect("a listed strategy");
    let options = EpisodeOptions {
        record: d.seed % 2 == 0,
        max_decisions: None,
        ..EpisodeOptions::default()
    };
    let report = run_episode_with(&scenario, d.seed, &options, strategy);
    assert!(
        !matches!(report.outcome, Outcome::Refused(_)),
        "the engine refused the world's report: {:?}\n{text}",
        report.outcome
    );
    // Without `[engine]` the scenario runs the noise-aware engine, which
    // may decide a leaf from its prior: only the paper's checks qualify.
    let perfect =
        text.contains("profile = \"perfect\"") && d.engine.as_ref().is_some_and(|e| e.perfect);
    if perfect && let Outcome::Found { object, correct } = &report.outcome {
        assert!(
            correct,
            "perfect sensors, perfect checks, strategy {name}: {object} is a wrong answer\n{text}"
        );
    }
});
