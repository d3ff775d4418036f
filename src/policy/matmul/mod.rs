//! The networks' matrix products: fp32 SGEMM as the reference, and bf16 operands with fp32
//! accumulation on the processor's matrix units (AMX tiles, else AVX-512 BF16), chosen at run
//! time.

#[cfg(target_arch = "x86_64")]
mod amx;
#[cfg(target_arch = "x86_64")]
mod avx512_bf16;
mod fp32;
mod kernel;
mod pack;
mod view;

pub use kernel::{gemm, Kernel, Precision};
pub use view::View;
