//! Case files and mesh files into model values, with errors located at file:line.

pub mod build;
pub mod case;
pub mod diagnostics;
pub mod mesh_file;
