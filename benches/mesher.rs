//! The quad-dominant mesher on every example face: quality figures and time per phase, one
//! row per face in a stable format (this output is how progress is read).
//!
//!   cargo bench --bench mesher                    our mesher, every face, SVGs
//!   BXI_GMSH=1 cargo bench --bench mesher         plus Gmsh 4.15 (Blossom, two variants)
//!                                                 on each face, same columns, side by side,
//!                                                 then one `# target` line per issue 6 target
//!   BXI_SCALING=1 cargo bench --bench mesher      plus growth from 100 to 1 000 000 elements
//!   BXI_FACES=DIR cargo bench --bench mesher      the face files in DIR instead of the
//!                                                 examples: faces the mesher was never
//!                                                 tuned on (examples/unseen_faces writes a set)
//!
//! All holes are plain frozen inner loops (no boxes yet). Pictures go to
//! target/mesher-svg/<face>.svg: quads blue, triangles yellow, failing elements red.

#[path = "../tests/common/face_json.rs"]
mod face_json;
#[path = "../tests/common/mesh_figures.rs"]
mod mesh_figures;

use boximprint::field::face_direction;
use boximprint::io::picture::domain_mesh;
use boximprint::io::svg::SvgCanvas;
use boximprint::mesh::check::check_mesh;
use boximprint::mesh::{mesh_domain, Domain, Mesh, MeshOutcome, MeshParams};
use boximprint::quality::{element_failures, Thresholds};
use boximprint::Options;
use glam::DVec2;
use mesh_figures::{figures, Figures};
use std::path::Path;
use std::process::Command;

const REPEAT: usize = 5;

/// One face against issue 6's per-face targets, from the rows above it.
struct Standing {
    face: String,
    /// The face's loops have an odd total node count: one triangle is forced.
    odd: bool,
    ours: Figures,
    ours_s: f64,
    /// Blossom-fdq's figures (the better Gmsh variant on every example face).
    fdq: Figures,
    /// The faster of the two Blossom variants' times.
    fastest_s: f64,
}

impl Standing {
    fn triangles_met(&self) -> bool {
        let forced = self.odd && self.ours.triangles <= 1;
        forced
            || (self.ours.tria_percent <= 5.0
                && self.ours.tria_percent <= self.fdq.tria_percent + 0.5)
    }

    fn irregular_met(&self) -> bool {
        self.ours.irregular_percent <= 0.5 * self.fdq.irregular_percent
    }

    fn condition_met(&self) -> bool {
        self.ours.condition_number >= 0.95
    }

    fn speed_met(&self) -> bool {
        self.fastest_s >= 10.0 * self.ours_s
    }
}

/// Issue 6's per-face targets as counts, each with the faces on the shorter side named, so
/// that a run says at a glance where the mesher stands.
fn print_targets(standings: &[Standing]) {
    let n = standings.len();
    let line = |what: &str, met: fn(&Standing) -> bool| {
        let (hits, misses): (Vec<&Standing>, Vec<&Standing>) =
            standings.iter().partition(|s| met(s));
        let (tag, named) = if 2 * hits.len() >= n {
            ("missed", &misses)
        } else {
            ("met", &hits)
        };
        let names: Vec<&str> = named.iter().map(|s| s.face.as_str()).collect();
        println!(
            "# target {what}: met on {} of {n} ({tag}: {})",
            hits.len(),
            if names.is_empty() {
                "none".to_string()
            } else {
                names.join(", ")
            }
        );
    };
    line(
        "triangles <= 5 % and <= Gmsh fdq + 0.5 point (or 1 where the loop count is odd)",
        Standing::triangles_met,
    );
    line(
        "irregular interior nodes <= half of Gmsh fdq's",
        Standing::irregular_met,
    );
    line("condition number >= 0.95", Standing::condition_met);
    line("10x the faster Blossom variant", Standing::speed_met);
}

fn header() {
    println!(
        "{:<30} {:>6} {:>6} {:>5} {:>5} {:>5} {:>5} {:>6} {:>5} {:>5} {:>5} {:>4} | {:>7} {:>7} {:>7} {:>7} {:>8} {:>6}",
        "face", "elems", "tri%", "minL", "maxE", "angle", "any", "irr%", "alM", "al95", "cond", "touch",
        "place", "cdt", "recomb", "smooth", "total_ms", "us/el"
    );
}

fn row(name: &str, f: &Figures, t: [f64; 5]) {
    println!(
        "{:<30} {:>6} {:>6.2} {:>5} {:>5} {:>5} {:>5} {:>6.1} {:>5.1} {:>5.1} {:>5.3} {:>4} | {:>7.3} {:>7.3} {:>7.3} {:>7.3} {:>8.3} {:>6.2}",
        name,
        f.elements,
        f.tria_percent,
        f.fail_min_length,
        f.fail_max_edge,
        f.fail_angle,
        f.fail_any,
        f.irregular_percent,
        f.align_mean_deg,
        f.align_p95_deg,
        f.condition_number,
        f.touching_triangles,
        t[0] * 1e3,
        t[1] * 1e3,
        t[2] * 1e3,
        t[3] * 1e3,
        t[4] * 1e3,
        t[4] * 1e6 / f.elements.max(1) as f64
    );
}

fn write_svg(mesh: &Mesh, domain: &Domain, path: &Path) {
    let masks = element_failures(mesh, &Thresholds::default());
    let mut c = SvgCanvas::fitting(domain.outer.iter().copied(), 1400.0);
    domain_mesh(&mut c, mesh, &domain.outer, &domain.inner, &masks);
    let _ = std::fs::write(path, c.finish());
}

/// Whether this is `cargo bench` (which passes --bench) rather than `cargo test`, where the
/// benchmark only checks itself on a few faces, once each.
fn full_run() -> bool {
    std::env::args().any(|a| a == "--bench")
}

/// Median of REPEAT runs per phase (the mesh is the same every run).
fn timed(domain: &Domain, params: &MeshParams) -> (MeshOutcome, [f64; 5]) {
    let repeat = if full_run() { REPEAT } else { 1 };
    let mut runs: Vec<MeshOutcome> = (0..repeat)
        .map(|_| mesh_domain(domain, params).expect("mesher failed"))
        .collect();
    let mut t = [0.0; 5];
    for (k, slot) in t.iter_mut().enumerate() {
        let mut v: Vec<f64> = runs
            .iter()
            .map(|r| {
                let p = &r.times;
                [
                    p.placement_s,
                    p.triangulation_s,
                    p.recombination_s,
                    p.smoothing_s,
                    p.total_s,
                ][k]
            })
            .collect();
        v.sort_by(f64::total_cmp);
        *slot = v[v.len() / 2];
    }
    (runs.swap_remove(0), t)
}

/// Gmsh's mesh of the face and its generate() time, via the shared peer script.
fn gmsh(face: &Path, algo: &str, out: &Path) -> Option<(Mesh, f64)> {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/tools/gmsh_peer.py");
    let script = if script.exists() {
        script
    } else {
        Path::new("/work/shared/tools/gmsh_peer.py").to_path_buf()
    };
    let st = Command::new("python3")
        .arg(&script)
        .arg(face)
        .args(["--algo", algo, "--repeat", "3", "--out"])
        .arg(out)
        .output()
        .ok()?;
    if !st.status.success() {
        return None;
    }
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out).ok()?).ok()?;
    let nodes: Vec<DVec2> = v["nodes"]
        .as_array()?
        .iter()
        .map(|p| DVec2::new(p[0].as_f64().unwrap_or(0.0), p[1].as_f64().unwrap_or(0.0)))
        .collect();
    let elements = v["elements"]
        .as_array()?
        .iter()
        .map(|e| {
            let a: Vec<u32> = e
                .as_array()
                .unwrap()
                .iter()
                .map(|k| k.as_u64().unwrap() as u32)
                .collect();
            [
                a[0],
                a[1],
                a[2],
                *a.get(3).unwrap_or(&boximprint::mesh::NO_NODE),
            ]
        })
        .collect();
    let eg = v["element_size"].as_f64()?;
    Some((
        Mesh::from_parts(eg, nodes, elements).ok()?,
        v["seconds"].as_f64()?,
    ))
}

fn direction_of(face: &boximprint::Face) -> f64 {
    face.crash_direction.map(|d| d.y.atan2(d.x)).unwrap_or(0.0)
}

fn main() {
    let with_gmsh = std::env::var("BXI_GMSH").is_ok();
    let svg_dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/mesher-svg");
    let _ = std::fs::create_dir_all(&svg_dir);
    println!("# boximprint quad-dominant mesher, {REPEAT} runs per face (median times in ms)");
    println!("# columns: failed elements (crate::quality, Table I defaults): min_length, max_edge, any angle");
    println!("# criterion, any criterion at all;");
    println!("# irr% irregular interior nodes, alM/al95 quad-edge deviation (deg, mean / 95th pct, modulo 90) from");
    println!("# the local cross field at each quad's centroid on faces the cross field orients (auto method:");
    println!("# c_arcstrip, nx_piattello_face11), from the face axis (crash direction, else u) on the others;");
    println!("# cond eq. 18 condition number, touch = triangle pairs sharing an edge");
    header();
    let mut total = Figures::default();
    let mut ours_s = 0.0;
    // (face, min_length failures, forced by short loop segments, across narrow parts),
    // from the mesher's stats.
    let mut min_length: Vec<(String, usize, usize, usize)> = Vec::new();
    let mut terms: Vec<String> = Vec::new();
    let mut outer_triangles: Vec<String> = Vec::new();
    let mut gmsh_s = 0.0;
    let mut standings: Vec<Standing> = Vec::new();
    let limit = if full_run() { usize::MAX } else { 3 };
    for path in face_json::measured_faces().into_iter().take(limit) {
        let face = face_json::read_face(&path).expect("bad face file");
        let domain = Domain::from_face(&face);
        let axis = direction_of(&face);
        let params = face_json::bench_params(&face);
        let (out, t) = timed(&domain, &params);
        if let Err(d) = check_mesh(&face, &out.mesh) {
            println!("{:<30} INVALID MESH: {d}", face.name);
            continue;
        }
        // The alignment reference: the local cross field at each quad's centroid on faces
        // the cross field orients (auto method), the face axis otherwise.
        let flow = face_direction(&face, &Options::default()).ok();
        let field_flow = flow.as_ref().filter(|d| d.field().is_some());
        let reference = |p: DVec2| field_flow.map_or(axis, |d| d.flow_angle_at(p));
        let f = figures(&out.mesh, &reference);
        let short: String = path
            .file_stem()
            .unwrap()
            .to_string_lossy()
            .chars()
            .take(30)
            .collect();
        row(&short, &f, t);
        let [ang, size, dist, quad] = f.condition_terms;
        terms.push(format!("{short} {ang:.3}/{size:.3}/{dist:.3}/{quad:.3}"));
        min_length.push((
            short.clone(),
            out.stats.min_length.failed,
            out.stats.min_length.forced,
            out.stats.min_length.narrow,
        ));
        write_svg(&out.mesh, &domain, &svg_dir.join(format!("{short}.svg")));
        total.elements += f.elements;
        total.triangles += f.triangles;
        total.fail_min_length += f.fail_min_length;
        total.fail_max_edge += f.fail_max_edge;
        total.fail_angle += f.fail_angle;
        total.fail_any += f.fail_any;
        total.outer_triangles += f.outer_triangles;
        if f.outer_triangles > 0 {
            outer_triangles.push(format!("{short} {}", f.outer_triangles));
        }
        if with_gmsh {
            let mut fdq = None;
            let mut fastest_s = f64::INFINITY;
            for algo in ["blossom-fdq", "blossom-delaunay"] {
                let tmp = std::env::temp_dir().join(format!("bxi-gmsh-{short}-{algo}.json"));
                match gmsh(&path, algo, &tmp) {
                    Some((m, secs)) => {
                        let g = figures(&m, &reference);
                        let tag = if algo == "blossom-fdq" {
                            "  gmsh fdq"
                        } else {
                            "  gmsh del"
                        };
                        row(tag, &g, [0.0, 0.0, 0.0, 0.0, secs]);
                        if algo == "blossom-fdq" {
                            gmsh_s += secs;
                            ours_s += t[4];
                            fdq = Some(g);
                        }
                        fastest_s = fastest_s.min(secs);
                        println!("{:<30} speed-up vs this Gmsh: {:.1}x", "", secs / t[4]);
                    }
                    None => println!("  gmsh {algo}: not available"),
                }
            }
            if let Some(fdq) = fdq.filter(|_| fastest_s.is_finite()) {
                let nodes = face.outer.len() + face.holes.iter().map(Vec::len).sum::<usize>();
                standings.push(Standing {
                    face: short.clone(),
                    odd: nodes % 2 == 1,
                    ours: f,
                    ours_s: t[4],
                    fdq,
                    fastest_s,
                });
            }
        }
    }
    println!(
        "# all faces: {} elements, {:.2} % triangles, failed min_length {}, max_edge {}, angle {}, any criterion {}",
        total.elements,
        100.0 * total.triangles as f64 / total.elements.max(1) as f64,
        total.fail_min_length,
        total.fail_max_edge,
        total.fail_angle,
        total.fail_any
    );
    if with_gmsh && ours_s > 0.0 {
        println!(
            "# total time ours {:.1} ms, gmsh blossom-fdq {:.1} ms: {:.1}x",
            ours_s * 1e3,
            gmsh_s * 1e3,
            gmsh_s / ours_s
        );
    }
    let failed: usize = min_length.iter().map(|m| m.1).sum();
    let forced: usize = min_length.iter().map(|m| m.2).sum();
    let narrow: usize = min_length.iter().map(|m| m.3).sum();
    println!(
        "# min_length (mesher's own count in uv): {failed} failed, {forced} forced by loop segments shorter than 0.71 Eg, {narrow} across parts of the face that narrow (a chord that short between loop nodes), {} avoidable",
        failed - forced - narrow
    );
    let avoidable: Vec<String> = min_length
        .iter()
        .filter(|m| m.1 > m.2 + m.3)
        .map(|m| format!("{} {}", m.0, m.1 - m.2 - m.3))
        .collect();
    println!(
        "# avoidable min_length failures per face: {}",
        if avoidable.is_empty() {
            "none".to_string()
        } else {
            avoidable.join(", ")
        }
    );
    println!(
        "# condition terms M_ang/M_s/M_dist/M_qd (eq. 18) per face: {}",
        terms.join(", ")
    );
    println!(
        "# triangles with an edge on the outer loop: {} of {} ({})",
        total.outer_triangles,
        total.triangles,
        if outer_triangles.is_empty() {
            "none".to_string()
        } else {
            outer_triangles.join(", ")
        }
    );
    if !standings.is_empty() {
        print_targets(&standings);
    }
    println!("# SVGs in {}", svg_dir.display());

    if std::env::var("BXI_SCALING").is_ok() {
        println!("# growth: a 1000 x 600 plate with 12 holes, Eg chosen for the element count");
        println!(
            "{:>10} {:>10} {:>10} {:>9}",
            "target", "elements", "total_ms", "us/el"
        );
        for target in [100.0f64, 1e3, 1e4, 1e5, 1e6] {
            let eg: f64 = (600_000.0 / target).sqrt();
            let domain = plate(eg);
            let params = MeshParams::new(eg);
            // Median of a few runs where a run is short enough to be noisy.
            let runs = if target <= 1e5 { REPEAT } else { 1 };
            let mut secs = Vec::new();
            let mut last = None;
            for _ in 0..runs {
                let o = mesh_domain(&domain, &params).expect("mesher failed");
                secs.push(o.times.total_s);
                last = Some(o);
            }
            let out = last.expect("at least one run");
            check_mesh(&domain.to_face(eg), &out.mesh).expect("invalid mesh");
            secs.sort_by(f64::total_cmp);
            let total = secs[secs.len() / 2];
            let n = out.mesh.elements.len();
            println!(
                "{:>10} {:>10} {:>10.1} {:>9.2}",
                target,
                n,
                total * 1e3,
                total * 1e6 / n as f64
            );
        }
    }
}

/// A 1000 x 600 rectangle with boundary nodes at spacing eg and a few round holes.
fn plate(eg: f64) -> Domain {
    let (w, h) = (1000.0, 600.0);
    let nx = (w / eg).round().max(2.0) as usize;
    let ny = (h / eg).round().max(2.0) as usize;
    let mut outer = Vec::new();
    for i in 0..nx {
        outer.push(DVec2::new(i as f64 * w / nx as f64, 0.0));
    }
    for i in 0..ny {
        outer.push(DVec2::new(w, i as f64 * h / ny as f64));
    }
    for i in 0..nx {
        outer.push(DVec2::new(w - i as f64 * w / nx as f64, h));
    }
    for i in 0..ny {
        outer.push(DVec2::new(0.0, h - i as f64 * h / ny as f64));
    }
    let mut inner = Vec::new();
    for k in 0..12 {
        let c = DVec2::new(
            125.0 + 250.0 * (k % 4) as f64,
            150.0 + 150.0 * (k / 4) as f64,
        );
        let r = 40.0;
        let n = ((std::f64::consts::TAU * r / eg).round() as usize).max(6);
        inner.push(
            (0..n)
                .map(|i| {
                    let a = std::f64::consts::TAU * i as f64 / n as f64;
                    c + r * DVec2::new(a.cos(), a.sin())
                })
                .collect(),
        );
    }
    Domain {
        name: "plate".into(),
        outer,
        inner,
    }
}
