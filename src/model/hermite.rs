//! The cubic Hermite basis on [0, 1]: the interpolation of the beam element and of road tables.
//!
//! With t ∈ [0, 1], the basis H = [H₀₀, H₁₀, H₀₁, H₁₁] interpolates a value and a slope at each
//! end: f(t) = H₀₀ f₀ + H₁₀ f₀' + H₀₁ f₁ + H₁₁ f₁' (slopes per unit t). On an interval of
//! length h the slopes per unit x carry a factor h, each x-derivative a factor 1/h.

/// H, dH/dt and d²H/dt² at `t`.
#[inline]
pub fn cubic(t: f64) -> [[f64; 4]; 3] {
    let t2 = t * t;
    let t3 = t2 * t;
    [
        [
            1.0 - 3.0 * t2 + 2.0 * t3,
            t - 2.0 * t2 + t3,
            3.0 * t2 - 2.0 * t3,
            t3 - t2,
        ],
        [
            6.0 * t2 - 6.0 * t,
            1.0 - 4.0 * t + 3.0 * t2,
            6.0 * t - 6.0 * t2,
            3.0 * t2 - 2.0 * t,
        ],
        [12.0 * t - 6.0, 6.0 * t - 4.0, 6.0 - 12.0 * t, 6.0 * t - 2.0],
    ]
}

/// d³H/dt³ (constant).
pub const THIRD: [f64; 4] = [12.0, 6.0, -12.0, 6.0];
