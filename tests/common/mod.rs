//! Helpers shared by integration tests.

use std::sync::Arc;

use reachrl::backend::{make_backend, BackendKind, BackendSpec};
use reachrl::collision::SphereModel;
use reachrl::env::EnvParams;
use reachrl::robot::load_robot;
use reachrl::workspace::{Workspace, WorkspaceSpec};

/// What `make_backend` answers for four planar2 environments under `params` on `kind`, with an
/// empty sphere model or (`with_model` false) none: the device's description or the error's text.
pub fn planar_backend(kind: BackendKind, params: EnvParams, with_model: bool) -> Result<String, String> {
    let robot = load_robot(concat!(env!("CARGO_MANIFEST_DIR"), "/robots/planar2")).unwrap();
    let ws = Arc::new(Workspace::sample(&robot.chain, &WorkspaceSpec::new([-1.0, 1.0]), None));
    let collision = with_model.then(|| Arc::new(SphereModel::default()));
    let spec =
        BackendSpec { kind, chain: &robot.chain, params, workspace: ws, collision, n_envs: 4, seed: 0, threads: 1 };
    make_backend(spec).map(|(_, device)| device).map_err(|e| e.to_string())
}
