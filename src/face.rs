//! The face a host hands over: its outer loop (the host's boundary nodes, shared with the
//! neighbouring faces), its holes, washer controls and an optional crash direction, all in
//! the face's 2D parameter space. Validation happens here, once, before any meshing: every
//! later stage may assume simple, properly nested, finite loops.

use crate::error::{Error, LoopId, PointId, Result};
use crate::geom::circle::{fit_circle, CircleFit};
use crate::geom::polygon::{contains, signed_area, Containment};
use crate::geom::segment_grid::first_intersection;
use glam::{DVec2, DVec3};

/// Largest number of points accepted on one loop. Mesh indices are `u32`; this leaves room
/// for the interior nodes of the largest face a body-in-white contains, many times over.
pub const MAX_LOOP_POINTS: usize = 1 << 24;
/// Largest coordinate magnitude accepted on a loop. The pipeline forms products of up to
/// three coordinate differences (areas times lengths in the quality metrics, determinants
/// in the predicates' error bounds), which stay finite below (f64::MAX)^(1/3) = 5.6e102;
/// past it a face would overflow to infinities deep inside the mesher.
pub const MAX_COORDINATE: f64 = 1e100;
/// Largest number of holes accepted on one face.
pub const MAX_HOLES: usize = 1 << 20;

/// A washer mesh control (paper section 7.1), applied to every circular hole whose fitted
/// radius lies in `[radius_min, radius_max]` (inclusive).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WasherControl {
    pub radius_min: f64,
    pub radius_max: f64,
    /// Wec: element count around the hole (>= 3).
    pub elements: u32,
    /// Wnl: washer layers (>= 1).
    pub layers: u32,
    /// Wlthk: total thickness of the washer layers (> 0).
    pub thickness: f64,
}

impl WasherControl {
    pub fn covers(&self, radius: f64) -> bool {
        radius >= self.radius_min && radius <= self.radius_max
    }
}

/// A piecewise-linear surface map (u, v) -> (x, y, z): a triangulation of the face in
/// parameter space with a 3D point per vertex.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SurfaceMap {
    pub uv: Vec<DVec2>,
    pub xyz: Vec<DVec3>,
    pub triangles: Vec<[u32; 3]>,
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct Face {
    pub name: String,
    /// Eg, the global target element size.
    pub element_size: f64,
    /// Counter-clockwise; first point not repeated.
    pub outer: Vec<DVec2>,
    /// Any orientation.
    pub holes: Vec<Vec<DVec2>>,
    pub washer_controls: Vec<WasherControl>,
    pub crash_direction: Option<DVec2>,
    pub surface: Option<SurfaceMap>,
}

/// What validation learned about one hole.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HoleInfo {
    /// The least-squares circle, when the points are not collinear.
    pub fit: Option<CircleFit>,
    /// Whether the fit is within the circle tolerance (a washer-hole candidate).
    pub circular: bool,
    /// The washer control that applies (first in input order whose range holds the radius).
    pub control: Option<usize>,
}

/// The result of validating a face: facts later stages need and should not recompute.
#[derive(Debug, Clone, PartialEq)]
pub struct ValidFace {
    pub outer_area: f64,
    pub holes: Vec<HoleInfo>,
    /// Outer area minus the hole areas.
    pub area: f64,
}

impl Face {
    pub fn new(element_size: f64) -> Face {
        Face {
            element_size,
            ..Face::default()
        }
    }

    pub fn loop_points(&self, id: LoopId) -> &[DVec2] {
        match id {
            LoopId::Outer => &self.outer,
            LoopId::Hole(i) => &self.holes[i],
        }
    }

    /// Checks everything the mesher relies on, and fits a circle to every hole.
    /// `circle_tolerance` is the largest radial deviation, as a fraction of the radius, for a
    /// hole to count as circular.
    pub fn validate(&self, circle_tolerance: f64) -> Result<ValidFace> {
        if !(self.element_size.is_finite() && self.element_size > 0.0) {
            return Err(Error::InvalidElementSize(self.element_size));
        }
        if let Some(d) = self.crash_direction {
            if !d.is_finite() || d.length_squared() == 0.0 {
                return Err(Error::InvalidCrashDirection(d.x, d.y));
            }
        }
        for (index, c) in self.washer_controls.iter().enumerate() {
            validate_control(index, c)?;
        }
        if self.outer.is_empty() {
            return Err(Error::MissingOuterLoop);
        }
        if self.holes.len() > MAX_HOLES {
            return Err(Error::TooManyHoles {
                count: self.holes.len(),
                limit: MAX_HOLES,
            });
        }
        validate_loop_points(LoopId::Outer, &self.outer)?;
        for (i, h) in self.holes.iter().enumerate() {
            validate_loop_points(LoopId::Hole(i), h)?;
        }
        let outer_area = signed_area(&self.outer);
        let mut loops: Vec<&[DVec2]> = vec![&self.outer];
        loops.extend(self.holes.iter().map(|h| h.as_slice()));
        if let Some((a, b)) = first_intersection(&loops) {
            let id = |k: usize| {
                if k == 0 {
                    LoopId::Outer
                } else {
                    LoopId::Hole(k - 1)
                }
            };
            if a.loop_index == b.loop_index {
                return Err(Error::SelfIntersectingLoop {
                    loop_id: id(a.loop_index),
                    segment: a.index,
                    other: b.index,
                });
            }
            let p = loops[b.loop_index][b.index];
            return Err(Error::LoopsIntersect {
                a: id(a.loop_index),
                a_segment: a.index,
                b: id(b.loop_index),
                b_segment: b.index,
                u: p.x,
                v: p.y,
            });
        }
        if outer_area < 0.0 {
            return Err(Error::ClockwiseOuterLoop {
                signed_area: outer_area,
            });
        }
        // No loops touch now, so one point of a hole tells where the whole hole lies.
        for (i, h) in self.holes.iter().enumerate() {
            if contains(&self.outer, h[0]) != Containment::Inside {
                return Err(Error::HoleOutside {
                    hole: LoopId::Hole(i),
                    u: h[0].x,
                    v: h[0].y,
                });
            }
        }
        self.check_nesting()?;
        if let Some(s) = &self.surface {
            validate_surface(s)?;
        }
        let holes: Vec<HoleInfo> = self
            .holes
            .iter()
            .map(|h| {
                let fit = fit_circle(h);
                let circular = fit.is_some_and(|f| f.is_circular(h.len(), circle_tolerance));
                let control = match (circular, fit) {
                    (true, Some(f)) => self.washer_controls.iter().position(|c| c.covers(f.radius)),
                    _ => None,
                };
                HoleInfo {
                    fit,
                    circular,
                    control,
                }
            })
            .collect();
        let hole_area: f64 = self.holes.iter().map(|h| signed_area(h).abs()).sum();
        Ok(ValidFace {
            outer_area,
            holes,
            area: outer_area - hole_area,
        })
    }

    /// A hole inside another hole: the sweep over hole bounding boxes keeps this near
    /// linear for the thousand-hole panels, and only boxes that contain each other are tested.
    fn check_nesting(&self) -> Result<()> {
        let bbs: Vec<(DVec2, DVec2)> = self
            .holes
            .iter()
            .map(|h| crate::geom::polygon::bounds(h))
            .collect();
        let mut order: Vec<usize> = (0..bbs.len()).collect();
        order.sort_by(|&a, &b| bbs[a].0.x.total_cmp(&bbs[b].0.x).then(a.cmp(&b)));
        let mut active: Vec<usize> = Vec::new();
        let mut found: Option<(usize, usize)> = None;
        for &i in &order {
            active.retain(|&j| bbs[j].1.x >= bbs[i].0.x);
            for &j in &active {
                for (inner, outer) in [(i, j), (j, i)] {
                    let (ilo, ihi) = bbs[inner];
                    let (olo, ohi) = bbs[outer];
                    if ilo.cmpge(olo).all()
                        && ihi.cmple(ohi).all()
                        && contains(&self.holes[outer], self.holes[inner][0]) == Containment::Inside
                        && found.is_none_or(|f| (inner, outer) < f)
                    {
                        found = Some((inner, outer));
                    }
                }
            }
            active.push(i);
        }
        match found {
            Some((inner, outer)) => Err(Error::HoleInsideHole {
                hole: LoopId::Hole(inner),
                container: LoopId::Hole(outer),
            }),
            None => Ok(()),
        }
    }
}

pub(crate) fn validate_control(index: usize, c: &WasherControl) -> Result<()> {
    let bad = |what: String| Err(Error::InvalidWasherControl { index, what });
    if !(c.radius_min.is_finite() && c.radius_max.is_finite()) || c.radius_min < 0.0 {
        return bad(format!(
            "radius range [{}, {}] must be finite and >= 0",
            c.radius_min, c.radius_max
        ));
    }
    if c.radius_min > c.radius_max {
        return bad(format!(
            "radius_min {} is greater than radius_max {}",
            c.radius_min, c.radius_max
        ));
    }
    if c.elements < 3 {
        return bad(format!("elements is {}; at least 3 are needed", c.elements));
    }
    if c.layers < 1 {
        return bad("layers is 0; at least 1 is needed".to_string());
    }
    if !(c.thickness.is_finite() && c.thickness > 0.0) {
        return bad(format!(
            "thickness must be finite and > 0, got {}",
            c.thickness
        ));
    }
    Ok(())
}

fn validate_loop_points(loop_id: LoopId, pts: &[DVec2]) -> Result<()> {
    if pts.len() < 3 {
        return Err(Error::TooFewPoints {
            loop_id,
            count: pts.len(),
        });
    }
    if pts.len() > MAX_LOOP_POINTS {
        return Err(Error::TooManyPoints {
            loop_id,
            count: pts.len(),
            limit: MAX_LOOP_POINTS,
        });
    }
    for (point, p) in pts.iter().enumerate() {
        if !p.is_finite() {
            return Err(Error::NonFiniteCoordinate {
                at: PointId { loop_id, point },
                u: p.x,
                v: p.y,
            });
        }
    }
    if let Some(point) = pts
        .iter()
        .position(|p| p.abs().max_element() > MAX_COORDINATE)
    {
        return Err(Error::CoordinateOutOfRange {
            at: PointId { loop_id, point },
            u: pts[point].x,
            v: pts[point].y,
            limit: MAX_COORDINATE,
        });
    }
    let n = pts.len();
    for point in 0..n {
        if pts[point] == pts[(point + n - 1) % n] {
            return Err(Error::RepeatedPoint {
                at: PointId { loop_id, point },
                u: pts[point].x,
                v: pts[point].y,
            });
        }
    }
    let a = signed_area(pts);
    if a == 0.0 || !a.is_finite() {
        return Err(Error::ZeroAreaLoop { loop_id });
    }
    Ok(())
}

pub(crate) fn validate_surface(s: &SurfaceMap) -> Result<()> {
    if s.uv.len() != s.xyz.len() {
        return Err(Error::InvalidSurface(format!(
            "{} uv points but {} xyz points",
            s.uv.len(),
            s.xyz.len()
        )));
    }
    if let Some(i) = s.uv.iter().position(|p| !p.is_finite()) {
        return Err(Error::InvalidSurface(format!("uv point {i} is not finite")));
    }
    if let Some(i) = s.xyz.iter().position(|p| !p.is_finite()) {
        return Err(Error::InvalidSurface(format!(
            "xyz point {i} is not finite"
        )));
    }
    if s.triangles.is_empty() {
        return Err(Error::InvalidSurface("no triangles".to_string()));
    }
    for (t, tri) in s.triangles.iter().enumerate() {
        if let Some(&k) = tri.iter().find(|&&k| k as usize >= s.uv.len()) {
            return Err(Error::InvalidSurface(format!(
                "triangle {t} refers to point {k}, but there are {} points",
                s.uv.len()
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    fn ring(c: DVec2, r: f64, n: usize) -> Vec<DVec2> {
        (0..n)
            .map(|i| {
                let t = i as f64 * std::f64::consts::TAU / n as f64;
                c + r * DVec2::new(t.cos(), t.sin())
            })
            .collect()
    }

    fn plate() -> Face {
        let mut f = Face::new(5.0);
        f.outer = vec![p(0., 0.), p(100., 0.), p(100., 50.), p(0., 50.)];
        f.holes = vec![ring(p(25., 25.), 4.0, 6), ring(p(75., 25.), 6.0, 8)];
        f.washer_controls = vec![
            WasherControl {
                radius_min: 2.0,
                radius_max: 4.5,
                elements: 8,
                layers: 1,
                thickness: 3.0,
            },
            WasherControl {
                radius_min: 4.0,
                radius_max: 7.0,
                elements: 12,
                layers: 1,
                thickness: 4.0,
            },
        ];
        f
    }

    #[test]
    fn valid_plate_fits_holes_and_picks_first_control() {
        let v = plate().validate(0.02).unwrap();
        assert_eq!(v.outer_area, 5000.0);
        assert!(v.holes.iter().all(|h| h.circular));
        // Radius 4 lies in both ranges: the first control wins.
        assert_eq!(v.holes[0].control, Some(0));
        assert_eq!(v.holes[1].control, Some(1));
    }

    #[test]
    fn each_kind_of_bad_loop_is_named() {
        let mut f = plate();
        f.outer.reverse();
        assert!(matches!(
            f.validate(0.02),
            Err(Error::ClockwiseOuterLoop { .. })
        ));

        let mut f = plate();
        f.holes[1][3] = p(f64::NAN, 1.0);
        let e = f.validate(0.02).unwrap_err();
        assert_eq!(e.location().unwrap().loop_id, LoopId::Hole(1));
        assert!(e.to_string().contains("hole 1 point 3"), "{e}");

        let mut f = plate();
        f.outer.insert(1, p(0., 0.));
        assert!(matches!(f.validate(0.02), Err(Error::RepeatedPoint { .. })));

        let mut f = plate();
        f.outer = vec![p(0., 0.), p(1., 0.), p(2., 0.)];
        f.holes.clear();
        assert!(matches!(f.validate(0.02), Err(Error::ZeroAreaLoop { .. })));

        let mut f = plate();
        f.outer = vec![p(0., 0.), p(100., 50.), p(100., 0.), p(0., 70.)];
        assert!(matches!(
            f.validate(0.02),
            Err(Error::SelfIntersectingLoop { .. })
        ));

        let mut f = plate();
        f.holes.push(ring(p(200., 25.), 3.0, 6));
        assert!(matches!(
            f.validate(0.02),
            Err(Error::HoleOutside {
                hole: LoopId::Hole(2),
                ..
            })
        ));

        let mut f = plate();
        f.holes.push(ring(p(98., 25.), 3.0, 6));
        assert!(matches!(
            f.validate(0.02),
            Err(Error::LoopsIntersect { .. })
        ));

        let mut f = plate();
        f.holes.push(ring(p(25., 25.), 1.0, 6));
        assert!(matches!(
            f.validate(0.02),
            Err(Error::HoleInsideHole {
                hole: LoopId::Hole(2),
                container: LoopId::Hole(0)
            })
        ));

        let mut f = plate();
        f.holes[0] = vec![p(1., 1.), p(2., 1.)];
        assert!(matches!(f.validate(0.02), Err(Error::TooFewPoints { .. })));
    }

    #[test]
    fn bad_sizes_and_controls_are_named() {
        for eg in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let mut f = plate();
            f.element_size = eg;
            assert!(matches!(
                f.validate(0.02),
                Err(Error::InvalidElementSize(_))
            ));
        }
        let mut f = plate();
        f.washer_controls[1].elements = 2;
        let e = f.validate(0.02).unwrap_err();
        assert!(
            matches!(e, Error::InvalidWasherControl { index: 1, .. }),
            "{e}"
        );
        let mut f = plate();
        f.washer_controls[0].layers = 0;
        assert!(f.validate(0.02).is_err());
        let mut f = plate();
        f.washer_controls[0].thickness = 0.0;
        assert!(f.validate(0.02).is_err());
        let mut f = plate();
        f.washer_controls[0].radius_min = 9.0;
        assert!(f.validate(0.02).is_err());
        let mut f = plate();
        f.crash_direction = Some(DVec2::ZERO);
        assert!(matches!(
            f.validate(0.02),
            Err(Error::InvalidCrashDirection(..))
        ));
        let mut f = plate();
        f.outer.clear();
        assert_eq!(f.validate(0.02), Err(Error::MissingOuterLoop));
    }

    #[test]
    fn rectangular_hole_is_not_washer_candidate() {
        let mut f = plate();
        f.holes[0] = vec![p(20., 20.), p(30., 20.), p(30., 30.), p(20., 30.)];
        let v = f.validate(0.02).unwrap();
        assert!(!v.holes[0].circular);
        assert_eq!(v.holes[0].control, None);
    }
}
