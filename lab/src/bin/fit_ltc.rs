//! `fit-ltc` (`make ltc`): fits the glossy floor's LTC table to our lobe (`ltc_fit`) and writes
//! it as `src/glossy/ltc/table.rs`, with each cell's fit error in `docs/bench/ltc-fit.json`.
//! Rows (roughnesses) in parallel; along a row each angle starts from the last one's fit.

#[cfg(not(target_arch = "wasm32"))]
fn main() -> Result<(), String> {
    native::main()
}

#[cfg(target_arch = "wasm32")]
fn main() {}

#[cfg(not(target_arch = "wasm32"))]
mod native {
    use std::fmt::Write as _;
    use std::path::PathBuf;

    use rayon::prelude::*;
    use serde::Serialize;
    use video_reflection::glossy::ltc::{
        angle_of_column, roughness_of_row, ANGLE_BINS, ROUGHNESS_BINS,
    };
    use video_reflection_lab::ltc_fit::{fit, straight_down_start, Fit};

    #[derive(Serialize)]
    struct Report {
        /// `∫ |lobe - ltc|` per cell, rows by roughness: twice the most a polygon's share of the
        /// lobe can be wrong by.
        distance_max: f32,
        distance_mean: f32,
        /// Per roughness: the largest distance over the angles up to 80 degrees (where the views
        /// the project draws look) and over all of them.
        rows: Vec<Row>,
    }

    #[derive(Serialize)]
    struct Row {
        roughness: f32,
        distance_max_to_80_degrees: f32,
        distance_max: f32,
    }

    pub fn main() -> Result<(), String> {
        let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
        let rows: Vec<Vec<Fit>> = (0..ROUGHNESS_BINS)
            .into_par_iter()
            .map(|j| {
                let roughness = roughness_of_row(j);
                let mut start = straight_down_start(roughness);
                (0..ANGLE_BINS)
                    .map(|i| {
                        let cell = fit(roughness, angle_of_column(i), start);
                        start = cell.params;
                        cell
                    })
                    .collect()
            })
            .collect();

        let mut table = String::from(
            "// Written by `make ltc` (lab/src/bin/fit_ltc.rs): the LTC fit of the floor's GGX lobe,\n\
             // rows by roughness, columns by viewing angle (see `super`), each\n\
             // [m00, m02, m20, m22, albedo, fresnel] as half floats' bits. Do not edit.\n\
             pub(super) const TABLE: [[u16; 6]; super::ROUGHNESS_BINS * super::ANGLE_BINS] = [\n",
        );
        for fit in rows.iter().flatten() {
            let values: Vec<String> = fit
                .cell
                .to_bits()
                .iter()
                .map(|v| format!("0x{v:04x}"))
                .collect();
            writeln!(table, "    [{}],", values.join(", ")).expect("a string");
        }
        table.push_str("];\n");
        let table_path = root.join("src/glossy/ltc/table.rs");
        std::fs::write(&table_path, table).map_err(|e| format!("{}: {e}", table_path.display()))?;

        let all: Vec<f32> = rows.iter().flatten().map(|f| f.distance).collect();
        let report = Report {
            distance_max: all.iter().copied().fold(0.0, f32::max),
            distance_mean: all.iter().sum::<f32>() / all.len() as f32,
            rows: rows
                .iter()
                .map(|row| Row {
                    roughness: row[0].roughness,
                    distance_max_to_80_degrees: row
                        .iter()
                        .filter(|f| f.angle <= 80f32.to_radians())
                        .map(|f| f.distance)
                        .fold(0.0, f32::max),
                    distance_max: row.iter().map(|f| f.distance).fold(0.0, f32::max),
                })
                .collect(),
        };
        let report_path = root.join("docs/bench/ltc-fit.json");
        let json = serde_json::to_string_pretty(&report).map_err(|e| e.to_string())?;
        std::fs::write(&report_path, json + "\n")
            .map_err(|e| format!("{}: {e}", report_path.display()))?;
        for row in &report.rows {
            println!(
                "roughness {:.2}: L1 distance at most {:.3} up to 80 degrees, {:.3} at any angle",
                row.roughness, row.distance_max_to_80_degrees, row.distance_max
            );
        }
        println!(
            "wrote {} and {}: L1 distance mean {:.3}, at most {:.3}",
            table_path.display(),
            report_path.display(),
            report.distance_mean,
            report.distance_max
        );
        Ok(())
    }
}
