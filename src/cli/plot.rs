//! `vbi plot DIR`: redraw a sweep's figures from their data.

use std::path::PathBuf;
use vbi::Result;

#[derive(clap::Args)]
pub struct Args {
    /// a `vbi sweep` output directory
    dir: PathBuf,
}

impl Args {
    pub fn run(self) -> Result<()> {
        let dir = self.dir;
        let figs = vbi::figures::load(&dir.join("figures"))?;
        // each figure is its own files, each written atomically (`output::write_atomic`)
        use rayon::prelude::*;
        figs.par_iter()
            .map(|f| f.draw(&dir))
            .collect::<Result<Vec<_>>>()?;
        say!("redrew {} figures in {}", figs.len(), dir.display());
        Ok(())
    }
}
