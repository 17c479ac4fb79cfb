//! The shift and block size of the subspace iteration, chosen from Sturm counts (`sturm`) so
//! that clustered eigenvalues converge: N equal spans have N nearly equal lowest frequencies,
//! and with the default shift far below them the iteration's ratio (λ_p + σ)/(λ_{q+1} + σ)
//! is within 1/N² of 1 (200 spans did not converge in 500 iterations).
//!
//! The default (shift `shift(mesh)`, block `block_size`) is kept whenever the counts predict
//! convergence in a quarter of the allowed iterations, so results that came out before are
//! unchanged. Otherwise the shift moves to just below λ₁ (K − σ'M stays positive definite,
//! checked by the count at σ'), which spreads the cluster: the ratio becomes
//! (λ_p − σ')/(λ_{q+1} − σ'), and the block grows until that is at most one half.

use super::sturm::Sturm;
use super::ModeParams;
use crate::fe::assembly::BridgeSystem;
use crate::model::mesh::Mesh;

/// Columns of the subspace iteration for `p` modes of `n`.
pub(super) fn block_size(p: usize, n: usize) -> usize {
    (2 * p).max(p + 8).min(n)
}

/// σ = EI/(ρ L⁴) from the stiffest-per-mass section and the total length: the shifted spectrum
/// starts at σ, far below the first elastic eigenvalue (≥ 22.4² σ for free–free, π⁴ σ pinned).
pub(super) fn shift(mesh: &Mesh) -> f64 {
    let l = mesh.length();
    let r = mesh
        .sections
        .iter()
        .map(|s| s.ei / s.mass)
        .fold(f64::INFINITY, f64::min);
    r / (l * l * l * l)
}

/// The shift σ of K + σM and the block size q of one subspace iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Plan {
    pub sigma: f64,
    pub q: usize,
    /// eigenvalues (ω²) within the slow ratio of λ_p under the default shift, when the
    /// default was left for that reason (for the message if even this does not converge)
    pub cluster: Option<usize>,
}

/// The convergence ratio the cluster shift aims at (about 20 iterations to 1e-12).
const FAST_RATIO: f64 = 0.5;
/// The shift stays at least this fraction of λ₁ below λ₁ (Sturm's λ₁ is that of the rounded
/// matrices, which differ from the exact ones by about ε λ_max).
const MIN_GAP: f64 = 1e-4;

/// The plan for the lowest `p` of the bridge's modes.
pub(super) fn plan(sys: &BridgeSystem, mesh: &Mesh, p: usize, params: &ModeParams) -> Plan {
    let n = sys.size();
    let default = Plan {
        sigma: shift(mesh),
        q: block_size(p, n),
        cluster: None,
    };
    // past `SHIFTED_ABOVE` the Sturm counts of the rounded matrices are wrong on the slow
    // modes (the factor's round-off, about ε max Kᵢᵢ/Mᵢᵢ in ω², exceeds λ₁): the default
    if default.q >= n || crate::fe::conditioning::is_shifted(mesh) {
        return default;
    }
    clustered(sys, p, params, default).unwrap_or(default)
}

/// `None`: keep the default (it converges fast enough, or the counts are not available).
fn clustered(sys: &BridgeSystem, p: usize, params: &ModeParams, default: Plan) -> Option<Plan> {
    let n = sys.size();
    let mut st = Sturm::new(sys)?;
    let s0 = default.sigma;
    // the Rayleigh quotients' error falls as r^(2k): r at which k = max_iterations / 4
    let slow = (params.tolerance.ln() / (0.5 * params.max_iterations as f64)).exp();
    let lp = st.eigenvalue(p, s0, 1e-6)?;
    let within = st.count_below((lp + s0) / slow - s0)?;
    if within <= default.q {
        return None;
    }
    let l1 = st.eigenvalue(1, s0, 1e-12)?;
    let mut gap = (lp - l1).max(MIN_GAP * l1).max(s0 * f64::EPSILON.sqrt());
    let mut sigma = l1 - gap;
    // below every eigenvalue of the rounded matrices, so the factor of K − σ'M exists
    for _ in 0..8 {
        if st.count_below(sigma)? == 0 {
            break;
        }
        gap *= 4.0;
        sigma = l1 - gap;
    }
    if st.count_below(sigma)? != 0 {
        return None;
    }
    let c = st.count_below(sigma + (lp - sigma) / FAST_RATIO)?;
    // at most half the space, as `subspace_fits` allows
    let q = default.q.max((c + 4).min(n / 2));
    Some(Plan {
        sigma: -sigma,
        q,
        cluster: Some(within),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fe::modes::subspace::subspace;
    use crate::model::mesh::Section;
    use crate::model::support::Support;

    fn bridge(spans: usize) -> Mesh {
        let section = Section {
            ei: 207e9 * 0.174,
            mass: 20_000.0,
            damping: 0.0,
            beam: Default::default(),
        };
        let supports = vec![Support::Pinned; spans + 1];
        Mesh::uniform(&vec![20.0; spans], &supports, section, 8)
    }

    /// Separated spectra keep the default shift and block (their modes as before); a cluster
    /// moves the shift below λ₁, and what still does not converge says so.
    #[test]
    fn only_a_cluster_leaves_the_default_and_a_failure_names_it() {
        let params = ModeParams {
            count: 3,
            ..Default::default()
        };
        for spans in [1, 3] {
            let mesh = bridge(spans);
            let sys = BridgeSystem::assemble(&mesh);
            let p = plan(&sys, &mesh, 3, &params);
            assert_eq!((p.sigma, p.q, p.cluster), (shift(&mesh), 11, None));
        }
        let mesh = bridge(200);
        let sys = BridgeSystem::assemble(&mesh);
        let p = plan(&sys, &mesh, 3, &params);
        assert!(p.sigma < 0.0 && p.cluster.unwrap() > 11, "{p:?}");
        let modes = subspace(&sys, &mesh, &params, None).unwrap();
        assert!(modes.iterations < 100, "{}", modes.iterations);
        let few = ModeParams {
            max_iterations: 2,
            ..params
        };
        let msg = subspace(&sys, &mesh, &few, None).unwrap_err().to_string();
        assert!(
            msg.contains("did not converge in 2 iterations")
                && msg.contains("cluster of")
                && msg.contains("ask for fewer modes"),
            "{msg}"
        );
    }
}
