//! Loops the mesher's unit tests mesh: a rectangle and a circle, counter-clockwise.

use glam::DVec2;

/// A w x h rectangle, counter-clockwise from the origin, nodes every `step`.
pub fn rect(w: f64, h: f64, step: f64) -> Vec<DVec2> {
    let (nx, ny) = ((w / step).round() as usize, (h / step).round() as usize);
    let mut v = Vec::new();
    for i in 0..nx {
        v.push(DVec2::new(i as f64 * w / nx as f64, 0.0));
    }
    for i in 0..ny {
        v.push(DVec2::new(w, i as f64 * h / ny as f64));
    }
    for i in 0..nx {
        v.push(DVec2::new(w - i as f64 * w / nx as f64, h));
    }
    for i in 0..ny {
        v.push(DVec2::new(0.0, h - i as f64 * h / ny as f64));
    }
    v
}

/// `n` points on the circle of centre `c` and radius `r`, counter-clockwise from angle 0.
pub fn circle(c: DVec2, r: f64, n: usize) -> Vec<DVec2> {
    (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            c + r * DVec2::new(a.cos(), a.sin())
        })
        .collect()
}
