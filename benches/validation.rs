//! Face validation on loops of 1e5, 1e6 and 1e7 points (issue 8: validation must be near
//! linear), step by step: the point checks and area, the segment grid's intersection
//! search, the holes-outside test, nesting and the circle fits, then the whole
//! `Face::validate`. Three shapes: a rectangle whose points crowd its sides (the 10 million
//! point catalogue case), a circle (a hole loop) and a star with many short spikes. Also a
//! face with many small holes (1e3, 1e4, 1e5) in a grid, for the per-hole steps.
//! Run: cargo bench --bench validation (under `cargo test`: 1e4 points and 100 holes only).

use boximprint::geom::circle::fit_circle;
use boximprint::geom::polygon::{contains, signed_area};
use boximprint::geom::segment_grid::first_intersection;
use boximprint::{Face, Options};
use glam::DVec2;
use std::f64::consts::TAU;
use std::time::Instant;

fn rect(w: f64, h: f64, n: usize) -> Vec<DVec2> {
    let per_side = n / 4;
    let k = per_side as f64;
    let mut out = Vec::with_capacity(n);
    for i in 0..per_side {
        out.push(DVec2::new(w * i as f64 / k, 0.0));
    }
    for i in 0..per_side {
        out.push(DVec2::new(w, h * i as f64 / k));
    }
    for i in 0..per_side {
        out.push(DVec2::new(w - w * i as f64 / k, h));
    }
    for i in 0..per_side {
        out.push(DVec2::new(0.0, h - h * i as f64 / k));
    }
    out
}

fn circle(c: DVec2, r: f64, n: usize) -> Vec<DVec2> {
    (0..n)
        .map(|i| c + r * DVec2::from_angle(TAU * i as f64 / n as f64))
        .collect()
}

fn star(n: usize) -> Vec<DVec2> {
    (0..n)
        .map(|i| {
            let r = if i % 2 == 0 { 100.0 } else { 60.0 };
            DVec2::new(50.0, 25.0) + r * DVec2::from_angle(TAU * i as f64 / n as f64)
        })
        .collect()
}

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

fn row(shape: &str, outer: Vec<DVec2>, holes: Vec<Vec<DVec2>>) {
    let tol = Options::default().circle_tolerance;
    let mut face = Face::new(5.0);
    face.outer = outer;
    face.holes = holes;
    let n = face.outer.len() + face.holes.iter().map(Vec::len).sum::<usize>();

    let t = Instant::now();
    let finite = face
        .outer
        .iter()
        .chain(face.holes.iter().flatten())
        .all(|p| p.is_finite());
    let area = signed_area(&face.outer);
    let points_ms = ms(t);
    assert!(finite && area > 0.0);

    let mut loops: Vec<&[DVec2]> = vec![&face.outer];
    loops.extend(face.holes.iter().map(|h| h.as_slice()));
    let t = Instant::now();
    let hit = first_intersection(&loops);
    let grid_ms = ms(t);
    assert_eq!(hit, None, "{shape}: the bench faces are valid");

    let t = Instant::now();
    for h in &face.holes {
        std::hint::black_box(contains(&face.outer, h[0]));
    }
    let outside_ms = ms(t);

    let t = Instant::now();
    for h in &face.holes {
        std::hint::black_box(fit_circle(h));
    }
    let fit_ms = ms(t);

    let t = Instant::now();
    let v = face.validate(tol).expect("the bench faces are valid");
    let total_ms = ms(t);
    std::hint::black_box(v);
    // Nesting is what the whole validation spends beyond the steps timed on their own.
    let rest_ms = total_ms - (points_ms + grid_ms + outside_ms + fit_ms);
    println!(
        "{shape:<10} {:>6} {n:>9} {points_ms:>9.1} {grid_ms:>9.1} {outside_ms:>9.1} {fit_ms:>9.1} {rest_ms:>9.1} {total_ms:>9.1} {:>8.0}",
        face.holes.len(),
        total_ms * 1e6 / n as f64
    );
}

fn hole_grid(k: usize) -> (Vec<DVec2>, Vec<Vec<DVec2>>) {
    // k x k holes of 12 points, radius 2, pitch 10, in a plate with a margin of 10.
    let side = 10.0 * (k as f64 + 1.0);
    let holes = (0..k * k)
        .map(|i| {
            let c = DVec2::new(10.0 * (1 + i % k) as f64, 10.0 * (1 + i / k) as f64);
            circle(c, 2.0, 12)
        })
        .collect();
    (rect(side, side, 400), holes)
}

fn main() {
    let full = std::env::args().any(|a| a == "--bench");
    println!(
        "{:<10} {:>6} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>8}",
        "shape",
        "holes",
        "points",
        "pts ms",
        "grid ms",
        "out ms",
        "fit ms",
        "nest ms",
        "total ms",
        "ns/pt"
    );
    let sizes: &[usize] = if full {
        &[100_000, 1_000_000, 10_000_000]
    } else {
        &[10_000]
    };
    for &n in sizes {
        row(
            "rectangle",
            rect(100.0, 50.0, n),
            vec![circle(DVec2::new(50.0, 25.0), 4.0, 12)],
        );
        row(
            "circle",
            circle(DVec2::ZERO, 500.0, n),
            vec![circle(DVec2::ZERO, 4.0, n)],
        );
        row(
            "star",
            star(n),
            vec![circle(DVec2::new(50.0, 25.0), 4.0, 12)],
        );
    }
    let grids: &[usize] = if full { &[32, 100, 316] } else { &[10] };
    for &k in grids {
        let (outer, holes) = hole_grid(k);
        row("holes", outer, holes);
    }
}
