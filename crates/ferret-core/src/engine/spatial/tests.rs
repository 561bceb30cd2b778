//! The grid against every member's own bound, and its sizing.

use super::*;

/// Before any decision looks at it, a grid filled with many members
/// sizes itself (one bucket of all of them made every insert cost its
/// length), and a bucket holds about `MEMBERS`.
#[test]
fn a_grid_filled_before_any_look_is_sized_as_it_grows() {
    let mut g = BoundGrid::default();
    let side = 100u32;
    for c in 0..side * side {
        let at = Vec2::new((c % side) as f32, (c / side) as f32);
        g.insert(c, TravelBound::around(1.0, 1.0, Some(at), [Some(at)]));
    }
    assert!(g.side.is_finite(), "sized while filling");
    let largest = g.buckets.values().map(|b| b.members.len()).max().unwrap();
    // Sized for n members, a grid holds up to 2n: about 128 a bucket
    // where anchors spread evenly; twice that for how they fall.
    assert!(largest <= 2 * 2 * MEMBERS, "largest bucket {largest}");
    assert_eq!(g.len(), (side * side) as usize);
}

/// Against every member's own bound, on a grid big enough for buckets:
/// the members reaching a cut are exactly those whose bound does.
#[test]
fn reaching_finds_exactly_the_members_above_the_cut() {
    let mut g = BoundGrid::default();
    let n = 2000u32;
    let bound = |c: u32| TravelBound {
        base: f64::from(c % 7),
        per_metre: 0.5 + f64::from(c % 3),
        anchor: Vec2::new((c % 50) as f32 * 0.7, (c / 50) as f32 * 1.3),
        reach: (c % 4) as f32 * 0.3,
    };
    for c in 0..n {
        g.insert(c, bound(c));
    }
    // Remove some, move others: the places must follow.
    for c in (0..n).step_by(5) {
        g.remove(c);
    }
    for c in (1..n).step_by(11) {
        let mut b = bound(c);
        b.anchor += Vec2::new(3.0, -2.0);
        g.insert(c, b);
    }
    let live = |c: u32| {
        (!c.is_multiple_of(5) || c % 11 == 1).then(|| {
            let mut b = bound(c);
            if c % 11 == 1 {
                b.anchor += Vec2::new(3.0, -2.0);
            }
            b
        })
    };
    // Sized as it filled, and again at a look when it shrank.
    g.reaching(
        Vec2::ZERO,
        Undercut::NONE,
        0.0,
        |_| 0.0,
        |c| c,
        &mut Vec::new(),
    );
    assert!(
        g.side.is_finite() && g.buckets.len() > 1,
        "sized into buckets"
    );
    // Inside the box, at its edge, and far outside it (the rings from
    // afar cost more than a look at every bucket).
    let robots = [
        Vec2::ZERO,
        Vec2::new(20.0, 30.0),
        Vec2::new(-5.0, 60.0),
        Vec2::new(34.0, 51.0),
        Vec2::new(900.0, -700.0),
    ];
    let cases = robots.into_iter().flat_map(|robot| {
        let undercut = |scale, slack| Undercut { scale, slack };
        [Undercut::NONE, undercut(1.0, 4.5), undercut(0.25, 2.0)].map(|u| (robot, u))
    });
    for (robot, undercut) in cases {
        for cut in [-3.0, -10.0, -25.0, -60.0] {
            let mut got = Vec::new();
            let mut seeded = None;
            g.reaching(
                robot,
                undercut,
                cut,
                |c| {
                    seeded = Some(c);
                    f64::NEG_INFINITY
                },
                |f| f,
                &mut got,
            );
            assert!(seeded.is_some(), "a member is scored");
            got.sort_unstable();
            let want: Vec<u32> = (0..n)
                .filter(|&c| {
                    live(c).is_some_and(|b| {
                        // The widened bound by hand.
                        let d = f64::from(robot.distance(b.anchor) - b.reach);
                        let least = f64::from(undercut.scale) * d - f64::from(undercut.slack);
                        let travel = b.per_metre * least.max(0.0);
                        -(b.base + travel) >= cut
                    })
                })
                .collect();
            assert_eq!(got, want, "robot {robot}, {undercut:?}, cut {cut}");
        }
    }
    assert_eq!(g.len(), (0..n).filter(|&c| live(c).is_some()).count());
}

/// 40 000 members on a 200 m square, one base: from inside, the rings
/// look at a few of the 625 buckets and find exactly the members a
/// brute force finds; from far away every bucket is looked at.
#[test]
fn the_rings_look_near_the_robot_only() {
    let mut g = BoundGrid::default();
    let n = 40_000u32;
    let bound = |c: u32| TravelBound {
        base: 1.0,
        per_metre: 1.0,
        anchor: Vec2::new((c % 200) as f32, (c / 200) as f32),
        reach: 0.5,
    };
    for c in 0..n {
        g.insert(c, bound(c));
    }
    for (robot, cut, near) in [
        (Vec2::new(100.3, 100.6), -4.0, true),
        (Vec2::new(3.0, 190.0), -9.0, true),
        (Vec2::new(5000.0, 5000.0), -7000.0, false),
    ] {
        let mut got = Vec::new();
        g.reaching(
            robot,
            Undercut::NONE,
            cut,
            |_| f64::NEG_INFINITY,
            |f| f,
            &mut got,
        );
        got.sort_unstable();
        let want: Vec<u32> = (0..n).filter(|&c| bound(c).upper(robot) >= cut).collect();
        assert!(!want.is_empty());
        assert_eq!(got, want, "robot {robot}");
        let buckets = g.buckets.len();
        if near {
            assert!(g.looked_at * 10 < buckets, "{} of {buckets}", g.looked_at);
        } else {
            assert_eq!(g.looked_at, buckets);
        }
    }
}
