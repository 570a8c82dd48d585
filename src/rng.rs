//! The one random generator of the crate: PCG64 (PCG XSL RR 128/64), which
//! gives the same sequence on every target, unlike `SmallRng`/`StdRng`.
use crate::error::{Error, Result};
use crate::math;
use rand::Rng as _;
use rand_pcg::Pcg64;
use crate::snapshot::{Reader, Snapshot, Writer};

/// The streams of [`Rng::new`], one per consumer of a user's seed, kept in
/// one list so that no two consumers draw the same numbers.
pub mod streams {
    /// CartPole resets (env i of a VecEnv takes seed + i).
    pub const ENV_RESET: u64 = 0;
    /// Network weight init.
    pub const WEIGHT_INIT: u64 = 1;
    /// Action sampling in rollouts.
    pub const ACTIONS: u64 = 2;
    /// Action sampling in the continuation of episode number `episode` past the
    /// time limit (for the value-vs-return scatter); these start above every
    /// other stream.
    pub const fn completion(episode: u64) -> u64 {
        (1 << 32) + episode
    }
}

#[derive(Clone, Debug)]
pub struct Rng(Pcg64);

impl Rng {
    /// A generator for `seed`; each `stream` gives an independent sequence,
    /// so one user seed can feed the env resets, the weight init and the
    /// action sampling without them sharing draws.
    pub fn new(seed: u64, stream: u64) -> Rng {
        // PCG streams whose states or increments are simply related are
        // correlated, so both come out of SplitMix64 rather than from the
        // raw (often small, consecutive) seed and stream numbers.
        let mut key = seed;
        let mut mix = splitmix64(&mut key) ^ stream;
        let mut word128 =
            || (u128::from(splitmix64(&mut mix)) << 64) | u128::from(splitmix64(&mut mix));
        let state = word128();
        let increment = word128();
        Rng(Pcg64::new(state, increment))
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0.next_u64()
    }

    /// Uniform in [0, 1) on a grid of 2^-53: every value is exact in f64.
    pub fn uniform_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// `lo + (hi - lo) * u` with u from [`Rng::uniform_f64`], as numpy's uniform.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform_f64()
    }

    /// Uniform in [0, 1) on a grid of 2^-24: every value is exact in f32.
    pub fn uniform_f32(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 * (1.0 / (1u32 << 24) as f32)
    }

    /// Standard normal by Box-Muller. Only the cosine half is used, which
    /// keeps the generator free of a cached second value.
    pub fn normal(&mut self) -> f64 {
        // 1 - u lies in (0, 1], so the logarithm is finite.
        let u1 = 1.0 - self.uniform_f64();
        let u2 = self.uniform_f64();
        math::sqrt_f64(-2.0 * math::ln_f64(u1)) * math::cos_f64(2.0 * std::f64::consts::PI * u2)
    }
}

/// A fresh seed from the operating system (or `crypto.getRandomValues` in
/// wasm), for when a user asks for a random seed.
pub fn random_seed() -> Result<u64> {
    getrandom::u64().map_err(|e| {
        Error::new(format!(
            "random seed: the system random source failed ({e}); pass an explicit seed instead"
        ))
    })
}

fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl Snapshot for Rng {
    fn save(&self, w: &mut Writer) {
        w.str(&serde_json::to_string(&self.0).expect("a PCG state is two integers"));
    }
    fn load(&mut self, r: &mut Reader) -> Result<()> {
        self.0 = serde_json::from_str(&r.str()?)
            .map_err(|_| Error::new("checkpoint: a random generator's state is damaged"))?;
        Ok(())
    }
}
