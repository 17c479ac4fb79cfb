//! Which nodal DOFs are free: constrained DOFs are eliminated and the rest numbered along the
//! mesh (natural order, so a beam's matrices are banded).

use crate::model::mesh::Mesh;

/// Global equation number of each nodal DOF (deflection, rotation); `None` where a support
/// removes it.
#[derive(Debug, Clone, PartialEq)]
pub struct DofMap {
    pub node_dofs: Vec<[Option<usize>; 2]>,
    pub count: usize,
}

impl DofMap {
    pub fn new(mesh: &Mesh) -> DofMap {
        let mut fixed = vec![[false; 2]; mesh.nodes.len()];
        for &(node, s) in &mesh.supports {
            let c = s.constrains();
            fixed[node][0] |= c[0];
            fixed[node][1] |= c[1];
        }
        let mut count = 0;
        let node_dofs = fixed
            .iter()
            .map(|f| {
                let mut d = [None; 2];
                for k in 0..2 {
                    if !f[k] {
                        d[k] = Some(count);
                        count += 1;
                    }
                }
                d
            })
            .collect();
        DofMap { node_dofs, count }
    }

    /// Equation numbers of the 4 element DOFs [w₀, θ₀, w₁, θ₁].
    pub fn element(&self, e: usize) -> [Option<usize>; 4] {
        let a = self.node_dofs[e];
        let b = self.node_dofs[e + 1];
        [a[0], a[1], b[0], b[1]]
    }

    /// Element nodal values gathered from a global vector (zero on constrained DOFs).
    pub fn gather(&self, e: usize, global: &[f64]) -> [f64; 4] {
        self.element(e).map(|d| d.map_or(0.0, |i| global[i]))
    }
}
