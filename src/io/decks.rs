//! The decks crash solvers read: Nastran bulk data (GRID, CQUAD4, CTRIA3, one PSHELL per
//! zone kind) and LS-DYNA keyword (*NODE, *ELEMENT_SHELL, *PART per zone kind). Node and
//! element ids start at 1. Coordinates are written in full precision: GRID* large fields
//! in Nastran, 16-character fields in LS-DYNA's long format would cut digits, so *NODE uses
//! comma-separated free format, which LS-DYNA reads exactly.
//!
//! Parts: zone kinds are numbered 1 (boolean), 2 (box_with_hole), 3 (washer_ring); a mesh
//! without zones (another tool's) is one part. The shell thickness and material are
//! placeholders a crash engineer replaces in the preprocessor: steel, 1 mm.

use crate::mesh::{corners, Mesh};
use std::fmt::Write;

/// Part id of each element, and the names of the parts used, from the zone kinds.
fn parts(mesh: &Mesh, zone_kinds: &[&str]) -> (Vec<u32>, Vec<(u32, String)>) {
    let id_of = |kind: &str| match kind {
        "boolean" => 1,
        "box_with_hole" => 2,
        "washer_ring" => 3,
        _ => 9,
    };
    let pid: Vec<u32> = (0..mesh.elements.len())
        .map(|e| {
            mesh.element_zone
                .get(e)
                .and_then(|&z| zone_kinds.get(z as usize))
                .map_or(1, |k| id_of(k))
        })
        .collect();
    let mut used: Vec<u32> = pid.clone();
    used.sort_unstable();
    used.dedup();
    let name = |p: u32| match p {
        1 => "boolean",
        2 => "box_with_hole",
        3 => "washer_ring",
        _ => "other",
    };
    (
        pid,
        used.into_iter().map(|p| (p, name(p).to_string())).collect(),
    )
}

fn xyz(mesh: &Mesh, i: usize) -> [f64; 3] {
    match &mesh.xyz {
        Some(x) => [x[i].x, x[i].y, x[i].z],
        None => [mesh.nodes[i].x, mesh.nodes[i].y, 0.0],
    }
}

/// A Nastran large-field real: at most 15 characters with a signed exponent (`5.0000E+00`),
/// right-aligned in its 16-character field so fields never run together.
fn large_real(v: f64) -> String {
    for digits in (1..=14).rev() {
        let s = format!("{v:.digits$E}");
        let (mant, exp) = s.split_once('E').unwrap_or((&s, "0"));
        let exp: i32 = exp.parse().unwrap_or(0);
        let t = format!("{mant}E{exp:+03}");
        if t.len() <= 15 {
            return format!("{t:>16}");
        }
    }
    format!("{:>16}", format!("{v:.1E}"))
}

/// Nastran bulk data, `zone_kinds[z]` naming the kind of zone z.
pub fn mesh_to_nastran(mesh: &Mesh, zone_kinds: &[&str]) -> String {
    let (pid, used) = parts(mesh, zone_kinds);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "$ boximprint {} mesh {}",
        env!("CARGO_PKG_VERSION"),
        mesh.name.replace('\n', " ")
    );
    s.push_str("BEGIN BULK\n");
    let _ = writeln!(s, "MAT1    1       210000.         0.3     7.85-9");
    for (p, name) in &used {
        let _ = writeln!(s, "$ part {p}: {name}");
        let _ = writeln!(s, "PSHELL  {p:<8}1       1.0");
    }
    for i in 0..mesh.nodes.len() {
        let [x, y, z] = xyz(mesh, i);
        // GRID* in large field: 8-character name, then 16-character fields, continued.
        let _ = writeln!(
            s,
            "GRID*   {:<16}{:<16}{}{}*\n*       {}",
            i + 1,
            "",
            large_real(x),
            large_real(y),
            large_real(z)
        );
    }
    for (e, el) in mesh.elements.iter().enumerate() {
        let c = corners(el);
        let card = if c.len() == 4 { "CQUAD4" } else { "CTRIA3" };
        let _ = write!(s, "{card:<8}{:<8}{:<8}", e + 1, pid[e]);
        for k in c {
            let _ = write!(s, "{:<8}", k + 1);
        }
        s.push('\n');
    }
    s.push_str("ENDDATA\n");
    s
}

/// LS-DYNA keyword deck.
pub fn mesh_to_lsdyna(mesh: &Mesh, zone_kinds: &[&str]) -> String {
    let (pid, used) = parts(mesh, zone_kinds);
    let mut s = String::new();
    s.push_str("*KEYWORD\n");
    let _ = writeln!(
        s,
        "*TITLE\nboximprint {} {}",
        env!("CARGO_PKG_VERSION"),
        mesh.name.replace('\n', " ")
    );
    s.push_str("*MAT_ELASTIC\n$#     mid        ro         e        pr\n         1   7.85E-9  210000.0       0.3\n");
    s.push_str("*SECTION_SHELL\n$#   secid    elform      shrf       nip     propt\n         1         2       1.0         5       1.0\n$#      t1        t2        t3        t4\n       1.0       1.0       1.0       1.0\n");
    for (p, name) in &used {
        let _ = writeln!(
            s,
            "*PART\n{name}\n$#     pid     secid       mid\n{p:>10}         1         1"
        );
    }
    s.push_str("*NODE\n");
    for i in 0..mesh.nodes.len() {
        let [x, y, z] = xyz(mesh, i);
        let _ = writeln!(s, "{},{x:?},{y:?},{z:?}", i + 1);
    }
    s.push_str("*ELEMENT_SHELL\n");
    for (e, el) in mesh.elements.iter().enumerate() {
        let c = corners(el);
        // A triangle repeats its third node, the LS-DYNA convention.
        let n4 = if c.len() == 4 { c[3] } else { c[2] };
        let _ = writeln!(
            s,
            "{:>8}{:>8}{:>8}{:>8}{:>8}{:>8}",
            e + 1,
            pid[e],
            c[0] + 1,
            c[1] + 1,
            c[2] + 1,
            n4 + 1
        );
    }
    s.push_str("*END\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn large_reals_fit_their_field_and_keep_precision() {
        for v in [
            0.0,
            1.0,
            -1.0 / 3.0,
            123456.789,
            1e-300,
            -2.5e17,
            std::f64::consts::PI,
        ] {
            let s = large_real(v);
            assert_eq!(s.len(), 16, "{s}");
            assert!(s.starts_with(' '), "{s}");
            let back: f64 = s.trim().parse().unwrap();
            assert!((back - v).abs() <= 1e-8 * v.abs(), "{v} -> {s}");
        }
    }
}
