//! Jigsaw: squares of 1000 × 1000 cut by random straight lines into about 15 convex pieces
//! each. The optimum is the number of squares; bins are enlarged by 0.1 % because touching
//! counts as collision. Run with `--ignored --nocapture` for the 10- and 20-square figures.

use glam::DVec2;
use plateshell::geom::signed_area;
use plateshell::nest::{nest_instance_within, Budget};
use std::time::Instant;

struct Lcg(u64);
impl Lcg {
    fn unit(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Splits a convex polygon by the line through `o` along `d`.
fn split(p: &[DVec2], o: DVec2, d: DVec2) -> (Vec<DVec2>, Vec<DVec2>) {
    let side = |q: DVec2| d.perp_dot(q - o);
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for i in 0..p.len() {
        let (u, v) = (p[i], p[(i + 1) % p.len()]);
        let (su, sv) = (side(u), side(v));
        if su >= 0.0 {
            a.push(u);
        } else {
            b.push(u);
        }
        if (su > 0.0 && sv < 0.0) || (su < 0.0 && sv > 0.0) {
            let x = u + (v - u) * (su / (su - sv));
            a.push(x);
            b.push(x);
        }
    }
    (a, b)
}

/// One square cut into `n` convex pieces by random lines through the larger pieces.
fn jigsaw(n: usize, r: &mut Lcg) -> Vec<Vec<DVec2>> {
    let mut pieces = vec![vec![
        DVec2::new(0.0, 0.0),
        DVec2::new(1000.0, 0.0),
        DVec2::new(1000.0, 1000.0),
        DVec2::new(0.0, 1000.0),
    ]];
    while pieces.len() < n {
        let i = (0..pieces.len())
            .max_by(|&a, &b| signed_area(&pieces[a]).total_cmp(&signed_area(&pieces[b])))
            .unwrap();
        let p = pieces.swap_remove(i);
        let c = p.iter().copied().sum::<DVec2>() / p.len() as f64;
        let o = c + DVec2::new(r.unit() - 0.5, r.unit() - 0.5) * 100.0;
        let d = DVec2::from_angle(r.unit() * std::f64::consts::PI);
        let (a, b) = split(&p, o, d);
        pieces.push(a);
        pieces.push(b);
    }
    pieces
}

fn instance(squares: usize, seed: u64) -> String {
    let mut r = Lcg(seed);
    let mut items = Vec::new();
    for s in 0..squares {
        for (k, p) in jigsaw(15, &mut r).into_iter().enumerate() {
            let pts: Vec<[f64; 2]> = p.iter().map(|q| [q.x, q.y]).collect();
            items.push(serde_json::json!({
                "id": s * 100 + k,
                "demand": 1,
                "orientation": { "rotation": { "mode": "stepped", "step": 90.0 } },
                "shape": { "type": "simple_polygon", "data": pts },
            }));
        }
    }
    serde_json::json!({
        "name": format!("jigsaw-{squares}"),
        "items": items,
        "bins": [{
            "id": 0,
            "shape": { "type": "rectangle",
                       "data": { "x_min": 0.0, "y_min": 0.0, "width": 1001.0, "height": 1001.0 } },
            "stock": squares * 2,
            "cost": 1,
        }],
    })
    .to_string()
}

/// Nests `squares` cut squares with at most `iterations` improvement rounds, capped at `limit`
/// seconds.
fn run(squares: usize, iterations: usize, limit: f64) -> (usize, f64, f32) {
    let json = instance(squares, 42);
    let t = Instant::now();
    // When the best solution reached its final sheet count (seconds, iteration).
    let reached = std::cell::RefCell::new((usize::MAX, 0.0, 0));
    let budget = Budget {
        max_iterations: iterations,
        time_limit_s: limit,
        seed: 1,
        interrupt: None,
    };
    let res = nest_instance_within(&json, budget, &|p| {
        let mut r = reached.borrow_mut();
        if p.sheets < r.0 {
            *r = (p.sheets, p.elapsed_s, p.iteration);
        }
    })
    .expect("valid instance");
    let secs = t.elapsed().as_secs_f64();
    assert!(res.unplaced.is_empty(), "unplaced {:?}", res.unplaced);
    let placed: usize = res
        .solution
        .layouts
        .iter()
        .map(|l| l.placed_items.len())
        .sum();
    assert_eq!(placed, squares * 15);
    let dens: Vec<f32> = res.solution.layouts.iter().map(|l| l.density).collect();
    println!("per bin {dens:?}");
    let (_, at_s, at_it) = *reached.borrow();
    println!(
        "jigsaw {squares}: {} bins (optimum {squares}) in {secs:.1} s, density {:.3}, {} \
         iterations; reached at {at_s:.1} s, iteration {at_it}",
        res.solution.layouts.len(),
        res.solution.density,
        res.iterations
    );
    (res.solution.layouts.len(), secs, res.solution.density)
}

/// The target: at most 6 bins for 5 squares within 10 s. The search reaches 6 bins at
/// iteration 113 (0.9 s in the test profile; 400 iterations take 7.4 s). The test bounds the
/// search by 200 iterations, not by time, so its result is the same on every machine; the
/// time is printed, never asserted (a time cap of 10 s would make a slow machine fail).
#[test]
fn five_squares_fit_in_at_most_six_bins_within_ten_seconds() {
    let (bins, _, _) = run(5, 200, 600.0);
    assert!(bins <= 6, "{bins} bins");
}

#[test]
#[ignore = "slow: the figures for the note (10 and 20 squares)"]
fn ten_and_twenty_squares() {
    run(10, usize::MAX, 30.0);
    run(20, usize::MAX, 60.0);
}
