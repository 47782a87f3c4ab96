//! The calibrated case as TOML: the source case text with every fitted
//! value written in place and labelled `[calibrated]` with the data it
//! came from (the source's other comments, e.g. duke.toml's `[paper]` /
//! `[assumed]` labels, are kept; the replaced label follows as "was …").
//! A key the text does not hold on a line of its own (an inline table, a
//! default) falls back to the whole case serialised, with the labels in a
//! header. The result always parses back to the calibrated case.

use crate::case::Case;
use crate::error::{Error, Result};
use crate::report::calibration::CalibrationReport;

/// The calibrated case of `report` as TOML, from the source case text
/// `source` (duke.toml or the user's file); `data_label` names the measured
/// data (file and source) in the labels.
pub fn calibrated_toml(
    source: &str,
    calibrated: &Case,
    report: &CalibrationReport,
    data_label: &str,
) -> Result<String> {
    let label = |path: &str| {
        let p = report.parameters.iter().find(|p| p.path == path);
        let se = p
            .and_then(|p| p.standard_error)
            .map(|s| format!(" ± {s:.3e}"))
            .unwrap_or_default();
        format!(
            "[calibrated]{se} fitted by fw calibrate to {data_label} (configurations: {})",
            report.configurations.join(", ")
        )
    };
    let header = format!(
        "# Calibrated case: the values marked [calibrated] were fitted by `fw calibrate` to\n\
         # {data_label}; RMS log-frequency residual {:.4}, rank {}/{}.\n",
        report.rms_log_residual,
        report.rank,
        report.parameters.len()
    );
    if let Some(text) = edit_in_place(source, calibrated, report, &label) {
        let out = format!("{header}{text}");
        if Case::from_toml_str(&out).as_ref() == Ok(calibrated) {
            return Ok(out);
        }
    }
    let mut out = header;
    for p in &report.parameters {
        out.push_str(&format!("# {} = {}  {}\n", p.path, p.value, label(&p.path)));
    }
    out.push_str(&calibrated.to_toml());
    match Case::from_toml_str(&out) {
        Ok(c) if &c == calibrated => Ok(out),
        _ => Err(Error::Numerical {
            what: "the calibrated case does not serialise back to itself".into(),
        }),
    }
}

/// The table path and key of a parameter (`B.span` → `components[1]`, `span`).
fn split_key(case: &Case, path: &str) -> (String, String) {
    let mut segs: Vec<String> = path.split('.').map(str::to_string).collect();
    if let Some(i) = case.component_index(&segs[0]) {
        segs[0] = format!("components[{i}]");
    }
    let key = segs.pop().unwrap_or_default();
    (segs.join("."), key)
}

/// The table each line of `text` belongs to (`""`, `materials.aluminium`,
/// `components[2]`, …).
fn sections(text: &str) -> Vec<String> {
    let mut current = String::new();
    let mut count = 0usize;
    text.lines()
        .map(|line| {
            let t = line.trim();
            if let Some(name) = t.strip_prefix("[[").and_then(|s| s.split("]]").next()) {
                if name.trim() == "components" {
                    current = format!("components[{count}]");
                    count += 1;
                } else {
                    current = name.trim().to_string();
                }
            } else if let Some(name) = t.strip_prefix('[').and_then(|s| s.split(']').next()) {
                current = name.trim().to_string();
            }
            current.clone()
        })
        .collect()
}

fn edit_in_place(
    source: &str,
    calibrated: &Case,
    report: &CalibrationReport,
    label: &dyn Fn(&str) -> String,
) -> Option<String> {
    let owners = sections(source);
    let mut lines: Vec<String> = source.lines().map(str::to_string).collect();
    for p in &report.parameters {
        let (table, key) = split_key(calibrated, &p.path);
        let at = lines.iter().zip(&owners).position(|(l, s)| {
            let t = l.trim_start();
            s == &table
                && t.strip_prefix(key.as_str())
                    .is_some_and(|rest| rest.trim_start().starts_with('='))
        })?;
        let line = &lines[at];
        let indent = &line[..line.len() - line.trim_start().len()];
        let (before, comment) = match line.split_once('#') {
            Some((b, c)) => (b, format!("; was {} #{}", value_text(b), c.trim_end())),
            None => (line.as_str(), format!("; was {}", value_text(line))),
        };
        let _ = before;
        let value = toml::Value::Float(p.value).to_string();
        lines[at] = format!("{indent}{key} = {value}  # {}{comment}", label(&p.path));
    }
    let mut out = lines.join("\n");
    out.push('\n');
    Some(out)
}

/// The value text of a `key = value` line (without its comment).
fn value_text(line: &str) -> String {
    line.split_once('=')
        .map(|(_, v)| v.trim().to_string())
        .unwrap_or_default()
}
