//! The registers the many-lane kernels run in: the Jacobian's factor and solve
//! (`ldlt.rs`) and the analytical derivatives' stages (`rnea_derivatives.rs`).  Each is
//! written once, generic over whether it fuses multiply-adds, and compiled once per
//! tier below; the tier is chosen at run time (std caches the detection), so one
//! binary runs on any x86-64 and uses the widest registers the CPU has.
//!
//! The two fused tiers give the same bits: the kernels' lanes are independent and
//! each entry's operations keep their order, so only the number of lanes per
//! instruction differs.  The portable tier rounds twice where they round once.

/// A kernel's compilation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lanes {
    /// No assumption beyond the target's baseline; multiply and add round apart.
    Portable,
    /// x86-64 with AVX2 and FMA: four doubles a register, fused multiply-adds.
    Avx2,
    /// x86-64 with AVX-512F: eight doubles a register (and 32 registers), fused.
    Avx512,
}

/// The widest tier this CPU runs.
#[inline]
pub fn widest() -> Lanes {
    #[cfg(target_arch = "x86_64")]
    {
        // the AVX-512 kernels are compiled with AVX2 and FMA as well
        let avx2 = std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma");
        if avx2 && std::is_x86_feature_detected!("avx512f") {
            return Lanes::Avx512;
        }
        if avx2 {
            return Lanes::Avx2;
        }
    }
    Lanes::Portable
}

/// Whether this CPU runs `tier` (the portable tier everywhere).
pub fn runs(tier: Lanes) -> bool {
    match tier {
        Lanes::Portable => true,
        Lanes::Avx2 => widest() != Lanes::Portable,
        Lanes::Avx512 => widest() == Lanes::Avx512,
    }
}
