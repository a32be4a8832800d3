//! Lookups over a `const` variable table, for the crate that declares it: a
//! variable's value reference by name at compile time (an unknown name fails
//! the build), the number of variables of each base type, and a row index
//! by Real value reference, so that an FMU's get and set find a variable
//! without searching the table.

use crate::{str_eq, BaseType, VariableKind, VariableSpec};

/// Defines, in a model's `variables` module, the lookups over its
/// `VARIABLES` table: `vr(name)` (compile-time: an unknown name fails the
/// build in a `const` item), `N_REAL`, `N_INTEGER`, `N_BOOLEAN` (the value
/// references of each base type are 0..N) and `real_variable(vr)` (a row
/// index built at compile time, so fmi2Get/SetReal do not search the table).
#[macro_export]
macro_rules! lookups {
    () => {
        /// The value reference of the variable called `name`.
        pub const fn vr(name: &str) -> u32 {
            $crate::lookup::vr_in(VARIABLES, name)
        }

        /// Number of Real variables.
        pub const N_REAL: usize = $crate::lookup::count(VARIABLES, $crate::BaseType::Real);
        /// Number of Integer and Enumeration variables.
        pub const N_INTEGER: usize = $crate::lookup::count(VARIABLES, $crate::BaseType::Integer);
        /// Number of Boolean variables.
        pub const N_BOOLEAN: usize = $crate::lookup::count(VARIABLES, $crate::BaseType::Boolean);
        /// Number of String variables.
        pub const N_STRING: usize = $crate::lookup::count(VARIABLES, $crate::BaseType::String);

        const REAL_ROWS: [usize; N_REAL] = $crate::lookup::real_rows(VARIABLES);

        /// The Real variable with value reference `vr`, if any.
        #[inline]
        pub fn real_variable(vr: u32) -> Option<&'static $crate::VariableSpec> {
            REAL_ROWS.get(vr as usize).map(|&row| &VARIABLES[row])
        }
    };
}

/// The value reference of the variable called `name` in `table`, for `const`
/// items: an unknown name fails the build.
pub const fn vr_in(table: &[VariableSpec], name: &str) -> u32 {
    let mut i = 0;
    while i < table.len() {
        if str_eq(table[i].name, name) {
            return table[i].value_reference;
        }
        i += 1;
    }
    panic!("no variable of that name in the table");
}

/// The number of variables of base type `base` in `table`.
pub const fn count(table: &[VariableSpec], base: BaseType) -> usize {
    let mut n = 0;
    let mut i = 0;
    while i < table.len() {
        if table[i].kind.base_type() as u8 == base as u8 {
            n += 1;
        }
        i += 1;
    }
    n
}

/// For each Real value reference, the index of its row in `table`, so that
/// fmi2Get/SetReal find a variable without searching.
pub const fn real_rows<const N: usize>(table: &[VariableSpec]) -> [usize; N] {
    let mut rows = [usize::MAX; N];
    let mut i = 0;
    while i < table.len() {
        if let VariableKind::Real { .. } = table[i].kind {
            rows[table[i].value_reference as usize] = i;
        }
        i += 1;
    }
    rows
}
