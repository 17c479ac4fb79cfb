//! The element interface: one type for an element of the mesh, built from its section and
//! length, that owns its matrices, interpolation, end forces, moment and shear recovery, load
//! vector and frequency bound. The beam theory (`Section::beam`) picks the kind; dispatch is
//! a `match` (static, no allocation), so the element sits in the hot loops.
//!
//! A new beam theory is one file here, one variant of `Element` and one line per method in
//! `each!`. Local DOFs are [w₀, θ₀, w₁, θ₁] for every kind.

mod euler_bernoulli;

pub use euler_bernoulli::EulerBernoulli;

use crate::model::mesh::{Beam, Location, Mesh, Section};

/// Shape functions and their x-derivatives at a local coordinate `s = (x - x₀)/h ∈ [0, 1]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shape {
    /// N(s)
    pub n: [f64; 4],
    /// dN/dx
    pub dn: [f64; 4],
    /// d²N/dx²
    pub ddn: [f64; 4],
}

/// One element of the mesh, by beam theory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Element {
    EulerBernoulli(EulerBernoulli),
}

/// Run `$body` with `$el` bound to the kind's element.
macro_rules! each {
    ($self:expr, $el:ident => $body:expr) => {
        match $self {
            Element::EulerBernoulli($el) => $body,
        }
    };
}

impl Element {
    /// The element of `section` and length `h`, m.
    #[inline]
    pub fn new(section: Section, h: f64) -> Element {
        match section.beam {
            Beam::EulerBernoulli => Element::EulerBernoulli(EulerBernoulli { section, h }),
        }
    }

    /// Element `e` of `mesh`.
    #[inline]
    pub fn of(mesh: &Mesh, e: usize) -> Element {
        Element::new(mesh.sections[e], mesh.element_length(e))
    }

    /// The element holding a located point.
    #[inline]
    pub fn at(mesh: &Mesh, loc: &Location) -> Element {
        Element::new(mesh.sections[loc.element], loc.h)
    }

    /// length h, m
    pub fn length(&self) -> f64 {
        each!(self, el => el.h)
    }

    /// N, N′, N″ at local coordinate `s`.
    #[inline]
    pub fn shape(&self, s: f64) -> Shape {
        each!(self, el => el.shape(s))
    }

    /// The row r with the bending moment M(s) = r·u.
    #[inline]
    pub fn moment_row(&self, s: f64) -> [f64; 4] {
        each!(self, el => el.moment_row(s))
    }

    /// The row r with the shear force V(s) = r·u.
    #[inline]
    pub fn shear_row(&self, _s: f64) -> [f64; 4] {
        each!(self, el => el.shear_row())
    }

    /// The bending moment at `s` for the nodal values `u`, N m.
    #[inline]
    pub fn moment(&self, s: f64, u: &[f64; 4]) -> f64 {
        each!(self, el => el.moment(s, u))
    }

    /// Element stiffness Kₑ.
    pub fn stiffness(&self) -> [[f64; 4]; 4] {
        each!(self, el => el.stiffness())
    }

    /// Consistent mass Mₑ.
    pub fn mass(&self) -> [[f64; 4]; 4] {
        each!(self, el => el.consistent(el.section.mass))
    }

    /// Consistent viscous damping Cₑ (the section's c per length).
    pub fn damping(&self) -> [[f64; 4]; 4] {
        each!(self, el => el.consistent(el.section.damping))
    }

    /// The consistent matrix of a per-length coefficient μ is `consistent_scale(μ)` times a
    /// pattern P; this is P·g (Mₑü + Cₑu̇ in one product when g carries both scales).
    #[inline]
    pub fn consistent_pattern(&self, g: &[f64; 4]) -> [f64; 4] {
        each!(self, el => el.consistent_pattern(g))
    }

    /// The scale of `consistent_pattern` for a per-length coefficient μ.
    #[inline]
    pub fn consistent_scale(&self, mu: f64) -> f64 {
        each!(self, el => el.consistent_scale(mu))
    }

    /// Kₑu in deformation form (rigid motions force-free to the last bit).
    #[inline]
    pub fn end_forces(&self, u: &[f64; 4]) -> [f64; 4] {
        each!(self, el => el.end_forces(u))
    }

    /// `end_forces` with a stored 1/h (the time-loop recovery).
    #[inline]
    pub fn end_forces_inv(&self, u: &[f64; 4], inv_h: f64) -> [f64; 4] {
        each!(self, el => el.end_forces_inv(u, inv_h))
    }

    /// uᵀKₑu without the cancellation of the product (the strain energy, doubled).
    pub fn bending_form(&self, u: &[f64; 4]) -> f64 {
        each!(self, el => el.bending_form(u))
    }

    /// N″ at both ends and EI h (the bending form from end curvatures, for exact sums).
    pub fn end_curvature_rows(&self) -> ([f64; 4], [f64; 4], f64) {
        each!(self, el => el.end_curvature_rows())
    }

    /// Consistent nodal loads ∫ q N dx of a uniform load q, N/m.
    pub fn uniform_load(&self, q: f64) -> [f64; 4] {
        each!(self, el => el.uniform_load(q))
    }

    /// The free element's highest natural frequency, rad/s: an upper bound of the mesh's.
    pub fn highest_omega(&self) -> f64 {
        each!(self, el => el.highest_omega())
    }
}

#[cfg(test)]
mod tests;
