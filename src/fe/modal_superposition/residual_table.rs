//! The static correction's table (`static_correction.rs`): the residual fields
//! r = K⁻¹eⱼ − ΦΛ⁻¹Φᵀeⱼ of a unit load on each free DOF j, read at a run's points, so that an
//! instant's correction is a sum over the loaded DOFs. Built once per basis and point set.

use std::sync::{Arc, Mutex};

use crate::error::Result;
use crate::fe::assembly::BridgeSystem;
use crate::fe::probe::Probe;
use crate::fe::recovery::Recovery;
use crate::fe::statics::unit_solutions;
use crate::model::mesh::Mesh;

/// The residual fields of unit loads: row j holds (w, M, V) at every point for F = eⱼ.
#[derive(Debug, Clone)]
pub struct ResidualTable {
    /// the points' coordinates, m, the key the table is kept under
    pub xs: Vec<f64>,
    pub width: usize,
    pub table: Vec<f64>,
}

impl ResidualTable {
    /// One refined solve per free DOF of the bridge, less the static share of the modes `phi`
    /// (by DOF, padded; ω² in `omega2`), read at `points` (coordinates `xs`).
    pub fn new(
        mesh: &Mesh,
        sys: &BridgeSystem,
        phi: &[f64],
        omega2: &[f64],
        points: &[Probe],
        xs: &[f64],
    ) -> Result<ResidualTable> {
        let nm = omega2.len();
        let (n, nn, width) = (sys.size(), mesh.nodes.len(), 3 * points.len());
        let mut recovery = Recovery::new(mesh, sys);
        let (mut moment, mut shear) = (vec![0.0; nn], vec![0.0; nn]);
        let mut g = vec![0.0; nm];
        let mut table = vec![0.0; n * width];
        unit_solutions(mesh, sys, |j, r| {
            // less the basis's own static share: Φ Λ⁻¹ Φᵀ eⱼ
            for (i, gi) in g.iter_mut().enumerate() {
                *gi = phi[j * nm + i] / omega2[i];
            }
            for (d, rd) in r[..n].iter_mut().enumerate() {
                let row = &phi[d * nm..(d + 1) * nm];
                *rd -= row.iter().zip(&g).map(|(a, b)| a * b).sum::<f64>();
            }
            recovery.nodal(r, None, &[], &mut moment, &mut shear);
            let row = &mut table[j * width..(j + 1) * width];
            for (k, p) in points.iter().enumerate() {
                let (w, m, v) = p.read_with(r, &moment, &shear);
                row[3 * k..3 * k + 3].copy_from_slice(&[w, m, v]);
            }
            Ok(())
        })?;
        Ok(ResidualTable {
            xs: xs.to_vec(),
            width,
            table,
        })
    }
}

/// The kept table of a basis: built by the first run that needs it, under a lock, so the runs
/// of a sweep that start together build it once; reused while the points are the same (a
/// sweep's runs share probes and envelope grid).
#[derive(Debug, Default)]
pub struct KeptTable(Mutex<Option<Arc<ResidualTable>>>);

impl Clone for KeptTable {
    fn clone(&self) -> KeptTable {
        KeptTable(Mutex::new(self.lock().clone()))
    }
}

impl KeptTable {
    fn lock(&self) -> std::sync::MutexGuard<'_, Option<Arc<ResidualTable>>> {
        // a run that panicked while building leaves nothing half-kept: the slot is only set
        // with a finished table
        self.0.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// The table for the points `xs`: the kept one, else `build`'s when `fits` (kept for the
    /// next runs if none is), else `None`.
    pub fn get_or_build(
        &self,
        xs: &[f64],
        fits: bool,
        build: impl FnOnce() -> Result<ResidualTable>,
    ) -> Result<Option<Arc<ResidualTable>>> {
        let mut slot = self.lock();
        if let Some(t) = slot.as_ref().filter(|t| t.xs == xs) {
            return Ok(Some(t.clone()));
        }
        if !fits {
            return Ok(None);
        }
        let t = Arc::new(build()?);
        if slot.is_none() {
            *slot = Some(t.clone());
        }
        Ok(Some(t))
    }
}
