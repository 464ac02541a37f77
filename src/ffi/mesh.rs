//! `bxi_mesh`: a mesh made by `bxi_mesh_face`, or a host's own mesh handed in for its
//! quality report. Data comes out by copy into caller buffers sized from the count calls.

use super::boundary::{copy_out, input, need_out, write_out, Fail, FfiResult};
use super::face::{bxi_face, face_of};
use super::handle::{self, Handle};
use super::options::{bxi_options, options_or_default};
use super::status::bxi_status;
use super::surface::mesh_with_surface;
use crate::field::DirectionReport;
use crate::imprint::HoleReport;
use crate::mesh::{Element, Mesh};
use crate::metric::MetricReport;
use crate::pipeline::{FaceMesh, Timing, ZoneReport};
use glam::DVec2;
use std::sync::Arc;

/// A shell mesh in the face's parameter space: nodes (u, v), elements of 4 node slots
/// counter-clockwise (`UINT32_MAX` in the 4th slot of a triangle), a zone per element, and
/// the node of each outer-loop point.
///
/// - Created by `bxi_mesh_face` or `bxi_mesh_new_from_arrays`; freed by the caller with
///   `bxi_mesh_free`, exactly once. Independent of the face and options it was made from.
/// - Immutable: any number of threads may read one mesh at the same time.
pub struct bxi_mesh {
    _private: [u8; 0],
}

/// A mesh and, when `bxi_mesh_face` made it, what the pipeline reported about its holes and
/// zones (empty for a host's own mesh).
pub(crate) struct MeshHandle {
    pub mesh: Mesh,
    pub holes: Vec<HoleReport>,
    pub zones: Vec<ZoneReport>,
    /// How the mesh-flow direction was chosen; None for a host's own mesh.
    pub direction: Option<DirectionReport>,
    /// Seconds per phase; None for a host's own mesh.
    pub timing: Option<Timing>,
    /// The surface map's metric; None without a map.
    pub surface_metric: Option<MetricReport>,
}

impl MeshHandle {
    fn bare(mesh: Mesh) -> MeshHandle {
        MeshHandle {
            mesh,
            holes: Vec::new(),
            zones: Vec::new(),
            direction: None,
            timing: None,
            surface_metric: None,
        }
    }

    /// What the C API keeps of a meshed face.
    pub(crate) fn of_face_mesh(m: FaceMesh) -> MeshHandle {
        MeshHandle {
            mesh: m.mesh,
            holes: m.holes,
            zones: m.zones,
            direction: Some(m.direction),
            timing: Some(m.timing),
            surface_metric: m.surface_metric,
        }
    }
}

impl Handle for MeshHandle {
    type C = bxi_mesh;
    const C_NAME: &'static str = "bxi_mesh";
}

pub(crate) fn mesh_of(mesh: *const bxi_mesh) -> FfiResult<Arc<MeshHandle>> {
    handle::get::<MeshHandle>(mesh, "mesh")
}

/// Meshes a face: validation first (same statuses as `bxi_face_validate`), then direction,
/// imprinting, washer templates, the quad-dominant mesher and assembly, and the assembled
/// mesh is checked by the invariant checker before it is handed out. A stage that does not
/// exist yet answers `BXI_STATUS_NOT_IMPLEMENTED`, a mesh that fails the checker
/// `BXI_STATUS_MESHING_FAILED`; there is never a partial or made-up mesh. Hole reports and
/// zone loops come with the mesh (`bxi_mesh_hole_report`, `bxi_mesh_zone_info`).
///
/// With a surface map (`bxi_face_set_surface_mesh` or `bxi_face_set_surface_callback`)
/// the nodes also get 3D coordinates (`bxi_mesh_copy_xyz`) and the quality report is
/// measured in 3D; a node the map does not cover, a callback that returns non-zero or a
/// non-finite point is `BXI_STATUS_INVALID_SURFACE` and no mesh. The callback is called on
/// this thread.
///
/// - `options`: NULL means defaults.
/// - `mesh_out`: required; receives the mesh on success (the caller frees it).
#[no_mangle]
pub extern "C" fn bxi_mesh_face(
    face: *const bxi_face,
    options: *const bxi_options,
    mesh_out: *mut *mut bxi_mesh,
) -> bxi_status {
    ffi_guard!("bxi_mesh_face", {
        need_out(mesh_out, "mesh_out")?;
        let (face, callback) = face_of(face, "face")?;
        let options = options_or_default(options)?;
        let meshed = mesh_with_surface(&face, callback.as_ref(), &options)?;
        let h = handle::insert(MeshHandle::of_face_mesh(meshed))?;
        // SAFETY: checked non-NULL at the start.
        unsafe { write_out(mesh_out, h, "mesh_out") }
    })
}

/// Makes a mesh from a host's arrays, for its quality report. Checked: finite nodes, every
/// element of 3 or 4 distinct existing nodes (`BXI_STATUS_NON_FINITE_NODE`,
/// `BXI_STATUS_INVALID_ELEMENT`, naming the node or element). Orientation and conformity
/// are not required: the quality report counts inverted elements.
///
/// - `element_size`: Eg the quality thresholds scale with; finite and > 0.
/// - `uv`: `node_count` interleaved (u, v) pairs; NULL only when `node_count` is 0.
/// - `elements`: `element_count` * 4 node indices, `UINT32_MAX` in the 4th slot of a
///   triangle; NULL only when `element_count` is 0.
/// - `mesh_out`: required; receives the mesh on success (the caller frees it).
///
/// The mesh has no zones and no outer nodes (their counts are 0).
#[no_mangle]
pub extern "C" fn bxi_mesh_new_from_arrays(
    element_size: f64,
    uv: *const f64,
    node_count: usize,
    elements: *const u32,
    element_count: usize,
    mesh_out: *mut *mut bxi_mesh,
) -> bxi_status {
    ffi_guard!("bxi_mesh_new_from_arrays", {
        need_out(mesh_out, "mesh_out")?;
        let too_many = |what: &str, n: usize| Fail::invalid(format!("{what} {n} is too large"));
        let uv_len = node_count
            .checked_mul(2)
            .ok_or_else(|| too_many("node_count", node_count))?;
        let el_len = element_count
            .checked_mul(4)
            .ok_or_else(|| too_many("element_count", element_count))?;
        // SAFETY: as documented, the arrays hold these many values.
        let uv = unsafe { input(uv, uv_len, "uv") }?;
        // SAFETY: as above.
        let el = unsafe { input(elements, el_len, "elements") }?;
        let nodes: Vec<DVec2> = uv.chunks_exact(2).map(|p| DVec2::new(p[0], p[1])).collect();
        let elements: Vec<Element> = el
            .chunks_exact(4)
            .map(|e| [e[0], e[1], e[2], e[3]])
            .collect();
        let mesh = Mesh::from_parts(element_size, nodes, elements)?;
        let h = handle::insert(MeshHandle::bare(mesh))?;
        // SAFETY: checked non-NULL at the start.
        unsafe { write_out(mesh_out, h, "mesh_out") }
    })
}

/// Frees a mesh. NULL is a no-op; a freed or foreign handle changes nothing and sets the
/// last error.
#[no_mangle]
pub extern "C" fn bxi_mesh_free(mesh: *mut bxi_mesh) {
    ffi_guard!("bxi_mesh_free", {
        handle::remove::<MeshHandle>(mesh, "mesh")
    });
}

/// Number of nodes (0 on a bad handle, which sets the last error).
#[no_mangle]
pub extern "C" fn bxi_mesh_node_count(mesh: *const bxi_mesh) -> usize {
    ffi_guard!("bxi_mesh_node_count", fallback = 0, {
        Ok(mesh_of(mesh)?.mesh.nodes.len())
    })
}

/// Number of elements (0 on a bad handle, which sets the last error).
#[no_mangle]
pub extern "C" fn bxi_mesh_element_count(mesh: *const bxi_mesh) -> usize {
    ffi_guard!("bxi_mesh_element_count", fallback = 0, {
        Ok(mesh_of(mesh)?.mesh.elements.len())
    })
}

/// Number of zones (box-with-hole faces, washer rings and the boolean face; zone ids run 0
/// to count - 1; `bxi_mesh_zone_info` tells what each is).
/// 0 for a mesh without zones (one from `bxi_mesh_new_from_arrays`) and on a bad handle,
/// which sets the last error.
#[no_mangle]
pub extern "C" fn bxi_mesh_zone_count(mesh: *const bxi_mesh) -> usize {
    ffi_guard!("bxi_mesh_zone_count", fallback = 0, {
        let m = mesh_of(mesh)?;
        let from_elements = m
            .mesh
            .element_zone
            .iter()
            .max()
            .map_or(0, |&z| z as usize + 1);
        Ok(m.zones.len().max(from_elements))
    })
}

/// Number of outer-loop nodes `bxi_mesh_copy_outer_nodes` writes (the face's outer-loop
/// point count; 0 for a mesh without a face, and on a bad handle, which sets the last error).
#[no_mangle]
pub extern "C" fn bxi_mesh_outer_node_count(mesh: *const bxi_mesh) -> usize {
    ffi_guard!("bxi_mesh_outer_node_count", fallback = 0, {
        Ok(mesh_of(mesh)?.mesh.outer_nodes.len())
    })
}

/// Copies the nodes as interleaved (u, v): 2 * `bxi_mesh_node_count` doubles.
///
/// - `buf`: at least that many doubles; NULL only when `buf_len` is 0.
/// - `buf_len`: capacity of `buf` in doubles; shorter is `BXI_STATUS_BUFFER_TOO_SMALL`,
///   and then nothing is written (neither `buf` nor `*written_out`).
/// - `written_out`: required; receives the number of doubles written.
#[no_mangle]
pub extern "C" fn bxi_mesh_copy_nodes(
    mesh: *const bxi_mesh,
    buf: *mut f64,
    buf_len: usize,
    written_out: *mut usize,
) -> bxi_status {
    ffi_guard!("bxi_mesh_copy_nodes", {
        need_out(written_out, "written_out")?;
        let m = mesh_of(mesh)?;
        let flat: Vec<f64> = m.mesh.nodes.iter().flat_map(|p| [p.x, p.y]).collect();
        // SAFETY: as documented.
        unsafe { copy_out(&flat, buf, buf_len, written_out, "nodes") }
    })
}

/// Copies the elements: 4 * `bxi_mesh_element_count` node indices, counter-clockwise,
/// `UINT32_MAX` in the 4th slot of a triangle. Buffer rules as `bxi_mesh_copy_nodes`
/// (`buf_len` counts `uint32_t`s).
#[no_mangle]
pub extern "C" fn bxi_mesh_copy_elements(
    mesh: *const bxi_mesh,
    buf: *mut u32,
    buf_len: usize,
    written_out: *mut usize,
) -> bxi_status {
    ffi_guard!("bxi_mesh_copy_elements", {
        need_out(written_out, "written_out")?;
        let m = mesh_of(mesh)?;
        let flat: Vec<u32> = m.mesh.elements.iter().flatten().copied().collect();
        // SAFETY: as documented.
        unsafe { copy_out(&flat, buf, buf_len, written_out, "elements") }
    })
}

/// Copies the zone id of each element: `bxi_mesh_element_count` values when the mesh has
/// zones, none (`*written_out` = 0) when `bxi_mesh_zone_count` is 0. Buffer rules as
/// `bxi_mesh_copy_nodes` (`buf_len` counts `uint32_t`s).
#[no_mangle]
pub extern "C" fn bxi_mesh_copy_element_zones(
    mesh: *const bxi_mesh,
    buf: *mut u32,
    buf_len: usize,
    written_out: *mut usize,
) -> bxi_status {
    ffi_guard!("bxi_mesh_copy_element_zones", {
        need_out(written_out, "written_out")?;
        let m = mesh_of(mesh)?;
        // SAFETY: as documented.
        unsafe {
            copy_out(
                &m.mesh.element_zone,
                buf,
                buf_len,
                written_out,
                "element zones",
            )
        }
    })
}

/// Copies the node index of each outer-loop point, in input order:
/// `bxi_mesh_outer_node_count` values. Buffer rules as `bxi_mesh_copy_nodes` (`buf_len`
/// counts `uint32_t`s).
#[no_mangle]
pub extern "C" fn bxi_mesh_copy_outer_nodes(
    mesh: *const bxi_mesh,
    buf: *mut u32,
    buf_len: usize,
    written_out: *mut usize,
) -> bxi_status {
    ffi_guard!("bxi_mesh_copy_outer_nodes", {
        need_out(written_out, "written_out")?;
        let m = mesh_of(mesh)?;
        // SAFETY: as documented.
        unsafe {
            copy_out(
                &m.mesh.outer_nodes,
                buf,
                buf_len,
                written_out,
                "outer nodes",
            )
        }
    })
}

/// Whether the mesh has 3D node coordinates: a mesh of a face with a surface map. False for
/// a 2D mesh and on a bad handle (which sets the last error).
#[no_mangle]
pub extern "C" fn bxi_mesh_has_xyz(mesh: *const bxi_mesh) -> bool {
    ffi_guard!("bxi_mesh_has_xyz", fallback = false, {
        Ok(mesh_of(mesh)?.mesh.xyz.is_some())
    })
}

/// Copies the 3D node coordinates as interleaved (x, y, z): 3 * `bxi_mesh_node_count`
/// doubles when `bxi_mesh_has_xyz`, none (`*written_out` = 0) for a 2D mesh. Buffer rules as
/// `bxi_mesh_copy_nodes` (`buf_len` counts doubles).
#[no_mangle]
pub extern "C" fn bxi_mesh_copy_xyz(
    mesh: *const bxi_mesh,
    buf: *mut f64,
    buf_len: usize,
    written_out: *mut usize,
) -> bxi_status {
    ffi_guard!("bxi_mesh_copy_xyz", {
        need_out(written_out, "written_out")?;
        let m = mesh_of(mesh)?;
        let flat: Vec<f64> = m
            .mesh
            .xyz
            .iter()
            .flatten()
            .flat_map(|p| p.to_array())
            .collect();
        // SAFETY: as documented.
        unsafe { copy_out(&flat, buf, buf_len, written_out, "xyz coordinates") }
    })
}
