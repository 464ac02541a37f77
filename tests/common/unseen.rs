//! CAD-like sheet-metal faces the mesher was never tuned on, from a seed: plates, L
//! brackets, plates with slanted sides, plates with filleted corners and flanged annuli,
//! each with round holes, discretized as a CAD tool would (every straight edge in equal
//! segments of at most Eg, arcs and holes in a fixed node count). The random stream is
//! proptest's ChaCha generator from the seed, so a seed names one set on every machine.
//! `examples/unseen_faces` writes them as face files; tests/unseen_faces.rs meshes some.

use boximprint::Face;
use glam::DVec2;
use proptest::prelude::RngExt;
use proptest::test_runner::{RngAlgorithm, TestRng};
use std::f64::consts::{FRAC_PI_2, TAU};

const EG: f64 = 5.0;

/// Hole diameters (mm) and their node counts, as bolt and locator holes come out of CAD.
const HOLES: [(f64, usize); 6] = [
    (4.0, 8),
    (6.0, 8),
    (8.5, 12),
    (10.5, 12),
    (13.0, 16),
    (17.0, 16),
];

/// The kinds of face, taken in turn.
pub const KINDS: [&str; 5] = ["plate", "bracket", "slanted", "filleted", "annulus"];

/// The first `count` faces of the set `seed`, named `unseen{seed}_{k}_{kind}`; each valid.
pub fn faces(count: usize, seed: u64) -> Vec<Face> {
    let mut seed_bytes = [0u8; 32];
    seed_bytes[..8].copy_from_slice(&seed.to_le_bytes());
    let mut rng = TestRng::from_seed(RngAlgorithm::ChaCha, &seed_bytes);
    (0..count)
        .map(|k| {
            let kind = KINDS[k % KINDS.len()];
            let mut face = make(kind, &mut rng);
            face.name = format!("unseen{seed}_{k:02}_{kind}");
            face.validate(boximprint::geom::circle::DEFAULT_CIRCLE_TOLERANCE)
                .unwrap_or_else(|e| {
                    panic!("{}: the generator made an invalid face: {e}", face.name)
                });
            face
        })
        .collect()
}

fn uniform(rng: &mut TestRng, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * rng.random::<f64>()
}

/// One face of `kind`, with up to eight holes placed where they fit.
fn make(kind: &str, rng: &mut TestRng) -> Face {
    let (outer, keep_out) = match kind {
        "plate" => {
            let (w, h) = (uniform(rng, 60.0, 300.0), uniform(rng, 40.0, 200.0));
            (straight(&rectangle(w, h)), None)
        }
        "bracket" => {
            let (w, h) = (uniform(rng, 80.0, 240.0), uniform(rng, 80.0, 240.0));
            let (a, b) = (uniform(rng, 0.25, 0.6) * w, uniform(rng, 0.25, 0.6) * h);
            let c = [
                DVec2::ZERO,
                DVec2::new(w, 0.0),
                DVec2::new(w, b),
                DVec2::new(a, b),
                DVec2::new(a, h),
                DVec2::new(0.0, h),
            ];
            (straight(&c), None)
        }
        "slanted" => {
            let (w, h) = (uniform(rng, 120.0, 300.0), uniform(rng, 50.0, 150.0));
            // Slopes of 30 to 70 degrees, the bottom side kept at least 0.3 w long.
            let run = |rng: &mut TestRng| h / uniform(rng, 30f64, 70.0).to_radians().tan();
            let left = run(rng);
            let right = if rng.random::<f64>() < 0.5 {
                0.0
            } else {
                run(rng)
            };
            let fit = (0.7 * w / (left + right)).min(1.0);
            let (left, right) = (fit * left, fit * right);
            let c = [
                DVec2::new(left, 0.0),
                DVec2::new(w - right, 0.0),
                DVec2::new(w, h),
                DVec2::new(0.0, h),
            ];
            (straight(&c), None)
        }
        "filleted" => {
            let (w, h) = (uniform(rng, 60.0, 260.0), uniform(rng, 50.0, 180.0));
            let r = uniform(rng, 4.0, 0.3 * w.min(h));
            (filleted(w, h, r, rng), None)
        }
        _ => {
            let r = uniform(rng, 35.0, 90.0);
            let bore = uniform(rng, 0.3, 0.6) * r;
            let n = (TAU * r / (EG * uniform(rng, 0.6, 1.0))).round() as usize;
            let m = (TAU * bore / (EG * uniform(rng, 0.6, 1.0))).round() as usize;
            (circle(DVec2::ZERO, r, n, 0.0), Some((bore, m)))
        }
    };
    let mut holes: Vec<Vec<DVec2>> = Vec::new();
    let mut discs: Vec<(DVec2, f64)> = Vec::new();
    if let Some((bore, m)) = keep_out {
        holes.push(circle(DVec2::ZERO, bore, m, 0.0));
        discs.push((DVec2::ZERO, bore));
    }
    let (lo, hi) = bounds(&outer);
    let wanted = holes.len() + (rng.random::<f64>() * 9.0) as usize;
    for _ in 0..40 * wanted {
        if holes.len() >= wanted {
            break;
        }
        let (d, n) = HOLES[(rng.random::<f64>() * HOLES.len() as f64) as usize];
        let r = 0.5 * d;
        let c = lo + (hi - lo) * DVec2::new(rng.random::<f64>(), rng.random::<f64>());
        let clearance = EG * uniform(rng, 1.0, 3.0);
        if !inside(c, &outer) || distance_to_loop(c, &outer) < r + clearance {
            continue;
        }
        if discs
            .iter()
            .any(|&(q, s)| q.distance(c) < r + s + clearance)
        {
            continue;
        }
        holes.push(circle(c, r, n, uniform(rng, 0.0, TAU)));
        discs.push((c, r));
    }
    let mut face = Face::new(EG);
    face.outer = outer;
    face.holes = holes;
    face
}

fn rectangle(w: f64, h: f64) -> [DVec2; 4] {
    [
        DVec2::ZERO,
        DVec2::new(w, 0.0),
        DVec2::new(w, h),
        DVec2::new(0.0, h),
    ]
}

/// A counter-clockwise polygon with every side in equal segments of at most Eg.
fn straight(corners: &[DVec2]) -> Vec<DVec2> {
    let mut out = Vec::new();
    for (k, &a) in corners.iter().enumerate() {
        let b = corners[(k + 1) % corners.len()];
        let n = (a.distance(b) / EG).ceil().max(1.0) as usize;
        out.extend((0..n).map(|i| a.lerp(b, i as f64 / n as f64)));
    }
    out
}

/// A w x h rectangle with corners filleted at radius r: straight sides in segments of at
/// most Eg, each quarter arc in a node count of its own.
fn filleted(w: f64, h: f64, r: f64, rng: &mut TestRng) -> Vec<DVec2> {
    let centres = [
        DVec2::new(w - r, r),
        DVec2::new(w - r, h - r),
        DVec2::new(r, h - r),
        DVec2::new(r, r),
    ];
    let mut out = Vec::new();
    for (k, &c) in centres.iter().enumerate() {
        // Side into the corner, then its arc, counter-clockwise from the bottom side.
        let start = -FRAC_PI_2 + k as f64 * FRAC_PI_2;
        let from = centres[(k + 3) % 4] + r * DVec2::from_angle(start);
        let to = c + r * DVec2::from_angle(start);
        let n = (from.distance(to) / EG).ceil().max(1.0) as usize;
        out.extend((0..n).map(|i| from.lerp(to, i as f64 / n as f64)));
        let arc = FRAC_PI_2 * r;
        let m = (arc / (EG * uniform(rng, 0.5, 1.0))).ceil().max(1.0) as usize;
        out.extend(
            (0..m).map(|i| c + r * DVec2::from_angle(start + FRAC_PI_2 * i as f64 / m as f64)),
        );
    }
    out
}

/// n points counter-clockwise on the circle, the first at angle `turn`.
fn circle(c: DVec2, r: f64, n: usize, turn: f64) -> Vec<DVec2> {
    (0..n)
        .map(|i| c + r * DVec2::from_angle(turn + TAU * i as f64 / n as f64))
        .collect()
}

fn bounds(l: &[DVec2]) -> (DVec2, DVec2) {
    l.iter().fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(lo, hi), &p| (lo.min(p), hi.max(p)),
    )
}

fn distance_to_loop(p: DVec2, l: &[DVec2]) -> f64 {
    (0..l.len())
        .map(|k| {
            let (a, b) = (l[k], l[(k + 1) % l.len()]);
            let t = ((p - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
            p.distance(a.lerp(b, t))
        })
        .fold(f64::INFINITY, f64::min)
}

/// Even-odd rule.
fn inside(p: DVec2, l: &[DVec2]) -> bool {
    let mut inside = false;
    for k in 0..l.len() {
        let (a, b) = (l[k], l[(k + 1) % l.len()]);
        if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x) {
            inside = !inside;
        }
    }
    inside
}
