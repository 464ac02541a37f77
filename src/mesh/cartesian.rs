//! Cartesian core: the paper's multizone idea for a face whose direction is one trusted
//! axis. The interior well away from every loop is a structured block of the lattice's own
//! squares, emitted directly as quads; the rest of the face (the paved rows along the loops
//! and the transition zone between them and the core, where the few triangles go) is meshed
//! by the quad-dominant mesher with the core's boundary as frozen loops, exactly as the
//! residual face is meshed around imprinted boxes.
//!
//! The core is made of lattice cells (the lattice of [`super::placement::lattice_points`]:
//! same anchor, same axes, spacing Eg) whose four corners all lie at least
//! [`OUTER_CLEARANCE`] Eg from every loop segment and [`HOLE_CLEARANCE`] Eg from every
//! inner loop. A corner that far from the loops means no loop crosses or lies inside the
//! cell (its diagonal is 1.41 Eg). Cells not part of a full 2 x 2 block are dropped (a
//! core arm one cell wide leaves two transition strips touching each other), and where two
//! cells meet only at a corner one is dropped, so every boundary of the core is a simple
//! loop.
//!
//! A core component with holes (a ring of cells round a washer hole) splits the rest of the
//! face into several zones: the face between its outer loop and the cores, and one zone
//! inside every hole of a core (its own outer loop, with the face's holes that lie in it).
//! Each zone is meshed on its own and stitched to the core through the core's boundary
//! nodes, which every zone takes bit for bit.
//!
//! Why: the mesher's smoothing spreads every disturbance (a hole, the strip where the paved
//! row meets the lattice) across the whole interior, so even the lattice's straight lines
//! wave and corners leave the 80-100 degree band that M_ang of eq. 18 counts; a core that is
//! never smoothed keeps its right angles and valence 4, and the smoothing, valence and
//! orthogonality passes only see the transition zone (less work: the voron faces take
//! 29 % fewer instructions).
//!
//! Only where the core covers most of the face ([`MIN_CORE_SHARE`]); measured with the
//! mesher bench's setup (holes frozen), the core takes the condition number and the
//! irregular nodes toward the targets on every large open face (e_panel 0.921 -> 0.952 and
//! 6.4 -> 3.8 %, sw_sheet_assy_face1589 0.881 -> 0.970 and 4.6 -> 2.1 %), but below that
//! share some other figure lost: the strips between a boundary whose node spacing is not Eg
//! and the core's Eg spacing take the count difference in triangles or short elements,
//! zones closed in round small holes cannot pair their triangles with any others (e_panel
//! 2 -> 24 triangles even with the zone variants), and on narrow faces the core's corners
//! cost irregular nodes (a_flange 4.2 -> 13.5 %). Switched off with
//! [`MeshParams::cartesian_core`].

use super::domain::{Domain, MeshParams};
use super::forced::{min_length_failures, short_loop_segments};
use super::placement::lattice_points;
use super::quad_dominant::{MeshOutcome, MeshStats, PhaseTimes};
use super::{Element, Mesh};
use crate::error::Result;
use crate::geom::polygon::{contains, region_area, signed_area, Containment};
use glam::DVec2;
use std::time::Instant;

/// Every corner of a core cell lies at least this many Eg from every loop segment: the
/// paved row sits at 1 Eg, and the strip between the loops and the core (1.5 to about
/// 2.5 Eg wide) takes one row at mid-width (two layers, [`super::paving`]).
pub const OUTER_CLEARANCE: f64 = 1.5;

/// ... and at least this many Eg from every inner loop: a hole's transition (its segment
/// count to the lattice's) needs more room than a straight side (measured on e_panel: 1.5
/// Eg gave 78 triangles, 2.0 Eg 64, 2.5 and 3.0 Eg lower condition numbers).
pub const HOLE_CLEARANCE: f64 = 2.0;

/// The core must cover at least this share of the face's area, else the face is meshed
/// without one. Measured with the mesher bench's setup: the two voron faces (85 % core)
/// gain on every figure; on every face with less core (e_panel 70 %, caxif_as1_plate_face1
/// and the sw_sheet_assy faces about 60 %, down to a_flange 16 %) some figure lost
/// (triangles, min_length or max_edge failures where the strips meet boundaries whose
/// spacing is not Eg, irregular nodes at the core's corners), whatever it gained in
/// condition number.
pub const MIN_CORE_SHARE: f64 = 0.8;

/// Fewer core cells than this and the face is meshed without a core: the transition zone
/// around a tiny core costs more irregular nodes than the core saves.
pub const MIN_CORE_CELLS: usize = 16;

/// The lattice window's cell count may exceed the lattice's point count by at most this
/// factor (a long thin face at a slant has a huge bounding window and no room for a core).
const MAX_WINDOW_FACTOR: usize = 32;

/// Lattice cells of the core in a rectangular window of the lattice.
#[derive(Debug, Clone)]
pub struct CoreCells {
    anchor: DVec2,
    e1: DVec2,
    e2: DVec2,
    h: f64,
    /// Lattice index of the window's lower-left node.
    i0: i64,
    j0: i64,
    /// Cells across and up the window.
    nx: usize,
    ny: usize,
    on: Vec<bool>,
}

impl CoreCells {
    fn cell(&self, i: i64, j: i64) -> bool {
        i >= 0
            && j >= 0
            && (i as usize) < self.nx
            && (j as usize) < self.ny
            && self.on[j as usize * self.nx + i as usize]
    }

    /// Number of cells in the core.
    pub fn count(&self) -> usize {
        self.on.iter().filter(|&&c| c).count()
    }

    /// Position of window node (i, j), by the same formula as the lattice's points.
    fn node(&self, i: usize, j: usize) -> DVec2 {
        let x = (self.i0 + i as i64) as f64 * self.h;
        let y = (self.j0 + j as i64) as f64 * self.h;
        self.anchor + x * self.e1 + y * self.e2
    }

    fn node_id(&self, i: usize, j: usize) -> usize {
        j * (self.nx + 1) + i
    }
}

/// The core cells of the domain bounded by `loops` (outer first), lattice spacing `h` at
/// angle `theta`, corners at least `clearance.0` from every loop segment and `clearance.1`
/// from every inner loop's; `None` when there is no core of at least [`MIN_CORE_CELLS`]
/// cells covering at least `min_share` of the face's area.
pub fn core_cells(
    loops: &[&[DVec2]],
    h: f64,
    theta: f64,
    clearance: (f64, f64),
    min_share: f64,
) -> Option<CoreCells> {
    let anchor = *loops.first()?.first()?;
    let area = region_area(loops.iter().copied());
    // The strip within the clearance along the outer loop holds no core cell, and unless
    // the loop zigzags finer than the clearance that strip is at least half its perimeter
    // times the clearance (corners overlap it by c^2 each): a face that strip leaves less
    // than the share of is refused before the lattice is placed (a face refused wrongly
    // is only meshed without a core). Small and narrow faces stop here.
    let perimeter = crate::geom::polygon::perimeter(loops[0]);
    if area - 0.5 * perimeter * clearance.0 < min_share * area {
        return None;
    }
    let mut far = lattice_points(loops, h, theta, clearance.0, (&[], 0.0));
    let hole_clear = clearance.1;
    if hole_clear > clearance.0 && loops.len() > 1 {
        let mut segs = Vec::new();
        for l in &loops[1..] {
            for i in 0..l.len() {
                segs.push((l[i], l[(i + 1) % l.len()]));
            }
        }
        let idx = super::placement::SegmentIndex::new(segs, hole_clear);
        far.retain(|&p| !idx.any_within(p, hole_clear));
    }
    // A core has no more cells than far nodes: too few and the share cannot be met.
    if far.len() < MIN_CORE_CELLS || (far.len() as f64) * h * h < min_share * area {
        return None;
    }
    let e1 = DVec2::new(theta.cos(), theta.sin());
    let e2 = e1.perp();
    let index: Vec<(i64, i64)> = far
        .iter()
        .map(|&p| {
            let d = p - anchor;
            (
                (d.dot(e1) / h).round() as i64,
                (d.dot(e2) / h).round() as i64,
            )
        })
        .collect();
    let (mut i0, mut j0, mut i1, mut j1) = (i64::MAX, i64::MAX, i64::MIN, i64::MIN);
    for &(i, j) in &index {
        i0 = i0.min(i);
        j0 = j0.min(j);
        i1 = i1.max(i);
        j1 = j1.max(j);
    }
    let (w, hgt) = ((i1 - i0) as usize, (j1 - j0) as usize);
    if w < 2 || hgt < 2 || w.saturating_mul(hgt) > MAX_WINDOW_FACTOR * far.len() {
        return None;
    }
    let mut far_node = vec![false; (w + 1) * (hgt + 1)];
    for &(i, j) in &index {
        far_node[(j - j0) as usize * (w + 1) + (i - i0) as usize] = true;
    }
    let node_far = |i: usize, j: usize| far_node[j * (w + 1) + i];
    let mut cells = CoreCells {
        anchor,
        e1,
        e2,
        h,
        i0,
        j0,
        nx: w,
        ny: hgt,
        on: vec![false; w * hgt],
    };
    for j in 0..hgt {
        for i in 0..w {
            cells.on[j * w + i] = node_far(i, j)
                && node_far(i + 1, j)
                && node_far(i, j + 1)
                && node_far(i + 1, j + 1);
        }
    }
    keep_full_blocks(&mut cells);
    remove_pinches(&mut cells);
    let share = cells.count() as f64 * h * h / area;
    (cells.count() >= MIN_CORE_CELLS && share >= min_share).then_some(cells)
}

/// Drops every cell that is not part of a full 2 x 2 block of cells.
fn keep_full_blocks(c: &mut CoreCells) {
    let block = |c: &CoreCells, i: i64, j: i64| {
        c.cell(i, j) && c.cell(i + 1, j) && c.cell(i, j + 1) && c.cell(i + 1, j + 1)
    };
    let mut keep = vec![false; c.on.len()];
    for j in 0..c.ny as i64 {
        for i in 0..c.nx as i64 {
            keep[j as usize * c.nx + i as usize] = c.cell(i, j)
                && (block(c, i - 1, j - 1)
                    || block(c, i, j - 1)
                    || block(c, i - 1, j)
                    || block(c, i, j));
        }
    }
    c.on = keep;
}

/// Where two cells meet only at a node (the other two cells at that node absent), drops
/// the upper one, until no such node is left: the core's boundary loops are then simple.
fn remove_pinches(c: &mut CoreCells) {
    loop {
        let mut changed = false;
        for j in 1..c.ny as i64 {
            for i in 1..c.nx as i64 {
                let (a, b) = (c.cell(i - 1, j - 1), c.cell(i, j - 1));
                let (d, e) = (c.cell(i - 1, j), c.cell(i, j));
                if a && e && !b && !d {
                    c.on[j as usize * c.nx + i as usize] = false;
                    changed = true;
                } else if b && d && !a && !e {
                    c.on[j as usize * c.nx + (i - 1) as usize] = false;
                    changed = true;
                }
            }
        }
        if !changed {
            return;
        }
    }
}

/// The boundary loops of the core as window node ids, each traversed with the core on its
/// left (a component's outer loop counter-clockwise, a hole of the core clockwise), in
/// order of their first node; `None` if a node carries two boundary edges (not simple).
fn boundary_loops(c: &CoreCells) -> Option<Vec<Vec<usize>>> {
    const NONE: usize = usize::MAX;
    let mut next = vec![NONE; (c.nx + 1) * (c.ny + 1)];
    let mut link = |from: usize, to: usize| -> bool {
        if next[from] != NONE {
            return false;
        }
        next[from] = to;
        true
    };
    for j in 0..c.ny {
        for i in 0..c.nx {
            let (ii, jj) = (i as i64, j as i64);
            if !c.cell(ii, jj) {
                continue;
            }
            let ok = (c.cell(ii, jj - 1) || link(c.node_id(i, j), c.node_id(i + 1, j)))
                && (c.cell(ii + 1, jj) || link(c.node_id(i + 1, j), c.node_id(i + 1, j + 1)))
                && (c.cell(ii, jj + 1) || link(c.node_id(i + 1, j + 1), c.node_id(i, j + 1)))
                && (c.cell(ii - 1, jj) || link(c.node_id(i, j + 1), c.node_id(i, j)));
            if !ok {
                return None;
            }
        }
    }
    let mut seen = vec![false; next.len()];
    let mut loops = Vec::new();
    for start in 0..next.len() {
        if next[start] == NONE || seen[start] {
            continue;
        }
        let mut l = Vec::new();
        let mut v = start;
        while !seen[v] {
            seen[v] = true;
            l.push(v);
            v = next[v];
            if v == NONE {
                return None;
            }
        }
        if v != start {
            return None;
        }
        loops.push(l);
    }
    Some(loops)
}

/// One zone of the face outside the core, and the global node of each of its loop nodes
/// (outer loop, then inner loops, in order).
struct Zone {
    domain: Domain,
    ids: Vec<u32>,
}

/// Meshes `domain` with a Cartesian core at angle `theta` (the module doc): the core's
/// quads, and every zone around it meshed by `mesh_zone` (the mesher itself, called with
/// the core turned off), stitched. `Ok(None)` when the face has no core worth having or a
/// zone could not be meshed (the caller then meshes the face without a core); the outcome
/// otherwise, its mesh with the domain's loop nodes first, exactly as given.
pub fn mesh_with_core(
    domain: &Domain,
    params: &MeshParams,
    theta: f64,
    mesh_zone: fn(&Domain, &MeshParams) -> Result<MeshOutcome>,
) -> Result<Option<MeshOutcome>> {
    mesh_with_core_within(domain, params, theta, mesh_zone, None)
}

/// [`mesh_with_core`], with `max_triangles` for a try whose mesh is only wanted with at
/// most that many triangles ([`super::core_variant`]): each zone is meshed once (no
/// [`ZONE_VARIANTS`]: on the example faces they cost three more meshings of a strip nearly
/// as costly as the face and changed no outcome of the try), and the meshing stops with
/// `Ok(None)` once the zones have more triangles than that.
pub fn mesh_with_core_within(
    domain: &Domain,
    params: &MeshParams,
    theta: f64,
    mesh_zone: fn(&Domain, &MeshParams) -> Result<MeshOutcome>,
    max_triangles: Option<usize>,
) -> Result<Option<MeshOutcome>> {
    let t_start = Instant::now();
    let eg = params.element_size;
    let loops: Vec<&[DVec2]> = domain.loops().collect();
    let clearance = (OUTER_CLEARANCE * eg, HOLE_CLEARANCE * eg);
    let Some(cells) = core_cells(&loops, eg, theta, clearance, params.core_min_share) else {
        return Ok(None);
    };
    let Some(boundary) = boundary_loops(&cells) else {
        return Ok(None);
    };

    // Global nodes: the domain's loop nodes, then the core's, then each zone's interior.
    let frozen = domain.loop_point_count();
    let mut nodes: Vec<DVec2> = loops.iter().flat_map(|l| l.iter().copied()).collect();
    let mut core_id = vec![u32::MAX; (cells.nx + 1) * (cells.ny + 1)];
    let mut elements: Vec<Element> = Vec::with_capacity(cells.count());
    for j in 0..=cells.ny {
        for i in 0..=cells.nx {
            let (ii, jj) = (i as i64, j as i64);
            let used = cells.cell(ii, jj)
                || cells.cell(ii - 1, jj)
                || cells.cell(ii, jj - 1)
                || cells.cell(ii - 1, jj - 1);
            if used {
                core_id[cells.node_id(i, j)] = nodes.len() as u32;
                nodes.push(cells.node(i, j));
            }
        }
    }
    for j in 0..cells.ny {
        for i in 0..cells.nx {
            if cells.cell(i as i64, j as i64) {
                elements.push([
                    core_id[cells.node_id(i, j)],
                    core_id[cells.node_id(i + 1, j)],
                    core_id[cells.node_id(i + 1, j + 1)],
                    core_id[cells.node_id(i, j + 1)],
                ]);
            }
        }
    }
    let core_quads = elements.len();

    // Core loops as positions and global ids; holes of the core become zones of their own.
    struct Pocket {
        outer: Vec<DVec2>,
        ids: Vec<u32>,
        area: f64,
    }
    let mut pockets: Vec<Pocket> = Vec::new();
    // Loops to place in a zone: (positions, global ids).
    let mut placed: Vec<(Vec<DVec2>, Vec<u32>)> = Vec::new();
    for l in &boundary {
        let pts: Vec<DVec2> = l.iter().map(|&v| nodes[core_id[v] as usize]).collect();
        let ids: Vec<u32> = l.iter().map(|&v| core_id[v]).collect();
        let area = signed_area(&pts);
        if area > 0.0 {
            placed.push((pts, ids));
        } else {
            pockets.push(Pocket {
                outer: pts.into_iter().rev().collect(),
                ids: ids.into_iter().rev().collect(),
                area: -area,
            });
        }
    }
    let mut offset = domain.outer.len() as u32;
    let mut holes: Vec<(Vec<DVec2>, Vec<u32>)> = Vec::new();
    for h in &domain.inner {
        let ids = (offset..offset + h.len() as u32).collect();
        offset += h.len() as u32;
        holes.push((h.clone(), ids));
    }
    holes.extend(placed);
    // Each loop goes to the smallest core hole that contains it, else to the main zone.
    let mut zone_of = Vec::with_capacity(holes.len());
    for (pts, _) in &holes {
        let p = pts[0];
        let mut best: Option<usize> = None;
        for (k, pk) in pockets.iter().enumerate() {
            if contains(&pk.outer, p) == Containment::Inside
                && best.is_none_or(|b| pk.area < pockets[b].area)
            {
                best = Some(k);
            }
        }
        zone_of.push(best);
    }
    let mut zones: Vec<Zone> = Vec::with_capacity(pockets.len() + 1);
    let mut main = Zone {
        domain: Domain {
            name: domain.name.clone(),
            outer: domain.outer.clone(),
            inner: Vec::new(),
        },
        ids: (0..domain.outer.len() as u32).collect(),
    };
    for ((pts, ids), z) in holes.iter().zip(&zone_of) {
        if z.is_none() {
            main.domain.inner.push(pts.clone());
            main.ids.extend_from_slice(ids);
        }
    }
    zones.push(main);
    for (k, pk) in pockets.iter().enumerate() {
        let mut z = Zone {
            domain: Domain {
                name: format!("{} core hole {k}", domain.name),
                outer: pk.outer.clone(),
                inner: Vec::new(),
            },
            ids: pk.ids.clone(),
        };
        for ((pts, ids), zk) in holes.iter().zip(&zone_of) {
            if *zk == Some(k) {
                z.domain.inner.push(pts.clone());
                z.ids.extend_from_slice(ids);
            }
        }
        zones.push(z);
    }
    let core_s = t_start.elapsed().as_secs_f64();

    let mut zone_params = *params;
    zone_params.cartesian_core = false;
    zone_params.pair_patches = false;
    zone_params.far_pairs = false;
    let mut stats = MeshStats {
        core_quads,
        ..MeshStats::default()
    };
    let mut times = PhaseTimes {
        placement_s: core_s,
        ..PhaseTimes::default()
    };
    let mut triangles = 0;
    for z in &zones {
        let out = match max_triangles {
            None => mesh_zone_best(&z.domain, &zone_params, mesh_zone),
            Some(_) => mesh_zone(&z.domain, &zone_params).ok(),
        };
        let Some(out) = out else {
            return Ok(None);
        };
        let m = &out.mesh;
        triangles += m.triangle_count();
        if max_triangles.is_some_and(|most| triangles > most) {
            return Ok(None);
        }
        // Every zone keeps its loop nodes first and bit for bit; anything else and the
        // stitching would not be conformal.
        let same = m.nodes.len() >= z.ids.len()
            && z.ids
                .iter()
                .enumerate()
                .all(|(k, &g)| m.nodes[k].to_array() == nodes[g as usize].to_array());
        if !same {
            return Ok(None);
        }
        let mut map: Vec<u32> = z.ids.clone();
        for &p in &m.nodes[z.ids.len()..] {
            map.push(nodes.len() as u32);
            nodes.push(p);
        }
        for e in &m.elements {
            let mut g = *e;
            for k in g.iter_mut().take(super::corner_count(e)) {
                *k = map[*k as usize];
            }
            elements.push(g);
        }
        add_stats(&mut stats, &out.stats);
        times.placement_s += out.times.placement_s;
        times.triangulation_s += out.times.triangulation_s;
        times.recombination_s += out.times.recombination_s;
        times.smoothing_s += out.times.smoothing_s;
    }
    if nodes.len() >= super::NO_NODE as usize {
        return Ok(None);
    }
    let loop_sizes: Vec<usize> = loops.iter().map(|l| l.len()).collect();
    let short = short_loop_segments(&nodes, &loop_sizes, eg);
    stats.min_length = min_length_failures(&nodes, &elements, &short, frozen, eg);
    stats.loop_nodes = frozen;
    stats.interior_points = nodes.len() - frozen;
    times.total_s = t_start.elapsed().as_secs_f64();
    let mesh = domain.mesh(eg, nodes, elements);
    Ok(Some(MeshOutcome { mesh, stats, times }))
}

/// Row variants tried on a zone that comes out with triangles: (paved row, row depth in
/// Eg). Without the row, the strip along a loop takes the lattice's own points, which
/// along a side parallel to the axis are rows of the lattice.
const ZONE_VARIANTS: [(bool, f64); 3] = [(false, 1.0), (true, 1.2), (true, 0.8)];

/// A zone's mesh. Between frozen loops on both sides, a zone's triangles can pair only
/// with its own, and whether a strip's layers pair up depends on the row points' count, so
/// a zone with triangles is meshed again with other rows ([`ZONE_VARIANTS`]) and the mesh
/// kept that has no more triangles and no more failing elements than the best before it,
/// and fewer of one (the first on a tie). Zones are the thin strips the core leaves, a
/// fraction of the face, so a try costs a fraction of a meshing. `None` if the zone cannot
/// be meshed.
fn mesh_zone_best(
    domain: &Domain,
    params: &MeshParams,
    mesh_zone: fn(&Domain, &MeshParams) -> Result<MeshOutcome>,
) -> Option<MeshOutcome> {
    let first = mesh_zone(domain, params).ok()?;
    if first.mesh.triangle_count() == 0 {
        return Some(first);
    }
    let th = crate::quality::Thresholds::default();
    let score = |m: &Mesh| {
        let failing = crate::quality::element_failures(m, &th)
            .iter()
            .filter(|&&f| f != 0)
            .count();
        (m.triangle_count(), failing)
    };
    let mut best_score = score(&first.mesh);
    // Every try's time is the zone's time: the phases then add up to the total.
    let mut spent = first.times;
    let mut best = first;
    for (paved, depth) in ZONE_VARIANTS {
        let mut p = *params;
        p.paved_row = paved;
        p.row_depth = depth;
        let Ok(out) = mesh_zone(domain, &p) else {
            continue;
        };
        spent.placement_s += out.times.placement_s;
        spent.triangulation_s += out.times.triangulation_s;
        spent.recombination_s += out.times.recombination_s;
        spent.smoothing_s += out.times.smoothing_s;
        spent.total_s += out.times.total_s;
        let s = score(&out.mesh);
        // Fewer triangles and no more failing elements, or fewer failing elements and no
        // more triangles: a triangle is never traded for a failing element, nor back.
        if s.0 <= best_score.0 && s.1 <= best_score.1 && s != best_score {
            best_score = s;
            best = out;
            if s.0 == 0 {
                break;
            }
        }
    }
    best.times = spent;
    Some(best)
}

/// Adds a zone's counters to the face's.
fn add_stats(s: &mut MeshStats, z: &MeshStats) {
    s.cdt_triangles += z.cdt_triangles;
    s.recombine.quads += z.recombine.quads;
    s.recombine.triangles += z.recombine.triangles;
    s.recombine.greedy_pairs += z.recombine.greedy_pairs;
    s.recombine.augmentations += z.recombine.augmentations;
    s.recombine.parity_moved |= z.recombine.parity_moved;
    s.recombine.fixed_reflex += z.recombine.fixed_reflex;
    s.smooth.sweeps += z.smooth.sweeps;
    s.smooth.moves += z.smooth.moves;
    s.transfinite |= z.transfinite;
    s.merged_triangle_pairs += z.merged_triangle_pairs;
    s.optimized_nodes += z.optimized_nodes;
    s.valence.collapses += z.valence.collapses;
    s.valence.rotations += z.valence.rotations;
    s.orthogonal.sweeps += z.orthogonal.sweeps;
    s.orthogonal.moves += z.orthogonal.moves;
    s.gate_splits += z.gate_splits;
    s.doublets += z.doublets;
    s.relocation_steps += z.relocation_steps;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::check::check_mesh;
    use crate::mesh::test_loops::{circle, rect};
    use crate::mesh::{mesh_domain, Direction};

    /// A window of cells from rows of '#' (core) and '.' (not), bottom row first.
    fn pattern(rows: &[&str]) -> CoreCells {
        let (nx, ny) = (rows[0].len(), rows.len());
        CoreCells {
            anchor: DVec2::ZERO,
            e1: DVec2::X,
            e2: DVec2::Y,
            h: 1.0,
            i0: 0,
            j0: 0,
            nx,
            ny,
            on: rows
                .iter()
                .flat_map(|r| r.chars().map(|c| c == '#'))
                .collect(),
        }
    }

    #[test]
    fn a_square_face_gets_the_cells_past_the_clearance() {
        // (No share asked here: the 16 x 16 cells are 64 % of the face.)
        // 20 x 20, nodes every 1: lattice nodes at least 1.5 from the sides are 2..=18,
        // so the core is the 16 x 16 cells between them.
        let sq = rect(20.0, 20.0, 1.0);
        let cells = core_cells(&[&sq], 1.0, 0.0, (1.5, 2.0), 0.0).unwrap();
        assert_eq!(cells.count(), 256);
        let loops = boundary_loops(&cells).unwrap();
        assert_eq!(loops.len(), 1);
        assert_eq!(loops[0].len(), 64);
        // Too small a face has no core, nor one asked to cover more than it can.
        let small = rect(5.0, 5.0, 1.0);
        assert!(core_cells(&[&small], 1.0, 0.0, (1.5, 2.0), 0.0).is_none());
        assert!(core_cells(&[&sq], 1.0, 0.0, (1.5, 2.0), 0.65).is_none());
        // A 40 x 5 strip could hold a core of 36 x 1 cells, far from 80 % of it: refused
        // before any lattice work (half its perimeter times 1.5 is 67 of its 200).
        let strip = rect(40.0, 5.0, 1.0);
        assert!(core_cells(&[&strip], 1.0, 0.0, (1.5, 2.0), 0.8).is_none());
    }

    #[test]
    fn thin_arms_and_pinches_are_dropped() {
        let mut c = pattern(&["##...", "##...", "..###", "..###", "..###"]);
        // The 2 x 2 block and the 3 x 3 block meet only at node (2, 2).
        remove_pinches(&mut c);
        assert!(boundary_loops(&c).is_some());
        assert_eq!(c.count(), 12);
        let mut arm = pattern(&["####", "####", "#...", "#..."]);
        keep_full_blocks(&mut arm);
        // The arm one cell wide (column 0 of the top two rows) goes, the 2 x 4 block stays.
        assert_eq!(arm.count(), 8);
        assert!(!arm.cell(0, 2) && !arm.cell(0, 3));
    }

    #[test]
    fn a_ring_of_cells_has_a_clockwise_hole_loop() {
        let c = pattern(&["####", "#..#", "#..#", "####"]);
        let loops = boundary_loops(&c).unwrap();
        assert_eq!(loops.len(), 2);
        let area = |l: &Vec<usize>| {
            let p: Vec<DVec2> = l
                .iter()
                .map(|&v| DVec2::new((v % 5) as f64, (v / 5) as f64))
                .collect();
            signed_area(&p)
        };
        assert_eq!(area(&loops[0]), 16.0);
        assert_eq!(area(&loops[1]), -4.0);
    }

    fn plate() -> Domain {
        // Two holes: one well inside (a zone of its own inside the core) and one near the
        // edge (in the main zone); the core covers about 90 % of it.
        Domain {
            name: "plate".into(),
            outer: rect(400.0, 300.0, 5.0),
            inner: vec![
                circle(DVec2::new(200.0, 150.0), 6.0, 12),
                circle(DVec2::new(12.0, 12.0), 4.0, 8),
            ],
        }
    }

    #[test]
    fn core_and_zones_stitch_into_a_valid_mesh() {
        let domain = plate();
        let mut p = MeshParams::new(5.0);
        p.cartesian_core = true;
        p.direction = Direction::Axis(0.0);
        let out = mesh_domain(&domain, &p).unwrap();
        check_mesh(&domain.to_face(5.0), &out.mesh).unwrap();
        assert!(out.stats.core_quads > 4000, "{:?}", out.stats);
        let n = domain.loop_point_count();
        assert_eq!(out.mesh.nodes[..domain.outer.len()], domain.outer[..]);
        assert_eq!(
            out.mesh.nodes[domain.outer.len()..n],
            domain.inner.concat()[..]
        );
        // The core's quads are the lattice's squares, exactly.
        for e in &out.mesh.elements[..out.stats.core_quads] {
            let c: Vec<DVec2> = e.iter().map(|&k| out.mesh.nodes[k as usize]).collect();
            for k in 0..4 {
                let edge = c[(k + 1) % 4] - c[k];
                assert!((edge.length() - 5.0).abs() < 1e-9, "{c:?}");
                let next = c[(k + 2) % 4] - c[(k + 1) % 4];
                assert!(edge.dot(next).abs() < 1e-9, "{c:?}");
            }
        }
        // Same input, same mesh.
        assert_eq!(mesh_domain(&domain, &p).unwrap().mesh, out.mesh);
    }

    #[test]
    fn the_core_squares_the_plate() {
        // On this plate the core leaves fewer triangles (0 against 4) than the lattice that
        // smoothing bends round the holes. It used to leave a higher condition number
        // (eq. 18: 0.9965 against 0.9961) and as many right-angled elements (M_ang 0.9890
        // against 0.9892); since the shear relaxation (mesh::shear) the lattice's are a
        // little higher (0.9968, M_ang 0.9910 against the core's 0.9900), and since the
        // near-square lift (mesh::lift, session 14) M_ang 0.9921: the core is pinned
        // within 0.0005 and 0.0025 of them.
        let domain = plate();
        let mut p = MeshParams::new(5.0);
        p.direction = Direction::Axis(0.0);
        p.cartesian_core = false;
        let without = mesh_domain(&domain, &p).unwrap();
        p.cartesian_core = true;
        let with = mesh_domain(&domain, &p).unwrap();
        check_mesh(&domain.to_face(5.0), &without.mesh).unwrap();
        check_mesh(&domain.to_face(5.0), &with.mesh).unwrap();
        assert_eq!(without.stats.core_quads, 0);
        let report = |m: &Mesh| crate::quality::evaluate(m, &crate::quality::Thresholds::default());
        let (a, b) = (report(&without.mesh), report(&with.mesh));
        let (ca, cb) = (a.condition_number.unwrap(), b.condition_number.unwrap());
        assert!(
            cb > ca - 0.0005,
            "condition number without the core {ca:.5}, with {cb:.5}"
        );
        let (ta, tb) = (without.mesh.triangle_count(), with.mesh.triangle_count());
        assert!(tb < ta, "triangles without the core {ta}, with {tb}");
        let m_ang = |r: &crate::quality::report::QualityReport| r.condition_terms.unwrap().angle;
        let (ma, mb) = (m_ang(&a), m_ang(&b));
        assert!(
            mb > ma - 0.0025,
            "M_ang without the core {ma:.4}, with {mb:.4}"
        );
    }

    #[test]
    fn no_core_on_a_cross_field() {
        let domain = plate();
        let field = |_: DVec2| 0.0;
        let mut p = MeshParams::new(5.0);
        p.cartesian_core = true;
        p.direction = Direction::Field(&field);
        let out = mesh_domain(&domain, &p).unwrap();
        check_mesh(&domain.to_face(5.0), &out.mesh).unwrap();
        assert_eq!(out.stats.core_quads, 0);
    }
}
