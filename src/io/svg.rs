//! A small SVG writer for looking at what the mesher makes: meshes, loops, boxes, fields.
//! Coordinates are (u, v) with v up; the canvas flips them and scales to a fixed width so
//! pictures of faces in millimetres and in metres look alike.

use crate::mesh::{corners, Mesh};
use glam::DVec2;
use std::fmt::Write;

pub struct SvgCanvas {
    lo: DVec2,
    hi: DVec2,
    scale: f64,
    width: f64,
    height: f64,
    body: String,
}

/// Stroke and fill of one shape; `None` fill means unfilled.
#[derive(Debug, Clone, Copy)]
pub struct Style<'a> {
    pub stroke: &'a str,
    pub fill: Option<&'a str>,
    /// Stroke width in pixels of the output picture (independent of the face's units).
    pub width_px: f64,
    pub opacity: f64,
}

impl<'a> Style<'a> {
    pub const fn line(stroke: &'a str, width_px: f64) -> Style<'a> {
        Style {
            stroke,
            fill: None,
            width_px,
            opacity: 1.0,
        }
    }

    pub const fn filled(stroke: &'a str, fill: &'a str, width_px: f64) -> Style<'a> {
        Style {
            stroke,
            fill: Some(fill),
            width_px,
            opacity: 1.0,
        }
    }
}

impl SvgCanvas {
    /// A canvas showing the box [lo, hi] (plus a margin) at `width_px` pixels wide.
    pub fn new(lo: DVec2, hi: DVec2, width_px: f64) -> SvgCanvas {
        let ext = (hi - lo).max(DVec2::splat(1e-300));
        let margin = 0.03 * ext.x.max(ext.y);
        let lo = lo - DVec2::splat(margin);
        let hi = hi + DVec2::splat(margin);
        let ext = hi - lo;
        let scale = width_px / ext.x.max(1e-300);
        SvgCanvas {
            lo,
            hi,
            scale,
            width: width_px,
            height: (ext.y * scale).ceil().max(1.0),
            body: String::new(),
        }
    }

    /// A canvas fitted to a set of points.
    pub fn fitting(points: impl IntoIterator<Item = DVec2>, width_px: f64) -> SvgCanvas {
        let mut lo = DVec2::splat(f64::INFINITY);
        let mut hi = DVec2::splat(f64::NEG_INFINITY);
        for p in points {
            lo = lo.min(p);
            hi = hi.max(p);
        }
        if !lo.is_finite() {
            lo = DVec2::ZERO;
            hi = DVec2::ONE;
        }
        SvgCanvas::new(lo, hi, width_px)
    }

    fn map(&self, p: DVec2) -> (f64, f64) {
        (
            (p.x - self.lo.x) * self.scale,
            (self.hi.y - p.y) * self.scale,
        )
    }

    /// Size in face units of one output pixel, for shapes drawn at a fixed picture size.
    pub fn pixel(&self) -> f64 {
        1.0 / self.scale
    }

    fn style_attrs(&mut self, s: &Style) {
        let _ = write!(
            self.body,
            " stroke=\"{}\" stroke-width=\"{:.3}\" fill=\"{}\"",
            s.stroke,
            s.width_px,
            s.fill.unwrap_or("none")
        );
        if s.opacity < 1.0 {
            let _ = write!(self.body, " opacity=\"{:.3}\"", s.opacity);
        }
    }

    fn points_attr(&mut self, pts: &[DVec2]) {
        self.body.push_str(" points=\"");
        for p in pts {
            let (x, y) = self.map(*p);
            let _ = write!(self.body, "{x:.2},{y:.2} ");
        }
        self.body.push('"');
    }

    pub fn polygon(&mut self, pts: &[DVec2], s: Style) {
        self.body.push_str("<polygon");
        self.points_attr(pts);
        self.style_attrs(&s);
        self.body.push_str(" stroke-linejoin=\"round\"/>\n");
    }

    pub fn polyline(&mut self, pts: &[DVec2], s: Style) {
        self.body.push_str("<polyline");
        self.points_attr(pts);
        self.style_attrs(&s);
        self.body.push_str(" stroke-linejoin=\"round\"/>\n");
    }

    pub fn line(&mut self, a: DVec2, b: DVec2, s: Style) {
        self.polyline(&[a, b], s);
    }

    /// A dot of `radius_px` pixels.
    pub fn dot(&mut self, c: DVec2, radius_px: f64, s: Style) {
        let (x, y) = self.map(c);
        let _ = write!(
            self.body,
            "<circle cx=\"{x:.2}\" cy=\"{y:.2}\" r=\"{radius_px:.2}\""
        );
        self.style_attrs(&s);
        self.body.push_str("/>\n");
    }

    /// Text at a point of the face, `size_px` high.
    pub fn text(&mut self, at: DVec2, size_px: f64, colour: &str, text: &str) {
        let (x, y) = self.map(at);
        let escaped = text
            .replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;");
        let _ = writeln!(
            self.body,
            "<text x=\"{x:.2}\" y=\"{y:.2}\" font-size=\"{size_px:.1}\" font-family=\"sans-serif\" fill=\"{colour}\">{escaped}</text>"
        );
    }

    /// Text at a pixel position of the picture (legends, titles).
    pub fn caption(&mut self, x_px: f64, y_px: f64, size_px: f64, text: &str) {
        let escaped = text
            .replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;");
        let _ = writeln!(
            self.body,
            "<text x=\"{x_px:.1}\" y=\"{y_px:.1}\" font-size=\"{size_px:.1}\" font-family=\"sans-serif\" fill=\"#000\">{escaped}</text>"
        );
    }

    /// Every element of a mesh, filled by `fill(element index)`.
    pub fn mesh(&mut self, mesh: &Mesh, fill: impl Fn(usize) -> &'static str, edge_px: f64) {
        for (i, e) in mesh.elements.iter().enumerate() {
            let pts: Vec<DVec2> = corners(e).iter().map(|&k| mesh.nodes[k as usize]).collect();
            self.polygon(&pts, Style::filled("#333", fill(i), edge_px));
        }
    }

    pub fn finish(self) -> String {
        format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0}\" height=\"{:.0}\" viewBox=\"0 0 {:.0} {:.0}\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n{}</svg>\n",
            self.width, self.height, self.width, self.height, self.body
        )
    }
}

/// Colours of the picture, named for what they show.
pub mod colour {
    pub const QUAD: &str = "#dbe9f6";
    pub const TRIANGLE: &str = "#f6c85f";
    pub const FAILED: &str = "#e8505b";
    pub const INVERTED: &str = "#5b2a86";
    pub const BOX_ZONE: &str = "#9ecae1";
    pub const BOOLEAN_ZONE: &str = "#e5f5e0";
    pub const OUTER: &str = "#000000";
    pub const HOLE: &str = "#1f4e9c";
    pub const BOX: &str = "#2171b5";
    pub const FIELD: &str = "#c2185b";
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flips_v_and_writes_shapes() {
        let mut c = SvgCanvas::new(DVec2::ZERO, DVec2::new(10.0, 5.0), 200.0);
        c.polygon(
            &[DVec2::ZERO, DVec2::new(10.0, 0.0), DVec2::new(10.0, 5.0)],
            Style::filled("#000", colour::QUAD, 1.0),
        );
        c.text(DVec2::new(1.0, 1.0), 10.0, "#000", "a<b");
        let s = c.finish();
        assert!(s.starts_with("<svg"));
        assert!(s.contains("<polygon"));
        assert!(s.contains("a&lt;b"));
        // (0, 0) is at the bottom of the picture: its y is the largest.
        let h: f64 = s
            .split("height=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        assert!(h > 90.0 && h < 120.0, "{h}");
    }
}
