//! TensorBoard scalar event files beside `metrics.csv`: `run_dir/tensorboard/events.out.tfevents.*`,
//! one scalar per metrics column (grouped `rollout/`, `train/`, `time/`) at the iteration's
//! environment steps, so `tensorboard --logdir runs` (or tbparse) shows every run.
//!
//! The format is TensorFlow's: a file of TFRecords (length, masked CRC-32C of the length, the
//! bytes, their masked CRC-32C), each an `Event` protocol buffer (wall_time = 1, step = 2,
//! file_version = 3, summary = 5); a `Summary` holds `Value`s (tag = 1, simple_value = 2).

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::export::protobuf::Message;

/// The folder of a run's event files.
pub const DIR: &str = "tensorboard";

/// CRC-32C (Castagnoli), bitwise.
fn crc32c(data: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in data {
        crc ^= b as u32;
        for _ in 0..8 {
            crc = if crc & 1 != 0 { (crc >> 1) ^ 0x82f6_3b78 } else { crc >> 1 };
        }
    }
    !crc
}

/// TFRecord's masked CRC.
fn masked_crc(data: &[u8]) -> u32 {
    let c = crc32c(data);
    (c.rotate_right(15)).wrapping_add(0xa282_ead8)
}

/// One TFRecord holding `data`.
fn record(data: &[u8]) -> Vec<u8> {
    let len = (data.len() as u64).to_le_bytes();
    let mut out = Vec::with_capacity(data.len() + 16);
    out.extend_from_slice(&len);
    out.extend_from_slice(&masked_crc(&len).to_le_bytes());
    out.extend_from_slice(data);
    out.extend_from_slice(&masked_crc(data).to_le_bytes());
    out
}

/// The TensorBoard tag of a metrics column.
fn tag(column: &str) -> Option<String> {
    let group = match column {
        "iteration" | "env_steps" | "samples" => return None,
        "sps" | "rollout_s" | "update_s" => "time",
        "policy_loss" | "value_loss" | "entropy" | "approx_kl" | "clip_fraction" | "explained_variance"
        | "grad_norm" => "train",
        _ => "rollout",
    };
    Some(format!("{group}/{column}"))
}

fn now() -> f64 {
    std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0.0, |d| d.as_secs_f64())
}

/// A run's event file, appended to once per iteration.
pub struct EventFile {
    path: PathBuf,
}

impl EventFile {
    /// A fresh event file in `run_dir/tensorboard/` (the run's earlier ones removed: the rows
    /// `rows` replays are the metrics log's, after a resume has dropped those it will redo).
    pub fn create(run_dir: &Path, rows: &[Vec<(String, f64)>]) -> Result<Self> {
        let dir = run_dir.join(DIR);
        std::fs::create_dir_all(&dir).map_err(|e| Error::writing(&dir, e))?;
        for old in std::fs::read_dir(&dir).map_err(|e| Error::reading(&dir, e))?.flatten() {
            if old.file_name().to_string_lossy().starts_with("events.out.tfevents.") {
                let _ = std::fs::remove_file(old.path());
            }
        }
        let path = dir.join(format!("events.out.tfevents.{}.reachrl", now() as u64));
        let version = Message::new().double(1, now()).string(3, "brain.Event:2");
        let mut bytes = record(&version.bytes);
        for row in rows {
            bytes.extend(event(row));
        }
        std::fs::write(&path, bytes).map_err(|e| Error::writing(&path, e))?;
        Ok(EventFile { path })
    }

    /// Appends one iteration's scalars (`(column, value)`; `env_steps` is the step).
    pub fn append(&self, row: &[(String, f64)]) -> Result<()> {
        let mut f =
            std::fs::OpenOptions::new().append(true).open(&self.path).map_err(|e| Error::writing(&self.path, e))?;
        f.write_all(&event(row)).map_err(|e| Error::writing(&self.path, e))
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

/// One row's scalars as an event record (non-finite values left out).
fn event(row: &[(String, f64)]) -> Vec<u8> {
    let step = row.iter().find(|(c, _)| c == "env_steps").map_or(0, |(_, v)| *v as i64);
    let mut summary = Message::new();
    for (column, v) in row {
        if let Some(t) = tag(column).filter(|_| v.is_finite()) {
            summary = summary.message(1, &Message::new().string(1, &t).float(2, *v as f32));
        }
    }
    record(&Message::new().double(1, now()).int(2, step).message(5, &summary).bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc32c_and_record_framing_by_hand() {
        // The CRC-32C check value (RFC 3720, B.4): "123456789" → 0xE3069283.
        assert_eq!(crc32c(b"123456789"), 0xe306_9283);
        let r = record(b"abc");
        assert_eq!(&r[..8], &3u64.to_le_bytes());
        assert_eq!(&r[12..15], b"abc");
        assert_eq!(r.len(), 8 + 4 + 3 + 4);
        let masked = u32::from_le_bytes(r[15..19].try_into().unwrap());
        assert_eq!(masked, crc32c(b"abc").rotate_right(15).wrapping_add(0xa282_ead8));
    }

    #[test]
    fn columns_group_into_tags_and_counters_are_left_out() {
        assert_eq!(tag("success_5cm").as_deref(), Some("rollout/success_5cm"));
        assert_eq!(tag("approx_kl").as_deref(), Some("train/approx_kl"));
        assert_eq!(tag("sps").as_deref(), Some("time/sps"));
        assert_eq!(tag("env_steps"), None);
    }
}
