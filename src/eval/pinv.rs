//! The controllers without learning — Agent 5, the raw damped-least-squares pseudo-inverse;
//! Agent 6, DLS with joint-limit handling (`env.base`); Agent 7, that with the self-collision
//! damper (`env.damper`); Agent 8, planned paths before the base controller — on a robot's fixed
//! test episodes (or the validation episodes that tune them), with or without self-collisions:
//! the evaluation `reachrl eval --agent pinv|nullspace|damper|planner` and `reachrl report` run.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::episodes::validation_episodes;
use super::recording::record_episodes;
use super::{evaluate, test_episodes, FailureBreakdown, Metrics};
use crate::agent::Agent;
use crate::backend::{make_backend, BackendKind, BackendSpec};
use crate::collision::CollisionModel;
use crate::env::{Control, EnvParams, Task};
use crate::error::Result;
use crate::math::Real;
use crate::plan::agent8::{plan, PlannerParams, Tracker};
use crate::robot::Robot;
use crate::workspace::cache::load_or_sample;
use crate::workspace::fixed_points::keep_fixed_points;
use crate::workspace::point_set::{read_point_set, LAST_REGION_FILE};
use crate::workspace::{Rejections, WorkspaceSpec};

/// What the evaluation runs on.
#[derive(Clone, Debug)]
pub struct PinvSetup {
    /// Reach or pose.
    pub task: Task,
    /// Collision-aware episodes.
    pub collisions: bool,
    /// Episode length, dt, DLS damping and gain, reward weights and the base controller (task,
    /// control and collisions are set from the fields above).
    pub env: EnvParams,
    /// Test episodes (≤ 1000).
    pub episodes: usize,
    /// Run the validation episodes instead of the test episodes.
    pub validation: bool,
    /// Where the environments run, on how many threads.
    pub backend: BackendKind,
    /// CPU threads.
    pub threads: usize,
    /// Also record the first this-many test episodes (at most `episodes`) to this MCAP file.
    pub record: Option<(PathBuf, usize)>,
    /// Also survey what escaping the failures takes ([`EscapeSurvey`](super::escapes::EscapeSurvey)).
    pub survey_escapes: bool,
    /// Run on a fixed point set instead of the sampled workspace: a folder holding `W4.csv`
    /// and `test_episodes.csv`, or one holding such a folder per robot name
    /// ([`crate::workspace::point_set`]).
    pub point_set: Option<PathBuf>,
    /// Read a collided episode's final speed as 0: the arm stopped at the contact
    /// ([`crate::eval::runner::EpisodeFinals::stop_at_contacts`]).
    pub stopped_at_contact: bool,
    /// Sampled workspace: each region keeps this many points and the test episodes pair the
    /// last region's ([`crate::workspace::fixed_points`]); 0: every point.
    pub points_per_region: usize,
}

impl PinvSetup {
    /// `episodes` validation episodes of `env`'s task on the sampled workspace, on the CPU
    /// (2 threads), nothing recorded: the tuning runs of Agents 6 and 7.
    pub fn validation(env: EnvParams, collisions: bool, episodes: usize) -> Self {
        PinvSetup {
            task: env.task,
            collisions,
            env,
            episodes,
            validation: true,
            backend: BackendKind::Cpu,
            threads: 2,
            record: None,
            survey_escapes: false,
            point_set: None,
            stopped_at_contact: false,
            points_per_region: 0,
        }
    }
}

/// The result: the metrics, why episodes failed, the params used, the workspace's rejection
/// counts and the device.
pub struct PinvResult {
    /// The evaluation metrics.
    pub metrics: Metrics,
    /// Failed episodes at joint limits, arrival times.
    pub failures: FailureBreakdown,
    /// The environment parameters.
    pub params: EnvParams,
    /// Workspace draw counts (collision rejections with collisions on).
    pub rejected: Rejections,
    /// The device description.
    pub device: String,
}

/// Runs Agent 5 (or 6, or 7: the base controller `s.env` names) for `robot` on the workspace
/// `spec` (cached under `cache`).
pub fn evaluate_pinv(robot: &Robot, spec: &WorkspaceSpec, cache: &Path, s: &PinvSetup) -> Result<PinvResult> {
    Ok(evaluate_controller(robot, spec, cache, s, None)?.0)
}

/// Runs Agent 8 — planned joint paths on the base controller of `s.env`, which takes over at
/// each plan's goal and runs the episodes without a plan — and says what the planning cost.
pub fn evaluate_planner(
    robot: &Robot,
    spec: &WorkspaceSpec,
    cache: &Path,
    s: &PinvSetup,
    planner: &PlannerParams,
) -> Result<(PinvResult, PlanSummary)> {
    let (r, summary) = evaluate_controller(robot, spec, cache, s, Some(planner))?;
    Ok((r, summary.expect("a planner's evaluation has a plan summary")))
}

/// Runs `agent`, one of the agents without learning (5–8) whose base controller and damper
/// `s.env` holds ([`Agent::env`]): Agent 8 plans first with `planner` and says what the planning
/// cost, the others follow their base controller.
pub fn evaluate_agent(
    agent: Agent,
    robot: &Robot,
    spec: &WorkspaceSpec,
    cache: &Path,
    s: &PinvSetup,
    planner: &PlannerParams,
) -> Result<(PinvResult, Option<PlanSummary>)> {
    evaluate_controller(robot, spec, cache, s, (agent == Agent::Planner).then_some(planner))
}

/// What Agent 8's planning cost on an evaluation's episodes.
#[derive(Clone, Copy, Debug, serde::Serialize)]
pub struct PlanSummary {
    /// Episodes planned.
    pub episodes: usize,
    /// Episodes without a plan: no IK solution, none collision-free, no path found.
    pub failures: [usize; 3],
    /// Episodes whose straight joint segment to the goal was blocked (RRT-Connect ran).
    pub rrt: usize,
    /// Mean planning time per episode (s): the batched IK's share plus its path search.
    pub mean_seconds: f64,
    /// The longest path search of one episode (s).
    pub max_path_seconds: f64,
}

fn evaluate_controller(
    robot: &Robot,
    spec: &WorkspaceSpec,
    cache: &Path,
    s: &PinvSetup,
    planner: Option<&PlannerParams>,
) -> Result<(PinvResult, Option<PlanSummary>)> {
    // Agent 8 commands its path velocity as the hybrid action's correction of the base.
    let control = if planner.is_some() { Control::Hybrid } else { Control::Pinv };
    let params = EnvParams { task: s.task, control, collisions: s.collisions, ..s.env };
    let collision = CollisionModel::spheres_if(params.needs_spheres(), robot, cache)?;
    // Only a collision-aware task's workspace leaves out self-colliding samples.
    let rejecting = collision.as_deref().filter(|_| s.collisions);
    let (ws, (starts, targets)) = match &s.point_set {
        Some(dir) => {
            let dir = if dir.join(LAST_REGION_FILE).is_file() { dir.clone() } else { dir.join(&robot.chain.name) };
            let (ws, (mut starts, mut targets)) = read_point_set(&dir, &robot.chain)?;
            starts.truncate(s.episodes);
            targets.truncate(s.episodes);
            (ws, (starts, targets))
        }
        None => {
            let (mut ws, _, _) = load_or_sample(&robot.chain, spec, rejecting, cache)?;
            let episodes = if s.points_per_region > 0 {
                let (mut starts, mut targets) = keep_fixed_points(&mut ws, s.points_per_region, spec.seed)?;
                starts.truncate(s.episodes);
                targets.truncate(s.episodes);
                (starts, targets)
            } else if s.validation {
                validation_episodes(&ws, s.episodes)
            } else {
                test_episodes(&ws, s.episodes)
            };
            (ws, episodes)
        }
    };
    let rejected = ws.rejected;
    let ws = Arc::new(ws);
    let s = &PinvSetup { episodes: starts.len(), ..s.clone() };
    let chain = &robot.chain;
    let pose = s.task == Task::Pose;
    let plans = match planner {
        Some(p) => Some((plan(chain, &ws, rejecting, pose, (&starts, &targets), p, s.threads)?, p.speed)),
        None => None,
    };
    // Each episode's tracker turns its plan into the action `v − qd_pinv` (the command `v`);
    // without a planner, or once handed over, the action is 0 and the base controller drives.
    let layout = crate::env::ObsLayout::new(chain.dof(), &params);
    let (dof, dim) = (layout.dof, layout.dim());
    let pinv = layout.slices().into_iter().find(|x| x.name == "qd_pinv").map_or(0, |x| x.start);
    let tracking = |k: usize| {
        let mut trackers: Vec<Tracker> = match &plans {
            Some((p, _)) => p.plans[..k].iter().map(Tracker::new).collect(),
            None => Vec::new(),
        };
        let speed = plans.as_ref().map_or(0.0, |(_, v)| *v);
        move |obs: &[Real], actions: &mut Vec<Real>| {
            if trackers.is_empty() {
                return;
            }
            actions.resize(trackers.len() * dof, 0.0);
            for (e, t) in trackers.iter_mut().enumerate() {
                let row = &obs[e * dim..(e + 1) * dim];
                let a = &mut actions[e * dof..(e + 1) * dof];
                match t.velocity(chain, &row[..dof], params.dt, speed, params.action_bound) {
                    Some(v) => (0..dof).for_each(|j| a[j] = v[j] - row[pinv + j]),
                    None => a.fill(0.0),
                }
            }
        }
    };
    let make = |n_envs| {
        make_backend(BackendSpec {
            kind: s.backend,
            chain,
            params,
            workspace: ws.clone(),
            collision: collision.clone(),
            n_envs,
            seed: 0,
            threads: s.threads,
        })
    };
    let (mut env, device) = make(s.episodes)?;
    let mut f = evaluate(env.as_mut(), &starts, &targets, params.episode_len, tracking(s.episodes));
    if s.stopped_at_contact {
        f.stop_at_contacts();
    }
    if let Some((path, k)) = &s.record {
        let k = (*k).min(s.episodes);
        let (mut env, _) = make(k)?;
        let (starts, targets) = (&starts[..k], &targets[..k]);
        let agent = match (planner.is_some(), s.env.damper.on()) {
            (true, _) => Agent::Planner,
            (_, true) => Agent::Damper,
            _ => Agent::of_base(&s.env.base),
        };
        let run = [("controller".to_owned(), agent.title())].into();
        record_episodes(env.as_mut(), robot, starts, targets, &params, path, run, tracking(k))?;
    }
    let metrics = Metrics::from_finals(&f.distance, &f.speed, &f.angle, &f.collided, pose, s.collisions);
    let survey = s.survey_escapes.then_some((&params, &*ws, &targets[..]));
    let failures = FailureBreakdown::explain(chain, &f, survey);
    let summary = plans.map(|(p, _)| {
        let n = p.plans.len().max(1);
        PlanSummary {
            episodes: p.plans.len(),
            failures: p.failures(),
            rrt: p.plans.iter().filter(|x| x.as_ref().is_ok_and(|w| w.len() > 2)).count(),
            mean_seconds: (p.ik_seconds + p.path_seconds.iter().sum::<f64>()) / n as f64,
            max_path_seconds: p.path_seconds.iter().copied().fold(0.0, f64::max),
        }
    });
    Ok((PinvResult { metrics, failures, params, rejected, device }, summary))
}
