//! Element sizes measured in 3D where the surface map stretches.
//!
//! The mesher sizes elements in (u, v). Under a map whose first fundamental form
//! M = J^T J is not the identity (a cylinder parametrised by angle, a plane with u scaled)
//! an edge of length Eg in (u, v) is not Eg long in 3D, and a circle in 3D is an ellipse in
//! (u, v). The survey measures M over the face (exactly per triangle for the format's
//! piecewise-linear map, by central differences for a host callback) and takes the
//! area-weighted mean M̄. The correction is the affine change of parameters s = A (u, v)
//! with A = M̄^(1/2), the symmetric square root, so |A du| = |J du| wherever M = M̄: exact
//! for constant-stretch maps, with no rotation of the face. The whole face is meshed in s
//! (direction, circle fits, boxes, the residual mesher) and the mesh mapped back; loop nodes
//! take the caller's coordinates bit for bit, never a round trip through A.
//!
//! Where M varies over the face (a cone) one A cannot be right everywhere: the report says
//! how far the local metric departs from the corrected mean (the worst factor by which a
//! length in s differs from its 3D length), and warns above [`STRETCH_WARNING`].
//!
//! Why not one affine correction per region: two regions with different A would give the
//! nodes of their shared border two images, so the zones could not be stitched (or one
//! side's border would be bent, which the mesher cannot see). A sound local correction
//! has to be one continuous, injective change of parameters over the whole face, a
//! flattening (piecewise linear on a triangulation, every triangle kept counter-clockwise,
//! loop points mapped back through the same table as here), or a size field measured
//! with M(u, v) inside the mesher; both are open, the second belongs to `crate::mesh`.

use crate::error::{Error, Result};
use crate::face::{Face, SurfaceMap};
use crate::surface::SurfaceEval;
use glam::{DMat2, DVec2, DVec3};
use serde::Serialize;

/// A mean metric whose square root is within this of the identity (entry by entry) needs
/// no correction: the meshes of isometric maps stay exactly those of their (u, v) face.
pub const ISOMETRY_TOLERANCE: f64 = 1e-3;

/// A local stretch departing from the corrected mean by more than this factor is warned
/// about: element sizes there are that far off in 3D.
pub const STRETCH_WARNING: f64 = 1.1;

/// Grid cells per side of the face's box sampled for a callback's metric, finer grids
/// tried in turn until at least `MIN_SAMPLES` centres fall inside the face (a thin face
/// across its box can miss every centre of a coarse grid).
const SAMPLE_GRIDS: [usize; 4] = [32, 128, 512, 2048];
const MIN_SAMPLES: usize = 16;

/// A symmetric 2 x 2 metric [[e, f], [f, g]] (the first fundamental form).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Metric {
    e: f64,
    f: f64,
    g: f64,
}

impl Metric {
    fn of_jacobian(ju: DVec3, jv: DVec3) -> Metric {
        Metric {
            e: ju.dot(ju),
            f: ju.dot(jv),
            g: jv.dot(jv),
        }
    }

    fn scaled(self, w: f64) -> Metric {
        Metric {
            e: w * self.e,
            f: w * self.f,
            g: w * self.g,
        }
    }

    fn add(self, o: Metric) -> Metric {
        Metric {
            e: self.e + o.e,
            f: self.f + o.f,
            g: self.g + o.g,
        }
    }

    fn det(self) -> f64 {
        self.e * self.g - self.f * self.f
    }

    fn is_positive_definite(self) -> bool {
        let fin = self.e.is_finite() && self.f.is_finite() && self.g.is_finite();
        fin && self.e > 0.0 && self.det() > 0.0
    }

    /// Eigenvalues, least first.
    fn eigenvalues(self) -> (f64, f64) {
        let m = 0.5 * (self.e + self.g);
        let r = (0.25 * (self.e - self.g).powi(2) + self.f * self.f).sqrt();
        (m - r, m + r)
    }

    /// The symmetric positive-definite square root (Cayley-Hamilton for 2 x 2).
    fn sqrt(self) -> DMat2 {
        let s = self.det().sqrt();
        let t = (self.e + self.g + 2.0 * s).sqrt();
        DMat2::from_cols(
            DVec2::new(self.e + s, self.f) / t,
            DVec2::new(self.f, self.g + s) / t,
        )
    }

    /// B^T M B for a linear map B (the metric seen in coordinates mapped by B).
    fn pulled_back(self, b: DMat2) -> Metric {
        let m = DMat2::from_cols(DVec2::new(self.e, self.f), DVec2::new(self.f, self.g));
        let r = b.transpose() * m * b;
        Metric {
            e: r.x_axis.x,
            f: 0.5 * (r.y_axis.x + r.x_axis.y),
            g: r.y_axis.y,
        }
    }
}

/// What the survey of a face's surface map found (the mesh file's `surface_metric`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MetricReport {
    /// `triangles` (exact per triangle of the format's map) or `finite_differences` (a
    /// host callback sampled on a grid inside the face).
    pub method: &'static str,
    pub samples: usize,
    /// The area-weighted mean metric [e, f, g] = [[e, f], [f, g]] of (u, v).
    pub mean_metric: [f64; 3],
    /// Length factors of the mean metric (3D length per unit of (u, v)), least first.
    pub stretch: [f64; 2],
    /// The correction s = A (u, v), A by rows, when the mean metric is not the identity.
    /// Then hole radii, box sizes, angles, areas and the positions named in reasons are
    /// those of the corrected frame (3D lengths); reported positions are in (u, v).
    pub correction: Option<[[f64; 2]; 2]>,
    /// The worst factor by which a length of the corrected frame differs from its 3D
    /// length anywhere on the face (1 for a constant-stretch map).
    pub worst_ratio: f64,
    /// Where that is, in (u, v).
    pub worst_at: [f64; 2],
    pub warning: Option<String>,
}

impl MetricReport {
    /// The correction matrix A, when there is one.
    pub fn correction_matrix(&self) -> Option<DMat2> {
        self.correction
            .map(|[r0, r1]| DMat2::from_cols(DVec2::new(r0[0], r1[0]), DVec2::new(r0[1], r1[1])))
    }
}

/// Measures the metric of `map` over `face` (a face that validates: the callback is
/// sampled inside it) and decides the correction. A map that fails or answers non-finite
/// values at a sample, or whose mean metric is degenerate, is an `InvalidSurface` error.
pub fn survey(face: &Face, map: &dyn SurfaceEval) -> Result<MetricReport> {
    let (method, samples) = match map.triangulation() {
        Some(tri) => ("triangles", triangle_samples(tri)),
        None => ("finite_differences", callback_samples(face, map)?),
    };
    let weight: f64 = samples.iter().map(|s| s.1).sum();
    let mean = samples
        .iter()
        .fold(
            Metric {
                e: 0.0,
                f: 0.0,
                g: 0.0,
            },
            |acc, s| acc.add(s.2.scaled(s.1)),
        )
        .scaled(1.0 / weight);
    // NaN weights and metrics fail these tests too.
    if samples.is_empty()
        || weight.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)
        || !mean.is_positive_definite()
    {
        return Err(Error::InvalidSurface(format!(
            "the surface map's mean metric over the face is degenerate ({} samples, \
             [e, f, g] = [{}, {}, {}]): it has no tangent plane to size elements by",
            samples.len(),
            mean.e,
            mean.f,
            mean.g
        )));
    }
    let a = mean.sqrt();
    let isometric = (a - DMat2::IDENTITY)
        .to_cols_array()
        .iter()
        .all(|d| d.abs() <= ISOMETRY_TOLERANCE);
    let frame = if isometric { DMat2::IDENTITY } else { a };
    let inv = frame.inverse();
    // The local metric in the corrected frame: its eigenvalues are the squared factors by
    // which lengths there differ from 3D.
    let (mut worst, mut worst_at) = (1.0f64, samples[0].0);
    for &(at, _, m) in &samples {
        let (lo, hi) = m.pulled_back(inv).eigenvalues();
        let ratio = if lo > 0.0 {
            hi.sqrt().max(1.0 / lo.sqrt())
        } else {
            f64::INFINITY
        };
        if ratio > worst {
            (worst, worst_at) = (ratio, at);
        }
    }
    let (l0, l1) = mean.eigenvalues();
    let warning = (worst > STRETCH_WARNING).then(|| {
        format!(
            "the surface map's stretch varies over the face: the local metric departs from \
             the corrected mean by a factor up to {worst:.3} near ({}, {}), so element \
             sizes there are off by as much in 3D",
            worst_at.x, worst_at.y
        )
    });
    Ok(MetricReport {
        method,
        samples: samples.len(),
        mean_metric: [mean.e, mean.f, mean.g],
        stretch: [l0.max(0.0).sqrt(), l1.sqrt()],
        correction: (!isometric).then_some([[a.x_axis.x, a.y_axis.x], [a.x_axis.y, a.y_axis.y]]),
        worst_ratio: worst,
        worst_at: [worst_at.x, worst_at.y],
        warning,
    })
}

/// (where, weight, metric) per triangle of the map: the exact metric of its linear piece,
/// weighted by its (u, v) area. Triangles flat in (u, v) carry no area and are skipped.
fn triangle_samples(map: &SurfaceMap) -> Vec<(DVec2, f64, Metric)> {
    let mut out = Vec::with_capacity(map.triangles.len());
    for t in &map.triangles {
        let [a, b, c] = t.map(|k| map.uv[k as usize]);
        let [xa, xb, xc] = t.map(|k| map.xyz[k as usize]);
        let (p, q) = (b - a, c - a);
        let d = p.perp_dot(q);
        if d == 0.0 || !d.is_finite() {
            continue;
        }
        // J = [xb - xa, xc - xa] [p q]^-1.
        let (dp, dq) = (xb - xa, xc - xa);
        let ju = (dp * q.y - dq * p.y) / d;
        let jv = (dq * p.x - dp * q.x) / d;
        out.push((
            (a + b + c) / 3.0,
            0.5 * d.abs(),
            Metric::of_jacobian(ju, jv),
        ));
    }
    out
}

/// (where, weight, metric) at the centres of a grid over the face's box that lie inside
/// the face, by central differences (equal weights: the grid is uniform in (u, v)).
fn callback_samples(face: &Face, map: &dyn SurfaceEval) -> Result<Vec<(DVec2, f64, Metric)>> {
    let mut out = Vec::new();
    for n in SAMPLE_GRIDS {
        out = grid_samples(face, map, n)?;
        if out.len() >= MIN_SAMPLES {
            break;
        }
    }
    Ok(out)
}

fn grid_samples(face: &Face, map: &dyn SurfaceEval, n: usize) -> Result<Vec<(DVec2, f64, Metric)>> {
    let (lo, hi) = crate::geom::polygon::bounds(&face.outer);
    let ext = hi - lo;
    let h = 1e-6 * ext.x.max(ext.y);
    let cell = ext / n as f64;
    let loops: Vec<&[DVec2]> = std::iter::once(face.outer.as_slice())
        .chain(face.holes.iter().map(|h| h.as_slice()))
        .collect();
    let eval = |p: DVec2| -> Result<DVec3> {
        match map.map_point(p) {
            Ok(q) if q.is_finite() => Ok(q),
            Ok(q) => Err(Error::InvalidSurface(format!(
                "the map gives a non-finite point {q} at ({}, {}), where its metric is measured",
                p.x, p.y
            ))),
            Err(why) => Err(Error::InvalidSurface(format!(
                "the map {why} the point ({}, {}), where its metric is measured",
                p.x, p.y
            ))),
        }
    };
    let mut out = Vec::new();
    for j in 0..n {
        let y = lo.y + (j as f64 + 0.5) * cell.y;
        // The rows through the stencil's upper and lower points too: a sample must be
        // inside on all three, away from every crossing, so that no evaluation steps out
        // of the face (a host map may be defined on the face alone).
        let rows = [y - h, y, y + h].map(|r| crossings(&loops, r));
        for i in 0..n {
            let x = lo.x + (i as f64 + 0.5) * cell.x;
            let inside = rows.iter().all(|cuts| {
                let left = cuts.partition_point(|&c| c < x);
                left % 2 == 1 && cuts.iter().all(|&c| (c - x).abs() > 2.0 * h)
            });
            if !inside {
                continue;
            }
            let p = DVec2::new(x, y);
            let ju = (eval(p + DVec2::X * h)? - eval(p - DVec2::X * h)?) / (2.0 * h);
            let jv = (eval(p + DVec2::Y * h)? - eval(p - DVec2::Y * h)?) / (2.0 * h);
            out.push((p, 1.0, Metric::of_jacobian(ju, jv)));
        }
    }
    Ok(out)
}

/// Sorted u of every crossing of the line v = y with the loops' edges (half-open in v, so a
/// vertex on the line counts once).
fn crossings(loops: &[&[DVec2]], y: f64) -> Vec<f64> {
    let mut out = Vec::new();
    for lp in loops {
        for k in 0..lp.len() {
            let (a, b) = (lp[k], lp[(k + 1) % lp.len()]);
            if (a.y <= y) != (b.y <= y) {
                out.push(a.x + (y - a.y) / (b.y - a.y) * (b.x - a.x));
            }
        }
    }
    out.sort_by(f64::total_cmp);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Formula(fn(DVec2) -> DVec3);

    impl SurfaceEval for Formula {
        fn eval(&self, uv: DVec2) -> Option<DVec3> {
            Some((self.0)(uv))
        }
    }

    fn square_face() -> Face {
        Face {
            name: "s".into(),
            element_size: 1.0,
            outer: vec![
                DVec2::ZERO,
                DVec2::new(2.0, 0.0),
                DVec2::new(2.0, 2.0),
                DVec2::new(0.0, 2.0),
            ],
            ..Face::default()
        }
    }

    #[test]
    fn the_square_root_of_a_metric_squares_back() {
        let m = Metric {
            e: 6.25,
            f: 1.5,
            g: 2.0,
        };
        let a = m.sqrt();
        let b = a.transpose() * a;
        assert!((b.x_axis.x - m.e).abs() < 1e-12 && (b.y_axis.y - m.g).abs() < 1e-12);
        assert!((b.x_axis.y - m.f).abs() < 1e-12 && (a.x_axis.y - a.y_axis.x).abs() < 1e-15);
    }

    #[test]
    fn a_sheared_plane_is_corrected_exactly_by_both_methods() {
        // x = 2u + v, y = v, z = u: constant metric [[5, 2], [2, 2]].
        let f = |p: DVec2| DVec3::new(2.0 * p.x + p.y, p.y, p.x);
        let face = square_face();
        let r = survey(&face, &Formula(f)).unwrap();
        assert_eq!(r.method, "finite_differences");
        assert!(r.samples > 500, "{}", r.samples);
        let want = [5.0, 2.0, 2.0];
        for (got, want) in r.mean_metric.iter().zip(want) {
            assert!((got - want).abs() < 1e-6, "{:?}", r.mean_metric);
        }
        assert!((r.worst_ratio - 1.0).abs() < 1e-6 && r.warning.is_none());
        // Corrected lengths are 3D lengths.
        let a = r.correction_matrix().unwrap();
        let d = DVec2::new(0.3, -0.7);
        assert!(((a * d).length() - (f(d) - f(DVec2::ZERO)).length()).abs() < 1e-6);

        let uv = vec![DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y];
        let map = SurfaceMap {
            xyz: uv.iter().map(|&p| f(p)).collect(),
            uv,
            triangles: vec![[0, 1, 2], [0, 2, 3]],
        };
        let t = crate::surface::TriangulatedSurface::new(&map);
        let r2 = survey(&face, &t).unwrap();
        assert_eq!((r2.method, r2.samples), ("triangles", 2));
        for (got, want) in r2.mean_metric.iter().zip(want) {
            assert!((got - want).abs() < 1e-12);
        }
    }

    #[test]
    fn an_isometric_map_needs_no_correction() {
        // The unit cylinder by arc length: isometric.
        let f = |p: DVec2| DVec3::new(p.x.cos(), p.x.sin(), p.y);
        let r = survey(&square_face(), &Formula(f)).unwrap();
        assert!(r.correction.is_none(), "{:?}", r.correction);
        assert!((r.worst_ratio - 1.0).abs() < 1e-6);
    }

    #[test]
    fn a_thin_face_across_its_box_is_still_sampled() {
        // A strip 0.3 wide along the diagonal of a 100 x 100 box, off the grid's centres.
        let face = Face {
            outer: vec![
                DVec2::new(0.0, 0.11),
                DVec2::new(100.0, 100.11),
                DVec2::new(100.0, 100.41),
                DVec2::new(0.0, 0.41),
            ],
            ..square_face()
        };
        let r = survey(&face, &Formula(|p| DVec3::new(3.0 * p.x, p.y, 0.0))).unwrap();
        assert!(r.samples >= MIN_SAMPLES, "{}", r.samples);
        assert!((r.mean_metric[0] - 9.0).abs() < 1e-6 && r.mean_metric[1].abs() < 1e-6);
    }

    #[test]
    fn a_map_defined_on_the_face_alone_is_never_sampled_outside_it() {
        // An L whose inner edge runs 1e-7 above a row of grid centres (h = 2e-6).
        let y0 = 8.5 / 16.0 + 1e-7;
        let outer: Vec<DVec2> = [
            (0.0, 0.0),
            (2.0, 0.0),
            (2.0, y0),
            (1.0, y0),
            (1.0, 2.0),
            (0.0, 2.0),
        ]
        .iter()
        .map(|&(x, y)| DVec2::new(x, y))
        .collect();
        struct OnFace(Vec<DVec2>);
        impl SurfaceEval for OnFace {
            fn eval(&self, p: DVec2) -> Option<DVec3> {
                let out = crate::geom::polygon::contains(&self.0, p)
                    == crate::geom::polygon::Containment::Outside;
                (!out).then_some(DVec3::new(2.0 * p.x, p.y, 0.0))
            }
        }
        let face = Face {
            outer: outer.clone(),
            ..square_face()
        };
        let r = survey(&face, &OnFace(outer)).unwrap();
        assert!((r.mean_metric[0] - 4.0).abs() < 1e-6, "{:?}", r.mean_metric);
    }

    #[test]
    fn failing_and_degenerate_maps_are_errors() {
        struct Fails;
        impl SurfaceEval for Fails {
            fn eval(&self, uv: DVec2) -> Option<DVec3> {
                (uv.x < 1.0).then_some(DVec3::new(uv.x, uv.y, 0.0))
            }
        }
        let e = survey(&square_face(), &Fails).unwrap_err().to_string();
        assert!(e.contains("does not cover the point"), "{e}");
        let nan = survey(&square_face(), &Formula(|_| DVec3::NAN)).unwrap_err();
        assert!(nan.to_string().contains("non-finite"), "{nan}");
        let flat = survey(&square_face(), &Formula(|p| DVec3::new(p.x, p.x, 0.0))).unwrap_err();
        assert!(flat.to_string().contains("degenerate"), "{flat}");
    }
}
