//! `reachrl mcap FILE`: what an MCAP file holds — its channels with their schemas and message
//! counts, and its time span — read back with the mcap crate.

use std::collections::BTreeMap;
use std::path::PathBuf;

use crate::error::{Error, Result};
use crate::report::table::Table;

/// Arguments of `reachrl mcap`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The MCAP file.
    file: PathBuf,
}

/// Reads every message and prints one row per channel.
pub fn run(a: Args) -> Result<()> {
    let bytes = std::fs::read(&a.file).map_err(|e| Error::reading(&a.file, e))?;
    let bad =
        |e: mcap::McapError| Error::Config { path: a.file.clone(), message: format!("not a readable MCAP file: {e}") };
    // topic → (schema, encoding, messages, first, last log time)
    let mut channels: BTreeMap<String, (String, String, u64, u64, u64)> = BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes).map_err(bad)? {
        let m = m.map_err(bad)?;
        let schema = m.channel.schema.as_ref().map(|s| format!("{} ({})", s.name, s.encoding)).unwrap_or_default();
        let e = channels.entry(m.channel.topic.clone()).or_insert((
            schema,
            m.channel.message_encoding.clone(),
            0,
            u64::MAX,
            0,
        ));
        e.2 += 1;
        e.3 = e.3.min(m.log_time);
        e.4 = e.4.max(m.log_time);
    }
    let mut t = Table::new(["topic", "schema", "encoding", "messages", "from (s)", "to (s)"]);
    for (topic, (schema, enc, n, first, last)) in &channels {
        t.row([
            topic.clone(),
            schema.clone(),
            enc.clone(),
            n.to_string(),
            format!("{:.2}", *first as f64 / 1e9),
            format!("{:.2}", *last as f64 / 1e9),
        ]);
    }
    println!(
        "{}: {} channels, {} messages",
        a.file.display(),
        channels.len(),
        channels.values().map(|c| c.2).sum::<u64>()
    );
    print!("{}", t.markdown());
    Ok(())
}
