//! Markdown of the study's evidence sections: agreement of seeds,
//! identifiability, the error budget, threshold sensitivity and the
//! conclusions. Pure rendering of `analysis` and `verdict` results; degrees
//! appear here for display only.

use std::fmt::Write as _;

use crate::evidence::analysis::Optimum;
use crate::evidence::identifiability::RMS_MARGIN_DEG;
use crate::evidence::thresholds::Variation;
use crate::evidence::verdict::Verdict;
use crate::fitting::agreement::TOLERANCE;
use crate::fitting::record::BoundsSet;
use crate::simulation::case::DamperKind;

/// "MR, Table 1 bounds" and the like.
pub fn title(o: &Optimum) -> String {
    let set = match o.set {
        BoundsSet::Table1 => "Table 1 bounds",
        BoundsSet::Widened => "bounds that do not bind",
    };
    format!("{}, {set}", o.fit().options.kind.label())
}

fn values(kind: DamperKind, v: [f64; 3]) -> String {
    kind.parameter_names()
        .iter()
        .zip(v)
        .map(|(n, x)| format!("{n} = {}", sig(x)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Four significant digits (fixed notation for ordinary magnitudes).
pub fn sig(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    let magnitude = x.abs().log10().floor() as i32;
    if !(-3..=5).contains(&magnitude) {
        return format!("{x:.3e}");
    }
    let digits = (3 - magnitude).max(0) as usize;
    format!("{x:.digits$}")
}

/// Every run of every optimum's agreement check, then one line per optimum.
pub fn agreement(optima: &[&Optimum]) -> String {
    let mut s = String::from("| Fit | Seed | Population | R (rad^2 s) | RMS (deg) | Parameters | On a bound |\n|---|---|---|---|---|---|---|\n");
    for o in optima {
        let kind = o.fit().options.kind;
        for (i, f) in o.agreement.runs.iter().enumerate() {
            let best = if i == o.agreement.best { " (best)" } else { "" };
            let _ = writeln!(
                s,
                "| {} | {} | {} | {:.5e}{best} | {:.4} | {} | {} |",
                title(o),
                f.options.de.seed,
                f.options.de.population,
                f.best.metrics.objective,
                f.best.metrics.rms_error.to_degrees(),
                values(kind, f.best.case.damper.values()),
                if f.on_bounds.is_empty() {
                    "-".to_string()
                } else {
                    f.on_bounds.join(", ")
                }
            );
        }
    }
    s.push('\n');
    for o in optima {
        let a = &o.agreement;
        let kind = o.fit().options.kind;
        let ranges = kind
            .parameter_names()
            .iter()
            .zip(a.parameter_ranges)
            .map(|(n, (lo, hi))| format!("{n} {} to {}", sig(lo), sig(hi)))
            .collect::<Vec<_>>()
            .join(", ");
        let verdict = if a.agrees {
            format!("agree within {:.0} %", TOLERANCE * 100.0)
        } else {
            format!(
                "**disagree** by more than {:.0} %: this optimum may not be the global one",
                TOLERANCE * 100.0
            )
        };
        let _ = writeln!(
            s,
            "- **{}**: the {} runs {verdict} (R spread {:.3} %); parameters across them: {ranges}. The polish from the best run gains {:.3e} rad^2 s ({:.4} % of R): optimum {}, RMS {:.4} deg.",
            title(o),
            a.runs.len(),
            a.spread * 100.0,
            a.polish_gain,
            100.0 * a.polish_gain / (a.optimum.best.metrics.objective + a.polish_gain),
            values(kind, a.optimum.best.case.damper.values()),
            a.optimum.best.metrics.rms_error.to_degrees()
        );
    }
    s
}

/// Profiles, ranges and correlation of one optimum, with its figures.
pub fn identifiability(o: &Optimum, figure_dir: &str) -> String {
    let id = &o.identifiability;
    let kind = o.fit().options.kind;
    let names = kind.parameter_names();
    let units = kind.parameter_units();
    let mut s = format!("#### {}\n\n| Parameter | Optimum | Range with RMS within +{RMS_MARGIN_DEG} deg | Bounds searched | Determined by the data? |\n|---|---|---|---|---|\n", title(o));
    let optimum = o.fit().best.case.damper.values();
    let mut loose = Vec::new();
    for p in &id.profiles {
        let i = p.index;
        let (lo, hi) = o.fit().options.bounds[i];
        let side = match p.open {
            (true, true) => "no: the whole searched range fits as well",
            (true, false) => "only from above: down to the lower bound fits as well",
            (false, true) => "only from below: up to the upper bound fits as well",
            (false, false) => "yes",
        };
        if p.open.0 || p.open.1 {
            loose.push(names[i]);
        }
        let _ = writeln!(
            s,
            "| {} ({}) | {} | {} to {} | {} to {} | {side} |",
            names[i],
            units[i],
            sig(optimum[i]),
            sig(p.range.0),
            sig(p.range.1),
            sig(lo),
            sig(hi)
        );
    }
    let (a, b) = id.map.pair;
    match &id.correlation {
        Some(c) => {
            let _ = write!(
                s,
                "\nCorrelations from the Hessian of R: {} / {} {:.3}, {} / {} {:.3}, {} / {} {:.3}; the map is over the most correlated pair, {} and {}. ",
                names[0], names[1], c[0][1], names[0], names[2], c[0][2], names[1], names[2], c[1][2], names[a], names[b]
            );
        }
        None => {
            let _ = write!(
                s,
                "\nThe Hessian of R is not positive definite here (a parameter at a bound or a flat direction), so no correlation follows from it; the map is over {} and {}. ",
                names[a], names[b]
            );
        }
    }
    if loose.is_empty() {
        let _ = writeln!(
            s,
            "Every parameter is determined by the data within the bounds.\n"
        );
    } else {
        let _ = writeln!(s, "The data do not determine {} on the side(s) shown: any value there follows normal gait within {RMS_MARGIN_DEG} deg of the optimum, so a design may choose it on other grounds (cost, robustness, a damper that can actually produce it).\n", loose.join(" and "));
    }
    let key = o.key();
    let _ = writeln!(
        s,
        "![{} profiles]({figure_dir}/profile_{key}.png)\n![{} RMS map]({figure_dir}/map_{key}.png)\n",
        title(o),
        title(o)
    );
    s
}

/// The error budget of the optima: per optimum the RMS change at the fitted
/// parameters, after re-fitting, and the largest knee-angle change.
pub fn budget(optima: &[&Optimum]) -> String {
    let mut s = String::from("| Choice -> alternative |");
    let mut rule = String::from("|---|");
    for o in optima {
        let _ = write!(
            s,
            " {}: RMS change, fixed / re-fitted (deg) | max knee change (deg) |",
            title(o)
        );
        rule.push_str("---|---|");
    }
    s.push('\n');
    s.push_str(&rule);
    s.push('\n');
    let _ = write!(s, "| (the study's RMS error) |");
    for o in optima {
        let _ = write!(s, " {:.4} | - |", o.budget.rms_deg);
    }
    s.push('\n');
    let rows = optima.first().map_or(0, |o| o.budget.effects.len());
    for r in 0..rows {
        let _ = write!(s, "| {} |", optima[0].budget.effects[r].label);
        for o in optima {
            let e = &o.budget.effects[r];
            let _ = write!(
                s,
                " {:+.2e} / {:+.2e} | {:.2e} |",
                e.rms_change_deg, e.refit_change_deg, e.knee_change_deg
            );
        }
        s.push('\n');
    }
    s
}

/// Acceptable counts under each threshold setting, one column per grid.
pub fn thresholds(variations: &[Variation], labels: &[String], total: usize) -> String {
    let mut s = String::from("| Thresholds |");
    let mut rule = String::from("|---|");
    for l in labels {
        let _ = write!(s, " {l} |");
        rule.push_str("---|");
    }
    s.push('\n');
    s.push_str(&rule);
    s.push('\n');
    for v in variations {
        let _ = write!(s, "| {} |", v.label);
        for c in &v.counts {
            let _ = write!(s, " {c} of {total} |");
        }
        s.push('\n');
    }
    s
}

fn robust_words(v: &Verdict) -> String {
    let (mr, hy, ties) = v.settings;
    let n = mr + hy + ties;
    let lead = match v.more_robust {
        Some(k) => format!(
            "the {} damper is the more robust under the default thresholds ({} vs {} of {} grid points acceptable, MR vs hydraulic)",
            k.label(),
            v.acceptable.0,
            v.acceptable.1,
            v.grid_points
        ),
        None => format!(
            "both dampers have {} of {} grid points acceptable under the default thresholds",
            v.acceptable.0, v.grid_points
        ),
    };
    let spread = if mr == n {
        "MR has more acceptable points under every one of the threshold settings tried".to_string()
    } else if hy == n {
        "the hydraulic damper has more under every one of the threshold settings tried".to_string()
    } else {
        format!("across the {n} threshold settings tried MR leads in {mr}, the hydraulic damper in {hy}, with {ties} ties, so this verdict depends on the thresholds")
    };
    format!("{lead}; {spread}")
}

fn accuracy_words(v: &Verdict) -> String {
    let k = v.tracks_better;
    let firm = if v.accuracy_is_firm() {
        format!("a gap larger than twice the largest change any modelling or numerical choice of the error budget makes ({:.3} deg)", v.budget_deg)
    } else {
        format!("a gap **within** twice the largest change of the error budget ({:.3} deg), so the ranking is not secure", v.budget_deg)
    };
    let seeds = if v.seeds_agree {
        String::new()
    } else {
        " (one of these fits' seeds disagree: see section 2)".to_string()
    };
    format!(
        "the {} damper follows normal gait more closely: RMS knee-angle error MR {:.3} deg, hydraulic {:.3} deg{seeds}, {firm}",
        k.label(),
        v.rms_deg.0,
        v.rms_deg.1
    )
}

/// The conclusions: both comparisons, against the paper.
pub fn conclusions(table_1: &Verdict, widened: &Verdict) -> String {
    let mut s = String::from("## Conclusions\n\n");
    let _ = writeln!(
        s,
        "- **Under the paper's Table 1 bounds**: {}. Also, {}.",
        accuracy_words(table_1),
        robust_words(table_1)
    );
    let _ = writeln!(
        s,
        "- **With bounds that do not bind** (widened until no parameter sits on a bound that is not a physical limit): {}. Also, {}.",
        accuracy_words(widened),
        robust_words(widened)
    );
    let paper = "The paper concludes that the MR damper tracks normal gait better (its \"mean square error\" 3.790 vs 3.941 deg) and is the more robust (acceptable from 70 % amplitude and 85 % frequency, the hydraulic from 80 % and 85 %).";
    let flip = table_1.tracks_better != widened.tracks_better;
    let agree_accuracy = widened.tracks_better == DamperKind::Mr;
    let agree_robust = widened.more_robust == Some(DamperKind::Mr);
    let mut words = String::new();
    if flip {
        let _ = write!(words, "The accuracy ranking reverses once the bounds stop binding: Table 1's ranges, not the dampers, decide it there. ");
    }
    let _ = write!(
        words,
        "On accuracy with bounds that do not bind, we {} the paper{}. ",
        if agree_accuracy {
            "agree with"
        } else {
            "disagree with"
        },
        if agree_accuracy {
            ""
        } else {
            ": a hydraulic damper allowed realistic damping follows normal gait more closely than the MR damper in this model"
        }
    );
    let _ = write!(
        words,
        "On robustness with bounds that do not bind, we {} the paper.",
        if agree_robust {
            "agree with"
        } else {
            "disagree with"
        }
    );
    let _ = writeln!(s, "\n{paper} {words}\n");
    s
}
