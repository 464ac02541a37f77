//! The bad-input catalogue (issue 8): every kind of face, file and call an integrator can
//! get wrong, each with the status it must end in and a piece of the message that must name
//! the problem. Each face case runs through the Rust API and, where a face file can carry
//! it, through `boximprint mesh`; each file case through the face reader and the command
//! line. Nothing may panic or hang: the command line runs under a deadline.
//!
//! The table of statuses is also docs/limits.md's table: the test fails when the two
//! drift apart, and `BXI_BLESS=1 cargo test --test bad_input` rewrites the document's table.

use boximprint::face::{SurfaceMap, MAX_HOLES, MAX_LOOP_POINTS};
use boximprint::ffi::status::bxi_status;
use boximprint::imprint::HoleStatus;
use boximprint::io::face_json::{face_to_json, parse_face};
use boximprint::mesh::check::check_mesh_with;
use boximprint::surface::SurfaceEval;
use boximprint::{mesh_face, Error, Face, Options, WasherControl};
use glam::{DVec2, DVec3};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// What a case must end in.
#[derive(Clone, Copy, Debug)]
enum Expect {
    /// An error with this status whose message contains the needle.
    Fails(bxi_status, &'static str),
    /// A valid mesh (checked by the invariant checker) whose every hole has this status.
    Meshes(HoleStatus),
}

enum Input {
    Face(Face),
    /// A face whose surface is a host callback, not the face's own map.
    FaceOn(Face, Box<dyn SurfaceEval>),
    /// A face with options changed from the defaults.
    FaceWith(Face, Options),
    /// The text of a face file.
    File(Vec<u8>),
}

struct Case {
    name: &'static str,
    input: Input,
    expect: Expect,
}

fn pts(v: &[(f64, f64)]) -> Vec<DVec2> {
    v.iter().map(|&(u, w)| DVec2::new(u, w)).collect()
}

/// A w x h rectangle with `per_side` points on each side, counter-clockwise from (x0, y0).
fn rect(x0: f64, y0: f64, w: f64, h: f64, per_side: usize) -> Vec<DVec2> {
    let mut out = Vec::new();
    let n = per_side as f64;
    for i in 0..per_side {
        out.push(DVec2::new(x0 + w * i as f64 / n, y0));
    }
    for i in 0..per_side {
        out.push(DVec2::new(x0 + w, y0 + h * i as f64 / n));
    }
    for i in 0..per_side {
        out.push(DVec2::new(x0 + w - w * i as f64 / n, y0 + h));
    }
    for i in 0..per_side {
        out.push(DVec2::new(x0, y0 + h - h * i as f64 / n));
    }
    out
}

fn circle(c: DVec2, r: f64, n: usize) -> Vec<DVec2> {
    (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            c + r * DVec2::new(a.cos(), a.sin())
        })
        .collect()
}

/// The good face every case spoils one thing of: a 100 x 50 plate meshed at 5 with one
/// bolt hole and the washer control that covers it.
fn plate() -> Face {
    let mut f = Face::new(5.0);
    f.name = "plate".into();
    f.outer = rect(0.0, 0.0, 100.0, 50.0, 10);
    f.holes = vec![circle(DVec2::new(50.0, 25.0), 4.0, 12)];
    f.washer_controls = vec![control()];
    f
}

fn control() -> WasherControl {
    WasherControl {
        radius_min: 2.0,
        radius_max: 6.0,
        elements: 8,
        layers: 1,
        thickness: 2.5,
    }
}

fn with(change: impl FnOnce(&mut Face)) -> Input {
    let mut f = plate();
    change(&mut f);
    Input::Face(f)
}

fn file(text: &str) -> Input {
    Input::File(text.as_bytes().to_vec())
}

/// A host surface callback that refuses every point.
struct Uncovered;
impl SurfaceEval for Uncovered {
    fn eval(&self, _: DVec2) -> Option<DVec3> {
        None
    }
}

/// A host surface callback that answers NaN.
struct NanSurface;
impl SurfaceEval for NanSurface {
    fn eval(&self, p: DVec2) -> Option<DVec3> {
        Some(DVec3::new(p.x, p.y, f64::NAN))
    }
}

fn square_map() -> SurfaceMap {
    SurfaceMap {
        uv: pts(&[(-1.0, -1.0), (101.0, -1.0), (101.0, 51.0), (-1.0, 51.0)]),
        xyz: vec![
            DVec3::new(-1.0, -1.0, 0.0),
            DVec3::new(101.0, -1.0, 0.0),
            DVec3::new(101.0, 51.0, 0.0),
            DVec3::new(-1.0, 51.0, 0.0),
        ],
        triangles: vec![[0, 1, 2], [0, 2, 3]],
    }
}

const HEAD: &str = r#"{"format": "boximprint-face/1", "element_size": 5, "outer": [[0,0],[100,0],[100,50],[0,50]]"#;

fn cases() -> Vec<Case> {
    use bxi_status as S;
    use Expect::*;
    let nan = f64::NAN;
    let inf = f64::INFINITY;
    let c = |name, input, expect| Case {
        name,
        input,
        expect,
    };
    vec![
        // ---- the face as a whole ---------------------------------------------------------
        c("element size 0", with(|f| f.element_size = 0.0), Fails(S::InvalidElementSize, "element size must be finite and > 0, got 0")),
        c("element size negative", with(|f| f.element_size = -5.0), Fails(S::InvalidElementSize, "got -5")),
        c("element size NaN", with(|f| f.element_size = nan), Fails(S::InvalidElementSize, "got NaN")),
        c("element size infinite", with(|f| f.element_size = inf), Fails(S::InvalidElementSize, "got inf")),
        c("element size 1e-9 on a 100 plate (1e22 elements)", with(|f| f.element_size = 1e-9), Fails(S::MeshingFailed, "elements")),
        c("element size 1e300 on a 100 plate", with(|f| f.element_size = 1e300), Fails(S::MeshingFailed, "triangulation refused a point")),
        c("no outer loop", with(|f| f.outer.clear()), Fails(S::MissingOuterLoop, "no outer loop")),
        c("crash direction zero", with(|f| f.crash_direction = Some(DVec2::ZERO)), Fails(S::InvalidCrashDirection, "(0, 0)")),
        c("crash direction NaN", with(|f| f.crash_direction = Some(DVec2::new(nan, 1.0))), Fails(S::InvalidCrashDirection, "NaN")),
        c("crash direction infinite", with(|f| f.crash_direction = Some(DVec2::new(1.0, inf))), Fails(S::InvalidCrashDirection, "inf")),
        // ---- washer controls -------------------------------------------------------------
        c("control radius_min > radius_max", with(|f| f.washer_controls[0].radius_min = 7.0), Fails(S::InvalidWasherControl, "washer control 0: radius_min 7 is greater than radius_max 6")),
        c("control radius negative", with(|f| f.washer_controls[0].radius_min = -1.0), Fails(S::InvalidWasherControl, "must be finite and >= 0")),
        c("control radius NaN", with(|f| f.washer_controls[0].radius_max = nan), Fails(S::InvalidWasherControl, "NaN")),
        c("control radius infinite", with(|f| f.washer_controls[0].radius_max = inf), Fails(S::InvalidWasherControl, "inf")),
        c("control 2 elements", with(|f| f.washer_controls[0].elements = 2), Fails(S::InvalidWasherControl, "elements is 2")),
        c("control 0 layers", with(|f| f.washer_controls[0].layers = 0), Fails(S::InvalidWasherControl, "layers is 0")),
        c("control thickness 0", with(|f| f.washer_controls[0].thickness = 0.0), Fails(S::InvalidWasherControl, "thickness must be finite and > 0, got 0")),
        c("control thickness NaN", with(|f| f.washer_controls[0].thickness = nan), Fails(S::InvalidWasherControl, "got NaN")),
        c("second control bad", with(|f| f.washer_controls.push(WasherControl { layers: 0, ..control() })), Fails(S::InvalidWasherControl, "washer control 1")),
        c("control covering no hole", with(|f| f.washer_controls[0] = WasherControl { radius_min: 10.0, radius_max: 20.0, ..control() }), Meshes(HoleStatus::NotWasher)),
        c("control on a face without holes", with(|f| f.holes.clear()), Meshes(HoleStatus::NotWasher)),
        // ---- loop sizes ------------------------------------------------------------------
        c("outer loop of 2 points", with(|f| f.outer.truncate(2)), Fails(S::TooFewPoints, "outer loop has 2 points; a loop needs at least 3")),
        c("hole of 2 points", with(|f| f.holes[0].truncate(2)), Fails(S::TooFewPoints, "hole 0 has 2 points")),
        c("hole of 0 points", with(|f| f.holes[0].clear()), Fails(S::TooFewPoints, "hole 0 has 0 points")),
        c("outer loop past the point limit", with(|f| f.outer = vec![DVec2::ZERO; MAX_LOOP_POINTS + 1]), Fails(S::TooManyPoints, "more than the limit of 16777216")),
        c("hole past the point limit", with(|f| f.holes[0] = vec![DVec2::ZERO; MAX_LOOP_POINTS + 1]), Fails(S::TooManyPoints, "hole 0 has 16777217 points")),
        c("holes past the hole limit", with(|f| f.holes = vec![Vec::new(); MAX_HOLES + 1]), Fails(S::TooManyHoles, "too many holes: 1048577, the limit is 1048576")),
        // ---- coordinates -----------------------------------------------------------------
        c("NaN u on the outer loop", with(|f| f.outer[3].x = nan), Fails(S::NonFiniteCoordinate, "outer loop point 3 has a non-finite coordinate (NaN")),
        c("NaN v on a hole", with(|f| f.holes[0][5].y = nan), Fails(S::NonFiniteCoordinate, "hole 0 point 5")),
        c("+inf on the outer loop", with(|f| f.outer[0].y = inf), Fails(S::NonFiniteCoordinate, "inf)")),
        c("-inf on a hole", with(|f| f.holes[0][0].x = -inf), Fails(S::NonFiniteCoordinate, "(-inf")),
        c("coordinates near 1e300", with(|f| scale(f, 1e300)), Fails(S::CoordinateOutOfRange, "outer loop point 1 has a coordinate beyond +-1e100")),
        c("coordinates near 1e-300", with(|f| scale(f, 1e-300)), Fails(S::ZeroAreaLoop, "too close together")),
        c("plate at 1e5 from the origin", with(|f| shift(f, 1e5)), Meshes(HoleStatus::Imprinted)),
        // Meshed relative to a local origin (src/local_origin.rs): at 1e12 a double has only
        // 1.2e-4 of precision, too little to place washer rings in place.
        c("plate at 1e12 from the origin", with(|f| shift(f, 1e12)), Meshes(HoleStatus::Imprinted)),
        // At 1e15 the host's points are 0.125 apart at best; the hole still fits its circle.
        c("plate at 1e15 from the origin", with(|f| shift(f, 1e15)), Meshes(HoleStatus::Imprinted)),
        // At 1e16 (2 apart) the host's own points of the hole fall onto each other.
        c("plate at 1e16 from the origin", with(|f| shift(f, 1e16)), Fails(S::RepeatedPoint, "hole 0 point 0 repeats the point before it")),
        // ---- loop shapes -----------------------------------------------------------------
        c("repeated point", with(|f| { let p = f.outer[4]; f.outer.insert(4, p) }), Fails(S::RepeatedPoint, "outer loop point 5 repeats the point before it")),
        c("closing point repeated", with(|f| { let p = f.outer[0]; f.outer.push(p) }), Fails(S::RepeatedPoint, "outer loop point 0 repeats")),
        c("collinear outer loop", with(|f| f.outer = pts(&[(0.0, 0.0), (1.0, 1.0), (2.0, 2.0)])), Fails(S::ZeroAreaLoop, "outer loop encloses zero area")),
        c("bow-tie outer loop", with(|f| f.outer = pts(&[(0.0, 0.0), (100.0, 50.0), (100.0, 0.0), (0.0, 60.0)])), Fails(S::SelfIntersectingLoop, "outer loop intersects itself")),
        c("self-intersecting hole", with(|f| f.holes[0] = pts(&[(40.0, 20.0), (60.0, 30.0), (60.0, 20.0), (40.0, 32.0)])), Fails(S::SelfIntersectingLoop, "hole 0 intersects itself")),
        c("clockwise outer loop", with(|f| f.outer.reverse()), Fails(S::ClockwiseOuterLoop, "outer loop is clockwise")),
        c("hole outside the outer loop", with(|f| f.holes[0] = circle(DVec2::new(200.0, 25.0), 4.0, 12)), Fails(S::HoleOutside, "hole 0 (point 0 at (204, 25)) lies outside")),
        c("hole inside a hole", with(|f| f.holes.push(circle(DVec2::new(50.0, 25.0), 2.0, 12))), Fails(S::HoleInsideHole, "hole 1 lies inside hole 0")),
        c("hole crossing the outer loop", with(|f| f.holes[0] = circle(DVec2::new(99.0, 25.0), 4.0, 12)), Fails(S::LoopsIntersect, "meets hole 0")),
        c("hole touching the outer loop at one point", with(|f| f.holes[0] = pts(&[(50.0, 0.0), (55.0, 10.0), (45.0, 10.0)])), Fails(S::LoopsIntersect, "outer loop segment 4 meets hole 0 segment 0 near (50, 0)")),
        c("hole equal to the outer loop", with(|f| f.holes[0] = f.outer.clone()), Fails(S::LoopsIntersect, "meets hole 0")),
        c("two holes crossing", with(|f| f.holes.push(circle(DVec2::new(54.0, 25.0), 4.0, 12))), Fails(S::LoopsIntersect, "hole 0 segment")),
        c("two holes sharing a point", with(|f| f.holes.push(pts(&[(54.0, 25.0), (60.0, 20.0), (60.0, 30.0)]))), Fails(S::LoopsIntersect, "meets hole 1")),
        // ---- surfaces --------------------------------------------------------------------
        c("surface map with more uv than xyz", with(|f| { let mut m = square_map(); m.xyz.pop(); f.surface = Some(m) }), Fails(S::InvalidSurface, "4 uv points but 3 xyz points")),
        c("surface map triangle past the points", with(|f| { let mut m = square_map(); m.triangles[1][2] = 9; f.surface = Some(m) }), Fails(S::InvalidSurface, "triangle 1 refers to point 9")),
        c("surface map without triangles", with(|f| { let mut m = square_map(); m.triangles.clear(); f.surface = Some(m) }), Fails(S::InvalidSurface, "no triangles")),
        c("surface map not covering the face", with(|f| { let mut m = square_map(); m.uv[2] = DVec2::new(60.0, 51.0); f.surface = Some(m) }), Fails(S::InvalidSurface, "does not cover node")),
        c("surface callback refusing every point", Input::FaceOn(plate(), Box::new(Uncovered)), Fails(S::InvalidSurface, "the map does not cover the point")),
        c("surface callback answering NaN", Input::FaceOn(plate(), Box::new(NanSurface)), Fails(S::InvalidSurface, "non-finite point")),
        // ---- options ---------------------------------------------------------------------
        c("unknown washer template", Input::FaceWith(plate(), Options { washer_template: Some("TM_nonsense".into()), ..Options::default() }), Fails(S::InvalidTemplate, "TM_nonsense")),
        c("area factor NaN", Input::FaceWith(plate(), Options { area_factor: nan, ..Options::default() }), Fails(S::InvalidOption, "area_factor")),
        // ---- files -----------------------------------------------------------------------
        c("file: empty", file(""), Fails(S::Parse, "EOF")),
        c("file: truncated", file(&HEAD[..HEAD.len() - 9]), Fails(S::Parse, "EOF")),
        c("file: not JSON", file("outer = [[0, 0]]"), Fails(S::Parse, "expected value")),
        c("file: invalid UTF-8", Input::File(b"{\"format\": \"\xff\xfe\"}".to_vec()), Fails(S::Parse, "UTF-8")),
        c("file: wrong format name", file(&HEAD.replace("face/1", "face/9").replace("]]", "]]}")), Fails(S::Parse, "field `format`")),
        c("file: element size a string", file(r#"{"format": "boximprint-face/1", "element_size": "5", "outer": []}"#), Fails(S::Parse, "field `element_size`: invalid type: string")),
        c("file: outer loop a number", file(r#"{"format": "boximprint-face/1", "element_size": 5, "outer": 7}"#), Fails(S::Parse, "field `outer`: invalid type: integer")),
        c("file: point of 3 numbers", file(r#"{"format": "boximprint-face/1", "element_size": 5, "outer": [[0,0,0]]}"#), Fails(S::Parse, "field `outer[0]`")),
        c("file: missing element size", file(r#"{"format": "boximprint-face/1", "outer": []}"#), Fails(S::Parse, "missing field `element_size`")),
        c("file: number 1e400", file(r#"{"format": "boximprint-face/1", "element_size": 1e400, "outer": []}"#), Fails(S::Parse, "number out of range")),
        c("file: NaN literal", file(r#"{"format": "boximprint-face/1", "element_size": NaN, "outer": []}"#), Fails(S::Parse, "expected value")),
        c("file: negative element count", file(&format!(r#"{HEAD}, "washer_controls": [{{"radius_min": 1, "radius_max": 2, "elements": -8, "layers": 1, "thickness": 1}}]}}"#)), Fails(S::Parse, "field `washer_controls[0].elements`")),
        c("file: element count past u32", file(&format!(r#"{HEAD}, "washer_controls": [{{"radius_min": 1, "radius_max": 2, "elements": 5000000000, "layers": 1, "thickness": 1}}]}}"#)), Fails(S::Parse, "field `washer_controls[0].elements`")),
        c("file: deep nesting in a loop", Input::File(format!(r#"{{"format": "boximprint-face/1", "element_size": 5, "outer": {}{}}}"#, "[".repeat(100_000), "]".repeat(100_000)).into_bytes()), Fails(S::Parse, "field `outer[0][0]`: invalid type: sequence")),
        // Unknown fields are skipped without recursion: the face is then judged on its own.
        c("file: deep nesting in an unknown field", Input::File(format!(r#"{{"format": "boximprint-face/1", "element_size": 5, "outer": [], "extra": {}{}}}"#, "[".repeat(100_000), "]".repeat(100_000)).into_bytes()), Fails(S::MissingOuterLoop, "no outer loop")),
        c("file: top level an array", file("[1, 2, 3]"), Fails(S::Parse, "field `[0]`: invalid type: integer")),
        c("file: huge digit string", Input::File(format!(r#"{{"format": "boximprint-face/1", "element_size": 1{}, "outer": []}}"#, "0".repeat(1_000_000)).into_bytes()), Fails(S::Parse, "number out of range")),
        c("file: valid JSON, clockwise face", file(r#"{"format": "boximprint-face/1", "element_size": 5, "outer": [[0,0],[0,50],[100,50],[100,0]]}"#), Fails(S::ClockwiseOuterLoop, "clockwise")),
    ]
}

/// A loop of 10 million points is within the point limit: validation must accept it in
/// bounded time (near-linear since the sweep: ~19 s in a debug build, ~2.3 s in release).
/// Meshing it is not part of the suite.
#[test]
fn a_loop_of_ten_million_points_validates() {
    let mut f = plate();
    f.outer = rect(0.0, 0.0, 100.0, 50.0, 2_500_000);
    assert_eq!(f.outer.len(), 10_000_000);
    let t = Instant::now();
    f.validate(Options::default().circle_tolerance).unwrap();
    eprintln!("10 million point loop validated in {:?}", t.elapsed());
}

/// Far from the origin a face meshes as it does at the origin, up to the translation: the
/// same elements on the same nodes, every node within a few units in the last place of the
/// offset (the host's coordinates are rounded there) of the node at the origin moved there.
#[test]
fn far_offsets_mesh_like_the_origin_up_to_translation() {
    let options = Options::default();
    let at_origin = mesh_face(&plate(), &options).expect("the plate meshes");
    for d in [1e6, 1e9, 1e12] {
        let mut f = plate();
        shift(&mut f, d);
        let fm = mesh_face(&f, &options).unwrap_or_else(|e| panic!("offset {d}: {e}"));
        check_mesh_with(&f, &fm.mesh, &fm.imprint.hole_boundaries)
            .unwrap_or_else(|e| panic!("offset {d}: {e}"));
        // The same elements on the same nodes; the mesher may list them in another order,
        // and start an element at another of its corners.
        let sorted = |m: &boximprint::Mesh| {
            let mut all: Vec<[u32; 4]> = m
                .elements
                .iter()
                .map(|e| {
                    let n = if e[3] == u32::MAX { 3 } else { 4 };
                    let first = (0..n).min_by_key(|&k| e[k]).unwrap();
                    let mut c = *e;
                    c[..n].rotate_left(first);
                    c
                })
                .collect();
            all.sort_unstable();
            all
        };
        assert_eq!(sorted(&fm.mesh), sorted(&at_origin.mesh), "offset {d}");
        assert_eq!(fm.mesh.nodes.len(), at_origin.mesh.nodes.len());
        let dev = fm
            .mesh
            .nodes
            .iter()
            .zip(&at_origin.mesh.nodes)
            .map(|(p, q)| (*p - DVec2::splat(d) - *q).abs().max_element())
            .fold(0.0, f64::max);
        // Two units in the last place of the offset (d * 2^-52 is one, within a factor 2):
        // the host's own points already move by up to half of one.
        let tolerance = 2.0 * d * f64::EPSILON;
        eprintln!(
            "offset {d:e}: nodes within {dev:.3e} of the origin's (tolerance {tolerance:.3e})"
        );
        assert!(dev <= tolerance, "offset {d}: {dev} > {tolerance}");
        for (k, &n) in fm.mesh.outer_nodes.iter().enumerate() {
            assert_eq!(
                fm.mesh.nodes[n as usize].to_array().map(f64::to_bits),
                f.outer[k].to_array().map(f64::to_bits)
            );
        }
        assert!(fm.holes.iter().all(|h| h.status == HoleStatus::Imprinted));
        let c = fm.holes[0].center.unwrap();
        assert!((c[0] - d - 50.0).abs() <= tolerance && (c[1] - d - 25.0).abs() <= tolerance);
    }
}

fn scale(f: &mut Face, s: f64) {
    for p in f.outer.iter_mut().chain(f.holes.iter_mut().flatten()) {
        *p *= s;
    }
    f.element_size *= s;
    for c in &mut f.washer_controls {
        c.radius_min *= s;
        c.radius_max *= s;
        c.thickness *= s;
    }
}

fn shift(f: &mut Face, d: f64) {
    for p in f.outer.iter_mut().chain(f.holes.iter_mut().flatten()) {
        *p += DVec2::splat(d);
    }
}

/// The outcome of a case through the Rust API: Ok(hole statuses) or the error.
fn through_api(input: &Input) -> Result<Vec<HoleStatus>, Error> {
    let run = |face: &Face, options: &Options, surface: Option<&dyn SurfaceEval>| {
        let fm = match surface {
            Some(s) => boximprint::pipeline::mesh_face_on(face, options, Some(s))?,
            None => mesh_face(face, options)?,
        };
        if let Err(d) = check_mesh_with(face, &fm.mesh, &fm.imprint.hole_boundaries) {
            panic!("a mesh that fails the invariant checker came back: {d}");
        }
        // Host outer nodes come back bit for bit, in input order.
        let outer: Vec<DVec2> = fm
            .mesh
            .outer_nodes
            .iter()
            .map(|&k| fm.mesh.nodes[k as usize])
            .collect();
        assert!(
            outer.len() == face.outer.len()
                && outer
                    .iter()
                    .zip(&face.outer)
                    .all(|(a, b)| a.to_array().map(f64::to_bits) == b.to_array().map(f64::to_bits)),
            "host outer nodes were not preserved"
        );
        Ok(fm.holes.iter().map(|h| h.status).collect())
    };
    match input {
        Input::Face(f) => run(f, &Options::default(), None),
        Input::FaceOn(f, s) => run(f, &Options::default(), Some(s.as_ref())),
        Input::FaceWith(f, o) => run(f, o, None),
        Input::File(bytes) => {
            let text = std::str::from_utf8(bytes)
                .map_err(|e| Error::Parse(format!("the file is not UTF-8: {e}")))?;
            let face = parse_face(text)?;
            run(&face, &Options::default(), None)
        }
    }
}

fn check_outcome(
    name: &str,
    expect: Expect,
    got: &Result<Vec<HoleStatus>, Error>,
) -> Option<String> {
    match (expect, got) {
        (Expect::Fails(status, needle), Err(e)) => {
            let msg = e.to_string();
            if bxi_status::of(e) != status || !msg.contains(needle) {
                return Some(format!(
                    "{name}: expected {status:?} with \"{needle}\", got {:?}: {msg}",
                    bxi_status::of(e)
                ));
            }
        }
        (Expect::Meshes(status), Ok(holes)) => {
            if !holes.iter().all(|h| *h == status) {
                return Some(format!(
                    "{name}: hole statuses {holes:?}, expected {status:?}"
                ));
            }
        }
        (e, g) => return Some(format!("{name}: expected {e:?}, got {g:?}")),
    }
    None
}

#[test]
fn every_case_ends_in_its_documented_status_through_the_api() {
    let cases = cases();
    assert!(
        cases.len() >= 40,
        "the catalogue has only {} cases",
        cases.len()
    );
    let mut wrong = Vec::new();
    for case in &cases {
        let t = Instant::now();
        // Printed so a hang names its case (shown by --nocapture or on failure).
        eprintln!("case: {}", case.name);
        let got = through_api(&case.input);
        wrong.extend(check_outcome(case.name, case.expect, &got));
        // A bad face is refused at once; only a face that meshes may take its time.
        if t.elapsed() > Duration::from_secs(20) {
            wrong.push(format!("{}: took {:?}", case.name, t.elapsed()));
        }
    }
    assert!(
        wrong.is_empty(),
        "{} case(s) wrong:\n{}",
        wrong.len(),
        wrong.join("\n")
    );
}

fn bin() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_boximprint"))
}

fn scratch() -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("bad_input");
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs the command line with a deadline: a hang is a failure, not a stuck suite.
fn run_cli(args: &[&Path], deadline: Duration) -> (Option<i32>, String) {
    let mut child = Command::new(bin())
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let t = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let mut err = String::new();
            use std::io::Read;
            child
                .stderr
                .take()
                .unwrap()
                .read_to_string(&mut err)
                .unwrap();
            return (status.code(), err);
        }
        if t.elapsed() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            return (None, "timed out".into());
        }
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// The file a case becomes for the command line: None when a face file cannot carry it
/// (non-finite numbers, host callbacks, options the command line does not take, loops of
/// millions of points).
fn as_file(case: &Case) -> Option<Vec<u8>> {
    match &case.input {
        Input::File(b) => Some(b.clone()),
        Input::Face(f) if f.outer.len() + f.holes.iter().map(Vec::len).sum::<usize>() < 100_000 => {
            face_to_json(f).ok().map(String::into_bytes)
        }
        _ => None,
    }
}

#[test]
fn every_case_a_file_can_carry_ends_the_same_through_the_command_line() {
    let dir = scratch();
    let mut ran = 0;
    for (k, case) in cases().iter().enumerate() {
        let Some(bytes) = as_file(case) else { continue };
        let face = dir.join(format!("case{k}.json"));
        std::fs::write(&face, &bytes).unwrap();
        let out = dir.join(format!("case{k}.mesh.json"));
        let (code, err) = run_cli(
            &[Path::new("mesh"), &face, Path::new("-o"), &out],
            Duration::from_secs(60),
        );
        assert!(!err.contains("panicked"), "{}: {err}", case.name);
        match case.expect {
            Expect::Fails(status, needle) => {
                let want = if (200..300).contains(&(status as u32)) {
                    1
                } else {
                    2
                };
                assert_eq!(code, Some(want), "{}: {err}", case.name);
                assert_eq!(err.lines().count(), 1, "{}: {err}", case.name);
                assert!(
                    err.contains(needle),
                    "{}: \"{err}\" lacks \"{needle}\"",
                    case.name
                );
                // Bad input names its file; a meshing outcome is about the face meshed.
                if want == 2 {
                    assert!(err.contains(face.to_str().unwrap()), "{}: {err}", case.name);
                }
            }
            Expect::Meshes(_) => assert_eq!(code, Some(0), "{}: {err}", case.name),
        }
        ran += 1;
    }
    assert!(ran >= 40, "only {ran} cases ran through the command line");
}

#[test]
fn a_missing_file_and_a_folder_are_io_errors() {
    let dir = scratch();
    let missing = dir.join("no such face.json");
    let (code, err) = run_cli(&[Path::new("check"), &missing], Duration::from_secs(20));
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("no such face.json"), "{err}");
    let (code, err) = run_cli(&[Path::new("check"), &dir], Duration::from_secs(20));
    assert_eq!(code, Some(2), "{err}");
}

/// The table in docs/limits.md between these markers is this catalogue.
const BEGIN: &str = "<!-- catalogue: begin (BXI_BLESS=1 cargo test --test bad_input) -->";
const END: &str = "<!-- catalogue: end -->";

fn catalogue_table() -> String {
    let mut t = String::from("| case | outcome | message contains |\n|---|---|---|\n");
    for case in cases() {
        if case.name.contains("10 million") {
            continue;
        }
        let (outcome, needle) = match case.expect {
            Expect::Fails(s, n) => (format!("{s:?} ({})", s as u32), n.to_string()),
            Expect::Meshes(h) => (format!("Ok, every hole {h:?}"), String::new()),
        };
        let cli = if as_file(&case).is_some() {
            ""
        } else {
            " (API only)"
        };
        t.push_str(&format!(
            "| {}{cli} | {outcome} | `` {} `` |\n",
            case.name,
            needle.replace('|', "\\|")
        ));
    }
    t
}

#[test]
fn docs_limits_lists_every_case_with_its_status() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/limits.md");
    let doc = std::fs::read_to_string(&path).unwrap();
    let (Some(b), Some(e)) = (doc.find(BEGIN), doc.find(END)) else {
        panic!("docs/limits.md lacks the catalogue markers");
    };
    let current = &doc[b + BEGIN.len()..e];
    let table = format!("\n{}", catalogue_table());
    if std::env::var_os("BXI_BLESS").is_some() {
        let new = format!("{}{table}{}", &doc[..b + BEGIN.len()], &doc[e..]);
        std::fs::write(&path, new).unwrap();
        return;
    }
    assert_eq!(
        current, table,
        "docs/limits.md is stale: BXI_BLESS=1 cargo test --test bad_input"
    );
}
