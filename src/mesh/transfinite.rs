//! The transfinite mesher for map-meshable faces (paper Fig. 21): a hole-free face whose
//! outer loop has four logical sides, found from the corner angles, with equal node counts
//! on opposite sides, gets a structured all-quad grid by transfinite interpolation (a
//! discrete Coons patch) of its boundary nodes. The loop nodes are the grid's boundary,
//! unmoved.

use super::shape::corner_angles_deg;
use super::Mesh;
use crate::geom::predicates::orient;
use glam::DVec2;

/// A node counts as a logical corner when its interior angle is at most this.
pub const CORNER_MAX_DEG: f64 = 135.0;
/// Every other node must be this flat (interior angle within 180 +- (180 - this)).
pub const FLAT_MIN_DEG: f64 = 155.0;

/// The four corner indices of `outer` (counter-clockwise) when it is map-meshable, in loop
/// order starting from the lowest index.
pub fn logical_corners(outer: &[DVec2]) -> Option<[usize; 4]> {
    let n = outer.len();
    if n < 4 {
        return None;
    }
    let mut corners = Vec::new();
    for i in 0..n {
        let p = [outer[(i + n - 1) % n], outer[i], outer[(i + 1) % n]];
        let mut a = [0.0; 4];
        corner_angles_deg(&p, &mut a);
        // corner_angles_deg gives the unsigned angle; a reflex corner is refused outright.
        let turn = (p[1] - p[0]).perp_dot(p[2] - p[1]);
        let interior = if turn >= 0.0 { a[1] } else { 360.0 - a[1] };
        if interior <= CORNER_MAX_DEG {
            corners.push(i);
        } else if (interior - 180.0).abs() > 180.0 - FLAT_MIN_DEG {
            return None;
        }
    }
    let c: [usize; 4] = corners.try_into().ok()?;
    Some(c)
}

/// The structured mesh of a map-meshable hole-free loop, or `None` when the loop is not
/// map-meshable or the interpolated grid would have an element that is not strictly convex.
pub fn transfinite_mesh(outer: &[DVec2], eg: f64) -> Option<Mesh> {
    let c = logical_corners(outer)?;
    let n = outer.len();
    let side = |k: usize| (c[(k + 1) % 4] + n - c[k]) % n;
    let (nu, nv) = (side(0), side(1));
    if nu != side(2) || nv != side(3) || nu == 0 || nv == 0 {
        return None;
    }
    // Boundary node index along each side, in the grid's (i, j) directions.
    let at = |k: usize| (c[0] + k) % n;
    let bottom = |i: usize| at(i);
    let right = |j: usize| at(nu + j);
    let top = |i: usize| at(nu + nv + (nu - i));
    let left = |j: usize| at(2 * nu + nv + (nv - j)) % n;
    let arc = |f: &dyn Fn(usize) -> usize, m: usize| {
        let mut s = vec![0.0; m + 1];
        for k in 1..=m {
            s[k] = s[k - 1] + outer[f(k)].distance(outer[f(k - 1)]);
        }
        let total = s[m].max(f64::MIN_POSITIVE);
        s.iter().map(|x| x / total).collect::<Vec<f64>>()
    };
    let (sb, st) = (arc(&bottom, nu), arc(&top, nu));
    let (sl, sr) = (arc(&left, nv), arc(&right, nv));
    let (p00, p10, p11, p01) = (
        outer[bottom(0)],
        outer[bottom(nu)],
        outer[top(nu)],
        outer[top(0)],
    );
    let mut nodes: Vec<DVec2> = outer.to_vec();
    let mut id = vec![0u32; (nu + 1) * (nv + 1)];
    let gid = |i: usize, j: usize| j * (nu + 1) + i;
    for j in 0..=nv {
        for i in 0..=nu {
            let k = if j == 0 {
                bottom(i)
            } else if j == nv {
                top(i)
            } else if i == 0 {
                left(j)
            } else if i == nu {
                right(j)
            } else {
                // Blend the parameters of the opposite sides so graded sides stay graded.
                let v0 = sl[j];
                let v1 = sr[j];
                let u0 = sb[i];
                let u1 = st[i];
                let u = (u0 * (1.0 - v0) + u1 * v0) / (1.0 - (u1 - u0) * (v1 - v0)).max(1e-12);
                let v = v0 + u * (v1 - v0);
                let p = (1.0 - v) * outer[bottom(i)]
                    + v * outer[top(i)]
                    + (1.0 - u) * outer[left(j)]
                    + u * outer[right(j)]
                    - ((1.0 - u) * (1.0 - v) * p00
                        + u * (1.0 - v) * p10
                        + u * v * p11
                        + (1.0 - u) * v * p01);
                nodes.push(p);
                nodes.len() - 1
            };
            id[gid(i, j)] = k as u32;
        }
    }
    let mut elements = Vec::with_capacity(nu * nv);
    for j in 0..nv {
        for i in 0..nu {
            let q = [
                id[gid(i, j)],
                id[gid(i + 1, j)],
                id[gid(i + 1, j + 1)],
                id[gid(i, j + 1)],
            ];
            let ok = (0..4).all(|k| {
                orient(
                    nodes[q[k] as usize],
                    nodes[q[(k + 1) % 4] as usize],
                    nodes[q[(k + 2) % 4] as usize],
                ) > 0
            });
            if !ok {
                return None;
            }
            elements.push(q);
        }
    }
    Some(Mesh {
        element_size: eg,
        nodes,
        elements,
        outer_nodes: (0..n as u32).collect(),
        ..Mesh::default()
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::face::Face;
    use crate::mesh::check::check_mesh;

    /// A quadrilateral with `nu` x `nv` segments per side, sides slightly bent.
    fn patch(nu: usize, nv: usize) -> Vec<DVec2> {
        let c = [
            DVec2::new(0.0, 0.0),
            DVec2::new(10.0, 1.0),
            DVec2::new(11.0, 7.0),
            DVec2::new(-1.0, 6.0),
        ];
        let mut v = Vec::new();
        for (k, m) in [(0, nu), (1, nv), (2, nu), (3, nv)] {
            for s in 0..m {
                let t = s as f64 / m as f64;
                v.push(c[k].lerp(c[(k + 1) % 4], t));
            }
        }
        v
    }

    #[test]
    fn a_four_sided_patch_is_all_quads_and_valid() {
        let outer = patch(10, 6);
        assert_eq!(logical_corners(&outer), Some([0, 10, 16, 26]));
        let m = transfinite_mesh(&outer, 1.0).unwrap();
        assert_eq!(m.elements.len(), 60);
        let mut face = Face::new(1.0);
        face.outer = outer;
        check_mesh(&face, &m).unwrap();
    }

    #[test]
    fn unequal_opposite_sides_or_extra_corners_are_not_map_meshable() {
        let mut outer = patch(10, 6);
        // Drop a node of the top side: 9 vs 10.
        outer.remove(20);
        assert!(transfinite_mesh(&outer, 1.0).is_none());
        // An L shape has six corners.
        let l: Vec<DVec2> = [(0., 0.), (2., 0.), (2., 1.), (1., 1.), (1., 2.), (0., 2.)]
            .iter()
            .map(|&(x, y)| DVec2::new(x, y))
            .collect();
        assert!(logical_corners(&l).is_none());
    }
}
