//! Eq. 18's terms worked out alone (`quality::condition_terms`, what the mesher's core retry
//! compares) are the quality report's bit for bit on real meshes: example faces as the bench
//! meshes them, and the same meshes with their free nodes pushed about (folded elements
//! among them, so a zero distortion term too).

mod common;

use boximprint::quality::{condition_terms, evaluate, mesh_condition_number, Thresholds};
use common::example_mesh::mesh_example;

fn bits(t: Option<boximprint::quality::report::ConditionTerms>) -> Option<[u64; 4]> {
    t.map(|t| [t.angle, t.size, t.distortion, t.quad].map(f64::to_bits))
}

#[test]
fn condition_terms_alone_match_the_report_on_example_meshes() {
    let th = Thresholds::default();
    let faces = [
        "a_flange",
        "b_lbracket",
        "caxif_as1_lbracket_face1",
        "sw_sheet_assy_face1589",
    ];
    let mut positive = 0;
    for name in faces {
        let (out, _) = mesh_example(name);
        let mut meshes = vec![out.mesh.clone()];
        for push in [0.05, 0.3, 0.8] {
            let mut m = out.mesh.clone();
            let eg = m.element_size;
            let frozen = m.outer_nodes.len();
            for (k, p) in m.nodes.iter_mut().enumerate().skip(frozen) {
                let a = k as f64 * 2.399_963;
                *p += push * eg * glam::DVec2::new(a.cos(), a.sin());
            }
            meshes.push(m);
        }
        for m in &meshes {
            let report = evaluate(m, &th);
            assert_eq!(
                bits(condition_terms(m)),
                bits(report.condition_terms),
                "{name}"
            );
            let alone = mesh_condition_number(m, &th.condition_weights);
            assert_eq!(
                alone.map(f64::to_bits),
                report.condition_number.map(f64::to_bits),
                "{name}"
            );
            positive += usize::from(alone.is_some_and(|c| c > 0.0));
        }
    }
    // The plain meshes at least have a positive condition number; the hardest push folds
    // some elements (a zero).
    assert!(positive >= faces.len(), "{positive}");
    assert!(positive < 4 * faces.len(), "{positive}");
}
