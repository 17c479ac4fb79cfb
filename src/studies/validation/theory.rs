//! Solutions of a validation check under another beam theory: a solution or reference ending in
//! `@euler-bernoulli` is the same case with every section an Euler–Bernoulli beam (a Timoshenko
//! case against its shear-rigid twin), for histories and for frequencies.

use crate::error::{Result, VbiError};
use crate::input::case::Case;
use crate::model::mesh::Mesh;
use crate::model::scenario::BridgeModel;

/// The suffix of a solution computed with every section an Euler–Bernoulli beam.
pub const EULER_BERNOULLI: &str = "@euler-bernoulli";

/// `mesh` with every section's beam theory Euler–Bernoulli.
pub(crate) fn euler_bernoulli(mesh: &Mesh) -> Mesh {
    let mut m = mesh.clone();
    m.sections
        .iter_mut()
        .for_each(|s| s.beam = Default::default());
    m
}

/// The FE frequency (Hz) of mode k and, if the mesh has one, its closed form.
fn fe_frequency(
    mesh: &crate::model::mesh::Mesh,
    model: &BridgeModel,
    k: usize,
) -> Result<(f64, Option<f64>)> {
    let model = BridgeModel {
        mesh: mesh.clone(),
        rayleigh: model.rayleigh,
        damping_ratio: model.damping_ratio,
        damage: model.damage.clone(),
    };
    let sys = crate::fe::prepared::assemble(&model)?;
    let (_, table) = crate::fe::modes::frequency_table(
        &sys,
        &model.mesh,
        &crate::fe::modes::ModeParams {
            count: k,
            ..Default::default()
        },
    )?;
    let r = table
        .get(k - 1)
        .ok_or_else(|| VbiError::usage(format!("mode {k} does not exist on this mesh")))?;
    Ok((r.frequency_hz, r.closed_form_hz))
}

/// (solution, reference) of `frequency:k`: each `fe` (the FE frequency) or `closed-form` (the
/// mesh's closed form), either with the `@euler-bernoulli` suffix.
pub(crate) fn frequency_pair(
    case: &Case,
    name: &str,
    k: usize,
    solution: &str,
    reference: &str,
) -> Result<(f64, f64)> {
    let model = crate::input::build::bridge_model(case)?;
    let value = |which: &str| -> Result<f64> {
        let (theory, mesh) = match which.strip_suffix(EULER_BERNOULLI) {
            Some(t) => (t, euler_bernoulli(&model.mesh)),
            None => (which, model.mesh.clone()),
        };
        let (f, cf) = fe_frequency(&mesh, &model, k)?;
        match theory {
            "fe" => Ok(f),
            _ => cf.ok_or_else(|| VbiError::usage(format!("{name}: no closed form for mode {k}"))),
        }
    };
    Ok((value(solution)?, value(reference)?))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::mesh::{Beam, Section};
    use crate::model::support::Support;

    #[test]
    fn the_twin_keeps_everything_but_the_beam_theory() {
        let sec = Section {
            ei: 2.0,
            mass: 3.0,
            damping: 0.5,
            beam: Beam::Timoshenko {
                kga: 4.0,
                i_over_a: 0.1,
            },
        };
        let m = Mesh::uniform(&[10.0], &[Support::Pinned, Support::Fixed], sec, 4);
        let eb = euler_bernoulli(&m);
        assert_eq!(eb.nodes, m.nodes);
        assert_eq!(eb.supports, m.supports);
        assert!(eb.sections.iter().all(|s| *s
            == Section {
                beam: Beam::EulerBernoulli,
                ..sec
            }));
    }
}
