//! How settings are spelled in run manifests (`run.json`): the CLI's names, so a manifest
//! reads like the command that made it, and losslessly, so two runs with different settings
//! never have equal manifests.
//!
//! * [`metric`]: `l2` or `l1`;
//! * [`generator`]: `exact`, `bernoulli` or `authors`;
//! * [`design`]: qrrt-goal's goal-bias design, `entries` or `attempt`;
//! * [`adaptive`]: the adaptive rule's constants, `drift:D,optimism:O`;
//! * [`interleave`]: qrrt-connect's bridge rounds, `balanced:P` (`--bridge-percent P`) or
//!   `every:G` (`--bridge-every G`);
//! * [`QrrtRule`]: its name (`reference`, `adaptive`, ...), with the settings a name alone
//!   would lose after a colon: `counting:8` (precision bits), `fitted:a,b,c,d,f` (coefficients
//!   given with `--coefficients FILE`; the built-in fit is plain `fitted`).

use crate::planning::QrrtRule;
use qrrt_kernel::theory::PStarCoefficients;
use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// A serde `with` module for a fieldless enum: one name per variant, written and read back;
/// an unknown name is refused with the list of names.
macro_rules! by_name {
    ($(#[$doc:meta])* $module:ident, $ty:ty, $what:literal, { $($variant:ident => $name:literal),+ $(,)? }) => {
        $(#[$doc])*
        pub mod $module {
            use serde::de::Error as _;
            use serde::{Deserialize, Deserializer, Serializer};

            type T = $ty;

            /// Write the variant's name.
            pub fn serialize<S: Serializer>(v: &T, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_str(match v {
                    $(T::$variant => $name,)+
                })
            }

            /// Read a variant's name.
            pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<T, D::Error> {
                match String::deserialize(d)?.as_str() {
                    $($name => Ok(T::$variant),)+
                    other => Err(D::Error::custom(format!(
                        "unknown {} {other:?} ({})",
                        $what,
                        super::choices(&[$($name),+])
                    ))),
                }
            }
        }
    };
}

/// `a`, `a or b`, `a, b or c`.
fn choices(names: &[&str]) -> String {
    match names.split_last() {
        Some((last, [])) => last.to_string(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
        None => String::new(),
    }
}

by_name!(
    /// `Metric` as `l2` or `l1` (serde `with`).
    metric, qrrt_kernel::planner::Metric, "metric", { L2 => "l2", L1 => "l1" }
);

by_name!(
    /// `Generator` as `exact`, `bernoulli` or `authors` (serde `with`).
    generator, qrrt_kernel::grid::generate::Generator, "lattice model",
    { Exact => "exact", Bernoulli => "bernoulli", Authors => "authors" }
);

by_name!(
    /// `GoalBiasDesign` as `entries` or `attempt` (serde `with`).
    design, qrrt_kernel::planner::qgoal::GoalBiasDesign, "goal-bias design",
    { Entries => "entries", Attempt => "attempt" }
);

/// `AdaptiveConfig` as `drift:D,optimism:O` (serde `with`).
pub mod adaptive {
    use qrrt_kernel::planner::adaptive::AdaptiveConfig;
    use serde::de::Error as _;
    use serde::{Deserialize, Deserializer, Serializer};

    /// Write the constants.
    pub fn serialize<S: Serializer>(a: &AdaptiveConfig, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&format!("drift:{},optimism:{}", a.drift, a.optimism))
    }

    /// Read the constants.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<AdaptiveConfig, D::Error> {
        let text = String::deserialize(d)?;
        let bad = || D::Error::custom(format!("bad adaptive constants {text:?} (drift:D,optimism:O)"));
        let (drift, optimism) = text.split_once(',').ok_or_else(bad)?;
        let value = |part: &str, name: &str| -> Result<f32, D::Error> {
            part.strip_prefix(name).and_then(|v| v.parse().ok()).ok_or_else(bad)
        };
        Ok(AdaptiveConfig { drift: value(drift, "drift:")?, optimism: value(optimism, "optimism:")? })
    }
}

/// `Interleave` as `balanced:P` or `every:G` (serde `with`).
pub mod interleave {
    use qrrt_kernel::planner::qconnect::Interleave;
    use serde::de::Error as _;
    use serde::{Deserialize, Deserializer, Serializer};

    /// Write the schedule.
    pub fn serialize<S: Serializer>(i: &Interleave, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&match i {
            Interleave::Balanced { percent } => format!("balanced:{percent}"),
            Interleave::Every { grows } => format!("every:{grows}"),
        })
    }

    /// Read a schedule.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Interleave, D::Error> {
        let text = String::deserialize(d)?;
        let bad = || D::Error::custom(format!("unknown bridge schedule {text:?} (balanced:P or every:G)"));
        match text.split_once(':') {
            Some(("balanced", p)) => {
                p.parse().map(|percent| Interleave::Balanced { percent }).map_err(|_| bad())
            }
            Some(("every", g)) => g.parse().map(|grows| Interleave::Every { grows }).map_err(|_| bad()),
            _ => Err(bad()),
        }
    }
}

/// A rule spelling that names no rule: the text and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("rule {text:?}: {why}")]
pub struct RuleSpellingError {
    /// The spelling.
    pub text: String,
    /// What is wrong with it.
    pub why: &'static str,
}

impl QrrtRule {
    /// The manifest spelling: the name, then `:` and what the name leaves out, if anything.
    pub fn spelling(self) -> String {
        match self {
            QrrtRule::Counting { bits } => format!("counting:{bits}"),
            QrrtRule::Fitted(Some(c)) => format!("fitted:{},{},{},{},{}", c.a, c.b, c.c, c.d, c.f),
            other => other.name().to_string(),
        }
    }

    /// Read a manifest spelling back ([`QrrtRule::spelling`]).
    pub fn from_spelling(text: &str) -> Result<QrrtRule, RuleSpellingError> {
        let bad = |why: &'static str| RuleSpellingError { text: text.to_string(), why };
        let (name, detail) = match text.split_once(':') {
            Some((n, d)) => (n, Some(d)),
            None => (text, None),
        };
        let simple = [
            QrrtRule::Paper,
            QrrtRule::Reference,
            QrrtRule::PrintedLine10,
            QrrtRule::P2,
            QrrtRule::Fitted(None),
            QrrtRule::Exact,
            QrrtRule::Bbht,
            QrrtRule::L1,
            QrrtRule::Adaptive,
        ];
        match (name, detail) {
            ("counting", Some(bits)) => {
                bits.parse().map(|bits| QrrtRule::Counting { bits }).map_err(|_| bad("bad bits"))
            }
            ("fitted", Some(list)) => {
                let v: Vec<f32> = list
                    .split(',')
                    .map(str::parse)
                    .collect::<Result<_, _>>()
                    .map_err(|_| bad("the coefficients are not numbers"))?;
                match v.as_slice() {
                    &[a, b, c, d, f] => Ok(QrrtRule::Fitted(Some(PStarCoefficients { a, b, c, d, f }))),
                    _ => Err(bad("needs 5 coefficients")),
                }
            }
            (_, None) => simple.into_iter().find(|r| r.name() == name).ok_or_else(|| bad("unknown rule")),
            _ => Err(bad("unknown rule")),
        }
    }
}

impl Serialize for QrrtRule {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.spelling())
    }
}

impl<'de> Deserialize<'de> for QrrtRule {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<QrrtRule, D::Error> {
        QrrtRule::from_spelling(&String::deserialize(d)?).map_err(D::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_rule_reads_back_as_itself() {
        let c = PStarCoefficients { a: -0.1597, b: -54.59, c: 0.3212, d: 1.195, f: 0.9542 };
        let rules = [
            QrrtRule::Paper,
            QrrtRule::Reference,
            QrrtRule::PrintedLine10,
            QrrtRule::P2,
            QrrtRule::Fitted(None),
            QrrtRule::Fitted(Some(c)),
            QrrtRule::Exact,
            QrrtRule::Counting { bits: 7 },
            QrrtRule::Bbht,
            QrrtRule::L1,
            QrrtRule::Adaptive,
        ];
        for r in rules {
            let json = serde_json::to_string(&r).unwrap();
            assert_eq!(serde_json::from_str::<QrrtRule>(&json).unwrap(), r, "{json}");
        }
        // The names a run of the defaults writes are the CLI's.
        assert_eq!(serde_json::to_string(&QrrtRule::Reference).unwrap(), "\"reference\"");
        assert!(QrrtRule::from_spelling("counting").is_err());
        assert!(QrrtRule::from_spelling("fitted:1,2").is_err());
        assert!(QrrtRule::from_spelling("nonsense").is_err());
        // The enums' names round-trip, and an unknown one names the choices.
        #[derive(serde::Serialize, serde::Deserialize, Debug, PartialEq)]
        struct Names {
            #[serde(with = "metric")]
            m: qrrt_kernel::planner::Metric,
            #[serde(with = "generator")]
            g: qrrt_kernel::grid::generate::Generator,
            #[serde(with = "design")]
            d: qrrt_kernel::planner::qgoal::GoalBiasDesign,
        }
        let v = Names {
            m: qrrt_kernel::planner::Metric::L1,
            g: qrrt_kernel::grid::generate::Generator::Authors,
            d: qrrt_kernel::planner::qgoal::GoalBiasDesign::Attempt,
        };
        let json = serde_json::to_string(&v).unwrap();
        assert_eq!(json, r#"{"m":"l1","g":"authors","d":"attempt"}"#);
        assert_eq!(serde_json::from_str::<Names>(&json).unwrap(), v);
        let bad = serde_json::from_str::<Names>(r#"{"m":"l3","g":"authors","d":"attempt"}"#).unwrap_err();
        assert!(bad.to_string().starts_with(r#"unknown metric "l3" (l2 or l1)"#), "{bad}");
        let bad = serde_json::from_str::<Names>(r#"{"m":"l1","g":"x","d":"attempt"}"#).unwrap_err();
        assert!(
            bad.to_string().starts_with(r#"unknown lattice model "x" (exact, bernoulli or authors)"#),
            "{bad}"
        );
    }
}
