//! Writes a case's assembled K and M (free DOFs, constrained ones eliminated) as Matrix Market
//! files, so a peer eigensolver (scipy's ARPACK, `arpack_modes.py`) solves the very matrices
//! `vbi modes` solves.
//!
//! cargo run --release --example dump_matrices -- CASE.toml OUT_DIR

use std::io::Write;

fn write_mm(
    path: &std::path::Path,
    sys: &vbi::BridgeSystem,
    values: &[f64],
) -> std::io::Result<()> {
    let n = sys.size();
    let mut lower = Vec::new();
    for j in 0..n {
        for p in sys.col_ptr[j]..sys.col_ptr[j + 1] {
            if sys.row_idx[p] >= j {
                lower.push((sys.row_idx[p], j, values[p]));
            }
        }
    }
    let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(f, "%%MatrixMarket matrix coordinate real symmetric")?;
    writeln!(f, "{n} {n} {}", lower.len())?;
    for (i, j, v) in lower {
        // 17 significant digits: the doubles round-trip exactly
        writeln!(f, "{} {} {:.16e}", i + 1, j + 1, v)?;
    }
    f.flush()
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() != 3 {
        eprintln!("usage: dump_matrices CASE.toml OUT_DIR");
        std::process::exit(2);
    }
    let case = vbi::Case::load_or_seed(Some(std::path::Path::new(&args[1]))).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(2);
    });
    let model = vbi::bridge_model(&case).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(2);
    });
    let sys = vbi::assemble(&model).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(2);
    });
    let dir = std::path::Path::new(&args[2]);
    let written = std::fs::create_dir_all(dir)
        .and_then(|_| write_mm(&dir.join("K.mtx"), &sys, &sys.k))
        .and_then(|_| write_mm(&dir.join("M.mtx"), &sys, &sys.m));
    if let Err(e) = written {
        eprintln!("{}: {e}", dir.display());
        std::process::exit(2);
    }
    println!("{} DOFs: K.mtx, M.mtx in {}", sys.size(), dir.display());
}
