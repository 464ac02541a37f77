//! Placing boxes without conflicts (the order of remedies): each box must keep a
//! clearance from the outer loop, from every other hole and from every box and washer ring
//! already placed. A box that does not fit is shrunk (the sizes its templates allow, largest
//! first), then turned within a tolerance, and only then falls back to a washer ring without
//! a box (`RingOnly`) or to no imprint at all (`NotImprinted`), with a reason a person can read.
//!
//! Holes are served largest first, then in input order, so the outcome never depends on
//! anything but the input.

use super::obstacles::{Hit, Obstacles, Owner};
use crate::face::Face;
use crate::geom::polygon::bounds;
use glam::DVec2;

/// One washer hole asking for a box.
#[derive(Debug, Clone)]
pub struct Request<C> {
    pub hole: usize,
    pub center: DVec2,
    pub radius: f64,
    /// Outer radius of the washer rings (r + Wlthk): what must fit when there is no box.
    pub ring_radius: f64,
    /// The box's turn from the direction field, radians.
    pub angle: f64,
    /// Box sizes to try with what each needs (a template choice), preferred first.
    pub candidates: Vec<(f64, C)>,
}

impl<C> Request<C> {
    /// How the hole appears in the final mesh once its nodes are clocked: `count` nodes on
    /// the circle the templates were built for.
    pub fn hole_boundary(&self, count: usize) -> crate::mesh::check::HoleBoundary {
        crate::mesh::check::HoleBoundary::OnCircle {
            center: self.center,
            radius: self.radius,
            count,
        }
    }
}

/// Where a hole ended up.
#[derive(Debug, Clone, PartialEq)]
pub enum Placement<C> {
    Boxed {
        side: f64,
        /// Radians, the box's final turn (the requested one plus `turned_by`).
        angle: f64,
        turned_by: f64,
        /// Whether a smaller size than the preferred one was needed.
        shrunk: bool,
        corners: [DVec2; 4],
        choice: C,
    },
    RingOnly {
        reason: String,
    },
    NotImprinted {
        reason: String,
    },
}

/// Tunables of conflict resolution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaceParams {
    /// Smallest gap between a box (or ring) and any other loop, box or ring.
    pub clearance: f64,
    /// Largest turn away from the direction field, radians.
    pub turn_tolerance: f64,
    /// Step between the turns tried, radians.
    pub turn_step: f64,
}

/// The corners of a square of side `side` about `center`, its side 0 at `angle` from the u
/// axis, counter-clockwise from its (-, -) corner: the template's own corners, bit for bit.
pub fn square_corners(center: DVec2, side: f64, angle: f64) -> [DVec2; 4] {
    crate::template::box_corners(&crate::template::BoxSpec {
        center,
        side,
        angle,
    })
}

/// A polygon around a circle (circumscribed, so distances to it never overstate the room).
fn ring_polygon(center: DVec2, radius: f64) -> Vec<DVec2> {
    let m = 32;
    let r = radius / (std::f64::consts::PI / m as f64).cos();
    (0..m)
        .map(|i| {
            let t = i as f64 * std::f64::consts::TAU / m as f64;
            center + r * DVec2::new(t.cos(), t.sin())
        })
        .collect()
}

fn owner_name(o: Owner) -> String {
    match o {
        Owner::Outer => "the outer loop".to_string(),
        Owner::Hole(j) => format!("hole {j}"),
        Owner::Box(j) => format!("the box of hole {j}"),
        Owner::Ring(j) => format!("the washer ring of hole {j}"),
    }
}

fn describe(what: &str, hit: &Hit, clearance: f64) -> String {
    if hit.distance == 0.0 {
        format!(
            "{what} would cross {} near ({:.3}, {:.3})",
            owner_name(hit.owner),
            hit.at.x,
            hit.at.y
        )
    } else {
        format!(
            "{what} would come {:.3} from {} near ({:.3}, {:.3}), less than the clearance {:.3}",
            hit.distance,
            owner_name(hit.owner),
            hit.at.x,
            hit.at.y,
            clearance
        )
    }
}

/// Places every request, in priority order, and returns the placements in request order.
pub fn place_boxes<C: Clone>(
    face: &Face,
    requests: &[Request<C>],
    p: PlaceParams,
) -> Vec<Placement<C>> {
    let (lo, hi) = bounds(&face.outer);
    let largest = requests
        .iter()
        .flat_map(|r| r.candidates.iter().map(|c| c.0))
        .fold(0.0f64, f64::max);
    let mut obstacles =
        Obstacles::new(lo, hi, (largest + 2.0 * p.clearance).max(face.element_size));
    obstacles.add_loop(&face.outer, Owner::Outer);
    for (i, h) in face.holes.iter().enumerate() {
        obstacles.add_loop(h, Owner::Hole(i));
    }
    let mut order: Vec<usize> = (0..requests.len()).collect();
    order.sort_by(|&a, &b| {
        requests[b]
            .radius
            .total_cmp(&requests[a].radius)
            .then(requests[a].hole.cmp(&requests[b].hole))
    });
    let steps = if p.turn_step > 0.0 {
        (p.turn_tolerance / p.turn_step).floor() as i64
    } else {
        0
    };
    let mut turns = vec![0.0];
    for k in 1..=steps {
        turns.push(k as f64 * p.turn_step);
        turns.push(-(k as f64) * p.turn_step);
    }

    let mut out: Vec<Option<Placement<C>>> = vec![None; requests.len()];
    for &ri in &order {
        let r = &requests[ri];
        let own = |o: Owner| o == Owner::Hole(r.hole);
        let mut first_conflict: Option<(f64, Hit)> = None;
        let mut placed = None;
        'search: for &turn in &turns {
            for (ci, (side, choice)) in r.candidates.iter().enumerate() {
                let corners = square_corners(r.center, *side, r.angle + turn);
                match obstacles.nearest_to_polygon(&corners, p.clearance, own) {
                    None => {
                        placed = Some(Placement::Boxed {
                            side: *side,
                            angle: r.angle + turn,
                            turned_by: turn,
                            shrunk: ci > 0,
                            corners,
                            choice: choice.clone(),
                        });
                        break 'search;
                    }
                    Some(hit) => {
                        if first_conflict.is_none() {
                            first_conflict = Some((*side, hit));
                        }
                    }
                }
            }
        }
        let placement = match placed {
            Some(pl) => {
                if let Placement::Boxed { corners, .. } = &pl {
                    obstacles.add_loop(corners, Owner::Box(r.hole));
                }
                pl
            }
            None => {
                let why_box = match &first_conflict {
                    Some((side, hit)) => {
                        describe(&format!("a box of side {side:.3}"), hit, p.clearance)
                    }
                    None => "no box size satisfies the template and the size limits".to_string(),
                };
                match obstacles.nearest_to_disc(r.center, r.ring_radius, p.clearance, own) {
                    None => {
                        obstacles
                            .add_loop(&ring_polygon(r.center, r.ring_radius), Owner::Ring(r.hole));
                        Placement::RingOnly {
                            reason: format!("{why_box}; the washer rings are meshed without a box"),
                        }
                    }
                    Some(hit) => Placement::NotImprinted {
                        reason: format!(
                            "{why_box}; and {}",
                            describe(
                                &format!("the washer ring of radius {:.3}", r.ring_radius),
                                &hit,
                                p.clearance
                            )
                        ),
                    },
                }
            }
        };
        out[ri] = Some(placement);
    }
    out.into_iter()
        .map(|p| p.expect("every request is placed"))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plate(holes: &[(f64, f64, f64)]) -> Face {
        let mut f = Face::new(5.0);
        f.outer = vec![
            DVec2::new(0., 0.),
            DVec2::new(100., 0.),
            DVec2::new(100., 50.),
            DVec2::new(0., 50.),
        ];
        f.holes = holes
            .iter()
            .map(|&(x, y, r)| {
                (0..8)
                    .map(|i| {
                        let t = i as f64 * std::f64::consts::TAU / 8.0;
                        DVec2::new(x, y) + r * DVec2::new(t.cos(), t.sin())
                    })
                    .collect()
            })
            .collect();
        f
    }

    fn req(f: &Face, hole: usize, sizes: &[f64]) -> Request<u32> {
        let c = f.holes[hole].iter().copied().sum::<DVec2>() / f.holes[hole].len() as f64;
        let r = f.holes[hole][0].distance(c);
        Request {
            hole,
            center: c,
            radius: r,
            ring_radius: r + 2.0,
            angle: 0.0,
            candidates: sizes
                .iter()
                .enumerate()
                .map(|(i, &s)| (s, i as u32))
                .collect(),
        }
    }

    const P: PlaceParams = PlaceParams {
        clearance: 2.5,
        turn_tolerance: 0.17453292519943295,
        turn_step: 0.04363323129985824,
    };

    #[test]
    fn a_free_hole_gets_its_preferred_box() {
        let f = plate(&[(50.0, 25.0, 4.0)]);
        let out = place_boxes(&f, &[req(&f, 0, &[16.0, 12.0])], P);
        assert!(
            matches!(
                out[0],
                Placement::Boxed {
                    side: 16.0,
                    shrunk: false,
                    ..
                }
            ),
            "{out:?}"
        );
    }

    #[test]
    fn near_the_edge_a_box_shrinks_then_falls_back() {
        // Centre 9 from the bottom edge: a 16 box (half 8) leaves 1 < 2.5; a 12 box leaves 3.
        let f = plate(&[(50.0, 9.0, 3.0)]);
        let out = place_boxes(&f, &[req(&f, 0, &[16.0, 12.0])], P);
        assert!(
            matches!(
                out[0],
                Placement::Boxed {
                    side: 12.0,
                    shrunk: true,
                    ..
                }
            ),
            "{out:?}"
        );
        // Centre 7.5 from the edge: no box fits; the ring (radius 5) leaves exactly 2.5.
        let f = plate(&[(50.0, 7.5, 3.0)]);
        let out = place_boxes(&f, &[req(&f, 0, &[16.0, 12.0])], P);
        match &out[0] {
            Placement::RingOnly { reason } => {
                assert!(reason.contains("the outer loop"), "{reason}")
            }
            other => panic!("{other:?}"),
        }
        let f = plate(&[(50.0, 6.0, 3.0)]);
        let out = place_boxes(&f, &[req(&f, 0, &[16.0, 12.0])], P);
        assert!(matches!(out[0], Placement::NotImprinted { .. }), "{out:?}");
    }

    #[test]
    fn a_box_turns_within_the_tolerance_to_clear_a_sloped_edge() {
        // The bottom edge rises at 8 degrees; the hole sits 8.8 from it. An axis-parallel
        // 12 box leaves 2.02 (< 2.5); turned by 7.5 degrees it leaves 2.75.
        let slope = 8f64.to_radians();
        let mut f = Face::new(5.0);
        f.outer = vec![
            DVec2::ZERO,
            DVec2::new(100.0, 100.0 * slope.tan()),
            DVec2::new(100.0, 60.0),
            DVec2::new(0.0, 60.0),
        ];
        let c = DVec2::new(50.0, 50.0 * slope.tan() + 8.8 / slope.cos());
        f.holes = vec![(0..8)
            .map(|i| c + 3.0 * DVec2::from_angle(i as f64 * std::f64::consts::TAU / 8.0))
            .collect()];
        let r = Request {
            hole: 0,
            center: c,
            radius: 3.0,
            ring_radius: 5.0,
            angle: 0.0,
            candidates: vec![(12.0, 0u32)],
        };
        let out = place_boxes(&f, &[r.clone()], P);
        match out[0] {
            Placement::Boxed { turned_by, .. } => {
                assert!((turned_by.to_degrees() - 7.5).abs() < 1e-9, "{turned_by}")
            }
            ref other => panic!("{other:?}"),
        }
        // Without the tolerance, the box cannot be placed.
        let out = place_boxes(
            &f,
            &[r],
            PlaceParams {
                turn_tolerance: 0.0,
                ..P
            },
        );
        assert!(!matches!(out[0], Placement::Boxed { .. }), "{out:?}");
    }

    #[test]
    fn two_close_holes_larger_first_then_input_order() {
        // Holes 14 apart: two 12 boxes leave 2 < 2.5; the larger hole keeps its box.
        let f = plate(&[(40.0, 25.0, 3.0), (54.0, 25.0, 4.0)]);
        let reqs = [req(&f, 0, &[12.0]), req(&f, 1, &[12.0])];
        let out = place_boxes(
            &f,
            &reqs,
            PlaceParams {
                turn_tolerance: 0.0,
                ..P
            },
        );
        assert!(matches!(out[1], Placement::Boxed { .. }), "{out:?}");
        match &out[0] {
            Placement::RingOnly { reason } | Placement::NotImprinted { reason } => {
                assert!(reason.contains("the box of hole 1"), "{reason}")
            }
            other => panic!("{other:?}"),
        }
        // Equal radii: input order decides.
        let f = plate(&[(40.0, 25.0, 4.0), (54.0, 25.0, 4.0)]);
        let reqs = [req(&f, 0, &[12.0]), req(&f, 1, &[12.0])];
        let out = place_boxes(
            &f,
            &reqs,
            PlaceParams {
                turn_tolerance: 0.0,
                ..P
            },
        );
        assert!(matches!(out[0], Placement::Boxed { .. }), "{out:?}");
        assert!(!matches!(out[1], Placement::Boxed { .. }), "{out:?}");
    }

    #[test]
    fn no_accepted_box_conflicts_with_anything() {
        // A crowded row: whatever is accepted must keep the clearance from everything.
        let holes: Vec<(f64, f64, f64)> = (0..7)
            .map(|i| {
                (
                    8.0 + 13.0 * i as f64,
                    25.0 + (i % 3) as f64 * 4.0,
                    2.0 + (i % 2) as f64,
                )
            })
            .collect();
        let f = plate(&holes);
        let reqs: Vec<_> = (0..holes.len())
            .map(|i| req(&f, i, &[12.0, 10.0]))
            .collect();
        let out = place_boxes(&f, &reqs, P);
        let boxes: Vec<(usize, [DVec2; 4])> = out
            .iter()
            .enumerate()
            .filter_map(|(i, p)| match p {
                Placement::Boxed { corners, .. } => Some((i, *corners)),
                _ => None,
            })
            .collect();
        assert!(boxes.len() >= 3 && boxes.len() < holes.len(), "{out:?}");
        for (i, a) in &boxes {
            for (j, b) in &boxes {
                if i < j {
                    for k in 0..4 {
                        for l in 0..4 {
                            let (d, _) = crate::geom::distance::segment_segment(
                                a[k],
                                a[(k + 1) % 4],
                                b[l],
                                b[(l + 1) % 4],
                            );
                            assert!(d >= P.clearance, "boxes {i} and {j}: {d}");
                        }
                    }
                }
            }
            for (h, hole) in f.holes.iter().enumerate() {
                if h == *i {
                    continue;
                }
                for k in 0..4 {
                    for m in 0..hole.len() {
                        let (d, _) = crate::geom::distance::segment_segment(
                            a[k],
                            a[(k + 1) % 4],
                            hole[m],
                            hole[(m + 1) % hole.len()],
                        );
                        assert!(d >= P.clearance, "box {i} and hole {h}: {d}");
                    }
                }
            }
        }
    }
}
