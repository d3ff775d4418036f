//! The one error type of the crate. Every variant names the file, element, key or value at fault
//! and, where there is one, what would be valid.

use std::path::PathBuf;

/// Errors from loading robots, configs and caches, and from checking user input.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read or written.
    #[error("{action} {path}: {source}")]
    Io {
        /// What was being done ("reading", "writing", ...).
        action: &'static str,
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },

    /// A file an option names does not exist.
    #[error("{flag} {path}: {source}; give {valid}")]
    MissingInput {
        /// The option that named the file (`--sweep`, `--config`).
        flag: &'static str,
        /// The path given.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
        /// What the option takes.
        valid: String,
    },

    /// The URDF is not well-formed XML or not a valid URDF document.
    #[error("{path}: not a valid URDF: {message}")]
    UrdfSyntax {
        /// The URDF file.
        path: PathBuf,
        /// The parser's message.
        message: String,
    },

    /// A link named by the robot config is not in the URDF.
    #[error("{path}: {role} link '{link}' is not in the URDF; links are: {available}")]
    UnknownLink {
        /// The URDF file.
        path: PathBuf,
        /// "base" or "end-effector".
        role: &'static str,
        /// The name asked for.
        link: String,
        /// The URDF's link names, comma-separated.
        available: String,
    },

    /// The end-effector link does not descend from the base link.
    #[error("{path}: end-effector link '{ee}' is not below base link '{base}' in the kinematic tree")]
    NoChain {
        /// The URDF file.
        path: PathBuf,
        /// Base link.
        base: String,
        /// End-effector link.
        ee: String,
    },

    /// The joints do not form a tree: a link with two parent joints, or a cycle.
    #[error("{path}: {what}; the links and joints of a URDF must form a tree")]
    NotATree {
        /// The URDF file.
        path: PathBuf,
        /// Where the tree breaks, naming the link and joints.
        what: String,
    },

    /// The chain from base to end-effector has no revolute, continuous or prismatic joint.
    #[error("{path}: the chain from '{base}' to '{ee}' has no movable joint (revolute, continuous or prismatic)")]
    NoMovableJoint {
        /// The URDF file.
        path: PathBuf,
        /// Base link.
        base: String,
        /// End-effector link.
        ee: String,
    },

    /// The chain has more movable joints than the batched kernels hold.
    #[error("{path}: the chain has {dof} movable joints; at most {max} are supported")]
    TooManyJoints {
        /// The URDF file.
        path: PathBuf,
        /// Movable joints found.
        dof: usize,
        /// [`crate::math::MAX_DOF`].
        max: usize,
    },

    /// A mimic joint lies on the base→end-effector chain, which the controller cannot drive.
    #[error("{path}: joint '{joint}' on the chain mimics '{mimics}'; mimic joints are only supported off the base→end-effector chain")]
    MimicOnChain {
        /// The URDF file.
        path: PathBuf,
        /// The mimic joint.
        joint: String,
        /// The joint it mimics.
        mimics: String,
    },

    /// A joint type that a serial arm chain cannot contain.
    #[error("{path}: joint '{joint}' has type '{kind}' on the chain; valid types are revolute, continuous, prismatic and fixed")]
    UnsupportedJoint {
        /// The URDF file.
        path: PathBuf,
        /// The joint.
        joint: String,
        /// Its type as written.
        kind: String,
    },

    /// A joint's axis is zero or not finite.
    #[error("{path}: joint '{joint}' has axis {axis:?}; the axis must be a finite, non-zero vector")]
    BadAxis {
        /// The URDF file.
        path: PathBuf,
        /// The joint.
        joint: String,
        /// The axis as written.
        axis: [f64; 3],
    },

    /// A joint's limits are not usable.
    #[error("{path}: joint '{joint}' has {what}; {valid}")]
    BadLimit {
        /// The URDF file.
        path: PathBuf,
        /// The joint.
        joint: String,
        /// What is wrong ("lower 1 > upper 0", "velocity limit 0").
        what: String,
        /// What would be valid.
        valid: &'static str,
    },

    /// A mesh file referenced by the URDF does not exist, or is not a regular file.
    #[error("{path}: link '{link}' references mesh '{filename}', resolved to {resolved}, which {why}")]
    MissingMesh {
        /// "does not exist" or "is not a regular file".
        why: &'static str,
        /// The URDF file.
        path: PathBuf,
        /// The link.
        link: String,
        /// The filename as written.
        filename: String,
        /// Where the program looked.
        resolved: PathBuf,
    },

    /// A `package://` mesh path whose package could not be found.
    #[error("{path}: link '{link}' references '{filename}', but package '{package}' is not under any package root ({roots}); add it to [package_roots] in the robot config or to ROS_PACKAGE_PATH")]
    UnknownPackage {
        /// The URDF file.
        path: PathBuf,
        /// The link.
        link: String,
        /// The filename as written.
        filename: String,
        /// The package name.
        package: String,
        /// The roots searched, comma-separated.
        roots: String,
    },

    /// A `<collision>` geometry that cannot be used: an unreadable or empty mesh, a zero-size or
    /// non-finite primitive.
    #[error("{path}: link '{link}': {what}")]
    BadGeometry {
        /// The URDF file.
        path: PathBuf,
        /// The link.
        link: String,
        /// What is wrong, naming the mesh file where there is one, and what would be valid.
        what: String,
    },

    /// A config file is not valid TOML or has a wrong, missing or unknown key.
    #[error("{path}: {message}")]
    Config {
        /// The config file.
        path: PathBuf,
        /// The parser's or validator's message, naming the key.
        message: String,
    },

    /// A `--robot` value that is neither a shipped robot, a directory nor a URDF file.
    #[error("unknown robot '{name}'{hint}: give a shipped robot ({shipped}), a robot directory holding robot.toml, or a .urdf file")]
    UnknownRobot {
        /// What was given.
        name: String,
        /// Shipped robot names.
        shipped: String,
        /// " (did you mean 'x'?)" for a shipped name it is close to, else empty.
        hint: String,
    },

    /// A joint-space input of the wrong length.
    #[error("{what} has {got} values, but robot '{robot}' has {expected} joints ({joints})")]
    WrongLength {
        /// What the input is ("--q").
        what: String,
        /// The robot.
        robot: String,
        /// Values expected.
        expected: usize,
        /// Values given.
        got: usize,
        /// Joint names, comma-separated.
        joints: String,
    },

    /// A value that is not a finite number.
    #[error("{what}: value '{value}' for joint '{joint}' is not a finite number")]
    NotFinite {
        /// Where it came from.
        what: String,
        /// The joint.
        joint: String,
        /// The value as written.
        value: String,
    },

    /// A joint value outside the joint's position limits.
    #[error("{what}: joint '{joint}' = {value} is outside its limits [{lower}, {upper}]")]
    OutOfLimits {
        /// Where it came from.
        what: String,
        /// The joint.
        joint: String,
        /// The value.
        value: f64,
        /// Lower limit.
        lower: f32,
        /// Upper limit.
        upper: f32,
    },

    /// A numeric argument or config value out of its valid range.
    #[error("{what} = {value} is invalid; valid: {valid}")]
    InvalidValue {
        /// The key or flag.
        what: String,
        /// The value as given.
        value: String,
        /// The valid range.
        valid: String,
    },

    /// A cache or data file that exists but cannot be used.
    #[error("{path}: {message}")]
    BadData {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        message: String,
    },

    /// A workspace region with too few points to sample from.
    #[error("robot '{robot}': workspace region {region} holds {points} points; at least {min} are needed (raise --samples or check workspace_z)")]
    EmptyRegion {
        /// The robot.
        robot: String,
        /// Region number (1–4).
        region: usize,
        /// Points found.
        points: usize,
        /// Points needed.
        min: usize,
    },

    /// No usable GPU adapter, or a device error.
    #[error("GPU: {message}")]
    Gpu {
        /// What went wrong and what to do.
        message: String,
    },

    /// Some runs of a sweep failed (the others ran to the end).
    #[error("{failed} of {total} runs failed: {names}; see {summary}")]
    SweepFailed {
        /// Runs that failed.
        failed: usize,
        /// Runs attempted.
        total: usize,
        /// Their names, comma-separated.
        names: String,
        /// The summary file with each failure's reason.
        summary: PathBuf,
    },

    /// A joint origin that is not finite or absurdly far.
    #[error("{path}: joint '{joint}' has origin {what}; {valid}")]
    BadOrigin {
        /// The URDF file.
        path: PathBuf,
        /// The joint.
        joint: String,
        /// What is wrong ("xyz [NaN, 0, 0]").
        what: String,
        /// What would be valid.
        valid: String,
    },

    /// A run or sweep directory that another process is working in.
    #[error("{path} is locked by process {holder}: another reachrl is working on this {what}; wait for it to end (a lock left by a process that has ended is taken over)")]
    Locked {
        /// The lock file.
        path: PathBuf,
        /// "run" or "sweep".
        what: &'static str,
        /// The holder's PID as its lock file gives it ("unknown" when unreadable).
        holder: String,
    },

    /// A signal stopped training after a checkpoint (see `train::stop`).
    #[error("{message}")]
    Stopped {
        /// What was stopped, what was kept and how to continue.
        message: String,
    },

    /// Training produced a non-finite loss, gradient or weight.
    #[error("run '{run}' diverged at iteration {iteration}: {what}; training stopped, and the newest finite checkpoint ({kept}) stays `latest`. Lower ppo.learning_rate or ppo.max_grad_norm, or check log_std_init")]
    Diverged {
        /// The run.
        run: String,
        /// The iteration whose update diverged (1-based).
        iteration: u64,
        /// Which quantity is non-finite, e.g. "value_loss = NaN".
        what: String,
        /// The checkpoint `latest` names, or "none yet".
        kept: String,
    },

    /// An allocation larger than the machine's available memory.
    #[error("{what} needs about {} of memory, but {} is available; {advice}", gib(*needed), gib(*available))]
    TooLarge {
        /// What would be allocated ("training buffers of 1000000000 environments").
        what: String,
        /// Estimated bytes.
        needed: u64,
        /// The machine's available memory (bytes).
        available: u64,
        /// What to reduce.
        advice: String,
    },

    /// A plot could not be drawn.
    #[error("drawing {path}: {message}")]
    Plot {
        /// The image file.
        path: PathBuf,
        /// The drawing backend's message.
        message: String,
    },
}

/// Bytes as GiB with two decimals (memory estimates).
fn gib(bytes: u64) -> String {
    format!("{:.2} GiB", bytes as f64 / (1u64 << 30) as f64)
}

/// The crate's result type.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// An I/O error while reading `path`.
    pub fn reading(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io { action: "reading", path: path.into(), source }
    }

    /// An I/O error while writing `path`.
    pub fn writing(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io { action: "writing", path: path.into(), source }
    }

    /// A CSV error while `action` ("reading", "writing") `path`: an I/O failure as such, any
    /// other (a malformed record, with its line) as an error in the file's content.
    pub fn csv(action: &'static str, path: impl Into<PathBuf>, e: csv::Error) -> Self {
        let (path, message) = (path.into(), e.to_string());
        match e.into_kind() {
            csv::ErrorKind::Io(source) => Error::Io { action, path, source },
            _ => Error::Config { path, message },
        }
    }
}
