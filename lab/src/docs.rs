//! The docs' generated parts: text written from data (the registry of methods and the
//! committed results files), never typed in. A generated part sits between two markers,
//!
//! ```text
//! <!-- generated: NAME -->...<!-- end generated: NAME -->
//! ```
//!
//! inline or over whole lines; `make docs` (the `docs` binary) rewrites what lies between
//! them, and `lab/tests/docs.rs` checks that the committed files are what it writes. The
//! output depends on the files alone, never on a measurement made on the machine that runs it.

use std::path::{Path, PathBuf};

use serde::Deserialize;
use video_reflection::Method;

/// A generated part could not be written.
#[derive(Debug, thiserror::Error)]
pub enum DocsError {
    #[error("{}: {error}", path.display())]
    Read {
        path: PathBuf,
        #[source]
        error: std::io::Error,
    },
    /// `docs/mutants.json` and the like: not of the shape expected.
    #[error("{}: {error}", path.display())]
    Results { path: PathBuf, error: String },
    /// A file lacks a part's markers, or they are out of order.
    #[error("{}: no `<!-- generated: {part} -->` ... `<!-- end generated: {part} -->` pair", path.display())]
    Markers { path: PathBuf, part: &'static str },
}

/// One generated part: the file it is in (from the repository's root), its name in the
/// markers, and what writes it.
struct Part {
    file: &'static str,
    name: &'static str,
    write: fn(&Path) -> Result<String, DocsError>,
}

const PARTS: &[Part] = &[
    Part {
        file: "README.md",
        name: "method-count",
        write: |_| Ok(number_in_words(Method::all().count(), true)),
    },
    Part {
        file: "README.md",
        name: "panel-methods",
        write: |_| Ok(panel_methods()),
    },
    Part {
        file: "docs/tests.md",
        name: "mutants",
        write: mutants_table,
    },
];

/// Every file with generated parts, as `make docs` would write it: `(path, text)`.
pub fn regenerate(root: &Path) -> Result<Vec<(PathBuf, String)>, DocsError> {
    let mut files: Vec<(PathBuf, String)> = Vec::new();
    for part in PARTS {
        let path = root.join(part.file);
        if !files.iter().any(|(p, _)| *p == path) {
            let text = std::fs::read_to_string(&path).map_err(|error| DocsError::Read {
                path: path.clone(),
                error,
            })?;
            files.push((path.clone(), text));
        }
        let generated = (part.write)(root)?;
        let (_, text) = files.iter_mut().find(|(p, _)| *p == path).unwrap();
        *text = replace_part(text, part.name, &generated).ok_or(DocsError::Markers {
            path,
            part: part.name,
        })?;
    }
    Ok(files)
}

/// `text` with the part `name` replaced by `generated`; `None` without its markers.
fn replace_part(text: &str, name: &str, generated: &str) -> Option<String> {
    let (start, end) = (
        format!("<!-- generated: {name} -->"),
        format!("<!-- end generated: {name} -->"),
    );
    let from = text.find(&start)? + start.len();
    let to = from + text[from..].find(&end)?;
    // Over whole lines when the marker ends its line, inline otherwise.
    let block = text[from..].starts_with('\n');
    let body = if block {
        format!("\n{generated}\n")
    } else {
        generated.to_string()
    };
    Some(format!("{}{body}{}", &text[..from], &text[to..]))
}

fn number_in_words(n: usize, capital: bool) -> String {
    const WORDS: [&str; 21] = [
        "zero",
        "one",
        "two",
        "three",
        "four",
        "five",
        "six",
        "seven",
        "eight",
        "nine",
        "ten",
        "eleven",
        "twelve",
        "thirteen",
        "fourteen",
        "fifteen",
        "sixteen",
        "seventeen",
        "eighteen",
        "nineteen",
        "twenty",
    ];
    let word = WORDS
        .get(n)
        .map_or_else(|| n.to_string(), |w| w.to_string());
    if capital {
        let mut chars = word.chars();
        chars.next().map_or(word.clone(), |c| {
            c.to_uppercase().collect::<String>() + chars.as_str()
        })
    } else {
        word
    }
}

/// The panel's radios, in order: each method on its own, each family once.
fn panel_methods() -> String {
    let mut radios: Vec<String> = Vec::new();
    for method in Method::all() {
        match method.variant() {
            None => radios.push(method.name().to_string()),
            Some(variant) => {
                let radio = format!(
                    "one for {} with a list of its {} variants",
                    variant.family_label.to_lowercase(),
                    Method::all()
                        .filter(|m| m.variant().is_some_and(|v| v.family == variant.family))
                        .count()
                );
                if !radios.contains(&radio) {
                    radios.push(radio);
                }
            }
        }
    }
    let last = radios.pop().unwrap_or_default();
    format!("{}, and {last}", radios.join(", "))
}

#[derive(Deserialize)]
struct MutantsReport {
    command: String,
    commit: String,
    mutants: Vec<MutantResult>,
}

#[derive(Deserialize)]
struct MutantResult {
    name: String,
    what: String,
    file: String,
    outcome: String,
    caught_by: Vec<String>,
}

/// The table of `docs/mutants.json`: each mutant, and the tests that caught it.
fn mutants_table(root: &Path) -> Result<String, DocsError> {
    let path = root.join("docs/mutants.json");
    let text = std::fs::read_to_string(&path).map_err(|error| DocsError::Read {
        path: path.clone(),
        error,
    })?;
    let report: MutantsReport = serde_json::from_str(&text).map_err(|e| DocsError::Results {
        path: path.clone(),
        error: e.to_string(),
    })?;
    let caught = report
        .mutants
        .iter()
        .filter(|m| m.outcome == "caught")
        .count();
    let mut out = format!(
        "`{}` at commit {}: {caught} of {} mutants caught.\n\n| mutant | the fault | in | outcome | caught by |\n|---|---|---|---|---|\n",
        report.command,
        report.commit,
        report.mutants.len()
    );
    for m in &report.mutants {
        let by = if m.caught_by.is_empty() {
            "nothing".to_string()
        } else {
            m.caught_by
                .iter()
                .map(|t| format!("`{t}`"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        out += &format!(
            "| `{}` | {} | `{}` | {} | {by} |\n",
            m.name, m.what, m.file, m.outcome
        );
    }
    Ok(out.trim_end().to_string())
}
