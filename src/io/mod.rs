//! File formats and safe writing: atomic replace, safetensors tensors, JSON figures, cache paths,
//! directory locks, names safe as file names, fixed-length TOML arrays, progress bars, and the
//! "did you mean" hint of a misspelt name.

pub mod atomic;
pub mod cache_dir;
pub mod did_you_mean;
pub mod fixed_array;
pub mod json;
pub mod lock;
pub mod mcap_json;
pub mod names;
pub mod task_bar;
pub mod tensors;

pub use atomic::write_atomic;
