//! `reachrl eval`: an agent on the fixed test episodes, beside the thesis's rows.

use std::collections::BTreeMap;
use std::path::PathBuf;

use serde::Serialize;

use super::common::{
    check_count, check_json, check_non_negative, check_positive, maybe_json, robots_as, WorkspaceArgs,
};
use crate::agent::Agent;
use crate::backend::BackendKind;
use crate::config::profile::Profile;
use crate::env::params::{Base, JointLimitParams, OrientationError};
use crate::env::{Actuator, DamperParams, EnvParams, Task};
use crate::error::{Error, Result};
use crate::eval::episodes::N_TEST_EPISODES;
use crate::eval::pinv::{evaluate_agent, evaluate_pinv, PinvSetup};
use crate::eval::{FailureBreakdown, Metrics};
use crate::plan::agent8::PlannerParams;
use crate::report::eval_table::{eval_table, EvalRow};
use crate::run::{TrainedPolicy, World};
use crate::thesis::thesis_row_for;

/// Arguments of `reachrl eval`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A robot (shipped name, directory, robot.toml or URDF), or `all` for the shipped four.
    #[arg(long, required_unless_present = "checkpoint", default_value = "all")]
    robot: String,
    /// Reach (position) or pose (position + orientation) targets.
    #[arg(long, value_enum, default_value = "reach")]
    task: Task,
    /// The agent to evaluate (without --checkpoint): one of Agents 5–8, which run without
    /// learning.
    #[arg(long, value_enum, default_value = "pinv")]
    agent: Agent,
    /// Evaluate a trained run instead: its directory (`runs/<name>`); robot and task come from it.
    #[arg(long, conflicts_with_all = ["robot", "task"])]
    checkpoint: Option<std::path::PathBuf>,
    /// With --checkpoint: the checkpoint of this iteration instead of the newest (a run keeps
    /// its newest `[checkpoint] keep`).
    #[arg(long, requires = "checkpoint")]
    iteration: Option<u64>,
    /// With --checkpoint: also evaluate with switching (DLS alone within 5 cm).
    #[arg(long, requires = "checkpoint")]
    switching: bool,
    /// With --checkpoint: also run the controllers without learning — Agent 5 (DLS) and Agent 6
    /// (DLS with joint-limit handling) — on the same test episodes, as rows of the same table.
    #[arg(long, requires = "checkpoint")]
    baseline: bool,
    /// With --checkpoint: change a key of the run's config for this evaluation, by its dotted
    /// path (repeatable): environment, evaluation and workspace settings, e.g.
    /// `--set env.damper.influence=0.05 --set eval.switching_radius=0.02`; keys that change
    /// what the networks read or output are refused.
    #[arg(long = "set", value_name = "KEY=VALUE", requires = "checkpoint")]
    set: Vec<crate::config::overrides::Assignment>,
    /// With --checkpoint: operand precision of the policy's matrix products (default: the one
    /// the run trained in).
    #[arg(long, value_enum, requires = "checkpoint")]
    precision: Option<crate::policy::matmul::Precision>,
    /// Evaluate the first N of the 1000 test episodes.
    #[arg(long, default_value_t = N_TEST_EPISODES)]
    episodes: usize,
    /// DLS damping k (default 0.05; under --profile thesis-code 0.001).
    #[arg(long)]
    damping: Option<f32>,
    /// Task-space gain K (1/s) (default 1).
    #[arg(long)]
    gain: Option<f32>,
    /// Agent 6: null-space pull toward mid-range (rad/s at a limit).
    #[arg(long, default_value_t = JointLimitParams::default().gain)]
    ns_gain: f32,
    /// Agent 6: weighted-least-norm strength for joints driven toward a limit.
    #[arg(long, default_value_t = JointLimitParams::default().weighting)]
    ns_weighting: f32,
    /// Agent 6: plain DLS within this distance to the target (m).
    #[arg(long, default_value_t = JointLimitParams::default().handover)]
    ns_handover: f32,
    /// Agent 7: pairs nearer than this (m) are held to the damper's bound.
    #[arg(long, default_value_t = DamperParams::AGENT7.influence)]
    damper_influence: f32,
    /// Agent 7: the distance (m) where the damper stops an approach.
    #[arg(long, default_value_t = DamperParams::AGENT7.safety)]
    damper_safety: f32,
    /// Agent 7: the approach speed (m/s) allowed at the influence distance.
    #[arg(long, default_value_t = DamperParams::AGENT7.gain)]
    damper_gain: f32,
    /// Agent 8: IK starts per episode (the episode's start, then workspace configurations).
    #[arg(long, default_value_t = PlannerParams::default().restarts)]
    plan_restarts: usize,
    /// Agent 8: the share of each joint's speed limit its path is tracked at.
    #[arg(long, default_value_t = PlannerParams::default().speed)]
    plan_speed: f32,
    /// Run the validation episodes (drawn apart from the test episodes, for tuning) instead of
    /// the test episodes.
    #[arg(long, conflicts_with = "checkpoint")]
    validation: bool,
    /// Self-collisions end episodes (and count in `collision_rate`); test episodes come from
    /// collision-free workspace points.
    #[arg(long, conflicts_with = "checkpoint")]
    collisions: bool,
    /// Worker threads (CPU backend).
    #[arg(long, default_value_t = 2)]
    threads: usize,
    /// Where the environments run.
    #[arg(long, value_enum, default_value = "cpu")]
    backend: BackendKind,
    #[command(flatten)]
    ws: WorkspaceArgs,
    /// Also write the figures as JSON.
    #[arg(long)]
    json: Option<PathBuf>,
    /// Record test episodes to this MCAP file for Foxglove (with `--robot all`, one file per
    /// robot: `<stem>_<robot>.mcap`).
    #[arg(long)]
    mcap: Option<PathBuf>,
    /// Also print why episodes fail: how many end beyond 5 cm with a joint at a position limit
    /// (per joint), how far from the target they end, how soon episodes first came within 5 cm,
    /// and what escaping the failures takes (moving toward the target's own joint vector until
    /// the DLS term alone converges).
    #[arg(long)]
    failures: bool,
    /// Episodes to record with --mcap (default: 5, or --episodes when fewer; at most --episodes).
    #[arg(long, requires = "mcap")]
    mcap_episodes: Option<usize>,
    /// Without --checkpoint: start and target from a fixed point set instead of the sampled
    /// workspace — a folder with `W4.csv` (joint vectors) and `test_episodes.csv`, or a folder
    /// of such folders by robot name, e.g. `data/thesis-code` (the thesis author's points and
    /// test episodes); `none`: sample, also under --profile thesis-code.
    #[arg(long, conflicts_with_all = ["checkpoint", "validation"])]
    point_set: Option<PathBuf>,
    /// Without --checkpoint: clip the base controller's velocity to ±this (rad/s) before the
    /// joints' limits (0: off, the default; the thesis author's Agent 5: 1).
    #[arg(long, conflicts_with = "checkpoint")]
    action_bound: Option<f32>,
    /// Without --checkpoint, reach: divide the error by --far-error-divisor beyond this
    /// distance (m) (0: off, the default; the thesis author's Agent 5: 0.5).
    #[arg(long, conflicts_with = "checkpoint")]
    far_error_distance: Option<f32>,
    /// See --far-error-distance (default 1; the thesis author's Agent 5: 3).
    #[arg(long, conflicts_with = "checkpoint")]
    far_error_divisor: Option<f32>,
    /// Without --checkpoint: how commands become motion: `kinematic` (the default) or `servo`,
    /// the arm's fitted position servo (thesis-code variants of the shipped arms only).
    #[arg(long, value_enum, conflicts_with = "checkpoint")]
    actuator: Option<ActuatorKind>,
    /// Without --checkpoint, pose: the orientation error DLS tracks (default rotation-vector;
    /// the thesis author's: rpy).
    #[arg(long, value_enum, conflicts_with = "checkpoint")]
    orientation_error: Option<OrientationError>,
    /// `thesis-code` runs Agent 5 as the thesis author's code did — each shipped arm's variant
    /// in robots/thesis-code/, the author's points and test episodes (data/thesis-code/, unless
    /// --point-set names others), velocities bounded at ±1 rad/s, the error divided by 3 beyond
    /// 0.5 m, damping 0.001 for its undamped pseudo-inverse, the fitted position-servo actuator,
    /// the RPY orientation error, collided episodes read with the arm stopped at the contact.
    /// Each of these flags given explicitly overrides its profile value (an ablation switches
    /// one back). Run from the repository root. With --checkpoint: the policy keeps its robot,
    /// workspace and observation, and runs under the profile's bound, base controller
    /// settings, actuator and reading of collided episodes.
    #[arg(long, value_enum, default_value = "default")]
    profile: Profile,
    /// Without --checkpoint: read a collided episode's final speed as 0, the arm stopped at the
    /// contact as the thesis author's physics stops it (`true` under --profile thesis-code;
    /// `--stopped-at-contact false` switches it off there).
    #[arg(long, conflicts_with = "checkpoint", num_args = 0..=1, default_missing_value = "true")]
    stopped_at_contact: Option<bool>,
}

impl Args {
    /// Agent 7's damper as the `--damper-*` flags set it.
    fn damper(&self) -> DamperParams {
        DamperParams { influence: self.damper_influence, safety: self.damper_safety, gain: self.damper_gain }
    }

    /// The episodes `--mcap` records.
    fn mcap_episodes(&self) -> usize {
        self.mcap_episodes.unwrap_or(self.episodes.min(5))
    }
}

/// The MCAP file for `robot` when `count` robots are evaluated.
fn mcap_path(base: &std::path::Path, robot: &str, count: usize) -> PathBuf {
    if count == 1 {
        return base.to_owned();
    }
    let stem = base.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "episodes".into());
    base.with_file_name(format!("{stem}_{robot}.mcap"))
}

#[derive(Serialize)]
struct EvalJson {
    robot: String,
    task: Task,
    agent: &'static str,
    params: EnvParams,
    metrics: Metrics,
    #[serde(skip_serializing_if = "Option::is_none")]
    failures: Option<FailureBreakdown>,
    thesis: Option<crate::thesis::ThesisRow>,
}

/// `--json` of a checkpoint's evaluation: the figures, and with `--failures` the breakdown per
/// agent label (`3`, `3/Sw`).
#[derive(Serialize)]
struct CheckpointJson<'a> {
    #[serde(flatten)]
    eval: &'a crate::eval::FinalEval,
    #[serde(skip_serializing_if = "Option::is_none")]
    failures: Option<BTreeMap<String, FailureBreakdown>>,
}

fn check(a: &Args) -> Result<()> {
    let bad = |what: &str, value: String, valid: &str| {
        Err(Error::InvalidValue { what: what.into(), value, valid: valid.into() })
    };
    if a.episodes == 0 || a.episodes > N_TEST_EPISODES {
        return bad("--episodes", a.episodes.to_string(), "1 to 1000");
    }
    // clap drops `requires = "checkpoint"` where --robot or --task is given (they conflict with
    // --checkpoint), so the checkpoint-only flags are checked here.
    if a.checkpoint.is_none() {
        let given = [
            ("--set", !a.set.is_empty()),
            ("--iteration", a.iteration.is_some()),
            ("--switching", a.switching),
            ("--baseline", a.baseline),
            ("--precision", a.precision.is_some()),
        ];
        if let Some((flag, _)) = given.iter().find(|(_, on)| *on) {
            return bad(
                flag,
                "given without --checkpoint".into(),
                "a flag of a trained run's evaluation: add --checkpoint DIR",
            );
        }
    }
    check_non_negative("--action-bound", a.action_bound.unwrap_or(0.0))?;
    check_non_negative("--far-error-distance", a.far_error_distance.unwrap_or(0.0))?;
    if let Some(d) = a.far_error_divisor.filter(|d| !(d.is_finite() && *d >= 1.0)) {
        return bad("--far-error-divisor", d.to_string(), "a finite number >= 1");
    }
    check_positive("--damping", a.damping.unwrap_or(1.0))?;
    check_positive("--gain", a.gain.unwrap_or(1.0))?;
    check_count("--threads", a.threads)?;
    for (what, v) in [("--ns-gain", a.ns_gain), ("--ns-weighting", a.ns_weighting), ("--ns-handover", a.ns_handover)] {
        check_non_negative(what, v)?;
    }
    if let Some((flag, value, valid)) = a.damper().invalid(|f| format!("--damper-{f}")) {
        return bad(&flag, value, &valid);
    }
    check_count("--plan-restarts", a.plan_restarts)?;
    if !(a.plan_speed > 0.0 && a.plan_speed <= 1.0) {
        return bad("--plan-speed", a.plan_speed.to_string(), "a share of the joint speed limits in (0, 1]");
    }
    if !(1..=a.episodes).contains(&a.mcap_episodes()) {
        return bad("--mcap-episodes", a.mcap_episodes().to_string(), &format!("1 to --episodes = {}", a.episodes));
    }
    check_json(a.json.as_deref())
}

/// How `--actuator` moves the arm.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum ActuatorKind {
    /// At the commanded velocity.
    Kinematic,
    /// The arm's fitted position servo.
    Servo,
}

/// Agent 5's environment on `arm`: the profile's settings, then every flag given explicitly.
fn environment(a: &Args, base: EnvParams, arm: &str) -> EnvParams {
    let p = a.profile.runtime(base, arm);
    let actuator = match a.actuator {
        None => p.actuator,
        Some(ActuatorKind::Kinematic) => Actuator::Kinematic,
        Some(ActuatorKind::Servo) => Profile::ThesisCode.actuator(arm),
    };
    if a.actuator == Some(ActuatorKind::Servo) && actuator == Actuator::Kinematic {
        eprintln!("{arm}: no fitted servo (only the shipped arms have one): kinematic");
    }
    EnvParams {
        damping: a.damping.unwrap_or(p.damping),
        gain: a.gain.unwrap_or(p.gain),
        action_bound: a.action_bound.unwrap_or(p.action_bound),
        far_error_distance: a.far_error_distance.unwrap_or(p.far_error_distance),
        far_error_divisor: a.far_error_divisor.unwrap_or(p.far_error_divisor),
        orientation_error: a.orientation_error.unwrap_or(p.orientation_error),
        actuator,
        ..p
    }
}

/// Runs the evaluation and prints the table.
pub fn run(a: Args) -> Result<()> {
    check(&a)?;
    if let Some(dir) = &a.checkpoint {
        return run_checkpoint(&a, dir);
    }
    let pose = a.task == Task::Pose;
    let mut rows = Vec::new();
    let mut out = Vec::new();
    let mut breakdowns = Vec::new();
    let robots = robots_as(&a.robot, |name| a.profile.robot(name))?;
    let point_set = match &a.point_set {
        Some(p) if p.as_os_str() == "none" => None,
        Some(p) => Some(p.clone()),
        None => a.profile.point_set()?,
    };
    let mut setup = PinvSetup {
        record: None,
        survey_escapes: a.failures,
        task: a.task,
        collisions: a.collisions,
        env: a.agent.env(
            EnvParams { collisions: a.collisions, ..EnvParams::new(a.task, crate::env::Control::Pinv) },
            JointLimitParams { gain: a.ns_gain, weighting: a.ns_weighting, handover: a.ns_handover },
            a.damper(),
        ),
        episodes: a.episodes,
        validation: a.validation,
        backend: a.backend,
        threads: a.threads,
        point_set,
        stopped_at_contact: a.stopped_at_contact.unwrap_or(a.profile.stops_at_contacts()),
        points_per_region: 0,
    };
    for robot in &robots {
        setup.env = environment(&a, setup.env, &robot.chain.name);
        setup.record = a.mcap.as_ref().map(|m| (mcap_path(m, &robot.chain.name, robots.len()), a.mcap_episodes()));
        let p = PlannerParams { restarts: a.plan_restarts, speed: a.plan_speed, ..Default::default() };
        let (r, plans) = evaluate_agent(a.agent, robot, &a.ws.spec(robot), &a.ws.cache(), &setup, &p)?;
        if let Some(plans) = plans {
            let [no_goal, no_free, no_path] = plans.failures;
            eprintln!(
                    "{}: agent 8 planned {} episodes, {:.2} ms each on average (longest path search {:.1} ms); {} by RRT-Connect; no plan: {no_goal} without an IK solution, {no_free} with none collision-free, {no_path} without a path ({:.1}%)",
                    robot.chain.name,
                    plans.episodes,
                    1e3 * plans.mean_seconds,
                    1e3 * plans.max_path_seconds,
                    plans.rrt,
                    100.0 * (no_goal + no_free + no_path) as f64 / plans.episodes.max(1) as f64
                );
        }
        if let Some((path, k)) = &setup.record {
            eprintln!("{}: recorded {k} episodes to {}", robot.chain.name, path.display());
        }
        eprintln!("{}: {}", robot.chain.name, r.device);
        if a.collisions {
            eprintln!(
                "{}: {} of {} sampled joint vectors rejected as self-colliding ({:.1}%)",
                robot.chain.name,
                r.rejected.collision,
                r.rejected.drawn,
                100.0 * r.rejected.collision as f64 / r.rejected.drawn.max(1) as f64
            );
        }
        let (m, params) = (r.metrics, r.params);
        let name = robot.chain.name.clone();
        if a.failures {
            breakdowns.push(format!("{name}, {}: {}", a.agent.name(), r.failures));
        }
        // The thesis has no Agent 6; its Pseudo row is the one to read it against.
        let th = thesis_row_for(&name, pose, a.collisions, Agent::Pinv, false);
        rows.push(EvalRow { robot: name.clone(), agent: a.agent.name().into(), metrics: m, thesis: th });
        let failures = a.failures.then_some(r.failures);
        out.push(EvalJson {
            robot: name,
            task: a.task,
            agent: a.agent.name(),
            params,
            metrics: m,
            failures,
            thesis: th,
        });
    }
    let set = if a.validation { "validation" } else { "test" };
    println!(
        "{} {set} episodes, task {:?}, damping {}, gain {} 1/s",
        a.episodes, a.task, setup.env.damping, setup.env.gain
    );
    if let Base::Nullspace(l) = setup.env.base {
        println!(
            "agent 6: null-space gain {} rad/s, weighting {}, plain DLS within {} m (thesis rows: Pseudo)",
            l.gain, l.weighting, l.handover
        );
    }
    let d = setup.env.damper;
    if d.on() {
        println!(
            "agent 7: agent 6 with pairs nearer than {} m closing at most {} m/s, slowing to a stop at {} m",
            d.influence, d.gain, d.safety
        );
    }
    print!("{}", eval_table(&rows, pose));
    if a.collisions {
        for r in &rows {
            let free = r.metrics.mjv_free.map_or("– (every episode collided)".into(), |v| format!("{v:.3} rad/s"));
            println!("{}: MJV over the episodes without a collision {free}", r.robot);
        }
    }
    print!("{}", breakdowns.concat());
    maybe_json(a.json.as_deref(), &out)
}

/// Agents 5 and 6 on the test episodes of the run of `t` (its workspace, episode length, damping
/// and gain), as table rows.
fn baseline_rows(a: &Args, t: &TrainedPolicy) -> Result<Vec<EvalRow>> {
    let cfg = &t.cfg;
    let spec = crate::workspace::WorkspaceSpec::for_robot(&t.robot.config, cfg.workspace.samples, cfg.workspace.seed);
    let mut rows = Vec::new();
    for agent in [Agent::Pinv, Agent::Nullspace] {
        eprintln!("evaluating Agent {agent} on the same {} test episodes", a.episodes);
        let setup = PinvSetup {
            task: cfg.task,
            collisions: cfg.collisions,
            env: agent.env(cfg.env_params(), JointLimitParams::default(), DamperParams::OFF),
            episodes: a.episodes,
            validation: false,
            backend: a.backend,
            threads: a.threads,
            record: None,
            survey_escapes: false,
            point_set: cfg.workspace.point_set().map(PathBuf::from),
            stopped_at_contact: cfg.eval.stopped_at_contact,
            points_per_region: cfg.workspace.points_per_region,
        };
        let r = evaluate_pinv(&t.robot, &spec, &a.ws.cache(), &setup)?;
        let (name, pose) = (&t.robot.chain.name, cfg.task == Task::Pose);
        let thesis = thesis_row_for(name, pose, cfg.collisions, agent, false);
        rows.push(EvalRow { robot: name.clone(), agent: agent.to_string(), metrics: r.metrics, thesis });
    }
    Ok(rows)
}

/// Evaluates a trained run's newest checkpoint (or `--iteration`'s).
fn run_checkpoint(a: &Args, dir: &std::path::Path) -> Result<()> {
    let mut t = TrainedPolicy::load_at(dir, a.iteration)?.with_overrides(&a.set)?;
    if let Some(p) = a.precision {
        t.ac.kernel = p.kernel();
    }
    if a.profile != Profile::Default {
        t.params = a.profile.runtime(t.params, &t.robot.chain.name);
        t.cfg.eval.stopped_at_contact |= a.profile.stops_at_contacts();
        eprintln!("evaluating under --profile {:?}: {:?}", a.profile, t.params.actuator);
    }
    let world = World::load(&t.cfg, &t.robot, a.ws.cache_dir.as_ref())?;
    eprintln!("evaluating {} on {} test episodes", t.cfg.name, a.episodes);
    let (e, explained) = t.final_eval_explained(&world, a.episodes, a.switching, a.failures)?;
    if let Some(path) = &a.mcap {
        let (path, c) = t.record_episodes(&world, a.mcap_episodes(), a.switching, path)?;
        eprintln!("recorded {} episodes ({} steps) to {}", c.episodes, c.steps, path.display());
    }
    let pose = t.cfg.task == Task::Pose;
    let agent = t.cfg.agent;
    let mut rows = e.rows(pose, agent);
    if a.baseline {
        rows.extend(baseline_rows(a, &t)?);
    }
    println!(
        "{}: {} test episodes, task {:?}, agent {agent}, {} training steps",
        e.run, a.episodes, t.cfg.task, e.env_steps
    );
    print!("{}", eval_table(&rows, pose));
    let failures = a.failures.then(|| explained.into_iter().collect::<BTreeMap<_, _>>());
    for (agent, b) in failures.iter().flatten() {
        print!("agent {agent}: {b}");
    }
    maybe_json(a.json.as_deref(), &CheckpointJson { eval: &e, failures })
}
