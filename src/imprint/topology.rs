//! Virtual topology (paper sections 3.1 and 3.3): virtual vertices, edges and faces that mark
//! out the zones of a face in its parameter space without touching its geometry. Each
//! virtual edge owns its discretization, and a zone's loop is a chain of edges, so the two
//! zones on either side of a box side see the very same nodes: conformity by construction.

use glam::DVec2;

#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum VertexKind {
    /// Point 0 of the host outer loop (the loop is one closed virtual edge).
    OuterStart,
    /// Point 0 of a hole kept as the host gave it.
    HoleStart { hole: usize },
    /// The ghost of a clocked washer hole's geometry vertex: the first of its new nodes.
    HoleGhost { hole: usize },
    /// Corner `corner` (0..4, counter-clockwise from the box's (-, -) corner) of a box.
    BoxCorner { hole: usize, corner: usize },
    /// First node of the outer ring of a ring-only washer.
    RingStart { hole: usize },
}

#[derive(Debug, Clone, PartialEq)]
pub struct VirtualVertex {
    pub kind: VertexKind,
    pub at: DVec2,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum EdgeKind {
    Outer,
    /// A hole loop (input points, or the clocked washer-hole nodes).
    Hole {
        hole: usize,
    },
    BoxSide {
        hole: usize,
        side: usize,
    },
    /// The outer ring of a ring-only washer, shared by its ring zone and the boolean face.
    RingOuter {
        hole: usize,
    },
}

/// A virtual edge from `start` to `end` (equal for a closed loop edge). `points` is its
/// discretization from start towards end, both ends included for an open edge; a closed
/// edge lists each of its nodes once, starting at the vertex.
#[derive(Debug, Clone, PartialEq)]
pub struct VirtualEdge {
    pub kind: EdgeKind,
    pub start: usize,
    pub end: usize,
    pub points: Vec<DVec2>,
}

impl VirtualEdge {
    pub fn is_closed(&self) -> bool {
        self.start == self.end
    }

    /// Number of mesh segments on the edge.
    pub fn segments(&self) -> usize {
        if self.is_closed() {
            self.points.len()
        } else {
            self.points.len() - 1
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum ZoneKind {
    /// One per imprinted box: the box loop outside, the hole loop inside.
    BoxWithHole,
    /// The rest of the face: the outer loop, every box loop and every other hole inside.
    Boolean,
    /// The washer rings of a ring-only hole: its outer ring outside, the hole inside.
    WasherRing,
}

impl ZoneKind {
    /// The name used in the mesh file's `zones[].kind`.
    pub fn name(self) -> &'static str {
        match self {
            ZoneKind::BoxWithHole => "box_with_hole",
            ZoneKind::Boolean => "boolean",
            ZoneKind::WasherRing => "washer_ring",
        }
    }
}

/// One use of an edge in a loop; `reversed` walks it from end to start.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EdgeUse {
    pub edge: usize,
    pub reversed: bool,
}

/// A virtual face. `loops[0]` is its outer boundary (counter-clockwise), the rest its
/// inner loops (clockwise), so that the face lies to the left of every edge use.
#[derive(Debug, Clone, PartialEq)]
pub struct VirtualFace {
    pub kind: ZoneKind,
    /// The hole a box-with-hole face belongs to.
    pub hole: Option<usize>,
    pub loops: Vec<Vec<EdgeUse>>,
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct VirtualTopology {
    pub vertices: Vec<VirtualVertex>,
    pub edges: Vec<VirtualEdge>,
    pub faces: Vec<VirtualFace>,
}

impl VirtualTopology {
    pub fn add_vertex(&mut self, kind: VertexKind, at: DVec2) -> usize {
        self.vertices.push(VirtualVertex { kind, at });
        self.vertices.len() - 1
    }

    pub fn add_edge(
        &mut self,
        kind: EdgeKind,
        start: usize,
        end: usize,
        points: Vec<DVec2>,
    ) -> usize {
        self.edges.push(VirtualEdge {
            kind,
            start,
            end,
            points,
        });
        self.edges.len() - 1
    }

    /// The nodes of one loop of a face, in the loop's direction, each once.
    pub fn loop_points(&self, face: usize, lp: usize) -> Vec<DVec2> {
        let mut out = Vec::new();
        for u in &self.faces[face].loops[lp] {
            let e = &self.edges[u.edge];
            if e.is_closed() {
                if u.reversed {
                    out.push(e.points[0]);
                    out.extend(e.points[1..].iter().rev());
                } else {
                    out.extend(e.points.iter());
                }
            } else if u.reversed {
                out.extend(e.points[1..].iter().rev());
            } else {
                out.extend(e.points[..e.points.len() - 1].iter());
            }
        }
        out
    }

    /// The strict Euler check: every loop is a closed chain of edges whose discretizations
    /// meet at their vertices; every outer-loop and hole edge bounds one face and every box
    /// side two, once in each direction; and V - E + sum over faces of (1 - inner loops)
    /// equals 1 - (holes of the input face), the Euler characteristic of the face.
    pub fn euler_check(&self, input_holes: usize) -> Result<(), String> {
        for (fi, f) in self.faces.iter().enumerate() {
            if f.loops.is_empty() {
                return Err(format!("zone {fi} has no loop"));
            }
            for (li, lp) in f.loops.iter().enumerate() {
                if lp.is_empty() {
                    return Err(format!("zone {fi} loop {li} is empty"));
                }
                for k in 0..lp.len() {
                    let (a, b) = (lp[k], lp[(k + 1) % lp.len()]);
                    let end = self.use_end(a);
                    let start = self.use_start(b);
                    if end != start {
                        return Err(format!(
                            "zone {fi} loop {li}: edge {} ends at vertex {end} but edge {} starts at vertex {start}",
                            a.edge, b.edge
                        ));
                    }
                }
            }
        }
        // Uses of every edge, counted in one pass over the loops.
        let mut uses = vec![(0usize, 0usize); self.edges.len()];
        for u in self.faces.iter().flat_map(|f| f.loops.iter().flatten()) {
            let Some(c) = uses.get_mut(u.edge) else {
                return Err(format!("a loop uses edge {}, which does not exist", u.edge));
            };
            if u.reversed {
                c.1 += 1;
            } else {
                c.0 += 1;
            }
        }
        for (ei, e) in self.edges.iter().enumerate() {
            let need = if e.is_closed() { 1 } else { 2 };
            if e.points.len() < need {
                return Err(format!("edge {ei} has {} points", e.points.len()));
            }
            if !e.is_closed() {
                let (s, t) = (self.vertices[e.start].at, self.vertices[e.end].at);
                if e.points[0] != s || e.points[e.points.len() - 1] != t {
                    return Err(format!(
                        "edge {ei}: its discretization does not end at its vertices"
                    ));
                }
            } else if e.points[0] != self.vertices[e.start].at {
                return Err(format!("closed edge {ei} does not start at its vertex"));
            }
            let (fwd, bwd) = uses[ei];
            let ok = match e.kind {
                EdgeKind::Outer | EdgeKind::Hole { .. } => fwd + bwd == 1,
                EdgeKind::BoxSide { .. } | EdgeKind::RingOuter { .. } => fwd == 1 && bwd == 1,
            };
            if !ok {
                return Err(format!(
                    "edge {ei} ({:?}) is used {fwd} time(s) forward and {bwd} reversed",
                    e.kind
                ));
            }
        }
        let v = self.vertices.len() as i64;
        let e = self.edges.len() as i64;
        let faces: i64 = self
            .faces
            .iter()
            .map(|f| 1 - (f.loops.len() as i64 - 1))
            .sum();
        let chi = v - e + faces;
        let expected = 1 - input_holes as i64;
        if chi != expected {
            return Err(format!(
                "Euler characteristic V - E + F = {v} - {e} + {faces} = {chi}, expected {expected}"
            ));
        }
        Ok(())
    }

    fn use_start(&self, u: EdgeUse) -> usize {
        let e = &self.edges[u.edge];
        if u.reversed {
            e.end
        } else {
            e.start
        }
    }

    fn use_end(&self, u: EdgeUse) -> usize {
        let e = &self.edges[u.edge];
        if u.reversed {
            e.start
        } else {
            e.end
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A square face with one box-with-hole zone: the smallest complete decomposition.
    fn one_box() -> VirtualTopology {
        let mut t = VirtualTopology::default();
        let outer = [
            DVec2::new(0., 0.),
            DVec2::new(10., 0.),
            DVec2::new(10., 10.),
            DVec2::new(0., 10.),
        ];
        let vo = t.add_vertex(VertexKind::OuterStart, outer[0]);
        let eo = t.add_edge(EdgeKind::Outer, vo, vo, outer.to_vec());
        let corners = [
            DVec2::new(3., 3.),
            DVec2::new(7., 3.),
            DVec2::new(7., 7.),
            DVec2::new(3., 7.),
        ];
        let vc: Vec<usize> = (0..4)
            .map(|k| t.add_vertex(VertexKind::BoxCorner { hole: 0, corner: k }, corners[k]))
            .collect();
        let sides: Vec<usize> = (0..4)
            .map(|k| {
                let (a, b) = (corners[k], corners[(k + 1) % 4]);
                t.add_edge(
                    EdgeKind::BoxSide { hole: 0, side: k },
                    vc[k],
                    vc[(k + 1) % 4],
                    vec![a, (a + b) / 2.0, b],
                )
            })
            .collect();
        let hole: Vec<DVec2> = (0..8)
            .map(|i| {
                let a = i as f64 * std::f64::consts::TAU / 8.0;
                DVec2::new(5.0, 5.0) + DVec2::new(a.cos(), a.sin())
            })
            .collect();
        let vh = t.add_vertex(VertexKind::HoleGhost { hole: 0 }, hole[0]);
        let eh = t.add_edge(EdgeKind::Hole { hole: 0 }, vh, vh, hole);
        let fwd = |e| EdgeUse {
            edge: e,
            reversed: false,
        };
        let bwd = |e| EdgeUse {
            edge: e,
            reversed: true,
        };
        t.faces.push(VirtualFace {
            kind: ZoneKind::BoxWithHole,
            hole: Some(0),
            loops: vec![sides.iter().map(|&e| fwd(e)).collect(), vec![bwd(eh)]],
        });
        t.faces.push(VirtualFace {
            kind: ZoneKind::Boolean,
            hole: None,
            loops: vec![vec![fwd(eo)], sides.iter().rev().map(|&e| bwd(e)).collect()],
        });
        t
    }

    #[test]
    fn one_box_passes_euler_and_shares_nodes() {
        let t = one_box();
        t.euler_check(1).unwrap();
        let inside = t.loop_points(0, 0);
        let mut outside = t.loop_points(1, 1);
        assert_eq!(inside.len(), 8);
        outside.reverse();
        // The same 8 box nodes, bit for bit, seen from both zones.
        let at = outside.iter().position(|p| *p == inside[0]).unwrap();
        outside.rotate_left(at);
        assert_eq!(inside, outside);
    }

    #[test]
    fn broken_topologies_are_caught() {
        let mut t = one_box();
        t.faces[1].loops[1].pop();
        assert!(t.euler_check(1).is_err());
        let mut t = one_box();
        t.faces[1].loops[1][0].reversed = false;
        assert!(t.euler_check(1).is_err());
        let t = one_box();
        assert!(t.euler_check(2).is_err());
    }
}
