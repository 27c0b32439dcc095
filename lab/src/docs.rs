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

use crate::bench::Cell;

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
        write: |_| Ok(capitalised_number(Method::all().count())),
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
    Part {
        file: "README.md",
        name: "showroom",
        write: |root| Ok(showroom_table(&read_json(&root.join(SHOWROOM))?)),
    },
    Part {
        file: "README.md",
        name: "sweep-vertices",
        write: |root| Ok(sweep_table(&read_json(&root.join(SWEEP_VERTICES))?)),
    },
    Part {
        file: "README.md",
        name: "sweep-screens",
        write: |root| Ok(sweep_table(&read_json(&root.join(SWEEP_SCREENS))?)),
    },
    Part {
        file: "README.md",
        name: "sweep-mirrors",
        write: |root| Ok(sweep_table(&read_json(&root.join(SWEEP_MIRRORS))?)),
    },
    Part {
        file: "README.md",
        name: "sweep-crowded-mirrors",
        write: |root| Ok(sweep_table(&read_json(&root.join(SWEEP_CROWDED_MIRRORS))?)),
    },
    Part {
        file: "README.md",
        name: "glossy-cost",
        write: |root| glossy_cost_table(&glossy_results(root, QUICK_GLOSSY)?),
    },
    Part {
        file: "README.md",
        name: "glossy-geometric-flip",
        write: |root| {
            Ok(flip_range(
                &glossy_results(root, QUICK_GLOSSY)?,
                "geometric",
                |s| s.flip_reflection_bare_screen_only,
            ))
        },
    },
    Part {
        file: "README.md",
        name: "glossy-area-light-flips",
        write: |root| {
            let summary = glossy_results(root, QUICK_GLOSSY)?.summary;
            Ok(summary
                .geometric_flip_max_by_roughness
                .iter()
                .map(|(r, flip)| format!("{flip:.3} at {r:.2}"))
                .collect::<Vec<_>>()
                .join(", "))
        },
    },
    Part {
        file: "README.md",
        name: "glossy-sampled-flip",
        write: |root| {
            Ok(flip_range(
                &glossy_results(root, QUICK_GLOSSY)?,
                "geometric, sampled lobe",
                |s| s.flip_reflection_bare_screen_only,
            ))
        },
    },
    Part {
        file: "README.md",
        name: "glossy-texture-flip-bare",
        write: |root| {
            Ok(flip_range(
                &glossy_results(root, QUICK_GLOSSY)?,
                "texture@1",
                |s| s.flip_reflection_bare,
            ))
        },
    },
    Part {
        file: "README.md",
        name: "glossy-texture-flip-full",
        write: |root| {
            Ok(flip_range(
                &glossy_results(root, QUICK_GLOSSY)?,
                "texture@1",
                |s| s.flip_reflection,
            ))
        },
    },
    Part {
        file: "README.md",
        name: "glossy-footprint-flip-full",
        write: |root| {
            Ok(flip_range(
                &glossy_results(root, QUICK_GLOSSY)?,
                "texture@1-footprint",
                |s| s.flip_reflection,
            ))
        },
    },
    Part {
        file: "README.md",
        name: "glossy-target",
        write: |root| {
            let summary = glossy_results(root, QUICK_GLOSSY)?.summary;
            let [low, high] = summary.geometric_over_mirror_max_ci95;
            Ok(format!(
                "worst cell {}, interval {}-{}",
                three_figures(summary.geometric_over_mirror_max),
                three_figures(low),
                three_figures(high)
            ))
        },
    },
    Part {
        file: "README.md",
        name: "glossy-coarse-saving",
        write: |root| {
            Ok(format!(
                "in `make bench-glossy`'s run ({QUICK_GLOSSY}) {}; in `make bench`'s ({FULL_GLOSSY}) {}",
                coarse_saving(&glossy_results(root, QUICK_GLOSSY)?),
                coarse_saving(&glossy_results(root, FULL_GLOSSY)?)
            ))
        },
    },
    Part {
        file: "README.md",
        name: "three-table",
        write: |root| Ok(three_table(&three_report(root)?)),
    },
    Part {
        file: "README.md",
        name: "three-lighting",
        write: |root| Ok(three_lighting(&three_report(root)?)),
    },
    Part {
        file: "README.md",
        name: "three-spread",
        write: |root| {
            let report = three_report(root)?;
            let (low, high) = extent(
                report
                    .in_order()
                    .flat_map(|(_, b)| &b.cells)
                    .flat_map(|c| c.variants.values().map(|v| v.round_spread)),
            );
            Ok(format!("{:.0}% to {:.0}%", 100.0 * low, 100.0 * high))
        },
    },
    Part {
        file: "README.md",
        name: "three-pictures",
        write: |root| Ok(three_pictures(&three_report(root)?)),
    },
    Part {
        file: "README.md",
        name: "wasm-size",
        write: |root| {
            let size = wasm_sizes(root)?;
            Ok(format!(
                "the WebGPU-only renderer is {} B, {} B gzipped; the one with WebGL2, loaded only where WebGPU is missing, {} B, {} B gzipped; the npm package that holds both (`make package`) is {} B",
                thousands(size.component_webgpu_only.wasm_opt_bytes),
                thousands(size.component_webgpu_only.wasm_opt_gzip_bytes),
                thousands(size.component.wasm_opt_bytes),
                thousands(size.component.wasm_opt_gzip_bytes),
                thousands(size.package.tarball_bytes),
            ))
        },
    },
    Part {
        file: "README.md",
        name: "package-size",
        write: |root| {
            let package = wasm_sizes(root)?.package;
            Ok(format!(
                "{} B ({} B unpacked, {} files",
                thousands(package.tarball_bytes),
                thousands(package.unpacked_bytes),
                package.files
            ))
        },
    },
    Part {
        file: "README.md",
        name: "test-times",
        write: |root| test_times(&read(&root.join("docs/bench/test-times.txt"))?),
    },
    Part {
        file: "docs/tests.md",
        name: "soak",
        write: |root| Ok(soak_table(&read_json(&root.join("docs/bench/soak.json"))?)),
    },
    Part {
        file: "docs/results.md",
        name: "wasm-size-table",
        write: |root| Ok(wasm_size_table(&wasm_sizes(root)?)),
    },
];

/// What a page downloads (`make wasm-size`'s file).
#[derive(Deserialize)]
struct WasmSizes {
    component: WasmSize,
    component_webgpu_only: WasmSize,
    lab: WasmSize,
    package: PackageSize,
}

#[derive(Deserialize)]
struct WasmSize {
    /// wasm-bindgen's output, before wasm-opt (not recorded for the lab).
    wasm_bytes: Option<u64>,
    wasm_opt_bytes: u64,
    wasm_opt_gzip_bytes: u64,
}

#[derive(Deserialize)]
struct PackageSize {
    tarball_bytes: u64,
    unpacked_bytes: u64,
    files: u64,
}

fn wasm_sizes(root: &Path) -> Result<WasmSizes, DocsError> {
    read_json(&root.join("docs/bench/wasm-size.json"))
}

/// docs/results.md's table of the modules' sizes, and the package's line after it.
fn wasm_size_table(size: &WasmSizes) -> String {
    let row = |label: &str, m: &WasmSize| {
        format!(
            "| {label} | {} | {} B | {} B |",
            m.wasm_bytes
                .map_or(String::new(), |b| format!("{} B", thousands(b))),
            thousands(m.wasm_opt_bytes),
            thousands(m.wasm_opt_gzip_bytes)
        )
    };
    [
        "| module | wasm-bindgen output | served (wasm-opt) | gzipped |".to_string(),
        "|---|---|---|---|".to_string(),
        row("component, WebGPU only (`www/pkg-webgpu/`)", &size.component_webgpu_only),
        row("component, WebGPU and WebGL2 (`www/pkg/`)", &size.component),
        row("the lab (`www/lab-pkg/`, the benchmark only)", &size.lab),
        String::new(),
        format!(
            "The npm package (`make package`: both builds of the component, their glue, the element, types,\nREADME and licence) is {} B as a tarball, {} B unpacked, {} files.",
            thousands(size.package.tarball_bytes),
            thousands(size.package.unpacked_bytes),
            size.package.files
        ),
    ]
    .join("\n")
}

/// `n` with commas between thousands, as the tables write vertex counts ("10,494").
pub(crate) fn thousands(n: impl Into<u64>) -> String {
    let digits = n.into().to_string();
    let mut out = String::new();
    for (i, digit) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            out.push(',');
        }
        out.push(digit);
    }
    out
}

/// The three.js comparison's results (`tests/e2e/compare.mjs`, part of `make bench`).
const THREE_RESULTS: &str = "docs/bench/three.json";

/// The glossy benchmark's results: `make bench-glossy`'s quick run and `make bench`'s full one.
const QUICK_GLOSSY: &str = "docs/bench/glossy-quick/results.json";
const FULL_GLOSSY: &str = "docs/bench/glossy/results.json";

/// `make bench-scene`'s run in the showroom, as `make bench` writes it.
const SHOWROOM: &str = "docs/bench/showroom/results.json";

/// `make bench`'s sweeps (`bench --sweep`).
const SWEEP_VERTICES: &str = "docs/bench/sweep-vertices/results.json";
const SWEEP_SCREENS: &str = "docs/bench/sweep-screens/results.json";
const SWEEP_MIRRORS: &str = "docs/bench/sweep-mirrors/results.json";
const SWEEP_CROWDED_MIRRORS: &str = "docs/bench/sweep-crowded-mirrors/results.json";

/// A sweep's table, under a line saying where it ran.
fn sweep_table(sweep: &crate::bench::sweep::Sweep) -> String {
    format!(
        "Frame time over `none` at each step (median of the paired rounds, 95% interval), {} on {} cores, {}x{}, view ({}):\n\n{}",
        sweep.adapter,
        sweep.cpus,
        sweep.width,
        sweep.height,
        sweep.view,
        sweep.table()
    )
}

/// A benchmark run's cells (the benchmark's own [`Cell`]), and the adapter they ran on.
#[derive(Deserialize)]
struct BenchResults {
    machine: BenchMachine,
    cells: Vec<Cell>,
}

#[derive(Deserialize)]
struct BenchMachine {
    adapter: String,
}

/// Each method's frame time over `none` (median and 95% interval of the paired rounds) and
/// FLIP over the reflection, in a one-cell run (`make bench-scene`).
fn showroom_table(results: &BenchResults) -> String {
    let mut table = format!(
        "| method | frame time over `none`, {} (95% interval) | FLIP over the reflection |\n|---|---|---|\n",
        results.machine.adapter
    );
    for cell in &results.cells {
        let Some(ratio) = &cell.frame_time_over_none else {
            continue;
        };
        let flip = cell
            .accuracy
            .flip_reflection
            .map_or("-".to_string(), |f| format!("{f:.3}"));
        table += &format!(
            "| {} | {} ({}-{}) | {flip} |\n",
            cell.method,
            three_figures(ratio.median),
            three_figures(ratio.ci95[0]),
            three_figures(ratio.ci95[1]),
        );
    }
    table
}

/// Every file with generated parts, as `make docs` would write it: `(path, text)`.
pub fn regenerate(root: &Path) -> Result<Vec<(PathBuf, String)>, DocsError> {
    let mut files: Vec<(PathBuf, String)> = Vec::new();
    for part in PARTS {
        let path = root.join(part.file);
        if !files.iter().any(|(p, _)| *p == path) {
            files.push((path.clone(), read(&path)?));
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
    let at = text.find(&start)?;
    let from = at + start.len();
    let to = from + text[from..].find(&end)?;
    // Over whole lines when the marker ends its line, indented as the marker is (inside a
    // list item, say); inline otherwise.
    let block = text[from..].starts_with('\n');
    let body = if block {
        let line_start = text[..at].rfind('\n').map_or(0, |i| i + 1);
        let indent = &text[line_start..at];
        let lines: Vec<String> = generated
            .lines()
            .map(|line| {
                if line.is_empty() {
                    String::new()
                } else {
                    format!("{indent}{line}")
                }
            })
            .collect();
        format!("\n{}\n{indent}", lines.join("\n"))
    } else {
        generated.to_string()
    };
    Some(format!("{}{body}{}", &text[..from], &text[to..]))
}

/// `n` in words with a capital, as a sentence starts ("Thirteen"); digits past twenty.
fn capitalised_number(n: usize) -> String {
    const WORDS: [&str; 21] = [
        "Zero",
        "One",
        "Two",
        "Three",
        "Four",
        "Five",
        "Six",
        "Seven",
        "Eight",
        "Nine",
        "Ten",
        "Eleven",
        "Twelve",
        "Thirteen",
        "Fourteen",
        "Fifteen",
        "Sixteen",
        "Seventeen",
        "Eighteen",
        "Nineteen",
        "Twenty",
    ];
    WORDS
        .get(n)
        .map_or_else(|| n.to_string(), |w| w.to_string())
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
    let report: MutantsReport = read_json(&root.join("docs/mutants.json"))?;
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

/// Mean FLIP over the reflection of one method, view and roughness, against the full truth
/// (`flip_reflection`, the full room; `_bare`, the bare room) or the screen reflected alone.
#[derive(Deserialize)]
struct GlossyScore {
    method: String,
    roughness: f64,
    flip_reflection: f64,
    flip_reflection_bare: f64,
    flip_reflection_bare_screen_only: f64,
}

/// "LOW to HIGH": `score` of `method` over the views and rough floors of `results`.
fn flip_range(results: &GlossyResults, method: &str, score: fn(&GlossyScore) -> f64) -> String {
    let (low, high) = extent(
        results
            .scores
            .iter()
            .filter(|s| s.method == method && s.roughness > 0.0)
            .map(score),
    );
    format!("{low:.3} to {high:.3}")
}

/// The least and the greatest of `values`.
fn extent(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values.fold((f64::INFINITY, f64::NEG_INFINITY), |(low, high), x| {
        (low.min(x), high.max(x))
    })
}

#[derive(Deserialize)]
struct GlossySummary {
    geometric_over_mirror_max: f64,
    geometric_over_mirror_max_ci95: [f64; 2],
    /// Absent from runs before the area light.
    #[serde(default)]
    geometric_flip_max_by_roughness: Vec<(f64, f64)>,
}

/// What the docs read of a glossy results file.
#[derive(Deserialize)]
struct GlossyResults {
    cells: Vec<GlossyCell>,
    scores: Vec<GlossyScore>,
    summary: GlossySummary,
}

#[derive(Deserialize)]
struct GlossyCell {
    method: String,
    roughness: f64,
    view: String,
    coarse_estimate: bool,
    width: u32,
    height: u32,
    vertex_budget: u32,
    over_mirror: Option<Ratio>,
}

#[derive(Deserialize)]
struct Ratio {
    median: f64,
}

fn glossy_results(root: &Path, file: &str) -> Result<GlossyResults, DocsError> {
    read_json(&root.join(file))
}

/// The results file at `path`, parsed.
fn read_json<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, DocsError> {
    let text = read(path)?;
    serde_json::from_str(&text).map_err(|e| DocsError::Results {
        path: path.to_path_buf(),
        error: e.to_string(),
    })
}

fn read(path: &Path) -> Result<String, DocsError> {
    std::fs::read_to_string(path).map_err(|error| DocsError::Read {
        path: path.to_path_buf(),
        error,
    })
}

/// The rough floors measured, in the order the results' roughness rises.
fn roughnesses(results: &GlossyResults) -> Vec<f64> {
    let mut r: Vec<f64> = results
        .cells
        .iter()
        .filter(|c| c.over_mirror.is_some())
        .map(|c| c.roughness)
        .collect();
    r.sort_by(f64::total_cmp);
    r.dedup();
    r
}

/// Three significant figures, as the README writes ratios.
fn three_figures(x: f64) -> String {
    let decimals = if x >= 100.0 {
        0
    } else if x >= 10.0 {
        1
    } else {
        2
    };
    format!("{x:.decimals$}")
}

/// Frame time over the same method on the mirror, per view and roughness: `geometric` as an
/// area light and with the lobe sampled (each with the coarse estimate and every pixel its own),
/// `texture@1` both ways, its footprint by depth, and drei's blur.
fn glossy_cost_table(results: &GlossyResults) -> Result<String, DocsError> {
    let rows = [
        ("`geometric`, area light (LTC)", "geometric", true),
        (
            "`geometric`, area light, every pixel its own",
            "geometric",
            false,
        ),
        ("`geometric`, sampled lobe", "geometric, sampled lobe", true),
        (
            "`geometric`, sampled lobe, every pixel its own",
            "geometric, sampled lobe",
            false,
        ),
        ("`texture@1`", "texture@1", true),
        ("`texture@1`, every pixel its own", "texture@1", false),
        (
            "`texture@1-footprint` (engines' blur by depth)",
            "texture@1-footprint",
            true,
        ),
        ("drei's blur", "texture@256-kawase", true),
    ];
    let roughness = roughnesses(results);
    let mut sizes: Vec<(u32, u32, u32)> = results
        .cells
        .iter()
        .map(|c| (c.width, c.height, c.vertex_budget))
        .collect();
    sizes.sort();
    sizes.dedup();
    let Some(&(width, height, budget)) = sizes.first() else {
        return Ok(String::new());
    };
    let cell = |method: &str, coarse: bool, view: &str, r: f64| {
        results
            .cells
            .iter()
            .find(|c| {
                c.method == method
                    && c.coarse_estimate == coarse
                    && c.view == view
                    && c.roughness == r
                    && (c.width, c.height, c.vertex_budget) == (width, height, budget)
            })
            .and_then(|c| c.over_mirror.as_ref())
            .map_or("-".to_string(), |ratio| three_figures(ratio.median))
    };
    let mut out = format!(
        "At {width}x{height}, {budget} vertices, roughness {}:\n\n| method | view (a) | view (b) |\n|---|---|---|\n",
        roughness
            .iter()
            .map(|r| format!("{r:.2}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    for (label, method, coarse) in rows {
        let per_view = |view: &str| {
            roughness
                .iter()
                .map(|&r| cell(method, coarse, view, r))
                .collect::<Vec<_>>()
                .join(", ")
        };
        out += &format!("| {label} | {} | {} |\n", per_view("a"), per_view("b"));
    }
    Ok(out.trim_end().to_string())
}

/// How many times cheaper the coarse estimate makes each glossy method than every pixel its
/// own, the range over the cells of each roughness (below 1: dearer).
fn coarse_saving(results: &GlossyResults) -> String {
    let ranges: Vec<String> = roughnesses(results)
        .iter()
        .map(|&r| {
            let savings: Vec<f64> = results
                .cells
                .iter()
                .filter(|c| c.coarse_estimate && c.roughness == r)
                .filter_map(|c| {
                    let own = results.cells.iter().find(|o| {
                        !o.coarse_estimate
                            && o.method == c.method
                            && o.view == c.view
                            && o.roughness == r
                            && (o.width, o.height, o.vertex_budget)
                                == (c.width, c.height, c.vertex_budget)
                    })?;
                    Some(own.over_mirror.as_ref()?.median / c.over_mirror.as_ref()?.median)
                })
                .collect();
            let (low, high) = extent(savings.iter().copied());
            format!(
                "{} to {} at roughness {r:.2}",
                three_figures(low),
                three_figures(high)
            )
        })
        .collect();
    format!(
        "every pixel its own over the coarse estimate is {}",
        ranges.join(", ")
    )
}

/// What the docs read of the three.js comparison's results.
#[derive(Deserialize)]
struct ThreeReport {
    backends: std::collections::HashMap<String, ThreeBackend>,
}

impl ThreeReport {
    /// The backends measured, WebGPU first, as the comparison runs them.
    fn in_order(&self) -> impl Iterator<Item = (&str, &ThreeBackend)> {
        ["webgpu", "webgl2"]
            .into_iter()
            .filter_map(|name| Some((name, self.backends.get(name)?)))
    }
}

#[derive(Deserialize)]
struct ThreeBackend {
    machine: ThreeMachine,
    cells: Vec<ThreeCell>,
    images: Option<ThreeImages>,
}

#[derive(Deserialize)]
struct ThreeMachine {
    ours: ThreeEngine,
}

#[derive(Deserialize)]
struct ThreeEngine {
    backend: String,
}

#[derive(Deserialize)]
#[serde(rename_all = "camelCase")]
struct ThreeCell {
    width: u32,
    height: u32,
    vertex_budget: u32,
    view: String,
    ratios: ThreeRatios,
    variants: std::collections::HashMap<String, ThreeVariant>,
}

impl ThreeCell {
    fn label(&self) -> String {
        format!(
            "{}x{}, {} vertices, view ({})",
            self.width,
            self.height,
            thousands(self.vertex_budget),
            self.view
        )
    }
}

#[derive(Deserialize)]
struct ThreeRatios {
    geometric_over_three_none: Ratio,
    stencil_over_three_reflector: Ratio,
    none_over_three_none: Ratio,
    none_over_three_our_lighting: Option<Ratio>,
}

#[derive(Deserialize)]
struct ThreeVariant {
    frame_ms_median: f64,
    round_spread: f64,
}

#[derive(Deserialize)]
struct ThreeImages {
    pairs: Vec<ThreePair>,
}

#[derive(Deserialize)]
struct ThreePair {
    three: String,
    mean_abs_diff: ThreeDifference,
}

#[derive(Deserialize)]
struct ThreeDifference {
    frame: f64,
}

/// three.js without a reflection, in node materials that do our lighting (www/compare.js).
const THREE_OUR_LIGHTING: &str = "three none, our lighting";

fn three_report(root: &Path) -> Result<ThreeReport, DocsError> {
    read_json(&root.join(THREE_RESULTS))
}

/// "LOW-HIGH" of `ratio` over the cells, and how many are at most 1 (no dearer than
/// three.js), with the worst cell where some are not.
fn three_ratio_range(cells: &[ThreeCell], ratio: fn(&ThreeRatios) -> Option<&Ratio>) -> String {
    let measured: Vec<(&ThreeCell, f64)> = cells
        .iter()
        .filter_map(|c| Some((c, ratio(&c.ratios)?.median)))
        .collect();
    let Some(&(worst_cell, worst)) = measured.iter().max_by(|a, b| a.1.total_cmp(&b.1)) else {
        return "-".to_string();
    };
    let (low, high) = extent(measured.iter().map(|&(_, r)| r));
    let no_dearer = measured.iter().filter(|&&(_, r)| r <= 1.0).count();
    let count = format!("no dearer in {no_dearer} of {}", measured.len());
    if no_dearer == measured.len() {
        format!("{low:.2}-{high:.2}: {count}")
    } else {
        format!(
            "{low:.2}-{high:.2}: {count} (worst {worst:.2}, {})",
            worst_cell.label()
        )
    }
}

/// The README's table of the three.js comparison: each ratio's range over the cells, per
/// backend.
fn three_table(report: &ThreeReport) -> String {
    let mut out = "| backend | our geometric / three.js with no reflection | our stencil / three.js's reflector | our none / three.js none | our none / three.js none with our lighting |\n|---|---|---|---|---|\n".to_string();
    for (_, backend) in report.in_order() {
        let cells = &backend.cells;
        out += &format!(
            "| {} | {} | {} | {} | {} |\n",
            backend.machine.ours.backend,
            three_ratio_range(cells, |r| Some(&r.geometric_over_three_none)),
            three_ratio_range(cells, |r| Some(&r.stencil_over_three_reflector)),
            three_ratio_range(cells, |r| Some(&r.none_over_three_none)),
            if cells
                .iter()
                .any(|c| c.ratios.none_over_three_our_lighting.is_some())
            {
                three_ratio_range(cells, |r| r.none_over_three_our_lighting.as_ref())
            } else {
                "- (node materials are WebGPURenderer's)".to_string()
            },
        );
    }
    out.trim_end().to_string()
}

/// Where three.js's frame goes on WebGPU: the share of its frame that its stock lighting
/// costs over our lighting in node materials, the range over the cells.
fn three_lighting(report: &ThreeReport) -> String {
    let shares: Vec<f64> = report
        .in_order()
        .flat_map(|(_, b)| &b.cells)
        .filter_map(|c| {
            let stock = c.variants.get("three none")?.frame_ms_median;
            let ours = c.variants.get(THREE_OUR_LIGHTING)?.frame_ms_median;
            Some(1.0 - ours / stock)
        })
        .collect();
    if shares.is_empty() {
        return "not measured".to_string();
    }
    let (low, high) = extent(shares.into_iter());
    format!("{:.0}% to {:.0}%", 100.0 * low, 100.0 * high)
}

/// The mean differences of the side-by-side pictures over the whole frame: without a
/// reflection (both lightings) and with the mirror, each a range over the backends.
fn three_pictures(report: &ThreeReport) -> String {
    let differences = |mirror: bool| {
        extent(
            report
                .in_order()
                .filter_map(|(_, b)| b.images.as_ref())
                .flat_map(|images| &images.pairs)
                .filter(|p| (p.three == "three reflector") == mirror)
                .map(|p| p.mean_abs_diff.frame),
        )
    };
    let range = |(low, high): (f64, f64)| {
        if format!("{low:.3}") == format!("{high:.3}") {
            format!("{low:.3}")
        } else {
            format!("{low:.3} to {high:.3}")
        }
    };
    format!(
        "{} of 255 without a reflection, {} over the frame with the mirror",
        range(differences(false)),
        range(differences(true))
    )
}

/// `make test-times`'s output ("PART rc=N SECONDS s" lines, then "total SECONDS s") in words:
/// the total, then each part's seconds.
fn test_times(text: &str) -> Result<String, DocsError> {
    let bad = |line: &str| DocsError::Results {
        path: PathBuf::from("docs/bench/test-times.txt"),
        error: format!("not a `make test-times` line: {line:?}"),
    };
    let seconds = |field: Option<&str>, line: &str| {
        field
            .and_then(|s| s.parse::<u64>().ok())
            .ok_or_else(|| bad(line))
    };
    let mut parts = Vec::new();
    let mut total = None;
    for line in text.lines().filter(|l| !l.trim().is_empty()) {
        let fields: Vec<&str> = line.split_whitespace().collect();
        match fields.as_slice() {
            ["total", s, "s"] => total = Some(seconds(Some(s), line)?),
            [part, rc, s, "s"] if rc.starts_with("rc=") => {
                if *rc != "rc=0" {
                    return Err(bad(line));
                }
                let s = seconds(Some(s), line)?;
                if s > 0 {
                    parts.push(format!("{part} {s} s"));
                }
            }
            _ => return Err(bad(line)),
        }
    }
    let total = total.ok_or_else(|| bad("(no total line)"))?;
    Ok(format!(
        "{} min {} s in the latest run ({})",
        total / 60,
        total % 60,
        parts.join(", ")
    ))
}

/// `make soak`'s file (tests/e2e/soak.mjs with SOAK_OUT).
#[derive(Deserialize)]
struct SoakRun {
    command: String,
    machine: String,
    chromium: String,
    date: String,
    reports: Vec<SoakReport>,
}

#[derive(Deserialize)]
#[serde(rename_all = "camelCase")]
struct SoakReport {
    backend: String,
    seconds: f64,
    warmup_seconds: f64,
    switches: u64,
    frames_drawn: u64,
    uploads: u64,
    baseline: SoakBaseline,
    worst_deviation: std::collections::BTreeMap<String, f64>,
    worst_deviation_percent: std::collections::BTreeMap<String, f64>,
    problems: Vec<String>,
}

#[derive(Deserialize)]
#[serde(rename_all = "camelCase")]
struct SoakBaseline {
    wasm_bytes: f64,
    js_object_bytes: f64,
    gpu: std::collections::BTreeMap<String, f64>,
}

/// docs/tests.md's soak table: per backend, what was drawn and how far each figure moved
/// after the warm-up.
fn soak_table(run: &SoakRun) -> String {
    let signed = |x: f64| {
        if x > 0.0 {
            format!("+{x:.0}")
        } else {
            format!("{x:.0}")
        }
    };
    let worst = |r: &SoakReport, key: &str| r.worst_deviation.get(key).copied().unwrap_or(0.0);
    let gpu_name = |kind: &str, n: f64| {
        let name = match kind {
            "bindGroup" => "bind group",
            "vertexarray" => "vertex array",
            other => other,
        };
        format!("{n:.0} {name}{}", if n == 1.0 { "" } else { "s" })
    };
    let mut lines = vec![
        format!(
            "Measured by `make soak` (`{}`) on {}, Chromium {}, {}:",
            run.command, run.machine, run.chromium, run.date
        ),
        String::new(),
        "| backend | seconds (warm-up) | frames drawn | uploads | method switches | wasm memory | JS values | V8 used heap | GPU objects, texels | errors |".to_string(),
        "|---|---|---|---|---|---|---|---|---|---|".to_string(),
    ];
    for r in &run.reports {
        let wasm = worst(r, "wasmBytes");
        let objects = worst(r, "jsObjectBytes");
        let heap = r
            .worst_deviation_percent
            .get("jsHeapBytes")
            .copied()
            .unwrap_or(0.0);
        let mut gpu: Vec<String> = r
            .baseline
            .gpu
            .iter()
            .filter(|(kind, _)| kind.as_str() != "texels")
            .map(|(kind, &n)| gpu_name(kind, n))
            .collect();
        gpu.push(format!(
            "{} texels",
            thousands(r.baseline.gpu.get("texels").copied().unwrap_or(0.0) as u64)
        ));
        let gpu_worst = r
            .worst_deviation
            .iter()
            .filter(|(k, _)| k.starts_with("gpu."))
            .map(|(_, v)| v.abs())
            .fold(0.0, f64::max);
        lines.push(format!(
            "| {} | {:.0} ({:.0}) | {} | {} | {} | {} B, {} | {} B, {} B at worst | {}% at worst | {}: {} | {} |",
            if r.backend == "webgpu" { "WebGPU" } else { "WebGL2" },
            r.seconds,
            r.warmup_seconds,
            thousands(r.frames_drawn),
            thousands(r.uploads),
            r.switches,
            thousands(r.baseline.wasm_bytes as u64),
            if wasm == 0.0 { "flat".to_string() } else { format!("{} B at worst", signed(wasm)) },
            thousands(r.baseline.js_object_bytes as u64),
            signed(objects),
            if heap > 0.0 { format!("+{heap:.1}") } else { format!("{heap:.1}") },
            gpu.join(", "),
            if gpu_worst == 0.0 { "flat".to_string() } else { format!("within {gpu_worst:.0} at worst") },
            if r.problems.is_empty() { "none".to_string() } else { r.problems.len().to_string() },
        ));
    }
    lines.join("\n")
}
