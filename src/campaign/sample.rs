//! Counter-based random numbers and the distributions of a study's varied keys.
//!
//! Every draw is a pure function of (study seed, task index, key, draw number): a [`Stream`]
//! hashes the first three into a base with SplitMix64 (Steele, Lea & Flood, *Fast splittable
//! pseudorandom number generators*, OOPSLA 2014) and its n-th number is SplitMix64's output
//! function of `base + n·γ`. No state carries from one task to the next, so any task can be
//! re-run alone, on any machine, in any order, and give the same parameters.

use crate::error::{Result, VbiError};

/// SplitMix64's increment (the golden ratio in 64-bit fixed point).
const GAMMA: u64 = 0x9e37_79b9_7f4a_7c15;

/// SplitMix64's output function: a bijective 64-bit mix.
pub fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(GAMMA);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// FNV-1a, 64 bits, of `bytes` (names a key in a stream, and a study's content in its hash).
pub fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// The random numbers of one (seed, index, key): the n-th is a function of n alone.
#[derive(Debug, Clone)]
pub struct Stream {
    base: u64,
    counter: u64,
}

impl Stream {
    pub fn new(seed: u64, index: u64, key: &str) -> Stream {
        let base = splitmix64(splitmix64(splitmix64(seed) ^ index) ^ fnv1a(key.as_bytes()));
        Stream { base, counter: 0 }
    }

    pub fn next_u64(&mut self) -> u64 {
        let v = splitmix64(self.base.wrapping_add(self.counter.wrapping_mul(GAMMA)));
        self.counter += 1;
        v
    }

    /// Uniform on the open interval (0, 1): the top 53 bits, offset by half a unit.
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
    }

    /// A whole number uniform on 0..n (Lemire's multiply-shift; bias below n/2⁶⁴).
    pub fn below(&mut self, n: u64) -> u64 {
        ((u128::from(self.next_u64()) * u128::from(n)) >> 64) as u64
    }

    /// A standard normal number (Box–Muller, the cosine branch: two uniforms per draw).
    pub fn normal(&mut self) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}

/// A distribution of one varied key, in the key's own unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Distribution {
    Normal {
        mean: f64,
        sd: f64,
    },
    Uniform {
        low: f64,
        high: f64,
    },
    /// ln X is normal with mean `mu` and standard deviation `sigma` (median e^mu)
    LogNormal {
        mu: f64,
        sigma: f64,
    },
}

impl Distribution {
    pub fn sample(&self, s: &mut Stream) -> f64 {
        match *self {
            Distribution::Normal { mean, sd } => mean + sd * s.normal(),
            Distribution::Uniform { low, high } => low + (high - low) * s.uniform(),
            Distribution::LogNormal { mu, sigma } => (mu + sigma * s.normal()).exp(),
        }
    }

    /// The closed-form mean.
    pub fn mean(&self) -> f64 {
        match *self {
            Distribution::Normal { mean, .. } => mean,
            Distribution::Uniform { low, high } => 0.5 * (low + high),
            Distribution::LogNormal { mu, sigma } => (mu + 0.5 * sigma * sigma).exp(),
        }
    }

    /// The closed-form variance.
    pub fn variance(&self) -> f64 {
        match *self {
            Distribution::Normal { sd, .. } => sd * sd,
            Distribution::Uniform { low, high } => (high - low).powi(2) / 12.0,
            Distribution::LogNormal { mu, sigma } => {
                let s2 = sigma * sigma;
                (s2.exp() - 1.0) * (2.0 * mu + s2).exp()
            }
        }
    }

    pub fn name(&self) -> &'static str {
        match self {
            Distribution::Normal { .. } => "normal",
            Distribution::Uniform { .. } => "uniform",
            Distribution::LogNormal { .. } => "lognormal",
        }
    }
}

/// Draws rejected before a bounded distribution gives up.
pub const MAX_TRIES: usize = 1000;

/// A distribution restricted to [min, max] by rejection (a truncated distribution).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounded {
    pub dist: Distribution,
    pub min: Option<f64>,
    pub max: Option<f64>,
}

impl Bounded {
    /// The draw of `key` for task `index` of a study seeded `seed`.
    pub fn draw(&self, seed: u64, index: u64, key: &str) -> Result<f64> {
        let mut s = Stream::new(seed, index, key);
        for _ in 0..MAX_TRIES {
            let v = self.dist.sample(&mut s);
            if self.min.is_none_or(|m| v >= m) && self.max.is_none_or(|m| v <= m) {
                return Ok(v);
            }
        }
        Err(VbiError::Numerical(format!(
            "task {index}: no draw of `{key}` from the {} distribution fell within [{}, {}] in {MAX_TRIES} tries: widen min/max",
            self.dist.name(),
            self.min.map_or("-inf".into(), |v| v.to_string()),
            self.max.map_or("inf".into(), |v| v.to_string()),
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Sample mean and (n − 1) variance.
    fn moments(x: &[f64]) -> (f64, f64) {
        let n = x.len() as f64;
        let m = x.iter().sum::<f64>() / n;
        (
            m,
            x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1.0),
        )
    }

    const N: u64 = 200_000;
    /// Tolerances are Z standard errors of the estimate at N samples (a 5-sigma band: a
    /// correct sampler fails it with probability below 1e-6).
    const Z: f64 = 5.0;

    fn draws(d: Distribution, key: &str) -> Vec<f64> {
        let b = Bounded {
            dist: d,
            min: None,
            max: None,
        };
        (0..N).map(|i| b.draw(7, i, key).unwrap()).collect()
    }

    /// Check mean and variance against the closed forms; `m4` is the closed-form fourth
    /// central moment, for the standard error of the sample variance, sqrt((m4 − σ⁴)/n).
    fn check(d: Distribution, m4: f64, x: &[f64]) {
        let n = x.len() as f64;
        let (m, v) = moments(x);
        let (mu, var) = (d.mean(), d.variance());
        let se_mean = (var / n).sqrt();
        let se_var = ((m4 - var * var) / n).sqrt();
        assert!(
            (m - mu).abs() < Z * se_mean,
            "{d:?}: mean {m} vs {mu} (se {se_mean})"
        );
        assert!(
            (v - var).abs() < Z * se_var,
            "{d:?}: variance {v} vs {var} (se {se_var})"
        );
    }

    #[test]
    fn the_samplers_have_their_closed_form_moments() {
        let d = Distribution::Normal { mean: 3.0, sd: 2.0 };
        check(d, 3.0 * 16.0, &draws(d, "vehicle.ms"));
        let d = Distribution::Uniform {
            low: -1.0,
            high: 5.0,
        };
        check(
            d,
            6f64.powi(4) / 80.0,
            &draws(d, "bridge.damping_per_length"),
        );
        // lognormal: ln X against its normal moments, X against its closed-form mean and
        // variance (the fourth central moment of a lognormal, for the variance's error)
        let (mu, sigma) = (0.5f64, 0.25f64);
        let d = Distribution::LogNormal { mu, sigma };
        let x = draws(d, "vehicle.k1");
        let logs: Vec<f64> = x.iter().map(|v| v.ln()).collect();
        check(
            Distribution::Normal {
                mean: mu,
                sd: sigma,
            },
            3.0 * sigma.powi(4),
            &logs,
        );
        let w = (sigma * sigma).exp();
        let m4 = (w - 1.0).powi(2)
            * (w.powi(4) + 2.0 * w.powi(3) + 3.0 * w * w - 3.0)
            * (4.0 * mu + 2.0 * sigma * sigma).exp();
        check(d, m4, &x);
    }

    #[test]
    fn draws_are_a_pure_function_of_seed_index_and_key_and_uncorrelated() {
        let b = Bounded {
            dist: Distribution::Normal { mean: 0.0, sd: 1.0 },
            min: None,
            max: None,
        };
        assert_eq!(b.draw(1, 42, "a").unwrap(), b.draw(1, 42, "a").unwrap());
        assert_ne!(b.draw(1, 42, "a").unwrap(), b.draw(2, 42, "a").unwrap());
        assert_ne!(b.draw(1, 42, "a").unwrap(), b.draw(1, 43, "a").unwrap());
        assert_ne!(b.draw(1, 42, "a").unwrap(), b.draw(1, 42, "b").unwrap());
        // neighbouring tasks, and two keys of one task, are uncorrelated: |r| < Z/sqrt(n)
        let n = 50_000u64;
        let a: Vec<f64> = (0..n).map(|i| b.draw(9, i, "a").unwrap()).collect();
        let c: Vec<f64> = (0..n).map(|i| b.draw(9, i, "c").unwrap()).collect();
        let r = |x: &[f64], y: &[f64]| {
            x.iter().zip(y).map(|(p, q)| p * q).sum::<f64>() / x.len() as f64
        };
        let tol = Z / (n as f64).sqrt();
        assert!(r(&a[1..], &a[..a.len() - 1]).abs() < tol);
        assert!(r(&a, &c).abs() < tol);
    }

    #[test]
    fn bounds_hold_and_an_empty_window_is_an_error() {
        let b = Bounded {
            dist: Distribution::Normal { mean: 0.0, sd: 1.0 },
            min: Some(0.0),
            max: Some(0.5),
        };
        assert!((0..1000).all(|i| (0.0..=0.5).contains(&b.draw(3, i, "k").unwrap())));
        let far = Bounded {
            min: Some(50.0),
            max: None,
            ..b
        };
        let e = far.draw(3, 17, "vehicle.ms").unwrap_err().to_string();
        assert!(e.contains("task 17") && e.contains("vehicle.ms"), "{e}");
        let mut s = Stream::new(1, 2, "x");
        assert!((0..10_000).all(|_| s.below(7) < 7));
    }
}
