//! The bf16 product on Intel AMX tiles: `tdpbf16ps` multiplies a 16 × 32 bf16 tile by a
//! 32 × 16 pair-interleaved one into 16 × 16 fp32 accumulators. Each 32 × 32 block of the
//! output keeps four accumulator tiles while the inner dimension streams through four operand
//! tiles. Stable Rust has no AMX intrinsics, so the instructions are written with `asm!`; the
//! compiler never allocates tile registers itself, which is why they need no declaring.

use std::arch::asm;
use std::sync::OnceLock;

/// Linux `arch_prctl` request for permission to use an extended state component.
#[cfg(target_os = "linux")]
const ARCH_REQ_XCOMP_PERM: i64 = 0x1023;
/// The AMX tile data state component.
#[cfg(target_os = "linux")]
const XFEATURE_XTILEDATA: i64 = 18;
/// `arch_prctl`'s system call number on x86-64 Linux.
#[cfg(target_os = "linux")]
const SYS_ARCH_PRCTL: i64 = 158;

/// Asks the kernel for the tile data state (Linux ≥ 5.16 grants it per process on request).
#[cfg(target_os = "linux")]
fn request_tile_permission() -> bool {
    let ret: i64;
    // SAFETY: arch_prctl(ARCH_REQ_XCOMP_PERM, XFEATURE_XTILEDATA) only changes which state
    // components this process may use; the syscall clobbers rcx and r11 only.
    unsafe {
        asm!(
            "syscall",
            inlateout("rax") SYS_ARCH_PRCTL => ret,
            in("rdi") ARCH_REQ_XCOMP_PERM,
            in("rsi") XFEATURE_XTILEDATA,
            lateout("rcx") _,
            lateout("r11") _,
            options(nostack),
        );
    }
    ret == 0
}

#[cfg(not(target_os = "linux"))]
fn request_tile_permission() -> bool {
    false
}

/// Whether AMX bf16 products can run here: the units, the AVX-512 BF16 conversions the packers
/// use, and the operating system's permission (asked for once per process).
pub fn available() -> bool {
    static OK: OnceLock<bool> = OnceLock::new();
    *OK.get_or_init(|| {
        crate::host::Features::here().amx_bf16 && super::pack::bf16_packers_available() && request_tile_permission()
    })
}

/// `ldtilecfg`'s 64-byte operand: palette 1, all eight tiles 16 rows × 64 bytes.
#[repr(C, align(64))]
struct TileConfig([u8; 64]);

impl TileConfig {
    fn full_tiles() -> Self {
        let mut c = [0u8; 64];
        c[0] = 1;
        for t in 0..8 {
            c[16 + 2 * t] = 64;
            c[48 + t] = 16;
        }
        TileConfig(c)
    }
}

/// `c = a · b` (or `c += a · b` with `accumulate`) for `c` `(mp × np, fp32)` with row stride
/// `ldc`, `a` `(mp × kp bf16, row-major)`, `b` `(kp/2 × 2·np bf16, pair-interleaved)`.
///
/// # Safety
/// [`available`] must be true; `mp` and `np` must be multiples of 32, `kp` a positive multiple of
/// 32, `ldc ≥ np`, the slices at least `mp·kp` and `kp·np` long and `c` valid for `mp` rows of
/// stride `ldc`.
#[allow(clippy::too_many_arguments)] // the operands and their tile-padded shape, as the kernel takes them
pub unsafe fn multiply(
    a: &[u16],
    b: &[u16],
    c: *mut f32,
    ldc: usize,
    accumulate: bool,
    mp: usize,
    np: usize,
    kp: usize,
) {
    assert!(mp.is_multiple_of(32) && np.is_multiple_of(32) && kp.is_multiple_of(32) && kp > 0 && ldc >= np);
    assert!(a.len() >= mp * kp && b.len() >= kp * np);
    let cfg = TileConfig::full_tiles();
    asm!("ldtilecfg [{}]", in(reg) cfg.0.as_ptr(), options(nostack, readonly));
    let (sa, sb, sc) = (2 * kp, 4 * np, 4 * ldc);
    for m0 in (0..mp).step_by(32) {
        for n0 in (0..np).step_by(32) {
            let a0 = a.as_ptr().add(m0 * kp);
            let a1 = a0.add(16 * kp);
            let b0 = b.as_ptr().add(2 * n0);
            let b1 = b0.add(32);
            let c0 = c.add(m0 * ldc + n0);
            let c1 = c0.add(16 * ldc);
            // The four accumulator tiles stay in tmm0–3 from one asm block to the next: nothing
            // else in the program touches tile registers.
            if accumulate {
                asm!(
                    "tileloadd tmm0, [{c0} + {sc}*1]",
                    "tileloadd tmm1, [{c0} + {sc}*1 + 64]",
                    "tileloadd tmm2, [{c1} + {sc}*1]",
                    "tileloadd tmm3, [{c1} + {sc}*1 + 64]",
                    c0 = in(reg) c0,
                    c1 = in(reg) c1,
                    sc = in(reg) sc,
                    options(nostack, readonly),
                );
            } else {
                asm!("tilezero tmm0", "tilezero tmm1", "tilezero tmm2", "tilezero tmm3", options(nostack, nomem));
            }
            asm!(
                "2:",
                "tileloadd tmm4, [{a0} + {sa}*1]",
                "tileloadd tmm5, [{a1} + {sa}*1]",
                "tileloadd tmm6, [{b0} + {sb}*1]",
                "tileloadd tmm7, [{b1} + {sb}*1]",
                "tdpbf16ps tmm0, tmm4, tmm6",
                "tdpbf16ps tmm1, tmm4, tmm7",
                "tdpbf16ps tmm2, tmm5, tmm6",
                "tdpbf16ps tmm3, tmm5, tmm7",
                "add {a0}, 64",
                "add {a1}, 64",
                "add {b0}, {bstep}",
                "add {b1}, {bstep}",
                "dec {steps}",
                "jnz 2b",
                "tilestored [{c0} + {sc}*1], tmm0",
                "tilestored [{c0} + {sc}*1 + 64], tmm1",
                "tilestored [{c1} + {sc}*1], tmm2",
                "tilestored [{c1} + {sc}*1 + 64], tmm3",
                a0 = inout(reg) a0 => _,
                a1 = inout(reg) a1 => _,
                b0 = inout(reg) b0 => _,
                b1 = inout(reg) b1 => _,
                steps = inout(reg) kp / 32 => _,
                sa = in(reg) sa,
                sb = in(reg) sb,
                sc = in(reg) sc,
                bstep = in(reg) 16 * sb,
                c0 = in(reg) c0,
                c1 = in(reg) c1,
                options(nostack),
            );
        }
    }
    asm!("tilerelease", options(nostack, nomem));
}
