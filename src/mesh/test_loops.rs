//! Loops the mesher's unit tests mesh: a rectangle and a circle, counter-clockwise; and a
//! grid of unit quads.

use super::Element;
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

/// An n x n grid of unit quads: the boundary loop first (counter-clockwise from the
/// origin, as the mesher orders loop nodes), then the interior row by row. Returns
/// nodes, elements, the loop length and the node id at each grid point, `id[x][y]`.
pub fn unit_grid(n: usize) -> (Vec<DVec2>, Vec<Element>, usize, Vec<Vec<u32>>) {
    let mut id = vec![vec![u32::MAX; n + 1]; n + 1];
    let mut nodes = Vec::new();
    let mut put = |x: usize, y: usize, nodes: &mut Vec<DVec2>| {
        id[x][y] = nodes.len() as u32;
        nodes.push(DVec2::new(x as f64, y as f64));
    };
    for x in 0..n {
        put(x, 0, &mut nodes);
    }
    for y in 0..n {
        put(n, y, &mut nodes);
    }
    for x in (1..=n).rev() {
        put(x, n, &mut nodes);
    }
    for y in (1..=n).rev() {
        put(0, y, &mut nodes);
    }
    let frozen = nodes.len();
    for y in 1..n {
        for x in 1..n {
            put(x, y, &mut nodes);
        }
    }
    let mut el = Vec::new();
    for y in 0..n {
        for x in 0..n {
            el.push([id[x][y], id[x + 1][y], id[x + 1][y + 1], id[x][y + 1]]);
        }
    }
    (nodes, el, frozen, id)
}
