//! Text forms of attribute values that serde's defaults get wrong for XML.
//!
//! Both helpers represent their value as a string in every serde format, so
//! reading back what was written works the same in XML and elsewhere.

use serde::de::{self, Deserializer, Visitor};
use serde::Serializer;
use std::fmt;

/// Writes an `xs:double` that parses back to the same bits.
///
/// Rust's `Display` gives the shortest round-trip digits but never an
/// exponent, so very small or large magnitudes use `LowerExp` instead
/// (also shortest round-trip). Non-finite values use the XML Schema names.
pub(crate) fn format_f64(x: f64) -> String {
    if x.is_nan() {
        "NaN".to_owned()
    } else if x.is_infinite() {
        if x > 0.0 { "INF" } else { "-INF" }.to_owned()
    } else {
        let a = x.abs();
        if a == 0.0 || (1e-5..1e16).contains(&a) {
            format!("{x}")
        } else {
            format!("{x:e}")
        }
    }
}

/// Parses an `xs:double`, accepting surrounding whitespace (the schema
/// collapses it) and the schema's `INF`/`-INF`/`NaN` as well as Rust's forms.
pub(crate) fn parse_f64(text: &str) -> Result<f64, String> {
    let t = text.trim();
    match t {
        "INF" | "+INF" => Ok(f64::INFINITY),
        "-INF" => Ok(f64::NEG_INFINITY),
        "NaN" => Ok(f64::NAN),
        _ => t
            .parse::<f64>()
            .map_err(|e| format!("invalid floating-point value {t:?}: {e}")),
    }
}

/// Writes a list of `xs:unsignedInt` separated by single spaces; an empty
/// list is the empty string.
pub(crate) fn format_index_list(list: &[u32]) -> String {
    let mut out = String::new();
    for (i, v) in list.iter().enumerate() {
        if i > 0 {
            out.push(' ');
        }
        out.push_str(&v.to_string());
    }
    out
}

/// Parses a whitespace-separated list of `xs:unsignedInt`; the empty string
/// is the empty list.
pub(crate) fn parse_index_list(text: &str) -> Result<Vec<u32>, String> {
    text.split_whitespace()
        .map(|t| {
            t.parse::<u32>()
                .map_err(|e| format!("invalid index {t:?} in list: {e}"))
        })
        .collect()
}

/// Deserializes `Some(T)` from a string via `parse`, `None` from a null.
struct OptFromStr<T> {
    expecting: &'static str,
    parse: fn(&str) -> Result<T, String>,
}

impl<'de, T> Visitor<'de> for OptFromStr<T> {
    type Value = Option<T>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.expecting)
    }

    fn visit_none<E: de::Error>(self) -> Result<Self::Value, E> {
        Ok(None)
    }

    fn visit_unit<E: de::Error>(self) -> Result<Self::Value, E> {
        Ok(None)
    }

    fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
        d.deserialize_str(FromStr {
            expecting: self.expecting,
            parse: self.parse,
        })
        .map(Some)
    }
}

/// Deserializes `T` from a string via `parse`.
struct FromStr<T> {
    expecting: &'static str,
    parse: fn(&str) -> Result<T, String>,
}

impl<'de, T> Visitor<'de> for FromStr<T> {
    type Value = T;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.expecting)
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<Self::Value, E> {
        (self.parse)(v).map_err(E::custom)
    }
}

/// `Option<f64>` attribute in `xs:double` text form.
pub(crate) mod opt_f64 {
    use super::*;

    pub(crate) fn serialize<S: Serializer>(v: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
        match v {
            Some(x) => s.serialize_some(&format_f64(*x)),
            None => s.serialize_none(),
        }
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
        d.deserialize_option(OptFromStr {
            expecting: "a floating-point number as text",
            parse: parse_f64,
        })
    }
}

/// `Option<Vec<u32>>` attribute as a space-separated list, keeping
/// `Some(vec![])` distinct from `None` (`attr=""` versus no attribute).
pub(crate) mod opt_index_list {
    use super::*;

    pub(crate) fn serialize<S: Serializer>(v: &Option<Vec<u32>>, s: S) -> Result<S::Ok, S::Error> {
        match v {
            Some(list) => s.serialize_some(&format_index_list(list)),
            None => s.serialize_none(),
        }
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Vec<u32>>, D::Error> {
        d.deserialize_option(OptFromStr {
            expecting: "a space-separated list of indices",
            parse: parse_index_list,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_use_plain_form_in_the_usual_range() {
        assert_eq!(format_f64(0.0833), "0.0833");
        assert_eq!(format_f64(1000.0), "1000");
        assert_eq!(format_f64(0.0001), "0.0001");
        assert_eq!(format_f64(-2.5), "-2.5");
        assert_eq!(format_f64(0.0), "0");
        assert_eq!(format_f64(57.29577951308232), "57.29577951308232");
    }

    #[test]
    fn floats_use_exponent_form_at_extremes() {
        assert_eq!(format_f64(1e-7), "1e-7");
        assert_eq!(format_f64(1.5e20), "1.5e20");
        assert_eq!(format_f64(f64::INFINITY), "INF");
        assert_eq!(format_f64(f64::NEG_INFINITY), "-INF");
        assert_eq!(format_f64(f64::NAN), "NaN");
    }

    #[test]
    fn floats_round_trip_bit_for_bit() -> Result<(), String> {
        let samples = [
            0.1,
            1.0 / 3.0,
            -0.0,
            f64::MIN_POSITIVE,
            f64::MAX,
            f64::MIN,
            5e-324,
            9_999_999_999_999_998.0,
            1e-5,
            9.999_999_999_999_999e-6,
            std::f64::consts::PI,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        for x in samples {
            let back = parse_f64(&format_f64(x))?;
            assert_eq!(back.to_bits(), x.to_bits(), "{x:e}");
        }
        assert!(parse_f64(&format_f64(f64::NAN))?.is_nan());
        Ok(())
    }

    #[test]
    fn float_parsing_accepts_schema_forms() -> Result<(), String> {
        assert_eq!(parse_f64(" 1.5E-3 ")?, 1.5e-3);
        assert_eq!(parse_f64("+INF")?, f64::INFINITY);
        assert_eq!(parse_f64("-INF")?, f64::NEG_INFINITY);
        assert!(parse_f64("1,5").is_err());
        Ok(())
    }

    #[test]
    fn index_lists() -> Result<(), String> {
        assert_eq!(format_index_list(&[]), "");
        assert_eq!(format_index_list(&[1, 22, 3]), "1 22 3");
        assert_eq!(parse_index_list("")?, Vec::<u32>::new());
        assert_eq!(parse_index_list(" 1\t2\n 3 ")?, vec![1, 2, 3]);
        assert!(parse_index_list("1 -2").is_err());
        Ok(())
    }
}
