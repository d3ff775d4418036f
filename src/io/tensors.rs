//! Named tensors in safetensors files: little-endian f32/u8/u32 arrays with string metadata.

use std::collections::HashMap;
use std::path::Path;

use safetensors::tensor::{Dtype, SafeTensors, TensorView};

use crate::error::{Error, Result};

/// One tensor to write: name, dtype, shape and little-endian bytes.
pub struct OwnedTensor {
    /// Tensor name.
    pub name: String,
    /// Element type.
    pub dtype: Dtype,
    /// Shape.
    pub shape: Vec<usize>,
    /// Little-endian data.
    pub bytes: Vec<u8>,
}

impl OwnedTensor {
    /// An f32 tensor.
    pub fn f32(name: &str, shape: Vec<usize>, data: &[f32]) -> Self {
        OwnedTensor {
            name: name.to_owned(),
            dtype: Dtype::F32,
            shape,
            bytes: data.iter().flat_map(|v| v.to_le_bytes()).collect(),
        }
    }

    /// An f64 tensor.
    pub fn f64(name: &str, shape: Vec<usize>, data: &[f64]) -> Self {
        OwnedTensor {
            name: name.to_owned(),
            dtype: Dtype::F64,
            shape,
            bytes: data.iter().flat_map(|v| v.to_le_bytes()).collect(),
        }
    }

    /// A u32 tensor.
    pub fn u32(name: &str, shape: Vec<usize>, data: &[u32]) -> Self {
        OwnedTensor {
            name: name.to_owned(),
            dtype: Dtype::U32,
            shape,
            bytes: data.iter().flat_map(|v| v.to_le_bytes()).collect(),
        }
    }

    /// A u8 tensor.
    pub fn u8(name: &str, shape: Vec<usize>, data: &[u8]) -> Self {
        OwnedTensor { name: name.to_owned(), dtype: Dtype::U8, shape, bytes: data.to_vec() }
    }
}

/// Serialises `tensors` with `metadata` and writes them atomically to `path`.
pub fn write_tensors(path: &Path, tensors: &[OwnedTensor], metadata: HashMap<String, String>) -> Result<()> {
    let bad = |e: safetensors::SafeTensorError| Error::BadData { path: path.to_owned(), message: e.to_string() };
    let views = tensors
        .iter()
        .map(|t| Ok((t.name.clone(), TensorView::new(t.dtype, t.shape.clone(), &t.bytes).map_err(bad)?)))
        .collect::<Result<Vec<_>>>()?;
    let mut bytes = safetensors::serialize(views, Some(metadata)).map_err(bad)?;
    sort_header_keys(&mut bytes);
    super::write_atomic(path, &bytes)
}

/// Rewrites the JSON header of serialised safetensors `bytes` with its keys in sorted order, in
/// place: the metadata arrives as a `HashMap`, whose order changes from process to process, so
/// without this the same tensors and metadata would give different files. The sorted header
/// has the same length (the same keys and values), so no offset moves.
fn sort_header_keys(bytes: &mut [u8]) {
    fn sorted(v: serde_json::Value) -> serde_json::Value {
        match v {
            serde_json::Value::Object(m) => {
                let entries: std::collections::BTreeMap<_, _> = m.into_iter().map(|(k, v)| (k, sorted(v))).collect();
                serde_json::Value::Object(entries.into_iter().collect())
            }
            other => other,
        }
    }
    let n = u64::from_le_bytes(bytes[..8].try_into().expect("8 bytes")) as usize;
    let header = &mut bytes[8..8 + n];
    let Ok(v) = serde_json::from_slice::<serde_json::Value>(header.trim_ascii_end()) else { return };
    let text = sorted(v).to_string();
    if text.len() <= n {
        header[..text.len()].copy_from_slice(text.as_bytes());
        header[text.len()..].fill(b' ');
    }
}

/// A read safetensors file: its bytes, kept for zero-copy views.
pub struct TensorFile {
    path: std::path::PathBuf,
    bytes: Vec<u8>,
}

impl TensorFile {
    /// Reads `path`.
    pub fn read(path: &Path) -> Result<Self> {
        let bytes = std::fs::read(path).map_err(|e| Error::reading(path, e))?;
        Ok(TensorFile { path: path.to_owned(), bytes })
    }

    fn parsed(&self) -> Result<SafeTensors<'_>> {
        SafeTensors::deserialize(&self.bytes).map_err(|e| self.bad(format!("not a valid safetensors file: {e}")))
    }

    fn bad(&self, message: String) -> Error {
        Error::BadData { path: self.path.clone(), message }
    }

    /// The file's string metadata.
    pub fn metadata(&self) -> Result<HashMap<String, String>> {
        let (_, meta) = SafeTensors::read_metadata(&self.bytes)
            .map_err(|e| self.bad(format!("not a valid safetensors file: {e}")))?;
        Ok(meta.metadata().clone().unwrap_or_default())
    }

    /// The shape of tensor `name`.
    pub fn shape(&self, name: &str) -> Result<Vec<usize>> {
        let st = self.parsed()?;
        let t = st.tensor(name).map_err(|_| self.bad(format!("missing tensor '{name}'")))?;
        Ok(t.shape().to_vec())
    }

    fn view(&self, name: &str, dtype: Dtype, shape: &[usize]) -> Result<Vec<u8>> {
        let st = self.parsed()?;
        let t = st.tensor(name).map_err(|_| self.bad(format!("missing tensor '{name}'")))?;
        if t.dtype() != dtype || t.shape() != shape {
            return Err(self.bad(format!(
                "tensor '{name}' is {:?} {:?}; expected {:?} {:?}",
                t.dtype(),
                t.shape(),
                dtype,
                shape
            )));
        }
        Ok(t.data().to_vec())
    }

    /// The f32 tensor `name`, which must have `shape`.
    pub fn f32(&self, name: &str, shape: &[usize]) -> Result<Vec<f32>> {
        let b = self.view(name, Dtype::F32, shape)?;
        Ok(b.chunks_exact(4).map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect())
    }

    /// The f64 tensor `name`, which must have `shape`.
    pub fn f64(&self, name: &str, shape: &[usize]) -> Result<Vec<f64>> {
        let b = self.view(name, Dtype::F64, shape)?;
        Ok(b.chunks_exact(8).map(|c| f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]])).collect())
    }

    /// The u32 tensor `name`, which must have `shape`.
    pub fn u32(&self, name: &str, shape: &[usize]) -> Result<Vec<u32>> {
        let b = self.view(name, Dtype::U32, shape)?;
        Ok(b.chunks_exact(4).map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect())
    }

    /// The u8 tensor `name`, which must have `shape`.
    pub fn u8(&self, name: &str, shape: &[usize]) -> Result<Vec<u8>> {
        self.view(name, Dtype::U8, shape)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_same_tensors_and_metadata_make_the_same_bytes() {
        let dir = tempfile::tempdir().unwrap();
        let t = [OwnedTensor::f32("w", vec![2], &[1.0, 2.0])];
        let meta = || (0..12).map(|i| (format!("key{i}"), format!("value {i}"))).collect::<HashMap<_, _>>();
        let files: Vec<Vec<u8>> = (0..4)
            .map(|i| {
                let p = dir.path().join(format!("{i}.safetensors"));
                write_tensors(&p, &t, meta()).unwrap();
                std::fs::read(&p).unwrap()
            })
            .collect();
        assert!(files.windows(2).all(|w| w[0] == w[1]), "hash-map order leaked into the file");
        let f = TensorFile::read(&dir.path().join("0.safetensors")).unwrap();
        assert_eq!(f.metadata().unwrap(), meta());
        assert_eq!(f.f32("w", &[2]).unwrap(), [1.0, 2.0]);
    }
}
