// Rigid transforms and the canonical joint motion (about or along local z), the twin of
// src/kinematics/fk.rs. Prepended to every kernel that computes frames; the kernel declares
// `chain`, its chain table: per joint JOINT_FLOATS floats, the origin (rotation columns,
// translation) then kind, limits and velocity at JOINT_KIND, JOINT_LOWER, JOINT_UPPER and
// JOINT_VELOCITY (src/backend/gpu/env_step.rs `chain_table`).

fn joint_kind(i: u32) -> u32 { return u32(chain[i * JOINT_FLOATS + JOINT_KIND]); }
fn joint_lower(i: u32) -> f32 { return chain[i * JOINT_FLOATS + JOINT_LOWER]; }
fn joint_upper(i: u32) -> f32 { return chain[i * JOINT_FLOATS + JOINT_UPPER]; }
fn joint_velocity(i: u32) -> f32 { return chain[i * JOINT_FLOATS + JOINT_VELOCITY]; }

struct Iso { r: mat3x3<f32>, t: vec3<f32> };

fn iso_mul(a: Iso, b: Iso) -> Iso {
    return Iso(a.r * b.r, a.r * b.t + a.t);
}

fn iso_identity() -> Iso {
    return Iso(mat3x3<f32>(vec3<f32>(1.0, 0.0, 0.0), vec3<f32>(0.0, 1.0, 0.0), vec3<f32>(0.0, 0.0, 1.0)), vec3<f32>(0.0));
}

// Joint motion v applied to frame t: along z for a prismatic joint, else rotation about z.
fn move_along_z(t: Iso, kind: u32, v: f32) -> Iso {
    var o = t;
    if (kind == JOINT_PRISMATIC) {
        o.t = t.t + t.r[2] * v;
    } else {
        let s = sin(v); let c = cos(v);
        let x = t.r[0]; let y = t.r[1];
        o.r[0] = x * c + y * s;
        o.r[1] = y * c - x * s;
    }
    return o;
}

// A rigid transform stored as 12 floats (rotation columns, translation) at `c` in the including
// kernel's `chain` table.
fn chain_iso(c: u32) -> Iso {
    return Iso(
        mat3x3<f32>(vec3<f32>(chain[c], chain[c + 1u], chain[c + 2u]),
                    vec3<f32>(chain[c + 3u], chain[c + 4u], chain[c + 5u]),
                    vec3<f32>(chain[c + 6u], chain[c + 7u], chain[c + 8u])),
        vec3<f32>(chain[c + 9u], chain[c + 10u], chain[c + 11u]));
}
