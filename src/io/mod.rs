//! File formats and safe writing: atomic replace, safetensors tensors, JSON figures, cache paths.

pub mod atomic;
pub mod cache_dir;
pub mod json;
pub mod mcap_json;
pub mod tensors;

pub use atomic::write_atomic;
