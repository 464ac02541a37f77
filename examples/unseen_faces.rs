//! Writes a reproducible set of sheet-metal faces the mesher was never tuned on
//! (tests/common/unseen.rs says which). The issue's targets hold "on faces you have not
//! seen"; the mesher bench reads such a folder through BXI_FACES:
//!
//!   cargo run --release --example unseen_faces -- DIR [COUNT] [SEED]
//!   BXI_FACES=DIR BXI_GMSH=1 cargo bench --bench mesher -- --bench

#[path = "../tests/common/unseen.rs"]
mod unseen;

use boximprint::io::face_json::face_to_json;
use std::path::PathBuf;

fn main() {
    let mut args = std::env::args().skip(1);
    let Some(dir) = args.next().map(PathBuf::from) else {
        eprintln!("usage: unseen_faces DIR [COUNT] [SEED]");
        std::process::exit(2);
    };
    let count: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(24);
    let seed: u64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(1);
    std::fs::create_dir_all(&dir).expect("cannot create the output folder");
    for face in unseen::faces(count, seed) {
        let path = dir.join(format!("{}.json", face.name));
        std::fs::write(&path, face_to_json(&face).expect("face JSON")).expect("cannot write");
        println!(
            "{} {} outer nodes, {} holes",
            path.display(),
            face.outer.len(),
            face.holes.len()
        );
    }
}
