//! The undamped natural frequencies of the bridge with one vehicle standing on it (issue 30
//! item 2): how the "bridge" frequency moves while a heavy vehicle is parked at x.
//!
//! The coupling is the time step's, at rest: a tyre (k_t between vehicle DOF j and the road
//! point w = Nᵀy) adds k_t N Nᵀ to the bridge, −k_t N to row/column j, and the vehicle's K
//! already holds k_t on j (tyres grounded); a rigid mass adds m N Nᵀ to the bridge's mass; a
//! force adds nothing; an axle off the deck stands on rigid ground. N is the contact module's
//! Hermite vector at the axle (`ContactPoint`). Damping and the static state do not enter
//! (linear springs, undamped frequencies).
//!
//! Solved on the bridge's lowest FE modes y = Φq (ΦᵀMΦ = I, ΦᵀKΦ = Ω²) plus the vehicle's
//! DOFs: a small dense symmetric problem per position. The modes left out only stiffen the
//! contact point (their flexibility, Σ φₙ(x)²/ωₙ², falls as n⁻⁴), so each position is solved
//! on `modes` and on half of them, and the largest relative change of the reported
//! frequencies between the two is returned as the truncation estimate (0 when every FE mode
//! is kept: the reduction is then exact).

use crate::error::{Result, VbiError};
use crate::fe::assembly::BridgeSystem;
use crate::fe::contact::ContactPoint;
use crate::fe::modes::{solve, ModeParams, Modes};
use crate::model::direction::Direction;
use crate::model::mesh::Mesh;
use crate::model::vehicle::{Contact, VehicleSystem};
use nalgebra::{DMatrix, DVector};

/// Settings of a parked-vehicle frequency analysis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParkedParams {
    /// coupled modes reported per position
    pub count: usize,
    /// bridge FE modes the reduction keeps (at most the free DOFs; 0: the default,
    /// max(4 count, 40))
    pub bridge_modes: usize,
    /// the vehicle's heading: the axles behind the front one stand at x − sign · offset
    pub direction: Direction,
}

impl Default for ParkedParams {
    fn default() -> Self {
        ParkedParams {
            count: 10,
            bridge_modes: 0,
            direction: Direction::LeftToRight,
        }
    }
}

impl ParkedParams {
    pub fn validate(&self) -> Result<()> {
        if self.count == 0 {
            return Err(VbiError::usage(crate::error::msg![
                crate::error::Param::Count,
                " must be at least 1"
            ]));
        }
        Ok(())
    }
}

/// One coupled mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParkedMode {
    pub frequency_hz: f64,
    /// the share of the mode's kinetic energy in the bridge's own mass (the rest is in the
    /// vehicle, its rigid masses included), 0 to 1
    pub bridge_energy: f64,
}

/// The coupled modes with the front axle at `position` (m).
#[derive(Debug, Clone, PartialEq)]
pub struct ParkedModes {
    pub position: f64,
    pub modes: Vec<ParkedMode>,
    /// the largest relative change of the reported frequencies between the reduction on
    /// half the bridge modes and on all of them (0: every FE mode kept, exact)
    pub truncation: f64,
}

/// The bridge's modes for the reduction, solved once.
#[derive(Debug, Clone)]
pub struct ParkedBasis {
    pub modes: Modes,
    /// whether these are every mode of the mesh (the reduction is then exact)
    pub complete: bool,
}

/// The lowest bridge modes the reduction keeps.
pub fn basis(sys: &BridgeSystem, mesh: &Mesh, p: &ParkedParams) -> Result<ParkedBasis> {
    p.validate()?;
    let n = sys.size();
    let want = if p.bridge_modes == 0 {
        (4 * p.count).max(40)
    } else {
        p.bridge_modes
    };
    let count = want.min(n);
    let modes = solve(
        sys,
        mesh,
        &ModeParams {
            count: count.max(1),
            ..Default::default()
        },
    )?;
    Ok(ParkedBasis {
        complete: modes.omega2.len() == n,
        modes,
    })
}

/// The coupled modes of the bridge (its `basis`) and `vehicle` with the front axle at each of
/// `positions` (m).
pub fn parked_modes(
    mesh: &Mesh,
    sys: &BridgeSystem,
    basis: &ParkedBasis,
    vehicle: &VehicleSystem,
    positions: &[f64],
    p: &ParkedParams,
) -> Result<Vec<ParkedModes>> {
    p.validate()?;
    let nb = basis.modes.omega2.len();
    positions
        .iter()
        .map(|&x| {
            let all = at(mesh, sys, basis, nb, vehicle, x, p)?;
            let count = p.count.min(all.len());
            let modes = all[..count].to_vec();
            let truncation = if basis.complete || nb < 2 {
                0.0
            } else {
                let half = at(mesh, sys, basis, nb / 2, vehicle, x, p)?;
                (0..count.min(half.len()))
                    .map(|k| (half[k].frequency_hz / modes[k].frequency_hz - 1.0).abs())
                    .fold(0.0, f64::max)
            };
            Ok(ParkedModes {
                position: x,
                modes,
                truncation,
            })
        })
        .collect()
}

/// Every coupled mode on the lowest `nb` bridge modes, the front axle at `x`.
fn at(
    mesh: &Mesh,
    sys: &BridgeSystem,
    basis: &ParkedBasis,
    nb: usize,
    vehicle: &VehicleSystem,
    x: f64,
    p: &ParkedParams,
) -> Result<Vec<ParkedMode>> {
    let nv = vehicle.dofs();
    let n = nb + nv;
    let mut m = DMatrix::<f64>::zeros(n, n);
    let mut k = DMatrix::<f64>::zeros(n, n);
    for i in 0..nb {
        m[(i, i)] = 1.0;
        k[(i, i)] = basis.modes.omega2[i];
    }
    for i in 0..nv {
        for j in 0..nv {
            m[(nb + i, nb + j)] = vehicle.mass[(i, j)];
            k[(nb + i, nb + j)] = vehicle.stiffness[(i, j)];
        }
    }
    for axle in &vehicle.axles {
        let xa = x - p.direction.sign() * axle.offset;
        // off the deck: rigid ground, which the vehicle's K already holds
        let Some(cp) = ContactPoint::at(mesh, &sys.dofs, xa) else {
            continue;
        };
        // φ_a = Φᵀ N at the axle: the modal amplitudes of the road point's deflection
        let phi: Vec<f64> = (0..nb)
            .map(|q| {
                let s = &basis.modes.shapes[q];
                (0..4)
                    .filter(|&c| cp.dofs[c] < sys.size())
                    .map(|c| cp.n[c] * s[cp.dofs[c]])
                    .sum()
            })
            .collect();
        match axle.contact {
            Contact::Force => {}
            Contact::Rigid { mass } => {
                for i in 0..nb {
                    for j in 0..nb {
                        m[(i, j)] += mass * phi[i] * phi[j];
                    }
                }
            }
            Contact::Tyre { dof, stiffness, .. } => {
                for i in 0..nb {
                    for j in 0..nb {
                        k[(i, j)] += stiffness * phi[i] * phi[j];
                    }
                    k[(i, nb + dof)] -= stiffness * phi[i];
                    k[(nb + dof, i)] -= stiffness * phi[i];
                }
            }
        }
    }
    let pairs = symmetric_pairs(&m, &k).ok_or_else(|| {
        VbiError::Numerical(format!(
            "the parked-vehicle mass matrix at x = {x} m is not positive definite (a vehicle DOF without mass?)"
        ))
    })?;
    let tau = 2.0 * std::f64::consts::PI;
    Ok(pairs
        .into_iter()
        .map(|(w2, u)| ParkedMode {
            frequency_hz: w2.max(0.0).sqrt() / tau,
            // uᵀ M u = 1: the bridge's own share is Σ q² (its modal mass is I)
            bridge_energy: u.rows(0, nb).norm_squared().min(1.0),
        })
        .collect())
}

/// The eigenpairs of K u = λ M u (M symmetric positive definite), λ ascending, uᵀMu = 1:
/// by the Cholesky factor M = LLᵀ, the symmetric L⁻¹KL⁻ᵀ.
fn symmetric_pairs(m: &DMatrix<f64>, k: &DMatrix<f64>) -> Option<Vec<(f64, DVector<f64>)>> {
    let l = m.clone().cholesky()?.l();
    let li = l.clone().try_inverse()?;
    let mut a = &li * k * li.transpose();
    a = 0.5 * (&a + a.transpose());
    let e = a.symmetric_eigen();
    let mut order: Vec<usize> = (0..e.eigenvalues.len()).collect();
    order.sort_by(|&i, &j| e.eigenvalues[i].total_cmp(&e.eigenvalues[j]));
    let lt = li.transpose();
    Some(
        order
            .into_iter()
            .map(|i| (e.eigenvalues[i], &lt * e.eigenvectors.column(i)))
            .collect(),
    )
}
