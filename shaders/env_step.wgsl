// The batched environment step on the GPU: one invocation per environment runs the same
// per-environment functions as the CPU reference (src/env/, src/kinematics/, src/rng.rs),
// line by line: command → integrate → FK → Jacobian → DLS → self-collision test, damper and
// distances → reward → auto-reset → observation.
// Its Rust twin, src/backend/gpu/env_step.rs, owns the bind-group layout and the Params mirror.
// Compiled after rng.wgsl, frames.wgsl and spheres.wgsl.

struct Params {
    n_envs: u32, dof: u32, obs_dim: u32, task: u32,             // task: TASK_*
    control: u32, episode_len: u32, seed: u32, n_reset: u32,   // control: CONTROL_*
    collisions: u32, with_pinv: u32, with_orientation: u32, point_stride: u32,
    dt: f32, damping: f32, gain: f32, success_radius: f32,
    w_pos: f32, w_vel: f32, w_ori: f32, w_coll: f32,
    o_q: u32, o_qd: u32, o_qd_pinv: u32, o_tpos: u32,
    o_tquat: u32, o_ep_return: u32, o_reward: u32, o_end_distance: u32,
    o_end_speed: u32, o_end_angle: u32, o_end_return: u32, o_obs: u32,
    o_end_obs: u32, u_t: u32, u_clock: u32, u_term: u32,
    u_trunc: u32, u_end_len: u32, n_links: u32, n_pairs: u32,
    c_links: u32, c_spheres: u32, c_groups: u32, c_pairs: u32,
    base: u32, ns_gain: f32, ns_weighting: f32, ns_handover: f32, // base: BASE_*
    action_bound: f32, far_error_distance: f32, far_error_divisor: f32, actuator: u32, // actuator: ACTUATOR_*
    servo_displacement: f32, servo_displacement_carry: f32, servo_readback: f32, servo_readback_carry: f32,
    with_positions: u32, orientation_error: u32, damper_influence: f32, damper_safety: f32, // orientation_error: ORIENTATION_*
    damper_slope: f32, c_chunks: u32, prox_on: u32, prox_observe: u32,
    prox_gradient: u32, prox_penalty: f32, prox_range: f32, _pad1: u32,
};

@group(0) @binding(0) var<uniform> p: Params;
// The chain table of frames.wgsl: per joint JOINT_FLOATS floats; then the end-effector offset
// (12 floats) at MAX_DOF * JOINT_FLOATS; then, for collision-aware tasks, the collision table of
// spheres.wgsl at the c_* offsets.
@group(0) @binding(1) var<storage, read> chain: array<f32>;
// Workspace points, point_stride floats each: q (dof), position (3), quaternion x y z w (4).
@group(0) @binding(2) var<storage, read> points: array<f32>;
@group(0) @binding(3) var<storage, read> reset_points: array<u32>;
@group(0) @binding(4) var<storage, read> actions: array<f32>;
@group(0) @binding(5) var<storage, read_write> fs: array<f32>;
@group(0) @binding(6) var<storage, read_write> us: array<u32>;
// Explicit (start, target) point indices for reset_to: starts at [0, n), targets at [n, 2n).
@group(0) @binding(7) var<storage, read> start_target: array<u32>;

// ---- math.rs ----
fn wrap_angle(a: f32) -> f32 {
    let two_pi = 2.0 * PI;
    return a - two_pi * floor((a + PI) / two_pi);
}

// ---- quaternions (x, y, z, w) as glam ----
fn quat_mul(a: vec4<f32>, b: vec4<f32>) -> vec4<f32> {
    return vec4<f32>(
        a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
        a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
        a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w,
        a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z);
}

fn quat_conj(q: vec4<f32>) -> vec4<f32> { return vec4<f32>(-q.xyz, q.w); }

fn quat_from_mat(m: mat3x3<f32>) -> vec4<f32> {
    let m00 = m[0].x; let m01 = m[0].y; let m02 = m[0].z;
    let m10 = m[1].x; let m11 = m[1].y; let m12 = m[1].z;
    let m20 = m[2].x; let m21 = m[2].y; let m22 = m[2].z;
    var q: vec4<f32>;
    if (m22 <= 0.0) {
        let dif10 = m11 - m00;
        let omm22 = 1.0 - m22;
        if (dif10 <= 0.0) {
            let f = omm22 - dif10; let inv = 0.5 / sqrt(f);
            q = vec4<f32>(f * inv, (m01 + m10) * inv, (m02 + m20) * inv, (m12 - m21) * inv);
        } else {
            let f = omm22 + dif10; let inv = 0.5 / sqrt(f);
            q = vec4<f32>((m01 + m10) * inv, f * inv, (m12 + m21) * inv, (m20 - m02) * inv);
        }
    } else {
        let sum10 = m11 + m00;
        let opm22 = 1.0 + m22;
        if (sum10 <= 0.0) {
            let f = opm22 - sum10; let inv = 0.5 / sqrt(f);
            q = vec4<f32>((m02 + m20) * inv, (m12 + m21) * inv, f * inv, (m01 - m10) * inv);
        } else {
            let f = opm22 + sum10; let inv = 0.5 / sqrt(f);
            q = vec4<f32>((m12 - m21) * inv, (m20 - m02) * inv, (m01 - m10) * inv, f * inv);
        }
    }
    return normalize(q);
}

// ---- kinematics/rotation.rs ----
fn rotation_error(cur: vec4<f32>, goal: vec4<f32>) -> vec3<f32> {
    var e = quat_mul(goal, quat_conj(cur));
    if (e.w < 0.0) { e = -e; }
    let v = e.xyz;
    let s = length(v);
    if (s < 1e-7) { return v * 2.0; }
    return v * (2.0 * atan2(s, e.w) / s);
}

// kinematics/rotation.rs rpy_error: KDL's roll, pitch, yaw of goal ⊗ cur⁻¹.
fn rpy_error(cur: vec4<f32>, goal: vec4<f32>) -> vec3<f32> {
    let e = quat_mul(goal, quat_conj(cur));
    let r00 = 1.0 - 2.0 * (e.y * e.y + e.z * e.z);
    let r10 = 2.0 * (e.x * e.y + e.w * e.z);
    let r20 = 2.0 * (e.x * e.z - e.w * e.y);
    let r21 = 2.0 * (e.y * e.z + e.w * e.x);
    let r22 = 1.0 - 2.0 * (e.x * e.x + e.y * e.y);
    let pitch = atan2(-r20, sqrt(r00 * r00 + r10 * r10));
    return vec3<f32>(atan2(r21, r22), pitch, atan2(r10, r00));
}

fn orientation_difference(cur: vec4<f32>, goal: vec4<f32>) -> vec4<f32> {
    let d = quat_mul(cur, quat_conj(goal));
    if (d.w < 0.0) { return -d; }
    return d;
}

fn rotation_angle(d: vec4<f32>) -> f32 { return 2.0 * atan2(length(d.xyz), abs(d.w)); }

// ---- kinematics: FK, Jacobian, DLS ----
var<private> jpos: array<vec3<f32>, MAX_DOF>;
var<private> jaxis: array<vec3<f32>, MAX_DOF>;
var<private> jlin: array<vec3<f32>, MAX_DOF>;
var<private> jang: array<vec3<f32>, MAX_DOF>;
var<private> q: array<f32, MAX_DOF>;
var<private> qd: array<f32, MAX_DOF>;
var<private> qd_pinv: array<f32, MAX_DOF>;
var<private> cmd: array<f32, MAX_DOF>;
var<private> a: array<f32, 36>;
var<private> b: array<f32, 6>;
var<private> inv_w: array<f32, MAX_DOF>;
var<private> zns: array<f32, MAX_DOF>;
var<private> qd_limited: array<f32, MAX_DOF>;

fn forward() -> Iso {
    var t = iso_identity();
    for (var i = 0u; i < p.dof; i++) {
        t = iso_mul(t, chain_iso(i * JOINT_FLOATS));
        jpos[i] = t.t;
        jaxis[i] = t.r[2];
        t = move_along_z(t, joint_kind(i), q[i]);
    }
    return iso_mul(t, chain_iso(MAX_DOF * JOINT_FLOATS));
}

fn jacobian(p_ee: vec3<f32>) {
    for (var i = 0u; i < p.dof; i++) {
        let ax = jaxis[i];
        if (joint_kind(i) == JOINT_PRISMATIC) {
            jlin[i] = ax;
            jang[i] = vec3<f32>(0.0);
        } else {
            jlin[i] = cross(ax, p_ee - jpos[i]);
            jang[i] = ax;
        }
    }
}

// Solves a x = b for the m×m SPD matrix in a (row-major, stride 6); b becomes x.
fn cholesky_solve(m: u32) {
    for (var j = 0u; j < m; j++) {
        var d = a[j * 6u + j];
        for (var k = 0u; k < j; k++) { d -= a[j * 6u + k] * a[j * 6u + k]; }
        d = sqrt(max(d, MIN_POSITIVE));
        a[j * 6u + j] = d;
        for (var i = j + 1u; i < m; i++) {
            var s = a[i * 6u + j];
            for (var k = 0u; k < j; k++) { s -= a[i * 6u + k] * a[j * 6u + k]; }
            a[i * 6u + j] = s / d;
        }
    }
    for (var i = 0u; i < m; i++) {
        var s = b[i];
        for (var k = 0u; k < i; k++) { s -= a[i * 6u + k] * b[k]; }
        b[i] = s / a[i * 6u + i];
    }
    for (var ii = 0u; ii < m; ii++) {
        let i = m - 1u - ii;
        var s = b[i];
        for (var k = i + 1u; k < m; k++) { s -= a[k * 6u + i] * b[k]; }
        b[i] = s / a[i * 6u + i];
    }
}

fn column(c: u32, i: u32) -> f32 {
    if (i < 3u) { return jlin[c][i]; }
    return jang[c][i - 3u];
}

fn dls(m: u32, v_lin: vec3<f32>, v_ang: vec3<f32>) {
    for (var i = 0u; i < 36u; i++) { a[i] = 0.0; }
    for (var c = 0u; c < p.dof; c++) {
        for (var i = 0u; i < m; i++) {
            for (var j = 0u; j <= i; j++) { a[i * 6u + j] += column(c, i) * column(c, j); }
        }
    }
    let k2 = p.damping * p.damping;
    for (var d = 0u; d < m; d++) { a[d * 6u + d] += k2; }
    b[0] = v_lin.x; b[1] = v_lin.y; b[2] = v_lin.z;
    b[3] = v_ang.x; b[4] = v_ang.y; b[5] = v_ang.z;
    cholesky_solve(m);
    let yl = vec3<f32>(b[0], b[1], b[2]);
    for (var c = 0u; c < p.dof; c++) {
        var v = dot(jlin[c], yl);
        if (m == 6u) { v += dot(jang[c], vec3<f32>(b[3], b[4], b[5])); }
        qd_pinv[c] = v;
    }
    for (var c = p.dof; c < MAX_DOF; c++) { qd_pinv[c] = 0.0; }
}

// kinematics/joint_limits.rs: inverse weights and the null-space velocity, given the plain
// DLS velocity in qd_pinv.
fn limit_terms() {
    for (var i = 0u; i < p.dof; i++) {
        inv_w[i] = 1.0;
        zns[i] = 0.0;
        if (joint_kind(i) == JOINT_CONTINUOUS) { continue; }
        let lo = joint_lower(i);
        let hi = joint_upper(i);
        let mid = 0.5 * (lo + hi);
        let half = 0.5 * (hi - lo);
        let s = clamp((q[i] - mid) / half, -1.0, 1.0);
        let slope = 2.0 * abs(s) / max(1.0 - s * s, 1e-3);
        let w = slope * p.ns_weighting + 1.0;
        if (0.0 < qd_pinv[i] * s) { inv_w[i] = 1.0 / w; }
        zns[i] = -(p.ns_gain * s);
    }
}

// kinematics/dls.rs dls_weighted: W⁻¹Jᵀ(J W⁻¹ Jᵀ + k²I)⁻¹ (v − J z) + z into qd_limited.
fn dls_weighted(m: u32, v_lin: vec3<f32>, v_ang: vec3<f32>) {
    for (var i = 0u; i < 36u; i++) { a[i] = 0.0; }
    b[0] = v_lin.x; b[1] = v_lin.y; b[2] = v_lin.z;
    b[3] = v_ang.x; b[4] = v_ang.y; b[5] = v_ang.z;
    for (var c = 0u; c < p.dof; c++) {
        for (var i = 0u; i < m; i++) {
            let wi = column(c, i) * inv_w[c];
            for (var j = 0u; j <= i; j++) { a[i * 6u + j] += wi * column(c, j); }
            b[i] -= column(c, i) * zns[c];
        }
    }
    let k2 = p.damping * p.damping;
    for (var d = 0u; d < m; d++) { a[d * 6u + d] += k2; }
    cholesky_solve(m);
    for (var c = 0u; c < p.dof; c++) {
        var s = 0.0;
        for (var i = 0u; i < m; i++) { s += column(c, i) * b[i]; }
        qd_limited[c] = inv_w[c] * s + zns[c];
    }
}

struct Measure { ee: vec3<f32>, dx: vec3<f32>, dq: vec4<f32>, beta: f32 };

// env/measure.rs: FK → Jacobian → DLS at q (fills qd_pinv with the base controller's velocity).
fn measure(tpos: vec3<f32>, tquat: vec4<f32>) -> Measure {
    let ee = forward();
    let ee_quat = quat_from_mat(ee.r);
    let dx = tpos - ee.t;
    let dq = orientation_difference(ee_quat, tquat);
    jacobian(ee.t);
    var m = 3u;
    var w = vec3<f32>(0.0);
    var v = dx * p.gain;
    if (p.task == TASK_POSE) {
        m = 6u;
        if (p.orientation_error == ORIENTATION_RPY) {
            w = rpy_error(ee_quat, tquat) * p.gain;
        } else {
            w = rotation_error(ee_quat, tquat) * p.gain;
        }
    } else if (p.far_error_distance > 0.0) {
        // env/measure.rs far_error_scale.
        let far = p.far_error_distance < length(dx);
        v = dx * (p.gain * select(1.0, 1.0 / p.far_error_divisor, far));
    }
    dls(m, v, w);
    if (p.base == BASE_NULLSPACE) {
        limit_terms();
        dls_weighted(m, v, w);
        // Plain DLS within the hand-over distance.
        if (!(length(dx) < p.ns_handover)) {
            for (var i = 0u; i < p.dof; i++) { qd_pinv[i] = qd_limited[i]; }
        }
    }
    return Measure(ee.t, dx, dq, rotation_angle(dq));
}

// ---- env/integrate.rs ----
fn bound(v: f32) -> f32 {
    if (p.action_bound > 0.0) { return clamp(v, -p.action_bound, p.action_bound); }
    return v;
}

fn command(e: u32) {
    for (var i = 0u; i < p.dof; i++) {
        if (p.control == CONTROL_PURE) { cmd[i] = bound(actions[e * p.dof + i]); }
        else if (p.control == CONTROL_HYBRID) { cmd[i] = bound(qd_pinv[i] + bound(actions[e * p.dof + i])); }
        else { cmd[i] = bound(qd_pinv[i]); }
    }
}

// qd holds the velocity read back after the previous step and receives this step's
// (env/actuator.rs for the servo model).
fn integrate() {
    for (var i = 0u; i < p.dof; i++) {
        let vmax = joint_velocity(i);
        let v = clamp(cmd[i], -vmax, vmax);
        var rate = v;
        var reading = v;
        if (p.actuator == ACTUATOR_SERVO) {
            rate = v * p.servo_displacement + qd[i] * p.servo_displacement_carry;
            reading = v * p.servo_readback + qd[i] * p.servo_readback_carry;
        }
        if (joint_kind(i) != JOINT_CONTINUOUS) {
            let free = q[i] + rate * p.dt;
            let next = clamp(free, joint_lower(i), joint_upper(i));
            let achieved = (next - q[i]) / p.dt;
            if (p.actuator == ACTUATOR_SERVO) {
                qd[i] = select(achieved, reading, !(next < free) && !(free < next));
            } else {
                qd[i] = achieved;
            }
            q[i] = next;
        } else {
            q[i] = wrap_angle(q[i] + rate * p.dt);
            qd[i] = reading;
        }
    }
}

// ---- collision/distance.rs: a pair's distance gradient ----
// ∂d/∂q (first dof entries) of the last pair_scan's closest sphere pair, on tested pair `pair`.
var<private> pair_grad: array<f32, MAX_DOF>;

// Link `k` (0: the first) of tested pair `pair`.
fn pair_link(st: SphereTable, pair: u32, k: u32) -> u32 {
    return u32(chain[st.groups + u32(chain[st.pairs + PAIR_FLOATS * pair + k]) * GROUP_FLOATS]);
}

// Whether joint j moves link `link`.
fn moves_link(st: SphereTable, link: u32, j: u32) -> bool {
    let after = chain[st.links + link * LINK_FLOATS];
    return after >= 0.0 && f32(j) <= after;
}

// The velocity of the world point x per unit rate of joint j.
fn point_velocity(j: u32, x: vec3<f32>) -> vec3<f32> {
    if (joint_kind(j) == JOINT_PRISMATIC) { return jaxis[j]; }
    return cross(jaxis[j], x - jpos[j]);
}

// pair_grad = n · (J_b(w_b) − J_a(w_a)) with the joint frames (jpos, jaxis) at q (PairDistance::
// gradient); returns its squared norm.
fn pair_gradient(st: SphereTable, pair: u32) -> f32 {
    let normal = closest_normal();
    let wa = closest_witness(0u);
    let wb = closest_witness(1u);
    let la = pair_link(st, pair, 0u);
    let lb = pair_link(st, pair, 1u);
    var g2 = 0.0;
    for (var j = 0u; j < p.dof; j++) {
        var g = 0.0;
        if (moves_link(st, lb, j)) { g += dot(normal, point_velocity(j, wb)); }
        if (moves_link(st, la, j)) { g -= dot(normal, point_velocity(j, wa)); }
        pair_grad[j] = g;
        g2 += g * g;
    }
    return g2;
}

// ---- env/damper.rs ----
// Agent 7's self-collision velocity damper on qd_pinv: each tested pair nearer than the
// influence distance (the first DAMPER_MAX_CONSTRAINED in pair order) may close no faster than
// slope·(d − d_s); qd_pinv takes the least-norm change that meets each violated bound,
// DAMPER_SWEEPS passes over the pairs. sphere_pass records the pairs.
var<private> damper_g: array<array<f32, MAX_DOF>, DAMPER_MAX_CONSTRAINED>;
var<private> damper_least: array<f32, DAMPER_MAX_CONSTRAINED>;
var<private> damper_g2: array<f32, DAMPER_MAX_CONSTRAINED>;

// Records pair_grad (squared norm g2) of a pair at distance d as bound n.
fn damper_record(n: u32, d: f32, g2: f32) {
    for (var j = 0u; j < p.dof; j++) { damper_g[n][j] = pair_grad[j]; }
    damper_least[n] = -p.damper_slope * (d - p.damper_safety);
    damper_g2[n] = g2;
}

// Meets the first n recorded bounds.
fn damp(n: u32) {
    for (var sweep = 0u; sweep < DAMPER_SWEEPS; sweep++) {
        for (var c = 0u; c < n; c++) {
            var rate = 0.0;
            for (var j = 0u; j < p.dof; j++) { rate += damper_g[c][j] * qd_pinv[j]; }
            if (rate < damper_least[c] && damper_g2[c] > DAMPER_MIN_GRADIENT2) {
                let step = (damper_least[c] - rate) / damper_g2[c];
                for (var j = 0u; j < p.dof; j++) { qd_pinv[j] += step * damper_g[c][j]; }
            }
        }
    }
}

// ---- env/proximity.rs ----
// The smallest tested-pair distances at q, ascending, each min(d, R)/R (1: R or farther), and
// the smallest one's gradient while it is below R (else 0); sphere_pass fills them.
var<private> near_d: array<f32, PROX_MAX_NEAREST>;
var<private> near_g: array<f32, MAX_DOF>;

// Inserts tested pair `pair` at distance d (its closest sphere pair the last pair_scan's).
fn proximity_insert(st: SphereTable, pair: u32, d: f32) {
    var x = min(d, p.prox_range) / p.prox_range;
    // Ties go to the first pair in the model's order.
    if (x < near_d[0] && p.prox_gradient != 0u) {
        _ = pair_gradient(st, pair);
        for (var j = 0u; j < p.dof; j++) { near_g[j] = pair_grad[j]; }
    }
    for (var k = 0u; k < PROX_MAX_NEAREST; k++) {
        if (x < near_d[k]) {
            let was = near_d[k];
            near_d[k] = x;
            x = was;
        }
    }
}

// The sphere model's part of a step at q, after measure(): whether q self-collides (with
// `test`, where the task tests collisions; else false), the damper on qd_pinv where it is on,
// and the distances where they are asked for (backend/cpu/env_step.rs sphere_pass).
fn sphere_pass(test: bool) -> bool {
    let tests = test && p.collisions != 0u;
    let damps = p.damper_influence > 0.0;
    let measures = p.prox_on != 0u;
    if (!tests && !damps && !measures) { return false; }
    for (var k = 0u; k < p.dof; k++) { sq[k] = q[k]; }
    let st = SphereTable(p.c_links, p.c_spheres, p.c_chunks, p.c_groups, p.c_pairs, p.n_links, p.n_pairs);
    link_frames(p.dof, st);
    if (!damps && !measures) { return sphere_scan(st, 0.0, true) < 0.0; }
    // One scan of every pair below the farthest distance asked for answers the test too.
    var below = 0.0;
    if (damps) { below = p.damper_influence; }
    if (measures) { below = max(below, p.prox_range); }
    if (measures) {
        for (var k = 0u; k < PROX_MAX_NEAREST; k++) { near_d[k] = 1.0; }
        for (var j = 0u; j < p.dof; j++) { near_g[j] = 0.0; }
    }
    var collided = false;
    var n = 0u;
    for (var pair = 0u; pair < st.n_pairs; pair++) {
        let d = pair_scan(st, pair, below, false);
        collided = collided || (tests && scan_overlap);
        if (!(d < below)) { continue; }
        if (damps && d < p.damper_influence && n < DAMPER_MAX_CONSTRAINED) {
            damper_record(n, d, pair_gradient(st, pair));
            n++;
        }
        if (measures) { proximity_insert(st, pair, d); }
    }
    if (damps) { damp(n); }
    return collided;
}

// ---- env/reward.rs ----
fn reward(dist: f32, speed: f32, beta: f32, collided: bool) -> f32 {
    var r = exp(-p.w_pos * dist * dist) - p.w_vel * speed / (1.0 + dist);
    if (p.collisions != 0u && collided) { r -= p.w_coll; }
    if (p.task == TASK_POSE) { r += exp(-p.w_ori * beta * beta); }
    if (p.prox_penalty > 0.0) { r += -p.prox_penalty * (1.0 - clamp(near_d[0], 0.0, 1.0)); }
    return r;
}

// ---- env/observation.rs ----
fn write_obs(base: u32, m: Measure) {
    let n = p.dof;
    for (var i = 0u; i < n; i++) {
        fs[base + i] = q[i];
        fs[base + n + i] = qd[i];
    }
    fs[base + 2u * n] = m.dx.x;
    fs[base + 2u * n + 1u] = m.dx.y;
    fs[base + 2u * n + 2u] = m.dx.z;
    fs[base + 2u * n + 3u] = select(0.0, 1.0, length(m.dx) < p.success_radius);
    var o = base + 2u * n + 4u;
    if (p.with_pinv != 0u) {
        for (var i = 0u; i < n; i++) { fs[o + i] = qd_pinv[i]; }
        o += n;
    }
    if (p.with_orientation != 0u) {
        fs[o] = m.dq.w; fs[o + 1u] = m.dq.x; fs[o + 2u] = m.dq.y; fs[o + 3u] = m.dq.z;
        o += 4u;
    }
    if (p.with_positions != 0u) {
        let goal = m.ee + m.dx;
        fs[o] = m.ee.x; fs[o + 1u] = m.ee.y; fs[o + 2u] = m.ee.z;
        fs[o + 3u] = goal.x; fs[o + 4u] = goal.y; fs[o + 5u] = goal.z;
        o += 6u;
    }
    for (var k = 0u; k < p.prox_observe; k++) { fs[o + k] = near_d[k]; }
    o += p.prox_observe;
    if (p.prox_gradient != 0u) {
        for (var i = 0u; i < n; i++) { fs[o + i] = near_g[i]; }
    }
}

// ---- backend/cpu/env_step.rs ----
fn target_pos(e: u32) -> vec3<f32> {
    let n = p.n_envs;
    return vec3<f32>(fs[p.o_tpos + e], fs[p.o_tpos + n + e], fs[p.o_tpos + 2u * n + e]);
}

fn target_quat(e: u32) -> vec4<f32> {
    let n = p.n_envs;
    return vec4<f32>(fs[p.o_tquat + e], fs[p.o_tquat + n + e], fs[p.o_tquat + 2u * n + e], fs[p.o_tquat + 3u * n + e]);
}

fn publish(e: u32, m: Measure) {
    let n = p.n_envs;
    for (var k = 0u; k < p.dof; k++) {
        fs[p.o_q + k * n + e] = q[k];
        fs[p.o_qd + k * n + e] = qd[k];
        fs[p.o_qd_pinv + k * n + e] = qd_pinv[k];
    }
    write_obs(p.o_obs + e * p.obs_dim, m);
}

fn start_episode(e: u32, start: u32, tgt: u32) {
    let n = p.n_envs;
    let sp = start * p.point_stride;
    let tp = tgt * p.point_stride + p.dof;
    for (var k = 0u; k < p.dof; k++) { q[k] = points[sp + k]; qd[k] = 0.0; }
    for (var k = 0u; k < 3u; k++) { fs[p.o_tpos + k * n + e] = points[tp + k]; }
    for (var k = 0u; k < 4u; k++) { fs[p.o_tquat + k * n + e] = points[tp + 3u + k]; }
    us[p.u_t + e] = 0u;
    fs[p.o_ep_return + e] = 0.0;
    let m = measure(target_pos(e), target_quat(e));
    sphere_pass(false);
    publish(e, m);
}

fn reset_env(e: u32) {
    let clock = us[p.u_clock + e];
    let w = pcg4d(p.seed, e, clock, STREAM_RESET);
    let start = reset_points[rng_index(w.x, p.n_reset)];
    let tgt = reset_points[rng_index(w.y, p.n_reset)];
    us[p.u_clock + e] = clock + 1u;
    start_episode(e, start, tgt);
}

@compute @workgroup_size(WORKGROUP)
fn step(@builtin(global_invocation_id) gid: vec3<u32>) {
    let e = gid.x;
    if (e >= p.n_envs) { return; }
    let n = p.n_envs;
    for (var k = 0u; k < p.dof; k++) {
        q[k] = fs[p.o_q + k * n + e];
        qd[k] = fs[p.o_qd + k * n + e];
        qd_pinv[k] = fs[p.o_qd_pinv + k * n + e];
    }
    command(e);
    integrate();
    let m = measure(target_pos(e), target_quat(e));
    let dist = length(m.dx);
    var s2 = 0.0;
    for (var k = 0u; k < p.dof; k++) { s2 += qd[k] * qd[k]; }
    let speed = sqrt(s2);
    let collided = sphere_pass(true);
    let r = reward(dist, speed, m.beta, collided);
    let t = us[p.u_t + e] + 1u;
    let ret = fs[p.o_ep_return + e] + r;
    let terminated = p.collisions != 0u && collided;
    let truncated = !terminated && t >= p.episode_len;
    fs[p.o_reward + e] = r;
    us[p.u_term + e] = select(0u, 1u, terminated);
    us[p.u_trunc + e] = select(0u, 1u, truncated);
    us[p.u_clock + e] = us[p.u_clock + e] + 1u;
    if (terminated || truncated) {
        fs[p.o_end_distance + e] = dist;
        fs[p.o_end_speed + e] = speed;
        fs[p.o_end_angle + e] = m.beta;
        fs[p.o_end_return + e] = ret;
        us[p.u_end_len + e] = t;
        write_obs(p.o_end_obs + e * p.obs_dim, m);
        reset_env(e);
    } else {
        us[p.u_t + e] = t;
        fs[p.o_ep_return + e] = ret;
        publish(e, m);
    }
}

@compute @workgroup_size(WORKGROUP)
fn reset(@builtin(global_invocation_id) gid: vec3<u32>) {
    let e = gid.x;
    if (e >= p.n_envs) { return; }
    reset_env(e);
}

@compute @workgroup_size(WORKGROUP)
fn reset_to(@builtin(global_invocation_id) gid: vec3<u32>) {
    let e = gid.x;
    if (e >= p.n_envs) { return; }
    start_episode(e, start_target[e], start_target[p.n_envs + e]);
}
