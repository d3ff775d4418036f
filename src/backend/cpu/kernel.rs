//! Which lane type the CPU backend runs its per-block functions on, chosen once from what the
//! processor has, and the loop that hands the blocks of a batch to the threads.
//!
//! A [`BlockOp`] is written once, generic over the lane type; [`Kernel::run`] instantiates it for
//! `f32` (the reference and fallback), or through the detected token of AVX2 (8 lanes) or
//! AVX-512 (16 lanes) inside its `#[target_feature]` function, so the SIMD instantiations are
//! compiled with those instructions while the rest of the program keeps the baseline target.

use rayon::prelude::*;

use crate::math::lane::OnLanes;
use crate::math::Lane;
#[cfg(target_arch = "x86_64")]
use crate::math::{avx2::Avx2, avx512::Avx512};

/// Environments a thread-pool task should at least get with lanes of `width`: some 20 µs of work
/// (an environment-step costs ~0.3 µs on `f32` lanes, under 0.1 µs on SIMD lanes). Below two
/// tasks' worth a batch runs on the calling thread, because waking a pool thread costs more than
/// that (microseconds, tens of them on a loaded machine).
fn grain(width: usize) -> usize {
    if width == 1 {
        64
    } else {
        256
    }
}

/// The instruction set of the batched CPU step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kernel {
    /// One environment per call, `f32` lanes: the reference, and the fallback on processors
    /// without the units below.
    Scalar,
    /// 8 environments per instruction (AVX2 + FMA).
    #[cfg(target_arch = "x86_64")]
    Avx2,
    /// 16 environments per instruction (AVX-512F).
    #[cfg(target_arch = "x86_64")]
    Avx512,
}

/// The environment variable that overrides [`Kernel::detect`].
const KERNEL_VAR: &str = "REACHRL_CPU_KERNEL";

impl Kernel {
    /// Every kernel, narrowest first.
    pub const ALL: &'static [Kernel] = &[
        Kernel::Scalar,
        #[cfg(target_arch = "x86_64")]
        Kernel::Avx2,
        #[cfg(target_arch = "x86_64")]
        Kernel::Avx512,
    ];

    /// Its name: `scalar`, `avx2` or `avx512`.
    pub fn name(self) -> &'static str {
        match self {
            Kernel::Scalar => "scalar",
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2 => "avx2",
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512 => "avx512",
        }
    }

    /// Environments per instruction.
    pub fn lanes(self) -> usize {
        match self {
            Kernel::Scalar => <f32 as Lane>::WIDTH,
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2 => Avx2::WIDTH,
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512 => Avx512::WIDTH,
        }
    }

    /// Whether this processor has the instructions.
    pub fn available(self) -> bool {
        match self {
            Kernel::Scalar => true,
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2 => Avx2::detect().is_some(),
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512 => Avx512::detect().is_some(),
        }
    }

    /// The kernels this processor runs, narrowest first.
    pub fn all_available() -> Vec<Kernel> {
        Kernel::ALL.iter().copied().filter(|k| k.available()).collect()
    }

    /// The widest supported kernel, or the one named by `REACHRL_CPU_KERNEL` (to measure or check
    /// the narrower ones on the same machine); an error names the variable and the kernels this
    /// processor runs when it names an unknown one or one the processor lacks. The command line
    /// checks it before any command runs.
    pub fn from_env() -> crate::error::Result<Kernel> {
        let widest = *Kernel::all_available().last().expect("the scalar kernel always runs");
        let Ok(name) = std::env::var(KERNEL_VAR) else { return Ok(widest) };
        let here = Kernel::all_available().iter().map(|k| k.name()).collect::<Vec<_>>().join(", ");
        match Kernel::ALL.iter().copied().find(|k| k.name() == name) {
            Some(k) if k.available() => Ok(k),
            found => Err(crate::error::Error::InvalidValue {
                what: KERNEL_VAR.into(),
                value: name,
                valid: format!(
                    "{}one of the CPU kernels this processor runs: {here}",
                    if found.is_some() { "this processor lacks its instructions; " } else { "" }
                ),
            }),
        }
    }

    /// [`Kernel::from_env`] for callers past the command line's check.
    ///
    /// # Panics
    /// If `REACHRL_CPU_KERNEL` names an unknown kernel or one this processor lacks.
    pub fn detect() -> Kernel {
        Kernel::from_env().unwrap_or_else(|e| panic!("{e}"))
    }

    /// Stops the program: [`Kernel::run`] asked for instructions this processor lacks.
    fn lacking(self) -> ! {
        panic!("this processor lacks the {} instructions", self.name())
    }

    /// Runs `op` on every block of [`Kernel::lanes`] environments among `n`, on `pool`'s
    /// threads or, for small batches or one thread, on the calling one.
    ///
    /// # Safety
    /// `op` may run its blocks concurrently, each exactly once.
    ///
    /// # Panics
    /// If this processor lacks the kernel's instructions.
    pub(super) unsafe fn run<O: BlockOp>(self, pool: &rayon::ThreadPool, n: usize, op: &O) {
        match self {
            // SAFETY (all arms): blocks are disjoint.
            Kernel::Scalar => for_each_block(pool, n, 1, |e0| unsafe { op.on::<f32>(e0) }),
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2 => {
                let t = Avx2::detect().unwrap_or_else(|| self.lacking());
                for_each_block(pool, n, Avx2::WIDTH, |e0| unsafe { t.run(op, e0) })
            }
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512 => {
                let t = Avx512::detect().unwrap_or_else(|| self.lacking());
                for_each_block(pool, n, Avx512::WIDTH, |e0| unsafe { t.run(op, e0) })
            }
        }
    }
}

/// Work on one block of environments, generic over the lane type: its [`OnLanes::on`]
/// processes environments `e0..min(e0 + L::WIDTH, n)`, `#[inline(always)]` down to every
/// lane-generic function it calls, and is unsafe to call while another task processes these
/// environments.
pub(super) trait BlockOp: OnLanes + Sync {}

impl<O: OnLanes + Sync> BlockOp for O {}

/// Calls `f(e0)` for the first environment of every block of `width` among `n`: in parallel on
/// `pool` when there is more than one task's worth of work, else here.
pub(super) fn for_each_block(pool: &rayon::ThreadPool, n: usize, width: usize, f: impl Fn(usize) + Sync) {
    let blocks = n.div_ceil(width);
    let min_blocks = grain(width).div_ceil(width);
    if pool.current_num_threads() == 1 || blocks < 2 * min_blocks {
        (0..blocks).for_each(|b| f(b * width));
    } else {
        pool.install(|| (0..blocks).into_par_iter().with_min_len(min_blocks).for_each(|b| f(b * width)));
    }
}
