//! The `boximprint` command line: meshes face files, checks them, measures mesh quality.
//! Every failure is one line on stderr naming the file and field, and a non-zero exit:
//! 2 for unusable input, 1 when the input is fine but the work could not be done.

use boximprint::io::face_json::{face_files, face_to_json, read_face};
use boximprint::io::mesh_json::{mesh_to_json, read_mesh};
use boximprint::io::picture::{face_picture, Layers};
use boximprint::io::vtk::mesh_to_vtk;
use boximprint::quality::{element_failures, evaluate, format_table};
use boximprint::{mesh_face, Error, Options};
use boximprint::{Face, FaceMesh};
use clap::{Parser, Subcommand};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "boximprint",
    version,
    about = "Box-imprinted quad-dominant shell meshes for crash analysis"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Mesh face files (boximprint-face/1) into mesh files (boximprint-mesh/1). One face
    /// file: OUTPUT, --svg and --vtk are files. Several files or a folder: they are
    /// directories, each face written as NAME.mesh.json (.svg, .vtk), meshed in parallel.
    Mesh {
        #[arg(required = true)]
        faces: Vec<PathBuf>,
        #[arg(short, long)]
        output: PathBuf,
        /// Also draw the mesh as SVG.
        #[arg(long)]
        svg: Option<PathBuf>,
        /// Also write legacy VTK for ParaView.
        #[arg(long)]
        vtk: Option<PathBuf>,
        /// Also write a Nastran bulk data deck (one face only).
        #[arg(long)]
        nastran: Option<PathBuf>,
        /// Also write an LS-DYNA keyword deck (one face only).
        #[arg(long)]
        dyna: Option<PathBuf>,
        /// Worker threads for several faces (default: one per core).
        #[arg(long)]
        threads: Option<usize>,
    },
    /// Draw the face's mesh-flow direction: outer loop, holes, the background mesh, the
    /// cross field as small crosses and each washer box's turn; print the direction report.
    Field {
        face: PathBuf,
        #[arg(long)]
        svg: PathBuf,
    },
    /// Validate a face file and report each hole's circle fit and washer control.
    Check { face: PathBuf },
    /// Mesh the built-in example (a curved flange with washer holes): writes the mesh file,
    /// VTK, SVG and the face file into DIR, and prints the quality table.
    Demo {
        #[arg(long, default_value = "boximprint-demo")]
        out: PathBuf,
    },
    /// Measure the crash quality (Table I) of any mesh file: ours or another tool's.
    Quality {
        mesh: PathBuf,
        /// Print the report as JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
}

/// Output to stdout that stops quietly when the reader has gone (`boximprint ... | head`):
/// a closed pipe is not an error worth a backtrace.
macro_rules! say {
    ($($t:tt)*) => {{
        use std::io::Write;
        let mut out = std::io::stdout().lock();
        if writeln!(out, $($t)*).is_err() {
            std::process::exit(0);
        }
    }};
}

macro_rules! say_raw {
    ($($t:tt)*) => {{
        use std::io::Write;
        let mut out = std::io::stdout().lock();
        if write!(out, $($t)*).is_err() {
            std::process::exit(0);
        }
    }};
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("boximprint: {}", one_line(&e));
            ExitCode::from(exit_code(&e))
        }
    }
}

/// The error as one line: a list of mesh defects spans several, and a host's log parser or
/// a batch script reads one line per failure.
fn one_line(e: &Error) -> String {
    e.to_string().replace('\n', ";")
}

fn exit_code(e: &Error) -> u8 {
    match e {
        Error::NotImplemented(_) | Error::MeshingFailed(_) | Error::Internal(_) => 1,
        _ => 2,
    }
}

fn write(path: &Path, text: &str) -> Result<(), Error> {
    std::fs::write(path, text).map_err(|e| Error::Io(format!("{}: {e}", path.display())))
}

fn in_file(path: &Path, e: Error) -> Error {
    match e {
        Error::Parse(_) | Error::Io(_) => e,
        other => Error::Parse(format!("{}: {other}", path.display())),
    }
}

fn mesh_many(
    inputs: &[PathBuf],
    out: &Path,
    svg: Option<&Path>,
    vtk: Option<&Path>,
    threads: Option<usize>,
    options: &Options,
) -> Result<(), Error> {
    let paths = face_files(inputs)?;
    for d in [Some(out), svg, vtk].into_iter().flatten() {
        std::fs::create_dir_all(d).map_err(|e| Error::Io(format!("{}: {e}", d.display())))?;
    }
    // Unreadable files are reported and left out; the rest are meshed.
    let mut faces = Vec::new();
    let mut failed = 0usize;
    for p in &paths {
        match read_face(p) {
            Ok(f) => faces.push((p.clone(), f)),
            Err(e) => {
                eprintln!("boximprint: {}", one_line(&e));
                failed += 1;
            }
        }
    }
    let bar = indicatif::ProgressBar::new(faces.len() as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} faces {elapsed_precise}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let list: Vec<Face> = faces.iter().map(|(_, f)| f.clone()).collect();
    let results = boximprint::batch::mesh_faces(&list, options, threads, &|done, _| {
        bar.set_position(done as u64);
        true
    })?;
    bar.finish_and_clear();
    let mut elements = 0usize;
    for ((path, face), r) in faces.iter().zip(results) {
        let stem = path
            .file_stem()
            .map_or("face".into(), |s| s.to_string_lossy().to_string());
        match r {
            Ok(fm) => {
                elements += fm.mesh.elements.len();
                write(
                    &out.join(format!("{stem}.mesh.json")),
                    &mesh_to_json(&fm.mesh, fm.report_fields())?,
                )?;
                if let Some(d) = svg {
                    write(&d.join(format!("{stem}.svg")), &picture(face, &fm, options))?;
                }
                if let Some(d) = vtk {
                    write(&d.join(format!("{stem}.vtk")), &mesh_to_vtk(&fm.mesh))?;
                }
                say!("{}", summary(&fm));
            }
            Err(e) => {
                eprintln!("boximprint: {}: {}", path.display(), one_line(&e));
                failed += 1;
            }
        }
    }
    say!(
        "{} faces meshed, {failed} failed, {elements} elements",
        paths.len() - failed
    );
    if failed > 0 {
        return Err(Error::MeshingFailed(format!(
            "{failed} of {} faces failed",
            paths.len()
        )));
    }
    Ok(())
}

/// One line a person reads after meshing a face.
fn summary(fm: &FaceMesh) -> String {
    let q = &fm.quality;
    let mut statuses: std::collections::BTreeMap<String, usize> = Default::default();
    for h in &fm.holes {
        *statuses.entry(format!("{:?}", h.status)).or_default() += 1;
    }
    format!(
        "{}: {} elements ({} quads, {} trias, {:.2} %), {} failed, condition number {}, direction {}, holes {:?}, {:.1} ms",
        fm.mesh.name,
        q.elements,
        q.quads,
        q.triangles,
        q.tria_percent,
        q.failed_elements,
        q.condition_number.map_or("-".to_string(), |c| format!("{c:.4}")),
        fm.direction.method,
        statuses,
        fm.timing.total_s * 1e3
    )
}

fn picture(face: &Face, fm: &FaceMesh, options: &Options) -> String {
    let failed = element_failures(&fm.mesh, &options.thresholds);
    let title = summary(fm);
    let layers = Layers {
        imprint: Some(&fm.imprint),
        mesh: Some(&fm.mesh),
        failed: Some(&failed),
        title: Some(&title),
    };
    face_picture(face, &layers, 1400.0)
}

fn run(cmd: Command) -> Result<(), Error> {
    let options = Options::default();
    match cmd {
        Command::Mesh {
            faces,
            output,
            svg,
            vtk,
            nastran,
            dyna,
            threads,
        } => {
            if faces.len() > 1 || faces[0].is_dir() {
                if nastran.is_some() || dyna.is_some() {
                    return Err(Error::Parse(
                        "--nastran and --dyna take one face (a deck per face is not a model)"
                            .to_string(),
                    ));
                }
                return mesh_many(
                    &faces,
                    &output,
                    svg.as_deref(),
                    vtk.as_deref(),
                    threads,
                    &options,
                );
            }
            let face = &faces[0];
            let f = read_face(face)?;
            let fm = mesh_face(&f, &options).map_err(|e| match e {
                Error::NotImplemented(_) | Error::MeshingFailed(_) | Error::Internal(_) => e,
                other => in_file(face, other),
            })?;
            write(&output, &mesh_to_json(&fm.mesh, fm.report_fields())?)?;
            if let Some(p) = vtk {
                write(&p, &mesh_to_vtk(&fm.mesh))?;
            }
            if let Some(p) = svg {
                write(&p, &picture(&f, &fm, &options))?;
            }
            let kinds: Vec<&str> = fm.zones.iter().map(|z| z.kind).collect();
            if let Some(p) = nastran {
                write(
                    &p,
                    &boximprint::io::decks::mesh_to_nastran(&fm.mesh, &kinds),
                )?;
            }
            if let Some(p) = dyna {
                write(&p, &boximprint::io::decks::mesh_to_lsdyna(&fm.mesh, &kinds))?;
            }
            say!("{}", summary(&fm));
            Ok(())
        }
        Command::Demo { out } => {
            std::fs::create_dir_all(&out)
                .map_err(|e| Error::Io(format!("{}: {e}", out.display())))?;
            let f = boximprint::demo::demo_face();
            let fm = mesh_face(&f, &options)?;
            let name = &f.name;
            write(&out.join(format!("{name}.face.json")), &face_to_json(&f)?)?;
            write(
                &out.join(format!("{name}.mesh.json")),
                &mesh_to_json(&fm.mesh, fm.report_fields())?,
            )?;
            write(&out.join(format!("{name}.vtk")), &mesh_to_vtk(&fm.mesh))?;
            write(
                &out.join(format!("{name}.svg")),
                &picture(&f, &fm, &options),
            )?;
            say!("{}", summary(&fm));
            for h in &fm.holes {
                say!(
                    "  hole {}: {:?}{}{}",
                    h.hole,
                    h.status,
                    h.template
                        .as_ref()
                        .map_or(String::new(), |t| format!(" {t}")),
                    h.reason
                        .as_ref()
                        .map_or(String::new(), |r| format!(" ({r})"))
                );
            }
            say_raw!("{}", format_table(&fm.quality));
            say!(
                "wrote {}/{name}.{{face.json,mesh.json,vtk,svg}}",
                out.display()
            );
            Ok(())
        }
        Command::Field { face, svg } => {
            let f = read_face(&face)?;
            let valid = f
                .validate(options.circle_tolerance)
                .map_err(|e| in_file(&face, e))?;
            // Each washer hole's smallest box: the washer rings plus one more ring.
            let boxes: Vec<(glam::DVec2, f64)> = valid
                .holes
                .iter()
                .filter_map(|h| {
                    let (fit, c) = (h.fit?, f.washer_controls[h.control?]);
                    Some((
                        fit.center,
                        fit.radius + c.thickness * (1.0 + 1.0 / c.layers as f64),
                    ))
                })
                .collect();
            write(&svg, &boximprint::field::field_svg(&f, &options, &boxes)?)?;
            let d = boximprint::field::face_direction(&f, &options)?;
            say!(
                "{}",
                serde_json::to_string_pretty(&d.report)
                    .map_err(|e| Error::Internal(e.to_string()))?
            );
            Ok(())
        }
        Command::Quality { mesh, json } => {
            let m = read_mesh(&mesh)?;
            let report = evaluate(&m, &options.thresholds);
            if json {
                let text = serde_json::to_string_pretty(&report)
                    .map_err(|e| Error::Internal(format!("writing the report: {e}")))?;
                say!("{text}");
            } else {
                say_raw!("{}", format_table(&report));
            }
            Ok(())
        }
        Command::Check { face } => {
            let f = read_face(&face)?;
            let v = f
                .validate(options.circle_tolerance)
                .map_err(|e| in_file(&face, e))?;
            say!(
                "{}: valid; outer loop {} points, area {:.6}; {} hole(s); face area {:.6}",
                face.display(),
                f.outer.len(),
                v.outer_area,
                f.holes.len(),
                v.area
            );
            for (i, h) in v.holes.iter().enumerate() {
                match h.fit {
                    Some(fit) => say!(
                        "  hole {i}: {} points, centre ({:.6}, {:.6}), radius {:.6}, max deviation {:.3e} ({:.3} %), {}, control {}",
                        f.holes[i].len(),
                        fit.center.x,
                        fit.center.y,
                        fit.radius,
                        fit.max_deviation,
                        100.0 * fit.max_deviation / fit.radius,
                        if h.circular { "circular" } else { "not circular" },
                        h.control.map_or("none".to_string(), |c| c.to_string())
                    ),
                    None => say!("  hole {i}: {} points, no circle fit", f.holes[i].len()),
                }
            }
            Ok(())
        }
    }
}
