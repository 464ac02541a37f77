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
