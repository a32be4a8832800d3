//! The two tables of FMI 2.0 section 2.2.7 that tie `causality`, `variability` and
//! `initial` together, as code. Validation and the default `initial` both read them from
//! here so that the two cannot disagree.

use crate::attributes::{Causality, Initial, Variability};

/// Which `initial` values the standard allows for one causality/variability
/// combination: the cases (A) to (E) of the second table of section 2.2.7.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum InitialChoice {
    /// (A): only `exact` (the default): constant output/local, fixed/tunable parameter.
    Exact,
    /// (B): `approx` or `calculated` (the default): fixed/tunable calculatedParameter and
    /// fixed/tunable local.
    ApproxOrCalculated,
    /// (C): `exact`, `approx` or `calculated` (the default): discrete/continuous output
    /// and local.
    Any,
    /// (D) inputs and (E) the independent variable: "initial" must not be given.
    Absent,
}

impl InitialChoice {
    /// The `initial` that applies when the attribute is absent.
    pub(crate) fn default_initial(self) -> Option<Initial> {
        match self {
            Self::Exact => Some(Initial::Exact),
            Self::ApproxOrCalculated | Self::Any => Some(Initial::Calculated),
            Self::Absent => None,
        }
    }

    /// Whether `initial` may be given explicitly.
    pub(crate) fn allows(self, initial: Initial) -> bool {
        match self {
            Self::Exact => initial == Initial::Exact,
            Self::ApproxOrCalculated => initial != Initial::Exact,
            Self::Any => true,
            Self::Absent => false,
        }
    }
}

/// The `initial` values allowed for `causality` with `variability`, or `None` if the
/// combination itself is not allowed (first table of section 2.2.7).
///
/// The excluded combinations and the standard's reasons:
/// - (a) constant parameter, calculatedParameter or input: "parameters and inputs are set
///   from the environment, whereas a constant has always a value";
/// - (b) discrete or continuous parameter or calculatedParameter: they "define variables
///   that do not depend on time";
/// - (c) "For an independent variable only variability = continuous makes sense";
/// - (d) fixed or tunable input: "has exactly the same properties as a fixed or tunable
///   parameter. For simplicity, only fixed and tunable parameters shall be defined";
/// - (e) fixed or tunable output: the same as a fixed or tunable calculatedParameter.
pub(crate) fn initial_choice(
    causality: Causality,
    variability: Variability,
) -> Option<InitialChoice> {
    use Causality as C;
    use Variability as V;
    match (causality, variability) {
        (C::Output | C::Local, V::Constant) | (C::Parameter, V::Fixed | V::Tunable) => {
            Some(InitialChoice::Exact)
        }
        (C::CalculatedParameter | C::Local, V::Fixed | V::Tunable) => {
            Some(InitialChoice::ApproxOrCalculated)
        }
        (C::Output | C::Local, V::Discrete | V::Continuous) => Some(InitialChoice::Any),
        (C::Input, V::Discrete | V::Continuous) | (C::Independent, V::Continuous) => {
            Some(InitialChoice::Absent)
        }
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const CAUSALITIES: [Causality; 6] = [
        Causality::Parameter,
        Causality::CalculatedParameter,
        Causality::Input,
        Causality::Output,
        Causality::Local,
        Causality::Independent,
    ];
    const VARIABILITIES: [Variability; 5] = [
        Variability::Constant,
        Variability::Fixed,
        Variability::Tunable,
        Variability::Discrete,
        Variability::Continuous,
    ];

    /// The first table of section 2.2.7 transcribed cell by cell (rows: variability,
    /// columns: parameter, calculatedParameter, input, output, local, independent), so
    /// that a wrong arm in `initial_choice` shows up as a differing cell.
    #[test]
    fn combination_table_matches_the_standard() {
        use InitialChoice::{Absent as D, Any as C, ApproxOrCalculated as B, Exact as A};
        let expected: [[Option<InitialChoice>; 6]; 5] = [
            [None, None, None, Some(A), Some(A), None],
            [Some(A), Some(B), None, None, Some(B), None],
            [Some(A), Some(B), None, None, Some(B), None],
            [None, None, Some(D), Some(C), Some(C), None],
            [None, None, Some(D), Some(C), Some(C), Some(D)],
        ];
        for (row, variability) in VARIABILITIES.into_iter().enumerate() {
            for (column, causality) in CAUSALITIES.into_iter().enumerate() {
                assert_eq!(
                    initial_choice(causality, variability),
                    expected[row][column],
                    "{} / {}",
                    variability.as_str(),
                    causality.as_str()
                );
            }
        }
    }

    #[test]
    fn initial_cases_allow_what_the_standard_lists() {
        use Initial::{Approx, Calculated, Exact};
        let allowed = |choice: InitialChoice| {
            [Exact, Approx, Calculated]
                .into_iter()
                .filter(|i| choice.allows(*i))
                .collect::<Vec<_>>()
        };
        assert_eq!(allowed(InitialChoice::Exact), [Exact]);
        assert_eq!(
            allowed(InitialChoice::ApproxOrCalculated),
            [Approx, Calculated]
        );
        assert_eq!(allowed(InitialChoice::Any), [Exact, Approx, Calculated]);
        assert_eq!(allowed(InitialChoice::Absent), []);
        assert_eq!(InitialChoice::Exact.default_initial(), Some(Exact));
        assert_eq!(
            InitialChoice::ApproxOrCalculated.default_initial(),
            Some(Calculated)
        );
        assert_eq!(InitialChoice::Any.default_initial(), Some(Calculated));
        assert_eq!(InitialChoice::Absent.default_initial(), None);
    }
}
