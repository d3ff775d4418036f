//! What this host's processor has and runs: its instruction sets, detected once
//! ([`Features`]), and what ran, said where a reader sees it. Tests and benchmarks whose
//! path depends on the processor (SIMD lanes, bf16 units) report which one ran, past the test
//! harness's output capture, so a log from an AVX2 host and one from an AMX host read
//! differently and a skipped path is never silent.

use std::io::Write;

/// Writes `host: ran WHAT` when `ran`, else `host: SKIPPED WHAT`, to the
/// process's standard error directly — not through `eprintln!`, which the test harness
/// captures — and returns `ran`.
pub fn ran_on(ran: bool, what: &str) -> bool {
    let line = if ran { format!("host: ran {what}\n") } else { format!("host: SKIPPED {what}\n") };
    // A closed standard error loses the line, nothing else.
    let _ = std::io::stderr().lock().write_all(line.as_bytes());
    ran
}

/// The instruction sets the program's kernels choose between, detected once per process: the
/// env step's lanes (`backend::cpu::Kernel`), the elementwise passes of the networks and the bf16
/// matrix kernels all ask here, and `reachrl bench` reports it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct Features {
    /// AVX2 and FMA.
    pub avx2_fma: bool,
    /// AVX-512 F.
    pub avx512f: bool,
    /// AVX-512 BW.
    pub avx512bw: bool,
    /// AVX-512 VL.
    pub avx512vl: bool,
    /// AVX-512 BF16.
    pub avx512bf16: bool,
    /// AMX-TILE and AMX-BF16 (the units; the operating system's permission to use them is asked
    /// for by the AMX kernel), unless hidden by [`HIDE_AMX_VAR`].
    pub amx_bf16: bool,
    /// Whether [`HIDE_AMX_VAR`] hid AMX units the processor has.
    pub amx_hidden: bool,
}

/// The environment variable that hides the AMX tiles (`REACHRL_NO_AMX=1`), to measure the
/// AVX-512 BF16 kernel on a processor that has both. The other override, of the CPU backend's
/// lanes, is `backend::cpu::Kernel`'s `REACHRL_CPU_KERNEL`.
pub const HIDE_AMX_VAR: &str = "REACHRL_NO_AMX";

impl Features {
    /// This processor's, detected on the first call.
    pub fn here() -> Features {
        static HERE: std::sync::OnceLock<Features> = std::sync::OnceLock::new();
        *HERE.get_or_init(Features::detect)
    }

    #[cfg(target_arch = "x86_64")]
    fn detect() -> Features {
        let hide = std::env::var_os(HIDE_AMX_VAR).is_some_and(|v| v != "0");
        let amx = cpu_has_amx_bf16();
        Features {
            avx2_fma: is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma"),
            avx512f: is_x86_feature_detected!("avx512f"),
            avx512bw: is_x86_feature_detected!("avx512bw"),
            avx512vl: is_x86_feature_detected!("avx512vl"),
            avx512bf16: is_x86_feature_detected!("avx512bf16"),
            amx_bf16: amx && !hide,
            amx_hidden: amx && hide,
        }
    }

    #[cfg(not(target_arch = "x86_64"))]
    fn detect() -> Features {
        Features::default()
    }

    /// What it has and lacks, e.g. `AVX2+FMA; no AVX-512 F, AVX-512 BF16, AMX-BF16`.
    pub fn describe(&self) -> String {
        let all = [
            (self.avx2_fma, "AVX2+FMA"),
            (self.avx512f, "AVX-512 F"),
            (self.avx512bw && self.avx512vl, "AVX-512 BW/VL"),
            (self.avx512bf16, "AVX-512 BF16"),
            (self.amx_bf16, "AMX-BF16"),
        ];
        let list = |has: bool| all.iter().filter(|(h, _)| *h == has).map(|(_, n)| *n).collect::<Vec<_>>().join(", ");
        let hidden = if self.amx_hidden { format!(" (AMX hidden by {HIDE_AMX_VAR})") } else { String::new() };
        match (list(true), list(false)) {
            (has, lacks) if lacks.is_empty() => has,
            (has, lacks) if has.is_empty() => format!("none of {lacks}{hidden}"),
            (has, lacks) => format!("{has}; no {lacks}{hidden}"),
        }
    }
}

/// Whether the processor has AMX-TILE and AMX-BF16 (CPUID leaf 7, EDX bits 24 and 22).
#[cfg(target_arch = "x86_64")]
fn cpu_has_amx_bf16() -> bool {
    #[allow(unused_unsafe)]
    // SAFETY: CPUID exists on every x86-64 processor; leaf 7 is read only where it exists.
    let (max, edx) = unsafe {
        let max = std::arch::x86_64::__cpuid(0).eax;
        (max, if max >= 7 { std::arch::x86_64::__cpuid_count(7, 0).edx } else { 0 })
    };
    max >= 7 && (edx >> 22) & 1 == 1 && (edx >> 24) & 1 == 1
}

/// The processor's model name (from /proc/cpuinfo where there is one, else the architecture).
pub fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|s| s.trim().to_owned())
        })
        .unwrap_or_else(|| std::env::consts::ARCH.to_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn features_describe_what_is_had_and_lacked() {
        let none = Features::default();
        assert_eq!(none.describe(), "none of AVX2+FMA, AVX-512 F, AVX-512 BW/VL, AVX-512 BF16, AMX-BF16");
        let avx2 = Features { avx2_fma: true, ..none };
        assert_eq!(avx2.describe(), "AVX2+FMA; no AVX-512 F, AVX-512 BW/VL, AVX-512 BF16, AMX-BF16");
        let all = Features { avx512f: true, avx512bw: true, avx512vl: true, avx512bf16: true, amx_bf16: true, ..avx2 };
        assert_eq!(all.describe(), "AVX2+FMA, AVX-512 F, AVX-512 BW/VL, AVX-512 BF16, AMX-BF16");
        let hidden = Features { amx_bf16: false, amx_hidden: true, ..all };
        assert_eq!(
            hidden.describe(),
            "AVX2+FMA, AVX-512 F, AVX-512 BW/VL, AVX-512 BF16; no AMX-BF16 (AMX hidden by REACHRL_NO_AMX)"
        );
        #[cfg(target_arch = "x86_64")]
        assert_eq!(Features::here().avx2_fma, is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma"));
        ran_on(true, &format!("on {}: {}", cpu_model(), Features::here().describe()));
    }
}
