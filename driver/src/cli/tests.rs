//! Parsing of the flags' value syntaxes.

use super::*;

#[test]
fn parses_and_refuses() {
    assert_eq!(parse_window("0:0.344").unwrap().end, 0.344);
    assert!(parse_window("0.3:0.1").is_err());
    let b = parse_bounds(DamperKind::Mr, Some("c_o=10:20,K=1:2")).unwrap();
    assert_eq!(b[0], (10.0, 20.0));
    assert_eq!(b[1], (0.0, 200.0));
    assert!(parse_bounds(DamperKind::Mr, Some("c_o=20:10"))
        .unwrap_err()
        .to_string()
        .contains("low bound"));
    assert!(parse_bounds(DamperKind::Mr, Some("x=1:2")).is_err());
    let p = parse_overrides(DamperKind::Hydraulic, "K=900")
        .unwrap()
        .over(DamperKind::Hydraulic.table_2());
    assert_eq!(p.values()[0], 900.0);
    assert!(parse_overrides(DamperKind::Mr, "c_o=NaN").is_err());
    assert_eq!(
        parse_range("--amplitudes", "0.5:1.2:0.05").unwrap(),
        (0.5, 1.2, 0.05)
    );
    assert_eq!(parse_events("1:28, 70:97").unwrap(), [(1, 28), (70, 97)]);
    assert!(parse_events("70-97").is_err());
    let flags = |swing: &str| GaitFlags {
        swing: Some(swing.into()),
        ..GaitFlags::default()
    };
    assert_eq!(flags("all").swing().unwrap(), SwingChoice::All);
    assert_eq!(flags("2").swing().unwrap(), SwingChoice::One(2));
    assert!(flags("0").swing().is_err());
    let bad_units = GaitFlags {
        units: Some("inch".into()),
        ..GaitFlags::default()
    };
    assert!(bad_units
        .options()
        .unwrap_err()
        .to_string()
        .contains("mm, cm or m"));
}
