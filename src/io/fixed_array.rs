//! Fixed-length arrays in TOML files (`workspace_z = [lo, hi]`, link pairs, spheres): exactly N
//! values. serde reads `[T; N]` as a tuple, and the TOML reader then drops the elements past N
//! without a word; these readers take the whole list and refuse any other length.

use serde::de::{Deserialize, Deserializer, Error as _};

fn exact_array<'de, D: Deserializer<'de>, T, const N: usize>(v: Vec<T>) -> Result<[T; N], D::Error> {
    let len = v.len();
    <[T; N]>::try_from(v).map_err(|_| D::Error::invalid_length(len, &format!("exactly {N} values").as_str()))
}

/// `#[serde(deserialize_with = "exact")]` for a `[T; N]` field.
pub fn exact<'de, D, T, const N: usize>(d: D) -> Result<[T; N], D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    exact_array::<D, T, N>(Vec::deserialize(d)?)
}

/// `#[serde(default, deserialize_with = "exact_optional")]` for an `Option<[T; N]>` field.
pub fn exact_optional<'de, D, T, const N: usize>(d: D) -> Result<Option<[T; N]>, D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    exact(d).map(Some)
}

/// `#[serde(deserialize_with = "exact_each")]` for a `Vec<[T; N]>` field.
pub fn exact_each<'de, D, T, const N: usize>(d: D) -> Result<Vec<[T; N]>, D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    Vec::<Vec<T>>::deserialize(d)?.into_iter().map(exact_array::<D, T, N>).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, serde::Deserialize)]
    struct Doc {
        #[serde(deserialize_with = "exact")]
        range: [f64; 2],
        #[serde(default, deserialize_with = "exact_each")]
        pairs: Vec<[String; 2]>,
    }

    #[test]
    fn other_lengths_are_refused() {
        let d: Doc = toml::from_str("range = [1.0, 2.0]\npairs = [[\"a\", \"b\"]]").unwrap();
        assert_eq!((d.range, d.pairs.len()), ([1.0, 2.0], 1));
        for text in ["range = [1.0, 2.0, 3.0]", "range = [1.0]", "range = [1.0, 2.0]\npairs = [[\"a\", \"b\", \"c\"]]"]
        {
            let e = toml::from_str::<Doc>(text).unwrap_err().to_string();
            assert!(e.contains("exactly 2 values"), "{text}: {e}");
        }
    }
}
