//! The solution method from the arguments that choose it (`--method`, `--modes`, `--cutoff`,
//! `--modal-damping` on the command line; `method=`, `modes=`, `cutoff_hz=`,
//! `modal_damping=` in Python), with one set of rules and messages named the way the caller
//! takes them: an argument that does not apply to the method is a usage error, except modes
//! with `fe`, which is reported as ignored.

use crate::error::{Result, VbiError};
use crate::model::scenario::{Method, ModalDamping, ModeSelection};

/// Where the arguments came from, for the names in messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ArgStyle {
    /// `--modes 3`, `--method fe`
    Cli,
    /// `modes=3`, `method="fe"`
    Python,
}

impl ArgStyle {
    /// The argument `name` ("modes", "cutoff", "modal-damping") as the caller spells it.
    fn arg(self, name: &str) -> String {
        match self {
            ArgStyle::Cli => format!("--{name}"),
            ArgStyle::Python => match name {
                "cutoff" => "cutoff_hz".into(),
                other => other.replace('-', "_"),
            },
        }
    }

    /// The argument with a value: `--modes 3` or `modes=3`.
    fn with(self, name: &str, value: impl std::fmt::Display) -> String {
        match self {
            ArgStyle::Cli => format!("{} {value}", self.arg(name)),
            ArgStyle::Python => format!("{}={value}", self.arg(name)),
        }
    }

    /// A method by name: `--method fe` or `method="fe"`.
    fn method(self, m: &str) -> String {
        match self {
            ArgStyle::Cli => format!("--method {m}"),
            ArgStyle::Python => format!("method={m:?}"),
        }
    }

    fn methods(self) -> &'static str {
        match self {
            ArgStyle::Cli => "fe, fe-modal or modal",
            ArgStyle::Python => "\"fe\", \"fe-modal\" or \"modal\"",
        }
    }
}

/// The method `method` ("fe", "fe-modal", "modal") with its options; warnings (an argument
/// given but ignored) are pushed to `warnings`.
pub fn choose_method(
    style: ArgStyle,
    method: &str,
    modes: Option<usize>,
    cutoff_hz: Option<f64>,
    modal_damping: Option<f64>,
    warnings: &mut Vec<String>,
) -> Result<Method> {
    let usage = |m: String| Err(VbiError::Usage(m));
    let fe_modal = style.method("fe-modal");
    if method != "fe-modal" {
        let flag = match (cutoff_hz, modal_damping) {
            (Some(f), _) => Some(style.with("cutoff", f)),
            (None, Some(z)) => Some(style.with("modal-damping", z)),
            (None, None) => None,
        };
        if let Some(flag) = flag {
            let only = style.method(method);
            return usage(format!("{flag} applies to {fe_modal} only, not to {only}"));
        }
    }
    let at_least_one = || usage(format!("{} must be at least 1", style.arg("modes")));
    match method {
        "fe" => {
            if let Some(n) = modes {
                warnings.push(format!(
                    "{} is ignored with {} (it sets the assumed modes of {})",
                    style.with("modes", n),
                    style.method("fe"),
                    style.method("modal")
                ));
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
                    return usage(format!(
                        "{} and {} both choose the modes of {fe_modal}: give one",
                        style.arg("modes"),
                        style.arg("cutoff")
                    ))
                }
                (None, None) => {
                    return usage(format!(
                        "{fe_modal} needs {} (the lowest N FE modes) or {} (every mode up to HZ)",
                        style.with("modes", "N"),
                        style.with("cutoff", "HZ")
                    ))
                }
                (Some(0), None) => return at_least_one(),
                (Some(n), None) => ModeSelection::Count(n),
                (None, Some(f)) if !(f.is_finite() && f > 0.0) => {
                    return usage(format!(
                        "{}: expected a frequency > 0 in Hz",
                        style.with("cutoff", f)
                    ))
                }
                (None, Some(f)) => ModeSelection::UpToHz(f),
            };
            let damping = match modal_damping {
                None => ModalDamping::Projected,
                Some(z) if z.is_finite() && (0.0..1.0).contains(&z) => ModalDamping::Ratio(z),
                Some(z) => {
                    return usage(format!(
                        "{}: expected a damping ratio >= 0 and < 1 (0.02 is 2 %)",
                        style.with("modal-damping", z)
                    ))
                }
            };
            Ok(Method::FeModal { modes, damping })
        }
        other => usage(format!(
            "{}: expected {}",
            style.method(other),
            style.methods()
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn message(
        style: ArgStyle,
        m: &str,
        modes: Option<usize>,
        c: Option<f64>,
        z: Option<f64>,
    ) -> String {
        choose_method(style, m, modes, c, z, &mut Vec::new())
            .unwrap_err()
            .to_string()
    }

    /// The command line's messages, word for word as before they were shared, and Python's
    /// with its own names.
    #[test]
    fn each_caller_reads_its_own_names() {
        use ArgStyle::{Cli, Python};
        assert!(message(Cli, "fe", None, Some(5.0), None)
            .contains("--cutoff 5 applies to --method fe-modal only, not to --method fe"));
        assert!(message(Python, "modal", None, None, Some(0.02)).contains(
            "modal_damping=0.02 applies to method=\"fe-modal\" only, not to method=\"modal\""
        ));
        assert!(message(Cli, "fe-modal", None, None, None).contains(
            "--method fe-modal needs --modes N (the lowest N FE modes) or --cutoff HZ (every mode up to HZ)"
        ));
        assert!(
            message(Python, "fe-modal", Some(3), Some(40.0), None).contains(
                "modes and cutoff_hz both choose the modes of method=\"fe-modal\": give one"
            )
        );
        assert!(message(Cli, "newmark", None, None, None)
            .contains("--method newmark: expected fe, fe-modal or modal"));
        assert!(message(Python, "newmark", None, None, None)
            .contains("method=\"newmark\": expected \"fe\", \"fe-modal\" or \"modal\""));
        assert!(message(Cli, "fe-modal", None, Some(-1.0), None)
            .contains("--cutoff -1: expected a frequency > 0 in Hz"));
        assert!(message(Python, "fe-modal", Some(4), None, Some(1.5))
            .contains("modal_damping=1.5: expected a damping ratio >= 0 and < 1"));
        assert!(message(Cli, "modal", Some(0), None, None).contains("--modes must be at least 1"));
        let mut w = Vec::new();
        let m = choose_method(Python, "fe", Some(3), None, None, &mut w).unwrap();
        assert_eq!(m, Method::Fe);
        assert_eq!(
            w,
            ["modes=3 is ignored with method=\"fe\" (it sets the assumed modes of method=\"modal\")"]
        );
        assert_eq!(
            choose_method(Python, "fe-modal", None, Some(40.0), Some(0.02), &mut w).unwrap(),
            Method::FeModal {
                modes: ModeSelection::UpToHz(40.0),
                damping: ModalDamping::Ratio(0.02)
            }
        );
    }
}
