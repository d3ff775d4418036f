//! MCAP files with JSON-encoded channels (JSON Schema schemas), the encoding Foxglove reads
//! without plugins. Written to a temporary file beside the target and renamed on `finish`, so a
//! crash never leaves a truncated file under the final name; a writer dropped unfinished (a
//! failed write) removes its temporary file.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::error::{Error, Result};

/// An MCAP file being written.
pub struct McapJson {
    /// `None` once finished.
    writer: Option<mcap::Writer<BufWriter<File>>>,
    path: PathBuf,
    tmp: PathBuf,
    sequence: u32,
}

/// The error of writing `path`, keeping the system's reason ("No space left on device") where
/// the MCAP writer's error wraps one.
fn mcap_err(path: &Path, e: mcap::McapError) -> Error {
    match e {
        mcap::McapError::Io(io) => Error::writing(path, io),
        other => Error::writing(path, std::io::Error::other(other.to_string())),
    }
}

impl Drop for McapJson {
    fn drop(&mut self) {
        if self.writer.is_some() {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

impl McapJson {
    /// Starts `path` (parent directories are created).
    pub fn create(path: &Path) -> Result<Self> {
        if let Some(d) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(d).map_err(|e| Error::writing(d, e))?;
        }
        let tmp = crate::io::atomic::temp_path(path);
        let file = File::create(&tmp).map_err(|e| Error::writing(&tmp, e))?;
        let writer = mcap::WriteOptions::new()
            .compression(Some(mcap::Compression::Zstd))
            .profile("")
            .library(concat!("reachrl ", env!("CARGO_PKG_VERSION")))
            .create(BufWriter::new(file))
            .map_err(|e| mcap_err(path, e))?;
        Ok(McapJson { writer: Some(writer), path: path.to_owned(), tmp, sequence: 0 })
    }

    /// Adds a JSON channel on `topic` with the JSON Schema `schema` named `schema_name`.
    pub fn channel(&mut self, topic: &str, schema_name: &str, schema: &str) -> Result<u16> {
        let writer = self.writer.as_mut().expect("unfinished");
        let sid =
            writer.add_schema(schema_name, "jsonschema", schema.as_bytes()).map_err(|e| mcap_err(&self.path, e))?;
        writer.add_channel(sid, topic, "json", &BTreeMap::new()).map_err(|e| mcap_err(&self.path, e))
    }

    /// Writes `message` on `channel` at `time_ns`.
    pub fn write<T: Serialize>(&mut self, channel: u16, time_ns: u64, message: &T) -> Result<()> {
        let data = serde_json::to_vec(message).map_err(|e| Error::writing(&self.path, std::io::Error::other(e)))?;
        let header = mcap::records::MessageHeader {
            channel_id: channel,
            sequence: self.sequence,
            log_time: time_ns,
            publish_time: time_ns,
        };
        self.sequence += 1;
        self.writer
            .as_mut()
            .expect("unfinished")
            .write_to_known_channel(&header, &data)
            .map_err(|e| mcap_err(&self.path, e))
    }

    /// Adds the attachment `name` (`media_type`) holding `data`.
    pub fn attach(&mut self, name: &str, media_type: &str, data: &[u8]) -> Result<()> {
        let a = mcap::Attachment {
            log_time: 0,
            create_time: 0,
            name: name.to_owned(),
            media_type: media_type.to_owned(),
            data: std::borrow::Cow::Borrowed(data),
        };
        self.writer.as_mut().expect("unfinished").attach(&a).map_err(|e| mcap_err(&self.path, e))
    }

    /// Adds the metadata record `name` with these entries.
    pub fn metadata(&mut self, name: &str, entries: BTreeMap<String, String>) -> Result<()> {
        let m = mcap::records::Metadata { name: name.to_owned(), metadata: entries };
        self.writer.as_mut().expect("unfinished").write_metadata(&m).map_err(|e| mcap_err(&self.path, e))
    }

    /// Writes the summary and moves the file into place.
    pub fn finish(mut self) -> Result<PathBuf> {
        let mut writer = self.writer.take().expect("unfinished");
        let done = (|| {
            writer.finish().map_err(|e| mcap_err(&self.path, e))?;
            let file = writer.into_inner().into_inner().map_err(|e| Error::writing(&self.path, e.into_error()))?;
            file.sync_all().map_err(|e| Error::writing(&self.path, e))?;
            std::fs::rename(&self.tmp, &self.path).map_err(|e| Error::writing(&self.path, e))
        })();
        if done.is_err() {
            let _ = std::fs::remove_file(&self.tmp);
        }
        done.map(|_| self.path.clone())
    }
}

/// A `{sec, nsec}` timestamp as Foxglove's schemas write it.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Time {
    /// Seconds.
    pub sec: u64,
    /// Nanoseconds.
    pub nsec: u32,
}

impl Time {
    /// The timestamp of `ns` nanoseconds.
    pub fn from_nanos(ns: u64) -> Self {
        Time { sec: ns / 1_000_000_000, nsec: (ns % 1_000_000_000) as u32 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entries(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> =
            std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
        v.sort();
        v
    }

    /// A writer dropped unfinished (a failed recording) leaves no temporary file; a finished one
    /// leaves only its file.
    #[test]
    fn an_unfinished_file_leaves_nothing_behind() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("e.mcap");
        let mut f = McapJson::create(&path).unwrap();
        let ch = f.channel("/t", "T", r#"{"type":"object"}"#).unwrap();
        f.write(ch, 1, &serde_json::json!({"x": 1})).unwrap();
        drop(f);
        assert!(entries(dir.path()).is_empty(), "{:?}", entries(dir.path()));
        let mut f = McapJson::create(&path).unwrap();
        let ch = f.channel("/t", "T", r#"{"type":"object"}"#).unwrap();
        f.write(ch, 1, &serde_json::json!({"x": 1})).unwrap();
        f.finish().unwrap();
        assert_eq!(entries(dir.path()), ["e.mcap"]);
    }

    /// The system's reason survives the MCAP writer's error type.
    #[test]
    fn io_errors_keep_their_reason() {
        let io = std::io::Error::new(std::io::ErrorKind::StorageFull, "No space left on device");
        let e = mcap_err(Path::new("x.mcap"), mcap::McapError::Io(io)).to_string();
        assert!(e.contains("No space left on device") && e.contains("x.mcap"), "{e}");
    }
}
