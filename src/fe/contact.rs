//! The moving contact: where an axle is on the mesh at a step, and the Hermite vectors that
//! carry its force to the element DOFs and read the road point's kinematics from them.

use crate::fe::assembly::DofMap;
use crate::fe::element::Element;
use crate::model::contact_kinematics::{Coupling, Field, Shape};
use crate::model::mesh::Mesh;

/// An axle's contact point on the bridge at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactPoint {
    pub element: usize,
    /// equation numbers of the element DOFs; constrained DOFs point at index `pad`
    /// (one past the last equation, a slot that always holds zero)
    pub dofs: [usize; 4],
    /// N, N', N'' at the point (seed eqs. 2–4 are their products with the nodal values)
    pub n: [f64; 4],
    pub dn: [f64; 4],
    pub ddn: [f64; 4],
}

impl ContactPoint {
    /// The point load on the bridge of a contact force `compressive` (N, compressive
    /// positive, as the steppers keep it): upward positive, through N at the point.
    #[inline]
    pub fn load(&self, compressive: f64) -> crate::fe::recovery::PointLoad {
        crate::fe::recovery::PointLoad {
            element: self.element,
            n: self.n,
            force: -compressive,
        }
    }

    /// The point at `x`, or `None` off the bridge (the seed's D = 0 stages, eq. 21).
    pub fn at(mesh: &Mesh, dofs: &DofMap, x: f64) -> Option<ContactPoint> {
        let loc = mesh.locate(x)?;
        let sh = Element::at(mesh, &loc).shape(loc.s);
        let pad = dofs.count;
        Some(ContactPoint {
            element: loc.element,
            dofs: dofs.element(loc.element).map(|d| d.unwrap_or(pad)),
            n: sh.n,
            dn: sh.dn,
            ddn: sh.ddn,
        })
    }

    /// The shape vector N, N' or N''.
    #[inline]
    pub fn shape(&self, s: Shape) -> &[f64; 4] {
        match s {
            Shape::N => &self.n,
            Shape::D => &self.dn,
            Shape::Dd => &self.ddn,
        }
    }

    /// The reader of `model/contact_kinematics.rs`: ⟨s, u⟩ of the padded fields y, ẏ, ÿ.
    #[inline]
    pub fn reader<'r>(
        &'r self,
        y: &'r [f64],
        yd: &'r [f64],
        ydd: &'r [f64],
    ) -> impl Fn(Shape, Field) -> f64 + 'r {
        move |s, f| {
            let u = match f {
                Field::Y => y,
                Field::Yd => yd,
                Field::Ydd => ydd,
            };
            self.dot(self.shape(s), u)
        }
    }

    /// The element vector of a coupling's hₐ.
    #[inline]
    pub fn combine(&self, h: &Coupling) -> [f64; 4] {
        [0, 1, 2, 3].map(|k| h.at(self.n[k], self.dn[k], self.ddn[k]))
    }

    /// Σ vₖ u[dofₖ] for one of the shape vectors and a padded global vector `u`.
    #[inline]
    pub fn dot(&self, v: &[f64; 4], u: &[f64]) -> f64 {
        v[0] * u[self.dofs[0]]
            + v[1] * u[self.dofs[1]]
            + v[2] * u[self.dofs[2]]
            + v[3] * u[self.dofs[3]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::mesh::Section;
    use crate::model::support::Support;

    #[test]
    fn contact_reads_the_interpolated_deflection() {
        let mesh = Mesh::uniform(
            &[10.0],
            &[Support::Pinned, Support::Pinned],
            Section {
                ei: 1.0,
                mass: 1.0,
                damping: 0.0,
                beam: Default::default(),
            },
            5,
        );
        let dofs = DofMap::new(&mesh);
        // nodal values of w = x (10 − x): w' = 10 − 2x (a quadratic is reproduced exactly)
        let mut u = vec![0.0; dofs.count + 1];
        for (i, &x) in mesh.nodes.iter().enumerate() {
            if let Some(d) = dofs.node_dofs[i][0] {
                u[d] = x * (10.0 - x);
            }
            if let Some(d) = dofs.node_dofs[i][1] {
                u[d] = 10.0 - 2.0 * x;
            }
        }
        let c = ContactPoint::at(&mesh, &dofs, 3.3).unwrap();
        assert!((c.dot(&c.n, &u) - 3.3 * 6.7).abs() < 1e-12);
        assert!((c.dot(&c.dn, &u) - (10.0 - 6.6)).abs() < 1e-12);
        assert!((c.dot(&c.ddn, &u) + 2.0).abs() < 1e-12);
        assert!(ContactPoint::at(&mesh, &dofs, 10.5).is_none());
    }
}
