//! The solution method from the arguments that choose it (`method`, `modes`, `cutoff_hz`,
//! `modal_damping`), with one set of rules and messages for every front end: an argument that
//! does not apply to the method is a usage error, except modes with `fe`, which is reported as
//! ignored. The messages name the arguments by [`Param`]; each front end spells them its way
//! (`--modes 3` on the command line, `modes=3` in Python).

use crate::error::{msg, Message, Param, Piece, Result, VbiError};
use crate::model::scenario::{Method, ModalDamping, ModeSelection};

/// The method `m` by name, as a parameter with its value.
fn method(m: &str) -> Piece {
    Param::Method.is_str(m)
}

/// The method `method` ("fe", "fe-modal", "modal") with its options; warnings (an argument
/// given but ignored) are pushed to `warnings`.
pub fn choose_method(
    name: &str,
    modes: Option<usize>,
    cutoff_hz: Option<f64>,
    modal_damping: Option<f64>,
    warnings: &mut Vec<Message>,
) -> Result<Method> {
    let usage = |m: Message| Err(VbiError::Usage(m));
    if name != "fe-modal" {
        let given = match (cutoff_hz, modal_damping) {
            (Some(f), _) => Some(Param::CutoffHz.is(f)),
            (None, Some(z)) => Some(Param::ModalDamping.is(z)),
            (None, None) => None,
        };
        if let Some(given) = given {
            return usage(msg![
                given,
                " applies to ",
                method("fe-modal"),
                " only, not to ",
                method(name)
            ]);
        }
    }
    let at_least_one = || usage(msg![Param::Modes, " must be at least 1"]);
    match name {
        "fe" => {
            if let Some(n) = modes {
                warnings.push(msg![
                    Param::Modes.is(n),
                    " is ignored with ",
                    method("fe"),
                    " (it sets the assumed modes of ",
                    method("modal"),
                    ")"
                ]);
            }
            Ok(Method::Fe)
        }
        "modal" => match modes.unwrap_or(4) {
            0 => at_least_one(),
            modes => Ok(Method::Modal { modes }),
        },
        "fe-modal" => {
            let modes = match (modes, cutoff_hz) {
                (Some(_), Some(_)) => {
                    return usage(msg![
                        Param::Modes,
                        " and ",
                        Param::CutoffHz,
                        " both choose the modes of ",
                        method("fe-modal"),
                        ": give one"
                    ])
                }
                (None, None) => {
                    return usage(msg![
                        method("fe-modal"),
                        " needs ",
                        Param::Modes.is("N"),
                        " (the lowest N FE modes) or ",
                        Param::CutoffHz.is("HZ"),
                        " (every mode up to HZ)"
                    ])
                }
                (Some(0), None) => return at_least_one(),
                (Some(n), None) => ModeSelection::Count(n),
                (None, Some(f)) if !(f.is_finite() && f > 0.0) => {
                    return usage(msg![
                        Param::CutoffHz.is(f),
                        ": expected a frequency > 0 in Hz"
                    ])
                }
                (None, Some(f)) => ModeSelection::UpToHz(f),
            };
            let damping = match modal_damping {
                None => ModalDamping::Projected,
                Some(z) if z.is_finite() && (0.0..1.0).contains(&z) => ModalDamping::Ratio(z),
                Some(z) => {
                    return usage(msg![
                        Param::ModalDamping.is(z),
                        ": expected a damping ratio >= 0 and < 1 (0.02 is 2 %)"
                    ])
                }
            };
            Ok(Method::FeModal { modes, damping })
        }
        other => usage(msg![
            method(other),
            ": expected ",
            Piece::Str("fe".into()),
            ", ",
            Piece::Str("fe-modal".into()),
            " or ",
            Piece::Str("modal".into())
        ]),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn error(m: &str, modes: Option<usize>, c: Option<f64>, z: Option<f64>) -> VbiError {
        choose_method(m, modes, c, z, &mut Vec::new()).unwrap_err()
    }

    /// The messages name the arguments by the library's names, never by a front end's (the
    /// command line's are checked in tests/cli.rs, Python's in python/tests/test_runs.py).
    #[test]
    fn the_messages_name_the_arguments() {
        let cases = [
            (
                error("fe", None, Some(5.0), None),
                "usage: `cutoff_hz = 5` applies to `method = \"fe-modal\"` only, not to `method = \"fe\"`",
            ),
            (
                error("fe-modal", None, None, None),
                "usage: `method = \"fe-modal\"` needs `modes = N` (the lowest N FE modes) or `cutoff_hz = HZ` (every mode up to HZ)",
            ),
            (
                error("fe-modal", Some(3), Some(40.0), None),
                "usage: `modes` and `cutoff_hz` both choose the modes of `method = \"fe-modal\"`: give one",
            ),
            (
                error("newmark", None, None, None),
                "usage: `method = \"newmark\"`: expected \"fe\", \"fe-modal\" or \"modal\"",
            ),
            (
                error("fe-modal", None, Some(-1.0), None),
                "usage: `cutoff_hz = -1`: expected a frequency > 0 in Hz",
            ),
            (
                error("fe-modal", Some(4), None, Some(1.5)),
                "usage: `modal_damping = 1.5`: expected a damping ratio >= 0 and < 1 (0.02 is 2 %)",
            ),
            (
                error("modal", Some(0), None, None),
                "usage: `modes` must be at least 1",
            ),
        ];
        for (e, text) in cases {
            assert_eq!(e.to_string(), text);
            assert!(!e.to_string().contains("--"), "{e}");
        }
        assert_eq!(
            error("modal", None, None, Some(0.02)).params(),
            [Param::ModalDamping, Param::Method, Param::Method]
        );
        let mut w = Vec::new();
        let m = choose_method("fe", Some(3), None, None, &mut w).unwrap();
        assert_eq!(m, Method::Fe);
        assert_eq!(
            w,
            [msg![
                Param::Modes.is(3),
                " is ignored with ",
                method("fe"),
                " (it sets the assumed modes of ",
                method("modal"),
                ")"
            ]]
        );
        assert_eq!(
            choose_method("fe-modal", None, Some(40.0), Some(0.02), &mut w).unwrap(),
            Method::FeModal {
                modes: ModeSelection::UpToHz(40.0),
                damping: ModalDamping::Ratio(0.02)
            }
        );
    }
}
