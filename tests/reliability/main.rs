//! Hostile and careless use: one regression test per defect of the reliability issue (locks,
//! divergence, degenerate workspaces, checkpoint order, overflow, names, sizes, broken pipes and
//! the smaller input checks). Each module is one defect; they share `common`.

mod broken_pipe;
mod checkpoint_order;
mod common;
mod degenerate_workspace;
mod divergence;
mod names;
mod overflow;
mod run_lock;
mod size_limits;
mod small_inputs;
