//! How well a mesh's stiffness matrix can be solved in double precision: its slenderness L/h,
//! the first-solve error the (L/h)⁴ law predicts, the threshold past which K's own factor is
//! replaced by that of K + σM (for the static solves in `statics` and the modal ones in
//! `fe::modes`) with its σ, and the message that refuses a mesh.

use crate::fe::assembly::BridgeSystem;
use crate::model::mesh::Mesh;

/// Largest first-solve error (the contraction of iterative refinement) vbi accepts on a
/// Timoshenko section whose shear rigidity is far too small (`Mesh::shear_limited`): above it
/// the element's own round-off, which no residual removes, is what the solves see.
pub const MAX_CONTRACTION: f64 = 0.2;

/// L/h (longest span over shortest element) above which the static solves are preconditioned
/// by the factor of K + σM instead of K's: the first-solve error of K's factor, about
/// 1e-17 (L/h)⁴, passes 0.4 there (measured: 4e-2 at 10,000 elements on 100 m) and K's band
/// factor stops being positive definite soon after (from 20,250 elements on 100 m).
pub const SHIFTED_ABOVE: f64 = 15_000.0;
/// σ of the shifted preconditioner K + σM, in units of ε max Kᵢᵢ/Mᵢᵢ: the factor's round-off
/// acts on the slow modes like a foundation of about that stiffness per unit mass
/// (ε EI/(ρh⁴) up to a constant), so a σ this many times over it keeps the factor positive
/// definite with margin; tried ten times larger (at most `statics::SHIFT_TRIES` times) when the factor
/// or the conjugate gradients find it indefinite.
const SHIFT_MARGIN: f64 = 1.0;

/// Whether the mesh is past `SHIFTED_ABOVE`: K's own factor does not precondition its solves
/// (the static ones in `statics`, the modal ones in `fe::modes`), the factor of K + σM does.
pub fn is_shifted(mesh: &Mesh) -> bool {
    mesh.span_over_element() > SHIFTED_ABOVE * (1.0 + 1e-9)
}

/// The first σ of the shifted preconditioner K + σM: `SHIFT_MARGIN` ε max Kᵢᵢ/Mᵢᵢ.
pub fn preconditioner_shift(sys: &BridgeSystem) -> f64 {
    SHIFT_MARGIN * f64::EPSILON * largest_diagonal_ratio(sys)
}

/// max Kᵢᵢ/Mᵢᵢ over the free DOFs with mass (1/s²): 420 EI/(ρh⁴) on a Hermite beam's
/// rotations, the scale of the factor's round-off per unit mass.
fn largest_diagonal_ratio(sys: &BridgeSystem) -> f64 {
    (0..sys.size())
        .map(|i| {
            let m = sys.entry(&sys.m, i, i);
            if m > 0.0 {
                sys.entry(&sys.k, i, i) / m
            } else {
                0.0
            }
        })
        .fold(0.0, f64::max)
}

/// The first-solve error the (L/h)⁴ law predicts for a mesh: 9.4e-18 (L/h)⁴ with L the longest
/// span and h the shortest element, fitted to the seed span (0.094 measured at 10,000
/// elements; the measured values scatter by a factor of about 2 either way).
pub fn estimated_contraction(mesh: &Mesh) -> f64 {
    9.4e-18 * slenderness(mesh).powi(4)
}

/// L/h: the longest span (the deck, without two supports) over the shortest element.
pub(crate) fn slenderness(mesh: &Mesh) -> f64 {
    let xs = mesh.support_positions();
    let span = xs
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(0.0, f64::max)
        .max(if xs.len() < 2 { mesh.length() } else { 0.0 });
    span / mesh.shortest_element()
}

/// Why a mesh is refused: its conditioning, and the element length that would be accepted.
pub fn conditioning_limit(mesh: &Mesh, contraction: f64) -> String {
    let h = mesh.shortest_element();
    // the round-off grows like (L/h)⁴: the element length at which it is MAX_CONTRACTION / 2
    let h_ok = h * (contraction / (0.5 * MAX_CONTRACTION)).powf(0.25);
    format!(
        "the mesh is too fine for double precision: with elements of {h:.3e} m the stiffness \
         matrix's condition number (about 0.4 (L/h)^4 for a span L) makes one solve {:.1}% \
         wrong, beyond what iterative refinement can recover (limit {}%); use elements of at \
         least {h_ok:.3e} m (fewer elements per span)",
        100.0 * contraction,
        100.0 * MAX_CONTRACTION
    )
}
