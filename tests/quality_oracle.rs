//! Every value of every element in tests/data/quality-vectors.json (VTK 9.7 / Verdict and the
//! reference formulas of ../shared/quality.md) reproduced by `element_metrics`.

use boximprint::quality::element_metrics;
use glam::DVec3;
use serde_json::Value;

const METRICS: [&str; 11] = [
    "min_length",
    "min_edge",
    "max_edge",
    "scaled_jacobian",
    "aspect_ratio",
    "warpage_deg",
    "skew_deg",
    "taper",
    "area",
    "min_angle_deg",
    "max_angle_deg",
];

#[test]
fn every_oracle_value_is_reproduced() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/quality-vectors.json"
    ))
    .expect("read quality-vectors.json");
    let doc: Value = serde_json::from_str(&text).expect("parse quality-vectors.json");
    let eg = doc["element_size"].as_f64().expect("element_size");
    let elements = doc["elements"].as_array().expect("elements");
    assert_eq!(elements.len(), 248, "the oracle file lists 248 elements");

    let mut failures = Vec::new();
    let mut checked = 0;
    for (i, e) in elements.iter().enumerate() {
        let points: Vec<DVec3> = e["nodes"]
            .as_array()
            .expect("nodes")
            .iter()
            .map(|p| {
                let c: Vec<f64> = p
                    .as_array()
                    .expect("node")
                    .iter()
                    .map(|x| x.as_f64().expect("coordinate"))
                    .collect();
                DVec3::new(c[0], c[1], c.get(2).copied().unwrap_or(0.0))
            })
            .collect();
        let m = element_metrics(&points);
        assert!(!m.inverted, "element {i} is convex and counter-clockwise");
        let got = |name: &str| -> Option<f64> {
            match name {
                "min_length" => Some(m.min_length),
                "min_edge" => Some(m.min_edge),
                "max_edge" => Some(m.max_edge),
                "scaled_jacobian" => Some(m.scaled_jacobian),
                "aspect_ratio" => Some(m.aspect_ratio),
                "warpage_deg" => m.warpage_deg,
                "skew_deg" => Some(m.skew_deg),
                "taper" => m.taper,
                "area" => Some(m.area),
                "min_angle_deg" => Some(m.min_angle_deg),
                "max_angle_deg" => Some(m.max_angle_deg),
                _ => unreachable!(),
            }
        };
        let values = &e["values"];
        for name in METRICS {
            let expected = values[name].as_f64();
            let value = got(name);
            checked += 1;
            let ok = match (expected, value) {
                (None, None) => true,
                (Some(x), Some(y)) => (x - y).abs() <= (1e-9 * x.abs()).max(1e-9 * eg),
                _ => false,
            };
            if !ok {
                failures.push(format!(
                    "element {i} ({} corners) {name}: expected {expected:?}, got {value:?}",
                    points.len()
                ));
            }
        }
    }
    assert_eq!(checked, 248 * METRICS.len());
    assert!(
        failures.is_empty(),
        "{} of {checked} values differ:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

// ---- cross-check against ../shared/tools/oracle_quality.py on hand-made meshes ------------
//
// tests/data/quality-crosscheck/: make_meshes.py writes crosscheck_2d.json (a jittered 8 x 6
// grid at Eg = 5 with triangles, concave and distorted quads) and crosscheck_3d.json (the
// same elements on a bent, twisted sheet); oracle_2d.json / oracle_3d.json are the oracle's
// reports, regenerated with
//   python3 oracle_quality.py crosscheck_2d.json --per-element -o full.json
// and trimmed to the fields read here (input, limits, fail counts, time step, per element).

use boximprint::io::svg::{colour, SvgCanvas};
use boximprint::mesh::{Mesh, NO_NODE};
use boximprint::quality::{element_failures, evaluate, Thresholds};
use glam::DVec2;

fn crosscheck_file(name: &str) -> Value {
    let path = format!(
        "{}/tests/data/quality-crosscheck/{name}",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn coords(v: &Value) -> Vec<Vec<f64>> {
    v.as_array()
        .expect("array of points")
        .iter()
        .map(|p| {
            p.as_array()
                .expect("point")
                .iter()
                .map(|x| x.as_f64().expect("number"))
                .collect()
        })
        .collect()
}

/// The cross-check mesh: (u, v) from the 2D file, and xyz from the 3D file when `lifted`.
fn crosscheck_mesh(lifted: bool) -> Mesh {
    let flat = crosscheck_file("crosscheck_2d.json");
    let nodes = coords(&flat["nodes"])
        .iter()
        .map(|c| DVec2::new(c[0], c[1]))
        .collect();
    let elements = flat["elements"]
        .as_array()
        .expect("elements")
        .iter()
        .map(|e| {
            let k: Vec<u32> = e
                .as_array()
                .expect("element")
                .iter()
                .map(|x| x.as_u64().expect("index") as u32)
                .collect();
            [k[0], k[1], k[2], k.get(3).copied().unwrap_or(NO_NODE)]
        })
        .collect();
    let eg = flat["element_size"].as_f64().expect("element_size");
    let mut mesh = Mesh::from_parts(eg, nodes, elements).expect("cross-check mesh");
    if lifted {
        let solid = crosscheck_file("crosscheck_3d.json");
        mesh.xyz = Some(
            coords(&solid["nodes"])
                .iter()
                .map(|c| DVec3::new(c[0], c[1], c[2]))
                .collect(),
        );
    }
    mesh
}

fn crosscheck(lifted: bool, oracle_name: &str) {
    let mesh = crosscheck_mesh(lifted);
    let oracle = crosscheck_file(oracle_name);
    let eg = mesh.element_size;
    let per = &oracle["per_element"];
    let n = mesh.elements.len();
    assert_eq!(oracle["input"]["n_elements"].as_u64(), Some(n as u64));
    let t = Thresholds::default();
    let report = evaluate(&mesh, &t);
    let metrics: Vec<_> = (0..n)
        .map(|e| element_metrics(&mesh.element_points(e)))
        .collect();
    let oracle_value = |key: &str, e: usize| per[key][e].as_f64();

    // Per element: (oracle key, ours, applies to quads, applies to triangles).
    type Get = fn(&boximprint::quality::ElementMetrics) -> Option<f64>;
    let pairs: [(&str, Get, bool, bool); 13] = [
        ("dMEL_lsdyna_Lc_diag", |m| Some(m.min_length), true, true),
        ("dMEL_min_edge", |m| Some(m.min_edge), true, true),
        ("dMAXEL_max_edge", |m| Some(m.max_edge), true, true),
        ("scaled_jacobian", |m| Some(m.scaled_jacobian), true, true),
        ("hm_aspect_ratio", |m| Some(m.aspect_ratio), true, true),
        ("quad_min_angle", |m| Some(m.min_angle_deg), true, false),
        ("quad_max_angle", |m| Some(m.max_angle_deg), true, false),
        ("tria_min_angle", |m| Some(m.min_angle_deg), false, true),
        ("tria_max_angle", |m| Some(m.max_angle_deg), false, true),
        ("hm_warpage_deg", |m| m.warpage_deg, true, false),
        ("hm_skew_deg", |m| Some(m.skew_deg), true, true),
        ("hm_taper", |m| m.taper, true, false),
        ("area", |m| Some(m.area), true, true),
    ];
    let mut failures = Vec::new();
    for (e, m) in metrics.iter().enumerate() {
        let quad = per["is_quad"][e].as_bool().expect("is_quad");
        for (key, get, on_quads, on_trias) in pairs {
            if !(if quad { on_quads } else { on_trias }) {
                continue;
            }
            let (expected, got) = (oracle_value(key, e), get(m));
            let ok = match (expected, got) {
                (Some(x), Some(y)) => (x - y).abs() <= (1e-9 * x.abs()).max(1e-9 * eg),
                _ => false,
            };
            // The one intended difference: quality.md defines warpage as 0 in 2D, where the
            // oracle splits a concave quad along its outside diagonal and finds the two
            // halves facing opposite ways (180). Such a quad is inverted and fails anyway.
            let ok = ok || (!lifted && key == "hm_warpage_deg" && m.inverted && got == Some(0.0));
            if !ok {
                failures.push(format!(
                    "element {e} (inverted {}) {key}: oracle {expected:?}, ours {got:?}",
                    m.inverted
                ));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} differences:\n{}",
        failures.len(),
        failures.join("\n")
    );

    // Inverted: the quads with a non-positive Verdict scaled Jacobian (a corner against the
    // centre normal, which is +z for these counter-clockwise elements), and in 2D any
    // element with non-positive signed area.
    let expected_inverted = (0..n)
        .filter(|&e| {
            let quad = per["is_quad"][e].as_bool().unwrap();
            let sj = oracle_value("scaled_jacobian", e).unwrap();
            (quad && sj <= 0.0) || (!lifted && oracle_value("signed_area_2d", e).unwrap() <= 0.0)
        })
        .count();
    assert!(
        expected_inverted > 0,
        "the cross-check mesh has concave quads"
    );
    assert_eq!(report.inverted, expected_inverted);
    for (e, m) in metrics.iter().enumerate() {
        let quad = per["is_quad"][e].as_bool().unwrap();
        let sj = oracle_value("scaled_jacobian", e).unwrap();
        assert_eq!(m.inverted, quad && sj <= 0.0, "element {e}");
    }

    // Failure counts: the oracle's per-element values against Table I, plus every inverted
    // element of the criterion's kind (the oracle does not fail those by themselves).
    let count = |key: &str, quads: bool, trias: bool, fails: &dyn Fn(f64) -> bool| {
        (0..n)
            .filter(|&e| {
                let quad = per["is_quad"][e].as_bool().unwrap();
                (if quad { quads } else { trias })
                    && (metrics[e].inverted || fails(oracle_value(key, e).unwrap()))
            })
            .count()
    };
    let c = &report.criteria;
    let expected = [
        (
            "min_length",
            c.min_length.failed,
            count("dMEL_lsdyna_Lc_diag", true, true, &|v| v < 0.5 * eg),
        ),
        (
            "max_edge",
            c.max_edge.failed,
            count("dMAXEL_max_edge", true, true, &|v| v > 1.5 * eg),
        ),
        (
            "scaled_jacobian",
            c.scaled_jacobian.failed,
            count("scaled_jacobian", true, false, &|v| v < 0.48),
        ),
        (
            "aspect_ratio",
            c.aspect_ratio.failed,
            count("hm_aspect_ratio", true, true, &|v| v > 4.0),
        ),
        (
            "warpage_deg",
            c.warpage_deg.failed,
            count("hm_warpage_deg", true, false, &|v| v > 15.0),
        ),
        (
            "skew_deg",
            c.skew_deg.failed,
            count("hm_skew_deg", true, true, &|v| v > 40.0),
        ),
        (
            "taper",
            c.taper.failed,
            count("hm_taper", true, false, &|v| v > 0.6),
        ),
        (
            "quad_min_angle_deg",
            c.quad_min_angle_deg.failed,
            count("quad_min_angle", true, false, &|v| v < 30.0),
        ),
        (
            "quad_max_angle_deg",
            c.quad_max_angle_deg.failed,
            count("quad_max_angle", true, false, &|v| v > 150.0),
        ),
        (
            "tria_min_angle_deg",
            c.tria_min_angle_deg.failed,
            count("tria_min_angle", false, true, &|v| v < 20.0),
        ),
        (
            "tria_max_angle_deg",
            c.tria_max_angle_deg.failed,
            count("tria_max_angle", false, true, &|v| v > 140.0),
        ),
    ];
    for (name, ours, theirs) in expected {
        assert_eq!(ours, theirs, "{name} failures");
    }
    assert!(
        c.max_edge.failed > 0 && c.min_length.failed > 0,
        "the mesh exercises failures"
    );

    // Per-element failure masks agree with the counts, and make a picture to look at:
    // target/tmp/quality_crosscheck_{2d,3d}.svg (failed red, inverted purple).
    let masks = element_failures(&mesh, &t);
    for (i, (name, stats)) in report.criteria.iter().into_iter().enumerate() {
        let marked = masks.iter().filter(|&&m| m & (1 << i) != 0).count();
        assert_eq!(marked, stats.failed, "{name} in element_failures");
    }
    let failed_any = masks.iter().filter(|&&m| m != 0).count();
    assert_eq!(failed_any, report.failed_elements);
    let mut canvas = SvgCanvas::fitting(mesh.nodes.iter().copied(), 900.0);
    canvas.mesh(
        &mesh,
        |e| match (
            metrics[e].inverted,
            masks[e] != 0,
            per["is_quad"][e].as_bool(),
        ) {
            (true, _, _) => colour::INVERTED,
            (false, true, _) => colour::FAILED,
            (false, false, Some(true)) => colour::QUAD,
            _ => colour::TRIANGLE,
        },
        1.0,
    );
    for e in 0..n {
        let c = mesh.element_uv(e).sum::<DVec2>()
            / boximprint::mesh::corners(&mesh.elements[e]).len() as f64;
        canvas.text(c, 11.0, "#000", &e.to_string());
    }
    let svg = format!(
        "{}/quality_crosscheck_{}.svg",
        env!("CARGO_TARGET_TMPDIR"),
        if lifted { "3d" } else { "2d" }
    );
    std::fs::write(&svg, canvas.finish()).expect("write the picture");

    // Time step and triangle share.
    let ts = &oracle["timestep"]["paper_diag_ISDO1_like"];
    let ours = report.time_step.expect("time step");
    let seconds = ts["min_dt"].as_f64().unwrap();
    assert!(
        (ours.seconds - seconds).abs() <= 1e-9 * seconds,
        "{ours:?} vs {ts}"
    );
    assert_eq!(
        Some(ours.element as u64),
        ts["controlling_element"].as_u64()
    );
    let tria = oracle["triangle_percentage"]["value"].as_f64().unwrap();
    assert!((report.tria_percent - tria).abs() <= 1e-12 * tria);
    assert_eq!(
        report.tria_percent_failed,
        !oracle["triangle_percentage"]["pass"].as_bool().unwrap()
    );
}

#[test]
fn flat_crosscheck_mesh_agrees_with_the_python_oracle() {
    crosscheck(false, "oracle_2d.json");
}

#[test]
fn lifted_crosscheck_mesh_agrees_with_the_python_oracle() {
    crosscheck(true, "oracle_3d.json");
}
