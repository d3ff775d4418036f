//! Whether two triangles intersect, by Möller's interval-overlap test in f64: each triangle
//! must straddle the other's plane, and then the two segments where they cross the line of
//! both planes must overlap; coplanar triangles are tested in 2D by their edges and vertices.
//! Touching counts as intersecting.
//!
//! The mesh test uses this rather than parry's GJK for triangle pairs: GJK reports some pairs
//! of thin triangles several millimetres apart as intersecting (tested below).

use glam::DVec3;

/// Signed distances below this (m, to a unit-normal plane) count as on the plane.
const ON_PLANE: f64 = 1e-12;

/// The unit normal and offset of the plane through `t` (`None` for a degenerate triangle).
fn plane(t: &[DVec3; 3]) -> Option<(DVec3, f64)> {
    let n = (t[1] - t[0]).cross(t[2] - t[0]).try_normalize()?;
    Some((n, -n.dot(t[0])))
}

/// Signed distances of `t`'s vertices to the plane `(n, d)`, snapped to 0 on the plane.
fn distances(t: &[DVec3; 3], (n, d): (DVec3, f64)) -> [f64; 3] {
    t.map(|v| {
        let s = n.dot(v) + d;
        if s.abs() < ON_PLANE {
            0.0
        } else {
            s
        }
    })
}

/// Whether all three are strictly on one side.
fn one_side(s: &[f64; 3]) -> bool {
    (s[0] > 0.0 && s[1] > 0.0 && s[2] > 0.0) || (s[0] < 0.0 && s[1] < 0.0 && s[2] < 0.0)
}

/// The interval where the triangle with projections `p` onto the planes' common line and
/// signed distances `s` to the other plane crosses that plane (it straddles it, not coplanar).
fn interval(p: [f64; 3], s: [f64; 3]) -> (f64, f64) {
    // The vertex alone on its side (or on the plane) is `k`; the edges from it to the other
    // two cross the plane.
    let k = if s[0] * s[1] > 0.0 {
        2
    } else if s[0] * s[2] > 0.0 {
        1
    } else if s[1] * s[2] > 0.0 || s[0] != 0.0 {
        0
    } else if s[1] != 0.0 {
        1
    } else {
        2
    };
    let (i, j) = ((k + 1) % 3, (k + 2) % 3);
    let at = |o: usize| if s[k] == s[o] { p[k] } else { p[k] + (p[o] - p[k]) * s[k] / (s[k] - s[o]) };
    let (a, b) = (at(i), at(j));
    (a.min(b), a.max(b))
}

/// 2D cross product of `b − a` and `c − a`.
fn orient(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// Whether closed segments `ab` and `cd` in 2D meet.
fn segments_meet(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let (o1, o2, o3, o4) = (orient(a, b, c), orient(a, b, d), orient(c, d, a), orient(c, d, b));
    let within = |p: [f64; 2], q: [f64; 2], r: [f64; 2]| {
        r[0] >= p[0].min(q[0]) && r[0] <= p[0].max(q[0]) && r[1] >= p[1].min(q[1]) && r[1] <= p[1].max(q[1])
    };
    if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
        return true;
    }
    (o1 == 0.0 && within(a, b, c))
        || (o2 == 0.0 && within(a, b, d))
        || (o3 == 0.0 && within(c, d, a))
        || (o4 == 0.0 && within(c, d, b))
}

/// Whether `p` lies in the closed 2D triangle `t`.
fn in_triangle(p: [f64; 2], t: &[[f64; 2]; 3]) -> bool {
    let o = [orient(t[0], t[1], p), orient(t[1], t[2], p), orient(t[2], t[0], p)];
    o.iter().all(|&v| v >= 0.0) || o.iter().all(|&v| v <= 0.0)
}

/// Coplanar triangles with common normal `n`, projected onto the axis plane `n` is most
/// perpendicular to.
fn coplanar_intersect(a: &[DVec3; 3], b: &[DVec3; 3], n: DVec3) -> bool {
    let drop = n.abs().max_position();
    let (u, v) = ((drop + 1) % 3, (drop + 2) % 3);
    let a2 = a.map(|p| [p[u], p[v]]);
    let b2 = b.map(|p| [p[u], p[v]]);
    for i in 0..3 {
        for j in 0..3 {
            if segments_meet(a2[i], a2[(i + 1) % 3], b2[j], b2[(j + 1) % 3]) {
                return true;
            }
        }
    }
    in_triangle(a2[0], &b2) || in_triangle(b2[0], &a2)
}

/// Whether triangles `a` and `b` share a point. A degenerate triangle (no area) never does.
pub fn triangles_intersect(a: &[DVec3; 3], b: &[DVec3; 3]) -> bool {
    let (Some(pa), Some(pb)) = (plane(a), plane(b)) else {
        return false;
    };
    let sa = distances(a, pb);
    if one_side(&sa) {
        return false;
    }
    let sb = distances(b, pa);
    if one_side(&sb) {
        return false;
    }
    if sa == [0.0; 3] {
        return coplanar_intersect(a, b, pa.0);
    }
    let line = pa.0.cross(pb.0);
    let axis = line.abs().max_position();
    let (ia, ib) = (interval(a.map(|p| p[axis]), sa), interval(b.map(|p| p[axis]), sb));
    ia.0 <= ib.1 && ib.0 <= ia.1
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(p: [[f64; 3]; 3]) -> [DVec3; 3] {
        p.map(DVec3::from_array)
    }

    #[test]
    fn crossing_touching_and_separate_triangles() {
        let base = t([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
        // Pierces the base's interior.
        assert!(triangles_intersect(&base, &t([[0.2, 0.2, -1.0], [0.2, 0.2, 1.0], [0.3, 0.5, 1.0]])));
        // Crosses the base's plane beside it.
        assert!(!triangles_intersect(&base, &t([[0.8, 0.8, -1.0], [0.8, 0.8, 1.0], [0.9, 0.9, 1.0]])));
        // Above it.
        assert!(!triangles_intersect(&base, &t([[0.0, 0.0, 0.1], [1.0, 0.0, 0.1], [0.0, 1.0, 0.2]])));
        // A vertex on its interior.
        assert!(triangles_intersect(&base, &t([[0.2, 0.2, 0.0], [0.2, 0.2, 1.0], [0.3, 0.5, 1.0]])));
        // Sharing an edge.
        assert!(triangles_intersect(&base, &t([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, 0.0, 1.0]])));
        // The order of the arguments does not matter.
        let c = t([[0.2, 0.2, -1.0], [0.2, 0.2, 1.0], [0.3, 0.5, 1.0]]);
        assert!(triangles_intersect(&c, &base));
    }

    #[test]
    fn coplanar_triangles_overlap_by_edges_or_containment() {
        let base = t([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
        assert!(triangles_intersect(&base, &t([[0.5, 0.5, 0.0], [-0.5, 0.5, 0.0], [0.5, -0.5, 0.0]])));
        assert!(triangles_intersect(&base, &t([[0.1, 0.1, 0.0], [0.2, 0.1, 0.0], [0.1, 0.2, 0.0]])), "inside");
        assert!(triangles_intersect(&t([[0.1, 0.1, 0.0], [0.2, 0.1, 0.0], [0.1, 0.2, 0.0]]), &base), "around");
        assert!(!triangles_intersect(&base, &t([[1.0, 1.0, 0.0], [2.0, 1.0, 0.0], [1.0, 2.0, 0.0]])));
    }

    /// Two triangles of the UR5's upper arm and wrist 2 at one drawn configuration: 7.9 mm apart
    /// (their closest points, found by dense sampling), which parry's GJK reports as touching.
    #[test]
    fn thin_triangles_millimetres_apart_do_not_intersect() {
        let a = [
            [-0.09971624, -0.068368606, 0.13096553],
            [-0.0634205, -0.056940693, 0.13272995],
            [-0.09160018, -0.052495275, 0.14062151],
        ];
        let b = [
            [-0.088987954, -0.06443224, 0.14155775],
            [-0.09513926, -0.06323927, 0.14439261],
            [-0.08691066, -0.06016368, 0.14705926],
        ];
        assert!(!triangles_intersect(&t(a), &t(b)));
        // Moved so that a vertex of `b` sits on the centroid of `a`, they do.
        let (ta, tb) = (t(a), t(b));
        let shift = (ta[0] + ta[1] + ta[2]) / 3.0 - tb[0];
        assert!(triangles_intersect(&ta, &tb.map(|p| p + shift)));
    }
}
