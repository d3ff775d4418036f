// The policy on the GPU, for the lockstep rollout: actor and critic MLP forward passes (tanh
// hidden layers, linear heads) and Gaussian action sampling with the counter-based RNG, one
// invocation per environment. The hidden layers use the prelude's rational_tanh, the CPU's
// approximation, not the builtin tanh. Mirrors src/policy/mlp.rs, src/ppo/act.rs, src/rng.rs
// and the time-limit bootstrap of src/train/rollout.rs. Rust twin: src/backend/gpu/policy.rs;
// driven by src/backend/gpu/rollout.rs. Compiled after rng.wgsl.

struct PolicyParams {
    n_envs: u32, obs_dim: u32, act_dim: u32, n_layers: u32,
    seed: u32, critic_off: u32, log_std_off: u32, o_obs: u32,
    o_end_obs: u32, o_reward: u32, u_term: u32, u_trunc: u32,
    o_end_distance: u32, o_end_return: u32, u_end_len: u32, r_obs: u32,
    r_act: u32, r_logp: u32, r_value: u32, r_reward: u32,
    r_done: u32, r_end_dist: u32, r_end_ret: u32, r_end_len: u32,
    r_last_value: u32, gamma: f32, pad0: u32, pad1: u32,
    widths: array<vec4<u32>, (MAX_LAYERS + 1u) / 4u>,
};

@group(0) @binding(0) var<uniform> pp: PolicyParams;
// [actor | log_std | critic]; each MLP as (W row-major out × in, b) per layer.
@group(0) @binding(1) var<storage, read> weights: array<f32>;
// The environment's packed state (env_step.wgsl).
@group(0) @binding(2) var<storage, read> fs: array<f32>;
@group(0) @binding(3) var<storage, read> us: array<u32>;
// The environment's action input (n_envs × act_dim), clipped to ±limits.
@group(0) @binding(4) var<storage, read_write> env_actions: array<f32>;
@group(0) @binding(5) var<storage, read> limits: array<f32>;
// Rollout sections (step-major rows, offsets r_*).
@group(0) @binding(6) var<storage, read_write> rollout: array<f32>;
// [step, clock]: the rollout row and the action-noise key, advanced by `tick`.
@group(0) @binding(7) var<storage, read_write> counter: array<u32>;

var<private> h0: array<f32, MAX_WIDTH>;
var<private> h1: array<f32, MAX_WIDTH>;

fn width(i: u32) -> u32 { return pp.widths[i / 4u][i % 4u]; }

// The MLP whose parameters start at `base`, on fs[obs..obs + obs_dim], with `out_dim` outputs
// (the actor and critic share the hidden widths); output in h0[0..out_dim).
fn mlp(base: u32, obs: u32, out_dim: u32) {
    var off = base;
    for (var i = 0u; i < pp.obs_dim; i++) { h0[i] = fs[obs + i]; }
    for (var l = 0u; l < pp.n_layers; l++) {
        let n_in = width(l);
        let n_out = select(width(l + 1u), out_dim, l + 1u == pp.n_layers);
        let b = off + n_out * n_in;
        let hidden = l + 1u < pp.n_layers;
        for (var o = 0u; o < n_out; o++) {
            var s = weights[b + o];
            for (var i = 0u; i < n_in; i++) { s += weights[off + o * n_in + i] * h0[i]; }
            h1[o] = select(s, rational_tanh(s), hidden);
        }
        for (var o = 0u; o < n_out; o++) { h0[o] = h1[o]; }
        off = b + n_out;
    }
}

fn normal(e: u32, clock: u32, k: u32) -> f32 {
    let w = pcg4d(pp.seed, e, clock, STREAM_ACTION + k / 4u);
    let j = k % 4u;
    if (j < 2u) { return box_muller(w.x, w.y)[j]; }
    return box_muller(w.z, w.w)[j - 2u];
}

// Samples the actions of step `counter[0]` and records observation, action and log-prob.
@compute @workgroup_size(WORKGROUP)
fn act(@builtin(global_invocation_id) gid: vec3<u32>) {
    let e = gid.x;
    if (e >= pp.n_envs) { return; }
    let row = counter[0] * pp.n_envs + e;
    let clock = counter[1];
    let obs = pp.o_obs + e * pp.obs_dim;
    for (var i = 0u; i < pp.obs_dim; i++) { rollout[pp.r_obs + row * pp.obs_dim + i] = fs[obs + i]; }
    mlp(0u, obs, pp.act_dim);
    var logp = 0.0;
    for (var k = 0u; k < pp.act_dim; k++) {
        let ls = weights[pp.log_std_off + k];
        let a = h0[k] + exp(ls) * normal(e, clock, k);
        let z = (a - h0[k]) * exp(-ls);
        logp += -0.5 * z * z - ls - HALF_LN_2PI;
        rollout[pp.r_act + row * pp.act_dim + k] = a;
        env_actions[e * pp.act_dim + k] = clamp(a, -limits[k], limits[k]);
    }
    rollout[pp.r_logp + row] = logp;
}

// The critic's value of the observation of step `counter[0]`, in its own dispatch before the
// environment step. (Running the critic after the actor in the same invocation gave wrong
// values on llvmpipe, cause not established; separate kernels also need fewer registers.)
@compute @workgroup_size(WORKGROUP)
fn value(@builtin(global_invocation_id) gid: vec3<u32>) {
    let e = gid.x;
    if (e >= pp.n_envs) { return; }
    let row = counter[0] * pp.n_envs + e;
    mlp(pp.critic_off, pp.o_obs + e * pp.obs_dim, 1u);
    rollout[pp.r_value + row] = h0[0];
}

// After the environment step: reward (+ γ·V(final obs) on truncation), done, episode ends.
@compute @workgroup_size(WORKGROUP)
fn record(@builtin(global_invocation_id) gid: vec3<u32>) {
    let e = gid.x;
    if (e >= pp.n_envs) { return; }
    let row = counter[0] * pp.n_envs + e;
    var r = fs[pp.o_reward + e];
    let term = us[pp.u_term + e];
    let trunc = us[pp.u_trunc + e];
    if (trunc != 0u && term == 0u) {
        mlp(pp.critic_off, pp.o_end_obs + e * pp.obs_dim, 1u);
        r += pp.gamma * h0[0];
    }
    let done = term != 0u || trunc != 0u;
    rollout[pp.r_reward + row] = r;
    rollout[pp.r_done + row] = select(0.0, 1.0, done);
    rollout[pp.r_end_dist + row] = select(0.0, fs[pp.o_end_distance + e], done);
    rollout[pp.r_end_ret + row] = select(0.0, fs[pp.o_end_return + e], done);
    rollout[pp.r_end_len + row] = select(0.0, f32(us[pp.u_end_len + e]), done);
}

// Advances the rollout row and the noise clock.
@compute @workgroup_size(1)
fn tick() {
    counter[0] = counter[0] + 1u;
    counter[1] = counter[1] + 1u;
}

// The critic's values of the observations after the last step.
@compute @workgroup_size(WORKGROUP)
fn last_value(@builtin(global_invocation_id) gid: vec3<u32>) {
    let e = gid.x;
    if (e >= pp.n_envs) { return; }
    mlp(pp.critic_off, pp.o_obs + e * pp.obs_dim, 1u);
    rollout[pp.r_last_value + e] = h0[0];
}
