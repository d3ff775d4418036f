//! The environment step on the CPU for a block of `L::WIDTH` environments (one for `f32` lanes):
//! gather their state from the struct-of-arrays buffers, run the per-environment functions of
//! [`crate::env`] on all lanes at once, scatter the results back. Episode bookkeeping, the
//! self-collision test, the damper and resets run per environment; the test runs only where the
//! clearance carried from the last step does not already rule a collision out
//! ([`crate::collision::clearance`]).

use std::mem::MaybeUninit;
use std::sync::Arc;

use super::lanes_io;
use super::par_slice::ParSlice;
use super::views::Views;
use crate::collision::clearance::{PairLevers, CLEARANCE_CAP, CLEARANCE_MARGIN};
use crate::collision::spheres::{SphereModel, MAX_LINKS, MAX_PAIRS};
use crate::env::damper::damp_at;
use crate::env::integrate::{command, integrate};
use crate::env::observation::MAX_OBS_DIM;
use crate::env::proximity::{Proximity, MAX_NEAREST};
use crate::env::reward::reward;
use crate::env::{measure, Control, EnvParams, Measure, ObsLayout};
use crate::kinematics::{forward, link_frames, JointFrames};
use crate::math::lane::MAX_LANES;
use crate::math::{Lane, Quat, Quaternion, Real, Transform, Vec3, Vector3, MAX_DOF};
use crate::rng::{index, KeyedRng, Stream};
use crate::robot::Chain;
use crate::workspace::Workspace;

/// What every environment shares: the robot, the task, the random key, the point set and, for
/// collision-aware tasks, the sphere model and its joints' levers.
pub struct EnvKernel {
    pub chain: Chain,
    pub collision: Option<(Arc<SphereModel>, PairLevers)>,
    pub params: EnvParams,
    pub layout: ObsLayout,
    pub rng: KeyedRng,
    pub ws: Arc<Workspace>,
}

/// Euclidean norm of the vector whose entries are `v`.
#[inline(always)]
fn norm<L: Lane>(v: &[L]) -> L {
    let mut s = L::splat(0.0);
    for &x in v {
        s = x.mul_add(x, s);
    }
    s.sqrt()
}

impl EnvKernel {
    /// # Safety (all methods)
    /// The environments named are processed by one task only.
    #[inline(always)]
    unsafe fn load_joints<L: Lane>(&self, v: &Views, buf: &ParSlice<Real>, e0: usize, valid: usize) -> [L; MAX_DOF] {
        let mut x = [L::splat(0.0); MAX_DOF];
        for k in 0..self.chain.dof() {
            x[k] = v.lanes(buf, k, e0, valid);
        }
        x
    }

    /// Writes the state of envs `e0..e0 + valid` after a (re)start or step: configuration,
    /// velocities, DLS velocity and observation.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    unsafe fn publish<L: Lane>(
        &self,
        v: &Views,
        e0: usize,
        valid: usize,
        q: &[L],
        qd: &[L],
        m: &Measure<L>,
        near: &Proximity<L>,
    ) {
        for k in 0..self.chain.dof() {
            v.set_lanes(&v.state.q, k, e0, valid, q[k]);
            v.set_lanes(&v.state.qd, k, e0, valid, qd[k]);
            v.set_lanes(&v.state.qd_pinv, k, e0, valid, m.qd_pinv[k]);
        }
        let dim = self.layout.dim();
        let mut obs = [L::splat(0.0); MAX_OBS_DIM];
        self.layout.write(q, qd, m, near, self.params.success_radius, &mut obs[..dim]);
        lanes_io::store_rows(&obs[..dim], v.obs.chunk(e0 * dim, valid * dim));
    }

    /// Starts env `e` at workspace point `start` with the target of point `target`.
    pub unsafe fn start_episode(&self, v: &Views, e: usize, start: usize, target: usize) {
        let n = v.n;
        let mut q = [0.0; MAX_DOF];
        q[..self.chain.dof()].copy_from_slice(self.ws.joints(start));
        let tp = self.ws.pos[target];
        let tq = self.ws.quat[target];
        for k in 0..3 {
            v.state.target_pos.set(k * n + e, tp[k]);
        }
        for k in 0..4 {
            v.state.target_quat.set(k * n + e, tq[k]);
        }
        v.state.t.set(e, 0);
        v.state.ep_return.set(e, 0.0);
        let dof = self.chain.dof();
        let mut m = measure(&self.chain, &self.params, &q[..dof], Vec3::from_array(tp), Quat::from_array(tq));
        // A new configuration: no clearance carries over.
        let (_, near) = self.sphere_pass(v, e, 1, &q[..dof], None, &mut m.qd_pinv[..dof]);
        self.publish(v, e, 1, &q, &[0.0; MAX_DOF], &m, &near);
    }

    /// Starts env `e` at a random start and target from the reset points, keyed on its clock.
    pub unsafe fn reset_env(&self, v: &Views, e: usize) {
        let clock = v.state.clock.get(e);
        let w = self.rng.words(e as u32, clock, Stream::Reset as u32);
        let len = v.reset_points.len() as u32;
        let start = v.reset_points[index(w[0], len) as usize] as usize;
        let target = v.reset_points[index(w[1], len) as usize] as usize;
        v.state.clock.set(e, clock.wrapping_add(1));
        self.start_episode(v, e, start, target);
    }

    /// Per lane of envs `e0..e0 + valid`: the damper's correction of the base velocity `qd_pinv`
    /// at `q`, whether the configuration self-collides (all false where the task ignores
    /// collisions) and its self-collision distances (far where none are asked for). `dq_abs`
    /// are the joints' absolute changes since the clearances were stored (`None`: a new
    /// configuration). A pair is tested per environment (the test's link loop does not
    /// vectorise), and only where its clearance carried forward is too small to answer.
    #[inline(always)]
    unsafe fn sphere_pass<L: Lane>(
        &self,
        v: &Views,
        e0: usize,
        valid: usize,
        q: &[L],
        dq_abs: Option<&[L]>,
        qd_pinv: &mut [L],
    ) -> ([bool; MAX_LANES], Proximity<L>) {
        let mut out = [false; MAX_LANES];
        let prox = &self.params.proximity;
        let (test, damps, measures) = (self.params.collisions, self.params.damper.on(), prox.on());
        let Some((model, levers)) = self.collision.as_ref().filter(|_| test || damps || measures) else {
            return (out, Proximity::far());
        };
        // What the step must know: an overlap, for the damper every pair within its reach, and
        // for the distances every pair within their range.
        let need = CLEARANCE_MARGIN + if damps { self.params.damper.influence } else { 0.0 };
        let need = if measures { need.max(prox.range) } else { need };
        // Per lane, the pairs whose carried clearance does not answer that.
        let mut stale = [[0u64; MAX_PAIRS / 64]; MAX_LANES];
        let mut any_stale = [false; MAX_LANES];
        for p in 0..model.pairs.len() {
            let carried = match dq_abs {
                Some(dq) => v.lanes::<L>(&v.clearance, p, e0, valid) - levers.motion(p, dq),
                None => L::splat(Real::NEG_INFINITY),
            };
            v.set_lanes(&v.clearance, p, e0, valid, carried);
            for (l, c) in lanes_io::to_array(carried)[..valid].iter().enumerate() {
                if *c <= need {
                    stale[l][p / 64] |= 1 << (p % 64);
                    any_stale[l] = true;
                }
            }
        }
        if !any_stale.contains(&true) {
            return (out, Proximity::far());
        }
        let (n, dof, links) = (v.n, q.len(), self.chain.links.len());
        // Link frames on all lanes at once, then one set per lane for both the test and the damper.
        let mut frames = [L::Iso::identity(); MAX_LINKS];
        link_frames(&self.chain, q, &mut frames[..links]);
        let mut per_lane = [[MaybeUninit::uninit(); MAX_LINKS]; MAX_LANES];
        lanes_io::split_frames::<L>(&frames[..links], valid, &mut per_lane);
        let (mut joints, mut velocity) = ([[0.0; MAX_LANES]; MAX_DOF], [[0.0; MAX_LANES]; MAX_DOF]);
        let mut near = [Proximity::<Real>::far(); MAX_LANES];
        if damps || measures {
            for k in 0..dof {
                joints[k] = lanes_io::to_array(q[k]);
                velocity[k] = lanes_io::to_array(qd_pinv[k]);
            }
        }
        for (l, c) in out.iter_mut().enumerate().take(valid).filter(|(l, _)| any_stale[*l]) {
            // SAFETY: split_frames wrote lanes 0..valid of every link.
            let frames = unsafe { lanes_io::lane_frames(&per_lane, l, links) };
            for p in (0..model.pairs.len()).filter(|p| stale[l][p / 64] & (1 << (p % 64)) != 0) {
                let clearance = model.pair_clearance_at(p, frames, need + CLEARANCE_CAP);
                v.clearance.set(p * n + e0 + l, clearance);
                // √d2 − r may round an overlap to 0: the exact test decides near contact.
                if test && clearance < CLEARANCE_MARGIN && model.pair_collides_at(p, frames) {
                    *c = true;
                    // The distances read every pair.
                    if !measures {
                        break;
                    }
                }
            }
            let mut ql = [0.0; MAX_DOF];
            for k in 0..dof {
                ql[k] = joints[k][l];
            }
            let joint_frames = || {
                let mut joints = JointFrames::default();
                forward(&self.chain, &ql[..dof], &mut joints);
                joints
            };
            if damps {
                let mut vl = [0.0; MAX_DOF];
                for k in 0..dof {
                    vl[k] = velocity[k][l];
                }
                damp_at(&self.chain, model, &self.params.damper, frames, &joint_frames(), &mut vl[..dof]);
                for k in 0..dof {
                    velocity[k][l] = vl[k];
                }
            }
            if measures {
                // Every clearance is now exact below the range, or a bound beyond it.
                let clearance = |p: usize| v.clearance.get(p * n + e0 + l);
                near[l] = Proximity::from_distances(&self.chain, model, prox, frames, joint_frames, clearance);
            }
        }
        if damps {
            for k in 0..dof {
                qd_pinv[k] = lanes_io::load(&velocity[k][..valid]);
            }
        }
        let mut lanes = Proximity::far();
        if measures {
            let gather = |f: &dyn Fn(&Proximity<Real>) -> Real| {
                let mut x = [0.0; MAX_LANES];
                for l in 0..valid {
                    x[l] = f(&near[l]);
                }
                lanes_io::load::<L>(&x[..valid])
            };
            for i in 0..MAX_NEAREST {
                lanes.nearest[i] = gather(&|p| p.nearest[i]);
            }
            for k in 0..dof {
                lanes.gradient[k] = gather(&|p| p.gradient[k]);
            }
        }
        (out, lanes)
    }

    /// One control step of envs `e0..min(e0 + L::WIDTH, n)` under `actions` (`(n_envs, dof)`;
    /// empty for pinv control, which ignores them).
    #[inline(always)]
    pub unsafe fn step_block<L: Lane>(&self, v: &Views, e0: usize, actions: &[Real]) {
        let (n, dof, p) = (v.n, self.chain.dof(), &self.params);
        let valid = L::WIDTH.min(n - e0);
        let mut q: [L; MAX_DOF] = self.load_joints(v, &v.state.q, e0, valid);
        let qd_pinv: [L; MAX_DOF] = self.load_joints(v, &v.state.qd_pinv, e0, valid);
        let q_before = q;
        let mut action = [L::splat(0.0); MAX_DOF];
        if p.control != Control::Pinv {
            lanes_io::load_rows(&actions[e0 * dof..(e0 + valid) * dof], &mut action[..dof]);
        }
        let cmd = command(p, &qd_pinv, &action, dof);
        // The servo model reads the previous step's velocity; the kinematic arm does not.
        let mut qd: [L; MAX_DOF] = if p.actuator.servo().is_some() {
            self.load_joints(v, &v.state.qd, e0, valid)
        } else {
            [L::splat(0.0); MAX_DOF]
        };
        integrate(&self.chain, p.dt, &p.actuator, &mut q[..dof], &cmd[..dof], &mut qd[..dof]);
        let [px, py, pz] = v.rows(&v.state.target_pos, e0, valid);
        let [qx, qy, qz, qw] = v.rows(&v.state.target_quat, e0, valid);
        let mut m = measure(&self.chain, p, &q[..dof], L::Vec3::new(px, py, pz), L::Quat::from_xyzw(qx, qy, qz, qw));
        let dist = m.dx.length();
        let speed = norm(&qd[..dof]);
        let mut dq_abs = [L::splat(0.0); MAX_DOF];
        for k in 0..dof {
            dq_abs[k] = (q[k] - q_before[k]).abs();
        }
        let (collided, near) = self.sphere_pass(v, e0, valid, &q[..dof], Some(&dq_abs[..dof]), &mut m.qd_pinv[..dof]);
        let r = reward(p, dist, speed, m.beta, L::mask_from(&collided), &near).total();
        self.publish(v, e0, valid, &q, &qd, &m, &near);
        let (r, dist, speed, beta) =
            (lanes_io::to_array(r), lanes_io::to_array(dist), lanes_io::to_array(speed), lanes_io::to_array(m.beta));
        let dim = self.layout.dim();
        for l in 0..valid {
            let e = e0 + l;
            let t = v.state.t.get(e) + 1;
            let ret = v.state.ep_return.get(e) + r[l];
            let terminated = p.collisions && collided[l];
            let truncated = !terminated && t >= p.episode_len;
            v.reward.set(e, r[l]);
            v.terminated.set(e, terminated as u8);
            v.truncated.set(e, truncated as u8);
            v.state.clock.set(e, v.state.clock.get(e).wrapping_add(1));
            if terminated || truncated {
                v.end_distance.set(e, dist[l]);
                v.end_speed.set(e, speed[l]);
                v.end_angle.set(e, beta[l]);
                v.end_return.set(e, ret);
                v.end_length.set(e, t);
                v.end_obs.chunk(e * dim, dim).copy_from_slice(v.obs.chunk(e * dim, dim));
                self.reset_env(v, e);
            } else {
                v.state.t.set(e, t);
                v.state.ep_return.set(e, ret);
            }
        }
    }
}
