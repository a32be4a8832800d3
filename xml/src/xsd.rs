//! Lexical form of `xs:double`, the XML Schema type of every real-valued FMI 2.0
//! attribute.
//!
//! quick-xml writes an `f64` with Rust's `Display`, which is shortest-round-trip but has
//! two problems for XML: it never uses an exponent (1e-300 becomes a 302-character
//! string) and it spells infinities `inf`, which `xs:double` does not accept (it wants
//! `INF`, `-INF` and `NaN`). [`format_double`] keeps the exact round trip and fixes both.
//! Reading needs nothing special: Rust's `f64::from_str` accepts every form written here
//! as well as the other `xs:double` spellings such as `1E3` or `.5`.

use serde::Serializer;

/// `value` in a form that `xs:double` accepts and that parses back to the same bits.
///
/// Plain decimal notation for magnitudes in [1e-5, 1e16) and zero, scientific notation
/// (`1.5e-9`) otherwise; both are shortest-round-trip.
pub fn format_double(value: f64) -> String {
    if value.is_nan() {
        "NaN".to_owned()
    } else if value.is_infinite() {
        if value > 0.0 { "INF" } else { "-INF" }.to_owned()
    } else {
        let magnitude = value.abs();
        if magnitude == 0.0 || (1e-5..1e16).contains(&magnitude) {
            format!("{value}")
        } else {
            format!("{value:e}")
        }
    }
}

/// `serialize_with` helper for `Option<f64>` attributes (used together with
/// `skip_serializing_if = "Option::is_none"`, so `None` is never written).
pub(crate) fn opt_double<S: Serializer>(
    value: &Option<f64>,
    serializer: S,
) -> Result<S::Ok, S::Error> {
    match value {
        Some(v) => serializer.serialize_str(&format_double(*v)),
        None => serializer.serialize_none(),
    }
}

#[cfg(test)]
mod tests {
    use super::format_double;

    #[test]
    fn small_and_large_values_use_an_exponent() {
        assert_eq!(format_double(1e-9), "1e-9");
        assert_eq!(format_double(-2.5e-7), "-2.5e-7");
        assert_eq!(format_double(6.02214076e23), "6.02214076e23");
        assert_eq!(format_double(1e300), "1e300");
    }

    #[test]
    fn ordinary_values_are_plain_decimals() {
        assert_eq!(format_double(0.0), "0");
        assert_eq!(format_double(-9.81), "-9.81");
        assert_eq!(format_double(0.001), "0.001");
        assert_eq!(format_double(57.29577951308232), "57.29577951308232");
        assert_eq!(format_double(1e15), "1000000000000000");
    }

    #[test]
    fn non_finite_values_use_the_xsd_spelling() {
        assert_eq!(format_double(f64::INFINITY), "INF");
        assert_eq!(format_double(f64::NEG_INFINITY), "-INF");
        assert_eq!(format_double(f64::NAN), "NaN");
    }

    #[test]
    fn every_form_parses_back_to_the_same_bits() {
        let values = [
            0.1,
            1.0 / 3.0,
            -0.0,
            1e-9,
            f64::MIN_POSITIVE,
            f64::MAX,
            5e-324,
            1e16,
            9_999_999_999_999_998.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        for value in values {
            let text = format_double(value);
            let back: f64 = text.parse().expect("parses");
            assert_eq!(back.to_bits(), value.to_bits(), "{value} → {text}");
        }
        assert!(format_double(f64::NAN)
            .parse::<f64>()
            .expect("parses")
            .is_nan());
    }
}
