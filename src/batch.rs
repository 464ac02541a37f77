//! Batches: many faces meshed in parallel, each exactly as `mesh_face` alone would mesh it
//! (faces are independent, and nothing in a face's meshing depends on thread timing), in
//! input order, one face's failure reported without losing the others.

use crate::error::{Error, Result};
use crate::face::Face;
use crate::options::Options;
use crate::pipeline::{mesh_face, FaceMesh};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

/// Meshes `faces` on `threads` worker threads (None: one per core). `progress(done, total)`
/// is called after each face, never from two threads at once and with `done` rising by one
/// each time; returning false cancels the batch: faces not started are skipped and the
/// whole call returns `Error::Cancelled`.
pub fn mesh_faces(
    faces: &[Face],
    options: &Options,
    threads: Option<usize>,
    progress: &(dyn Fn(usize, usize) -> bool + Sync),
) -> Result<Vec<Result<FaceMesh>>> {
    run_batch(faces.len(), threads, progress, &|i| {
        mesh_face(&faces[i], options)
    })
}

/// The batch machinery of [`mesh_faces`] for any per-item job (the C API meshes each face
/// with its own surface callback): `job(i)` for every i in 0..total on `threads` workers,
/// results in index order, progress and cancellation as in `mesh_faces`.
pub fn run_batch<T: Send>(
    total: usize,
    threads: Option<usize>,
    progress: &(dyn Fn(usize, usize) -> bool + Sync),
    job: &(dyn Fn(usize) -> Result<T> + Sync),
) -> Result<Vec<Result<T>>> {
    use rayon::prelude::*;
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        if n == 0 {
            return Err(Error::InvalidOption {
                name: "threads",
                what: "must be at least 1".to_string(),
            });
        }
        builder = builder.num_threads(n);
    }
    let done = Mutex::new(0usize);
    let cancelled = AtomicBool::new(false);
    // The workers are our own threads, joined before this returns: no worker outlives the
    // call, so a host that exits or unloads the library right after finds no thread of
    // ours (memcheck counts a live thread's memory as lost). rayon's scoped pools would
    // do the same but make std cache a thread handle in the caller's thread for good.
    let workers = Mutex::new(Vec::new());
    let pool = builder
        .spawn_handler(|thread| {
            let handle = std::thread::Builder::new().spawn(move || thread.run())?;
            workers
                .lock()
                .unwrap_or_else(|p| p.into_inner())
                .push(handle);
            Ok(())
        })
        .build()
        .map_err(|e| Error::Internal(format!("cannot start the worker threads: {e}")))?;
    let results: Vec<Option<Result<T>>> = pool.install(|| {
        (0..total)
            .into_par_iter()
            .map(|i| {
                if cancelled.load(Ordering::Relaxed) {
                    return None;
                }
                let r = job(i);
                // One lock around the count and the callback: calls are serial and ordered.
                let mut d = done.lock().unwrap_or_else(|p| p.into_inner());
                *d += 1;
                if !cancelled.load(Ordering::Relaxed) && !progress(*d, total) {
                    cancelled.store(true, Ordering::Relaxed);
                }
                Some(r)
            })
            .collect()
    });
    // Dropping the pool tells its threads to finish; they hold no work any more.
    drop(pool);
    for w in workers.into_inner().unwrap_or_else(|p| p.into_inner()) {
        // A worker's panic was already handed to `install`'s caller; nothing is left of it.
        let _ = w.join();
    }
    if cancelled.load(Ordering::Relaxed) {
        return Err(Error::Cancelled);
    }
    Ok(results
        .into_iter()
        .map(|r| r.unwrap_or(Err(Error::Cancelled)))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::demo::demo_face;

    fn faces() -> Vec<Face> {
        let mut v = Vec::new();
        for k in 0..6 {
            let mut f = demo_face();
            f.name = format!("demo_{k}");
            f.element_size = 5.0 + k as f64;
            v.push(f);
        }
        let mut bad = demo_face();
        bad.outer.reverse();
        v.insert(3, bad);
        v
    }

    #[test]
    fn same_results_on_any_thread_count_and_one_by_one() {
        let fs = faces();
        let o = Options::default();
        let one: Vec<_> = fs
            .iter()
            .map(|f| mesh_face(f, &o).map(|m| m.mesh))
            .collect();
        for threads in [1, 2, 5] {
            let calls = Mutex::new(Vec::new());
            let got = mesh_faces(&fs, &o, Some(threads), &|d, t| {
                calls.lock().unwrap().push((d, t));
                true
            })
            .unwrap();
            let got: Vec<_> = got.into_iter().map(|r| r.map(|m| m.mesh)).collect();
            assert!(got == one, "{threads} threads");
            assert!(matches!(got[3], Err(Error::ClockwiseOuterLoop { .. })));
            let calls = calls.into_inner().unwrap();
            assert_eq!(
                calls,
                (1..=fs.len()).map(|d| (d, fs.len())).collect::<Vec<_>>()
            );
        }
    }

    #[test]
    fn progress_returning_false_cancels() {
        let fs = faces();
        let r = mesh_faces(&fs, &Options::default(), Some(1), &|d, _| d < 2);
        assert_eq!(r.err(), Some(Error::Cancelled));
        assert!(mesh_faces(&fs, &Options::default(), Some(0), &|_, _| true).is_err());
    }
}
