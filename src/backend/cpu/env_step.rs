//! One environment's step on the CPU: gather its state from the struct-of-arrays buffers, run
//! the per-environment functions of [`crate::env`], scatter the results back.

use std::sync::Arc;

use super::par_slice::ParSlice;
use crate::backend::layout::{EnvState, StepOutputs};
use crate::collision::spheres::{collides, SphereModel};
use crate::env::integrate::{command, integrate};
use crate::env::reward::reward;
use crate::env::{measure, EnvParams, Measure, ObsLayout};
use crate::math::{Quat, Real, Vec3, MAX_DOF};
use crate::rng::{index, KeyedRng, Stream};
use crate::robot::Chain;
use crate::workspace::Workspace;

/// What every environment shares: the robot, the task, the random key, the point set and, for
/// collision-aware tasks, the sphere model.
pub struct EnvKernel {
    pub chain: Chain,
    pub collision: Option<Arc<SphereModel>>,
    pub params: EnvParams,
    pub layout: ObsLayout,
    pub rng: KeyedRng,
    pub ws: Arc<Workspace>,
}

/// Parallel views of the state and output buffers.
pub struct Views<'a> {
    n: usize,
    reset_points: &'a [u32],
    q: ParSlice<'a, Real>,
    qd: ParSlice<'a, Real>,
    qd_pinv: ParSlice<'a, Real>,
    target_pos: ParSlice<'a, Real>,
    target_quat: ParSlice<'a, Real>,
    t: ParSlice<'a, u32>,
    clock: ParSlice<'a, u32>,
    ep_return: ParSlice<'a, Real>,
    obs: ParSlice<'a, Real>,
    reward: ParSlice<'a, Real>,
    terminated: ParSlice<'a, u8>,
    truncated: ParSlice<'a, u8>,
    end_distance: ParSlice<'a, Real>,
    end_speed: ParSlice<'a, Real>,
    end_angle: ParSlice<'a, Real>,
    end_return: ParSlice<'a, Real>,
    end_length: ParSlice<'a, u32>,
    end_obs: ParSlice<'a, Real>,
}

impl<'a> Views<'a> {
    pub fn new(s: &'a mut EnvState, o: &'a mut StepOutputs, n: usize, reset_points: &'a [u32]) -> Self {
        Views {
            n,
            reset_points,
            q: ParSlice::new(&mut s.q),
            qd: ParSlice::new(&mut s.qd),
            qd_pinv: ParSlice::new(&mut s.qd_pinv),
            target_pos: ParSlice::new(&mut s.target_pos),
            target_quat: ParSlice::new(&mut s.target_quat),
            t: ParSlice::new(&mut s.t),
            clock: ParSlice::new(&mut s.clock),
            ep_return: ParSlice::new(&mut s.ep_return),
            obs: ParSlice::new(&mut o.obs),
            reward: ParSlice::new(&mut o.reward),
            terminated: ParSlice::new(&mut o.terminated),
            truncated: ParSlice::new(&mut o.truncated),
            end_distance: ParSlice::new(&mut o.ends.distance),
            end_speed: ParSlice::new(&mut o.ends.joint_speed),
            end_angle: ParSlice::new(&mut o.ends.angle),
            end_return: ParSlice::new(&mut o.ends.ret),
            end_length: ParSlice::new(&mut o.ends.length),
            end_obs: ParSlice::new(&mut o.ends.obs),
        }
    }
}

/// Euclidean norm of the first `n` entries.
#[inline]
fn norm(v: &[Real]) -> Real {
    v.iter().map(|x| x * x).sum::<Real>().sqrt()
}

impl EnvKernel {
    /// # Safety (all methods)
    /// Env `e` is processed by one task only.
    #[inline]
    unsafe fn load_joints(&self, buf: &ParSlice<Real>, n: usize, e: usize) -> [Real; MAX_DOF] {
        let mut x = [0.0; MAX_DOF];
        for (k, xk) in x.iter_mut().enumerate().take(self.chain.dof()) {
            *xk = buf.get(k * n + e);
        }
        x
    }

    #[inline]
    unsafe fn store_joints(&self, buf: &ParSlice<Real>, n: usize, e: usize, x: &[Real]) {
        for (k, &xk) in x.iter().enumerate().take(self.chain.dof()) {
            buf.set(k * n + e, xk);
        }
    }

    #[inline]
    unsafe fn target(&self, v: &Views, e: usize) -> (Vec3, Quat) {
        let n = v.n;
        let p = Vec3::new(v.target_pos.get(e), v.target_pos.get(n + e), v.target_pos.get(2 * n + e));
        let q = Quat::from_xyzw(
            v.target_quat.get(e),
            v.target_quat.get(n + e),
            v.target_quat.get(2 * n + e),
            v.target_quat.get(3 * n + e),
        );
        (p, q)
    }

    /// Writes the state after a (re)start or step: configuration, velocities, DLS velocity and
    /// observation.
    #[inline]
    unsafe fn publish(&self, v: &Views, e: usize, q: &[Real], qd: &[Real], m: &Measure) {
        self.store_joints(&v.q, v.n, e, q);
        self.store_joints(&v.qd, v.n, e, qd);
        self.store_joints(&v.qd_pinv, v.n, e, &m.qd_pinv);
        let dim = self.layout.dim();
        self.layout.write(q, qd, m, self.params.success_radius, v.obs.chunk(e * dim, dim));
    }

    /// Starts env `e` at workspace point `start` with the target of point `target`.
    pub unsafe fn start_episode(&self, v: &Views, e: usize, start: usize, target: usize) {
        let n = v.n;
        let mut q = [0.0; MAX_DOF];
        q[..self.chain.dof()].copy_from_slice(self.ws.joints(start));
        let tp = self.ws.pos[target];
        let tq = self.ws.quat[target];
        for k in 0..3 {
            v.target_pos.set(k * n + e, tp[k]);
        }
        for k in 0..4 {
            v.target_quat.set(k * n + e, tq[k]);
        }
        v.t.set(e, 0);
        v.ep_return.set(e, 0.0);
        let m = measure(&self.chain, &self.params, &q[..self.chain.dof()], Vec3::from_array(tp), Quat::from_array(tq));
        self.publish(v, e, &q, &[0.0; MAX_DOF], &m);
    }

    /// Starts env `e` at a random start and target from the reset points, keyed on its clock.
    pub unsafe fn reset_env(&self, v: &Views, e: usize) {
        let clock = v.clock.get(e);
        let w = self.rng.words(e as u32, clock, Stream::Reset as u32);
        let len = v.reset_points.len() as u32;
        let start = v.reset_points[index(w[0], len) as usize] as usize;
        let target = v.reset_points[index(w[1], len) as usize] as usize;
        v.clock.set(e, clock.wrapping_add(1));
        self.start_episode(v, e, start, target);
    }

    /// One control step of env `e` under `action` (ignored for pinv control).
    pub unsafe fn step_env(&self, v: &Views, e: usize, action: &[Real]) {
        let (n, dof, p) = (v.n, self.chain.dof(), &self.params);
        let mut q = self.load_joints(&v.q, n, e);
        let qd_pinv = self.load_joints(&v.qd_pinv, n, e);
        let cmd = command(p, &qd_pinv, action, dof);
        let mut qd = [0.0; MAX_DOF];
        integrate(&self.chain, p.dt, &mut q[..dof], &cmd[..dof], &mut qd[..dof]);
        let (tp, tq) = self.target(v, e);
        let m = measure(&self.chain, p, &q[..dof], tp, tq);
        let dist = m.dx.length();
        let speed = norm(&qd[..dof]);
        let collided = match &self.collision {
            Some(model) if p.collisions => collides(&self.chain, model, &q[..dof]),
            _ => false,
        };
        let r = reward(p, dist, speed, m.beta, collided).total();
        let t = v.t.get(e) + 1;
        let ret = v.ep_return.get(e) + r;
        let terminated = p.collisions && collided;
        let truncated = !terminated && t >= p.episode_len;
        v.reward.set(e, r);
        v.terminated.set(e, terminated as u8);
        v.truncated.set(e, truncated as u8);
        v.clock.set(e, v.clock.get(e).wrapping_add(1));
        if terminated || truncated {
            v.end_distance.set(e, dist);
            v.end_speed.set(e, speed);
            v.end_angle.set(e, m.beta);
            v.end_return.set(e, ret);
            v.end_length.set(e, t);
            let dim = self.layout.dim();
            self.layout.write(&q, &qd, &m, p.success_radius, v.end_obs.chunk(e * dim, dim));
            self.reset_env(v, e);
        } else {
            v.t.set(e, t);
            v.ep_return.set(e, ret);
            self.publish(v, e, &q, &qd, &m);
        }
    }
}
