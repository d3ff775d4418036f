//! The fixed test episodes: (start, target) pairs of main-workspace points, drawn with a seed of
//! their own so they are the same for every agent of a robot.

use crate::rng::{index, pcg4d, Stream};
use crate::workspace::Workspace;

/// Seed of the test-episode draw (independent of training seeds).
pub const TEST_SEED: u32 = 0x7E57_0001;

/// Seed of the validation-episode draw: episodes for tuning a controller's parameters, drawn
/// apart from the test episodes so that the test set stays unseen.
pub const VALIDATION_SEED: u32 = 0x7E57_0002;

/// Number of test episodes in the thesis's evaluation.
pub const N_TEST_EPISODES: usize = 1000;

/// The first `count` test episodes of `ws` as (start point, target point) index lists.
pub fn test_episodes(ws: &Workspace, count: usize) -> (Vec<u32>, Vec<u32>) {
    episodes_of(TEST_SEED, ws, count)
}

/// The first `count` validation episodes of `ws` (see [`VALIDATION_SEED`]).
pub fn validation_episodes(ws: &Workspace, count: usize) -> (Vec<u32>, Vec<u32>) {
    episodes_of(VALIDATION_SEED, ws, count)
}

fn episodes_of(seed: u32, ws: &Workspace, count: usize) -> (Vec<u32>, Vec<u32>) {
    let len = ws.len() as u32;
    (0..count as u32)
        .map(|i| {
            let w = pcg4d(seed, i, 0, Stream::TestEpisodes as u32);
            (index(w[0], len), index(w[1], len))
        })
        .unzip()
}
