//! Memory estimates checked before large allocations: a request that cannot fit (a billion
//! environments, hidden layers 100,000 wide, 4·10⁹ workspace samples) is refused with the
//! estimate and the machine's available memory, instead of aborting inside the allocator.

use crate::error::{Error, Result};

/// The memory the operating system says is available to new allocations (bytes): Linux's
/// `MemAvailable`; `None` where the platform does not say.
pub fn available() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib.saturating_mul(1024))
}

/// Refuses `bytes` (an estimate, in f64 so that absurd sizes never overflow) when they exceed
/// the available memory; `what` describes the allocation and `advice` says what to reduce.
pub fn check(what: impl FnOnce() -> String, bytes: f64, advice: &str) -> Result<()> {
    match available() {
        Some(avail) if bytes > avail as f64 => Err(Error::TooLarge {
            what: what(),
            needed: if bytes >= u64::MAX as f64 { u64::MAX } else { bytes as u64 },
            available: avail,
            advice: advice.to_owned(),
        }),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn absurd_requests_are_refused_with_both_figures() {
        if available().is_none() {
            eprintln!("skipping: this platform does not report available memory");
            return;
        }
        check(|| "nothing".into(), 1.0, "").unwrap();
        let e = check(|| "a test buffer".into(), 1e30, "ask for less").unwrap_err().to_string();
        assert!(e.contains("a test buffer needs about") && e.contains("GiB is available; ask for less"), "{e}");
    }
}
