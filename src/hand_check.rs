//! Numeric comparison of the generated arm equations (`models/arm.rs`, derived at
//! build time) with the hand derivation of the listing ([`crate::hand::arm`]).
//!
//! At a few pseudo-random states (fixed seed, so runs are reproducible) both mass
//! matrices, forcing vectors and the resulting accelerations are evaluated; the
//! difference of each is measured relative to its largest entry in magnitude.

use crate::hand::arm as hand;
use crate::models::arm as generated;

/// One compared state.
#[derive(Debug, Clone, PartialEq)]
pub struct ComparedState {
    pub q: [f64; 2],
    pub u: [f64; 2],
    pub torques: [f64; 2],
    /// `max |M_gen - M_hand| / max |M_hand|`.
    pub mass_matrix: f64,
    /// `max |f_gen - f_hand| / max |f_hand|`.
    pub forcing: f64,
    /// `max |a_gen - a_hand| / max |a_hand|`.
    pub accelerations: f64,
}

impl ComparedState {
    /// The largest of the three relative differences.
    pub fn max(&self) -> f64 {
        self.mass_matrix.max(self.forcing).max(self.accelerations)
    }
}

/// The comparison at every state.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    pub seed: u64,
    pub states: Vec<ComparedState>,
}

impl Comparison {
    /// Largest relative difference over all states and quantities.
    pub fn max_relative_difference(&self) -> f64 {
        self.states
            .iter()
            .map(ComparedState::max)
            .fold(0.0, f64::max)
    }
}

/// splitmix64: a tiny deterministic generator, enough to pick test states.
struct SplitMix(u64);

impl SplitMix {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in `[lo, hi)`.
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let unit = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * unit
    }
}

/// `max |a - b| / max |b|` (absolute when `b` is all zeros).
fn relative(a: &[f64], b: &[f64]) -> f64 {
    let diff = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    let scale = b.iter().map(|y| y.abs()).fold(0.0, f64::max);
    if scale > 0.0 {
        diff / scale
    } else {
        diff
    }
}

/// The hand derivation's parameters from the generated model's.
pub fn hand_params(p: &generated::Params) -> hand::ArmParams {
    hand::ArmParams {
        m1: p.m1,
        m2: p.m2,
        i1: p.I1,
        i2: p.I2,
        d1: p.d1,
        cm1: p.cm1,
        cm2: p.cm2,
    }
}

/// Compare at `samples` states drawn from `seed`: angles in `[-pi, pi)`, speeds in
/// `[-10, 10)` rad/s, torques in `[-5, 5)` N m, with parameters `params`.
pub fn compare_arm(params: &generated::Params, samples: usize, seed: u64) -> Comparison {
    use std::f64::consts::PI;
    let hp = hand_params(params);
    let mut rng = SplitMix(seed);
    let states = (0..samples)
        .map(|_| {
            let q = [rng.uniform(-PI, PI), rng.uniform(-PI, PI)];
            let u = [rng.uniform(-10.0, 10.0), rng.uniform(-10.0, 10.0)];
            let torques = [rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0)];
            let (gm, gf) = generated::mass_matrix_and_forcing(params, &q, &u, &torques);
            let (hm, hf) = hand::mass_matrix_and_forcing(&hp, q, u, torques);
            let gm_rows = [gm[(0, 0)], gm[(0, 1)], gm[(1, 0)], gm[(1, 1)]];
            let hm_rows = [hm[0][0], hm[0][1], hm[1][0], hm[1][1]];
            let ha = hand::accelerations(&hp, q, u, torques);
            let ga = match generated::accelerations(params, &q, &u, &torques) {
                Ok(a) => [a[0], a[1]],
                Err(_) => [f64::NAN, f64::NAN],
            };
            let nan_is_inf = |r: f64| if r.is_nan() { f64::INFINITY } else { r };
            ComparedState {
                q,
                u,
                torques,
                mass_matrix: nan_is_inf(relative(&gm_rows, &hm_rows)),
                forcing: nan_is_inf(relative(gf.as_slice(), &hf)),
                accelerations: nan_is_inf(relative(&ga, &ha)),
            }
        })
        .collect();
    Comparison { seed, states }
}
