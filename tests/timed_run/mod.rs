//! Waiting for a spawned vbi with a bound, for the tests that provoke hangs and failing
//! streams (`tests/safety.rs`, `tests/trust_io.rs`): the bound guards against a hang, it is
//! never a timing check.

use std::io::Read;
use std::process::Child;
use std::time::{Duration, Instant};

/// Wait for `child` at most `limit`; read its piped output. Exit code -1: killed by a signal
/// or by the time limit.
pub fn finish(mut child: Child, limit: Duration) -> (i32, String, String) {
    let take = |r: Option<Box<dyn Read + Send>>| {
        std::thread::spawn(move || {
            let mut b = Vec::new();
            if let Some(mut r) = r {
                let _ = r.read_to_end(&mut b);
            }
            String::from_utf8_lossy(&b).into_owned()
        })
    };
    let out = take(child.stdout.take().map(|r| Box::new(r) as _));
    let err = take(child.stderr.take().map(|r| Box::new(r) as _));
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break Some(s);
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let code = status.and_then(|s| s.code()).unwrap_or(-1);
    (code, out.join().unwrap(), err.join().unwrap())
}
