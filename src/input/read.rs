//! Bounded reads of input files: case, mesh, road and train tables, validation cases.

use crate::error::{Result, VbiError};
use std::path::Path;

/// The largest case, mesh, road or train file vbi reads (case files are a few kB).
pub const MAX_INPUT_BYTES: u64 = 64 << 20;

/// Read an input file of at most [`MAX_INPUT_BYTES`] (read through `take`, so a device such as
/// /dev/zero or an endless pipe is refused, not read without end); `what` names it in messages.
pub fn read_input(path: &Path, what: &str) -> Result<String> {
    use std::io::Read;
    let name = path.display().to_string();
    let too_big = || {
        VbiError::input(
            &name,
            "",
            format!(
                "{what} larger than {} MiB: refusing to read it (is it the right file?)",
                MAX_INPUT_BYTES >> 20
            ),
        )
    };
    let f = std::fs::File::open(path).map_err(|e| VbiError::io(path, e))?;
    if f.metadata()
        .is_ok_and(|m| m.is_file() && m.len() > MAX_INPUT_BYTES)
    {
        return Err(too_big());
    }
    let mut bytes = Vec::new();
    f.take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| VbiError::io(path, e))?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(too_big());
    }
    String::from_utf8(bytes)
        .map_err(|e| VbiError::input(&name, "", format!("{what} is not UTF-8 text: {e}")))
}
