//! Imprinting cost against hole count (issue: near-linear from 1 to 10 000 holes, and a small
//! share of the whole meshing time). A rectangular panel with a grid of washer holes of a
//! few bolt sizes; prints, per hole count, the time of imprinting (sizing, placement,
//! clocking, topology) and, up to 1000 holes, of the whole pipeline and the share.
//! Run: cargo bench --bench imprint (under `cargo test`: one small case).

use boximprint::face::{Face, WasherControl};
use boximprint::field::{BoxTurn, DirectionSource};
use boximprint::imprint::{imprint, ImprintParams};
use boximprint::{mesh_face, Options};
use glam::DVec2;
use std::time::Instant;

fn panel(holes: usize) -> Face {
    let eg = 5.0;
    let cols = (holes as f64).sqrt().ceil() as usize;
    let rows = holes.div_ceil(cols.max(1));
    let pitch = 40.0;
    let (w, h) = (pitch * cols as f64, pitch * rows.max(1) as f64);
    let mut outer = Vec::new();
    let (nx, ny) = ((w / eg) as usize, (h / eg) as usize);
    for i in 0..nx {
        outer.push(DVec2::new(i as f64 * eg, 0.0));
    }
    for i in 0..ny {
        outer.push(DVec2::new(w, i as f64 * eg));
    }
    for i in 0..nx {
        outer.push(DVec2::new(w - i as f64 * eg, h));
    }
    for i in 0..ny {
        outer.push(DVec2::new(0.0, h - i as f64 * eg));
    }
    let radii = [2.5, 3.0, 3.5, 4.0, 5.0, 6.0];
    let mut hs = Vec::new();
    for k in 0..holes {
        let c = DVec2::new(
            pitch * ((k % cols) as f64 + 0.5),
            pitch * ((k / cols) as f64 + 0.5),
        );
        let r = radii[k % radii.len()];
        hs.push(
            (0..12)
                .map(|i| c + r * DVec2::from_angle(i as f64 * std::f64::consts::TAU / 12.0))
                .collect(),
        );
    }
    Face {
        name: format!("panel_{holes}"),
        element_size: eg,
        outer,
        holes: hs,
        washer_controls: vec![
            WasherControl {
                radius_min: 2.0,
                radius_max: 4.5,
                elements: 8,
                layers: 1,
                thickness: 3.0,
            },
            WasherControl {
                radius_min: 4.5,
                radius_max: 7.0,
                elements: 12,
                layers: 1,
                thickness: 4.0,
            },
        ],
        crash_direction: None,
        surface: None,
    }
}

fn best_of<T>(runs: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut best = f64::INFINITY;
    let mut out = None;
    for _ in 0..runs {
        let t = Instant::now();
        let r = f();
        best = best.min(t.elapsed().as_secs_f64());
        out = Some(r);
    }
    (best, out.expect("at least one run"))
}

fn main() {
    let full = std::env::args().any(|a| a == "--bench");
    let counts: &[usize] = if full {
        &[1, 10, 100, 1000, 10_000]
    } else {
        &[10]
    };
    let uv = |_: DVec2, _: f64| BoxTurn {
        angle_deg: 0.0,
        source: DirectionSource::Uv,
        confidence: None,
    };
    println!(
        "{:>7} {:>12} {:>12} {:>9} {:>12} {:>8}",
        "holes", "imprint ms", "us / hole", "boxes", "whole ms", "share %"
    );
    for &n in counts {
        let face = panel(n);
        let valid = face.validate(0.02).expect("a valid panel");
        let runs = if n >= 1000 { 1 } else { 5 };
        let (t_imp, imp) = best_of(runs, || {
            imprint(&face, &valid, &uv, &ImprintParams::default()).expect("imprinted")
        });
        let boxes = imp.holes.iter().filter(|h| h.box_.is_some()).count();
        let whole = if n <= 1000 {
            let (t, fm) = best_of(runs.min(3), || {
                mesh_face(&face, &Options::default()).expect("meshed")
            });
            Some((t, fm.timing.imprint_s / fm.timing.total_s))
        } else {
            None
        };
        println!(
            "{:>7} {:>12.3} {:>12.1} {:>9} {:>12} {:>8}",
            n,
            t_imp * 1e3,
            t_imp * 1e6 / n as f64,
            boxes,
            whole.map_or("-".to_string(), |w| format!("{:.1}", w.0 * 1e3)),
            whole.map_or("-".to_string(), |w| format!("{:.2}", 100.0 * w.1)),
        );
    }
}
