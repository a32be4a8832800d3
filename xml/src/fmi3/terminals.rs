//! `terminalsAndIcons/terminalsAndIcons.xml` (FMI 3.0 section 2.4.9): terminals
//! group variables by meaning, so that a tool connects two FMUs' terminals as a
//! whole (a gait model's thigh motion to the knee's) instead of variable by
//! variable. A terminal is declared beside the model's variable table
//! ([`TerminalSpec`]) and names its variables; [`terminals_and_icons`] checks
//! that they are the table's and writes the file. Every member is a signal
//! (`variableKind="signal"`: a value passed as it is, not a flow), and terminals
//! match by the members' names (`matchingRule="bus"`: members of the same name
//! are connected, whatever else either side has).

use serde::Serialize;

use crate::spec_error::SpecError;
use crate::table::ModelSpec;
use crate::XmlError;

/// A terminal of a model: its name, what it carries, and its members as
/// (variable of the table, member name).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TerminalSpec {
    /// `name`: unique among the model's terminals.
    pub name: &'static str,
    /// `description`.
    pub description: &'static str,
    /// (the table's variable, its `memberName`), in order.
    pub members: &'static [(&'static str, &'static str)],
}

/// The root element `<fmiTerminalsAndIcons>`.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename = "fmiTerminalsAndIcons")]
struct TerminalsAndIcons {
    #[serde(rename = "@fmiVersion")]
    fmi_version: &'static str,
    #[serde(rename = "Terminals")]
    terminals: Terminals,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
struct Terminals {
    #[serde(rename = "Terminal")]
    terminals: Vec<Terminal>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
struct Terminal {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@matchingRule")]
    matching_rule: &'static str,
    #[serde(rename = "@description")]
    description: &'static str,
    #[serde(rename = "TerminalMemberVariable")]
    members: Vec<Member>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
struct Member {
    #[serde(rename = "@variableName")]
    variable_name: &'static str,
    #[serde(rename = "@memberName")]
    member_name: &'static str,
    #[serde(rename = "@variableKind")]
    variable_kind: &'static str,
}

/// The text of `terminalsAndIcons.xml` for `terminals` of `spec`, after checking
/// that every member is a variable of `spec`, named once in its terminal, and
/// that the terminals' names are unique.
pub fn terminals_and_icons(
    spec: &ModelSpec,
    terminals: &[TerminalSpec],
) -> Result<String, XmlError> {
    check(spec, terminals).map_err(XmlError::Spec)?;
    let root = TerminalsAndIcons {
        fmi_version: super::FMI3_VERSION,
        terminals: Terminals {
            terminals: terminals
                .iter()
                .map(|t| Terminal {
                    name: t.name,
                    matching_rule: "bus",
                    description: t.description,
                    members: t
                        .members
                        .iter()
                        .map(|&(variable_name, member_name)| Member {
                            variable_name,
                            member_name,
                            variable_kind: "signal",
                        })
                        .collect(),
                })
                .collect(),
        },
    };
    crate::codec::document_named("fmiTerminalsAndIcons", &root)
}

fn check(spec: &ModelSpec, terminals: &[TerminalSpec]) -> Result<(), SpecError> {
    let mut names = std::collections::HashSet::new();
    for t in terminals {
        if !names.insert(t.name) || t.members.is_empty() {
            return Err(SpecError::BadTerminal(t.name));
        }
        let mut members = std::collections::HashSet::new();
        for &(variable, member) in t.members {
            if spec.by_name(variable).is_none() || !members.insert(member) {
                return Err(SpecError::BadTerminal(t.name));
            }
        }
    }
    Ok(())
}
