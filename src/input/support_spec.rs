//! A support as written in a case or mesh file: a word or an elastic `{ vertical, rotational }`.

use crate::model::support::Support;
use serde::de::{self, Deserializer, MapAccess, Visitor};
use serde::Deserialize;
use std::fmt;

/// A support as written in a case or mesh file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupportSpec(pub Support);

impl<'de> Deserialize<'de> for SupportSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = SupportSpec;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                write!(
                    f,
                    "\"pinned\", \"fixed\", \"free\" or {{ vertical = N/m, rotational = N m/rad }}"
                )
            }
            fn visit_str<E: de::Error>(self, v: &str) -> std::result::Result<SupportSpec, E> {
                Support::from_word(v).map(SupportSpec).ok_or_else(|| {
                    E::custom(format!(
                        "unknown support \"{v}\": expected \"pinned\", \"fixed\", \"free\" or {{ vertical = N/m, rotational = N m/rad }}"
                    ))
                })
            }
            fn visit_map<A: MapAccess<'de>>(
                self,
                mut m: A,
            ) -> std::result::Result<SupportSpec, A::Error> {
                let (mut vertical, mut rotational) = (None, None);
                while let Some(k) = m.next_key::<String>()? {
                    match k.as_str() {
                        "vertical" => vertical = Some(m.next_value::<f64>()?),
                        "rotational" => rotational = Some(m.next_value::<f64>()?),
                        other => {
                            return Err(de::Error::custom(format!(
                                "unknown key `{other}` in an elastic support: expected `vertical` (N/m) and `rotational` (N m/rad)"
                            )))
                        }
                    }
                }
                let vertical = vertical.unwrap_or(0.0);
                let rotational = rotational.unwrap_or(0.0);
                for (key, v, unit) in [
                    ("vertical", vertical, "N/m"),
                    ("rotational", rotational, "N m/rad"),
                ] {
                    if !(v.is_finite() && v >= 0.0) {
                        return Err(de::Error::custom(format!(
                            "elastic support `{key}` = {v}: expected a finite stiffness >= 0 {unit}"
                        )));
                    }
                }
                Ok(SupportSpec(Support::Elastic {
                    vertical,
                    rotational,
                }))
            }
        }
        d.deserialize_any(V)
    }
}
