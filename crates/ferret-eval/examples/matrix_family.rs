//! The travel family given as distance matrices (docs/instances.md): each
//! instance of `ferret eval --workloads travel` drawn for a seed, its
//! coordinates replaced by the matrix of their straight lines, or by
//! scrambled legs (asymmetric, no triangle inequality, each 0..20), then
//! `lookahead` and `ratio` evaluated exactly through the bridge against
//! the optimum: mean and worst cost / optimum (docs/performance.md).
//!
//!     cargo run --release -p ferret-eval --example matrix_family -- TESTS SEED N [scrambled]
use ferret_core::strategy::by_name;
use ferret_eval::generate::{Family, Shape};
use ferret_eval::{Instance, Optimum, engine_cost};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

/// `i` with a matrix instead of coordinates: the straight lines, or legs
/// drawn from `scramble`.
fn as_matrix(i: &Instance, scramble: Option<&mut ChaCha8Rng>) -> Instance {
    let lines = i.as_matrix().expect("the travel family has coordinates");
    let Some(rng) = scramble else {
        return lines;
    };
    let mut w = lines.to_wire();
    let d = w.distances.as_mut().expect("a matrix");
    for (a, row) in d.matrix.iter_mut().enumerate() {
        for (b, x) in row.iter_mut().enumerate() {
            if a != b {
                *x = rng.random_range(0.0..20.0);
            }
        }
    }
    Instance::from_wire(w).expect("legs in 0..20 are costs")
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let tests: usize = args[1].parse().unwrap();
    let seed: u64 = args[2].parse().unwrap();
    let n: u64 = args[3].parse().unwrap();
    let scramble = args.get(4).is_some_and(|a| a == "scrambled");
    let fam = Family {
        tests,
        shape: Shape::OrOfAnds,
        travel: true,
    };
    let (mut sl, mut wl, mut sr, mut wr, mut at_opt) = (0.0, 1.0f64, 0.0, 1.0f64, 0);
    for k in 0..n {
        let mut rng = ChaCha8Rng::seed_from_u64(seed + k);
        let plane = fam.draw(&mut rng).unwrap();
        let i = as_matrix(&plane, scramble.then_some(&mut rng));
        let opt = Optimum::solve(&i).unwrap().cost();
        let l = engine_cost(&i, &|| by_name("lookahead").unwrap()).unwrap() / opt;
        let r = engine_cost(&i, &|| by_name("ratio").unwrap()).unwrap() / opt;
        sl += l;
        sr += r;
        wl = wl.max(l);
        wr = wr.max(r);
        if l <= 1.0 + 1e-9 {
            at_opt += 1;
        }
    }
    println!(
        "tests {tests} seeds {seed}.. n {n} scrambled {scramble}: lookahead {:.4} ({:.4}) at optimum {at_opt}/{n}; ratio {:.4} ({:.4})",
        sl / n as f64,
        wl,
        sr / n as f64,
        wr
    );
}
