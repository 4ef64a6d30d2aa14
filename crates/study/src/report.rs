//! A comparison as text, as `mrtrain compare` prints it: the car-body and truck RMS accelerations
//! with their ratios to the reference in the layout of thesis Tables 5.5/5.6, the floor ride
//! comfort, and the thesis's own ratios beside them ([`ComparisonTables`]); and, over several
//! seeds, each suspension's ratios with their mean ± standard deviation ([`SeedTable`]).
//! Both are [`Display`](std::fmt::Display): a front end prints them or takes `to_string()`.

use std::fmt;

use crate::comparison::SeedStatistics;
use crate::thesis::table_5_5_ratios;
use crate::writers::ComparisonRow;

/// The width of the suspension column: the longest name, at least 16 characters.
pub fn name_width<'a>(names: impl Iterator<Item = &'a str>) -> usize {
    names.map(|n| n.chars().count()).max().unwrap_or(0).max(16)
}

/// The tables of one comparison ([`crate::writers::comparison_rows`], reference first): car body
/// (m/s², rad/s²) and trucks with ratios to the reference, floor comfort (`N_y`, Sperling `Wz`,
/// the leading damper's RMS force in N, the clipped share of ticks), and thesis Table 5.5's ratios.
/// Each table begins with an empty line; nothing is written for no rows.
pub struct ComparisonTables<'r, 'a>(pub &'r [ComparisonRow<'a>]);

impl fmt::Display for ComparisonTables<'_, '_> {
    fn fmt(&self, out: &mut fmt::Formatter<'_>) -> fmt::Result {
        let rows = self.0;
        let Some(reference) = rows.first() else { return Ok(()) };
        let w = name_width(rows.iter().map(|r| r.suspension));
        writeln!(
            out,
            "\nCar body, RMS acceleration (thesis Table 5.5 layout); ratio to {}",
            reference.suspension
        )?;
        writeln!(
            out,
            "{:<w$} {:>12} {:>7} {:>12} {:>7} {:>12} {:>7}",
            "suspension", "lat m/s²", "ratio", "yaw rad/s²", "ratio", "roll rad/s²", "ratio"
        )?;
        for r in rows {
            let s = r.summary;
            writeln!(
                out,
                "{:<w$} {:>12.4} {:>7.3} {:>12.4} {:>7.3} {:>12.2e} {:>7.3}",
                r.suspension,
                s.body_lateral_rms,
                r.body_lateral_ratio,
                s.body_yaw_rms,
                r.body_yaw_ratio,
                s.body_roll_rms,
                r.body_roll_ratio
            )?;
        }
        writeln!(
            out,
            "\nTrucks, RMS acceleration (thesis Table 5.6 layout); ratio to {}",
            reference.suspension
        )?;
        writeln!(
            out,
            "{:<w$} {:>11} {:>7} {:>11} {:>7} {:>11} {:>7} {:>11} {:>7}",
            "suspension",
            "lat1 m/s²",
            "ratio",
            "yaw1 r/s²",
            "ratio",
            "lat2 m/s²",
            "ratio",
            "yaw2 r/s²",
            "ratio"
        )?;
        for r in rows {
            let s = r.summary;
            writeln!(
                out,
                "{:<w$} {:>11.4} {:>7.3} {:>11.4} {:>7.3} {:>11.4} {:>7.3} {:>11.4} {:>7.3}",
                r.suspension,
                s.truck_lateral_rms[0],
                r.truck_lateral_ratio[0],
                s.truck_yaw_rms[0],
                r.truck_yaw_ratio[0],
                s.truck_lateral_rms[1],
                r.truck_lateral_ratio[1],
                s.truck_yaw_rms[1],
                r.truck_yaw_ratio[1]
            )?;
        }
        writeln!(
            out,
            "\nRide comfort at the floor over the leading / trailing truck (UIC 513 lateral 6·aYP95, Sperling Wz)"
        )?;
        writeln!(
            out,
            "{:<w$} {:>9} {:>9} {:>8} {:>8} {:>8} {:>10} {:>8}",
            "suspension",
            "N_y lead",
            "N_y trail",
            "Wz lead",
            "Wz trail",
            "windows",
            "force rms",
            "clipped"
        )?;
        for r in rows {
            let s = r.summary;
            match &s.floor_comfort {
                Some(c) => writeln!(
                    out,
                    "{:<w$} {:>9.3} {:>9.3} {:>8.3} {:>8.3} {:>8} {:>8.0} N {:>7.1}%",
                    r.suspension,
                    c[0].n_y,
                    c[1].n_y,
                    c[0].sperling_wz,
                    c[1].sperling_wz,
                    c[0].windows,
                    s.damper_force_rms[0],
                    100.0 * s.clipped_fraction
                )?,
                None => writeln!(
                    out,
                    "{:<w$} {}",
                    r.suspension,
                    s.comfort_note.as_deref().unwrap_or("n/a")
                )?,
            }
        }
        writeln!(
            out,
            "\nThesis Table 5.5 ratios to passive (its measured track is unpublished: compare ratios only):"
        )?;
        for (name, lateral, yaw) in table_5_5_ratios() {
            writeln!(out, "  {name:<14} lateral {lateral:.3}  yaw {yaw:.3}")?;
        }
        Ok(())
    }
}

/// A comparison over seeds ([`crate::comparison::Comparison::seed_statistics`]): per suspension
/// the car-body lateral and yaw RMS ratios to `reference`, mean ± sample standard deviation, and
/// the lateral ratio of each seed; then thesis Table 5.5's ratios. Begins with an empty line.
pub struct SeedTable<'a> {
    /// The reference suspension's label.
    pub reference: &'a str,
    /// The seeds, in run order.
    pub seeds: &'a [u64],
    /// One entry per suspension, reference first.
    pub statistics: &'a [SeedStatistics],
}

impl fmt::Display for SeedTable<'_> {
    fn fmt(&self, out: &mut fmt::Formatter<'_>) -> fmt::Result {
        let w = name_width(self.statistics.iter().map(|s| s.suspension.as_str()));
        writeln!(
            out,
            "\nCar-body RMS acceleration ratios to {} over seeds {:?}",
            self.reference, self.seeds
        )?;
        writeln!(
            out,
            "{:<w$} {:>22} {:>22}   per-seed lateral ratios",
            "suspension", "lateral ratio (±sd)", "yaw ratio (±sd)"
        )?;
        for s in self.statistics {
            let each: Vec<String> = s.lateral_ratios.iter().map(|r| format!("{r:.3}")).collect();
            writeln!(
                out,
                "{:<w$} {:>14.3} ± {:<5.3} {:>14.3} ± {:<5.3}   {}",
                s.suspension,
                s.lateral_ratio_mean,
                s.lateral_ratio_sd,
                s.yaw_ratio_mean,
                s.yaw_ratio_sd,
                each.join(" ")
            )?;
        }
        let thesis = table_5_5_ratios();
        writeln!(
            out,
            "thesis Table 5.5: clipped-nsv {:.3} / {:.3}, nsf {:.3} / {:.3} (lateral / yaw)",
            thesis[1].1, thesis[1].2, thesis[2].1, thesis[2].2
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use vehicle::simulation::{FloorComfort, Summary};

    fn summary(body_lateral_rms: f64, floor_comfort: Option<[FloorComfort; 2]>) -> Summary {
        Summary {
            body_lateral_rms,
            body_yaw_rms: 0.0344,
            body_roll_rms: 0.0376,
            body_lateral_max: 0.5,
            truck_lateral_rms: [0.61, 0.62],
            truck_yaw_rms: [0.071, 0.072],
            floor_lateral_rms: [0.1, 0.1],
            damper_force_rms: [1234.4, 0.0, 0.0, 0.0],
            damper_current_mean: [0.0; 4],
            clipped_fraction: 0.125,
            floor_comfort,
            comfort_note: Some("shorter than 5 s".into()),
            bogie_stability: None,
            stability_note: None,
        }
    }

    fn row<'a>(suspension: &'a str, summary: &'a Summary, ratio: f64) -> ComparisonRow<'a> {
        ComparisonRow {
            suspension,
            summary,
            body_lateral_ratio: ratio,
            body_yaw_ratio: 1.0,
            body_roll_ratio: 1.0,
            truck_lateral_ratio: [1.0, 1.0],
            truck_yaw_ratio: [1.0, 1.0],
            wall_time_s: 1.0,
        }
    }

    /// The rows line up under the headers at the widths of the thesis-layout tables, with a
    /// suspension column of 16 characters (wider for a longer name); a run too short for comfort
    /// shows its note instead of the indices.
    #[test]
    fn tables_are_aligned_columns_with_the_reference_named() {
        let comfort = FloorComfort { n_y: 1.2341, a_yp95: 0.2, windows: 5, sperling_wz: 2.5 };
        let passive = summary(0.14504, Some([comfort.clone(), comfort]));
        let short = summary(0.0725, None);
        let rows = [row("passive", &passive, 1.0), row("active-skyhook", &short, 0.5)];
        let text = ComparisonTables(&rows).to_string();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "");
        assert_eq!(
            lines[1],
            "Car body, RMS acceleration (thesis Table 5.5 layout); ratio to passive"
        );
        assert_eq!(
            lines[3],
            "passive                0.1450   1.000       0.0344   1.000      3.76e-2   1.000"
        );
        assert_eq!(
            lines[4],
            "active-skyhook         0.0725   0.500       0.0344   1.000      3.76e-2   1.000"
        );
        assert_eq!(
            lines[8],
            "passive               0.6100   1.000      0.0710   1.000      0.6200   1.000      \
             0.0720   1.000"
        );
        assert_eq!(
            lines[13],
            "passive              1.234     1.234    2.500    2.500        5     1234 N    12.5%"
        );
        assert_eq!(lines[14], "active-skyhook   shorter than 5 s");
        assert_eq!(lines.last(), Some(&"  nsf            lateral 0.518  yaw 0.523"));
        let long = [row("a-suspension-of-20ch", &passive, 1.0)];
        let wide = ComparisonTables(&long).to_string();
        assert!(wide.contains("\nsuspension               lat m/s²"), "{wide}");
        assert_eq!(ComparisonTables(&[]).to_string(), "");
    }

    /// Means ± deviations and each seed's ratio, to three decimals, under their headers.
    #[test]
    fn the_seed_table_lists_each_seeds_ratio() {
        let statistics = [SeedStatistics {
            suspension: "nsf".into(),
            lateral_ratios: vec![0.5, 0.6254],
            yaw_ratios: vec![0.4, 0.5],
            lateral_ratio_mean: 0.5627,
            lateral_ratio_sd: 0.0887,
            yaw_ratio_mean: 0.45,
            yaw_ratio_sd: 0.0707,
        }];
        let table = SeedTable { reference: "passive", seeds: &[3, 4], statistics: &statistics };
        let text = table.to_string();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[1], "Car-body RMS acceleration ratios to passive over seeds [3, 4]");
        assert_eq!(
            lines[2],
            "suspension          lateral ratio (±sd)        yaw ratio (±sd)   per-seed lateral ratios"
        );
        assert_eq!(
            lines[3],
            "nsf                       0.563 ± 0.089          0.450 ± 0.071   0.500 0.625"
        );
        assert_eq!(
            lines[4],
            "thesis Table 5.5: clipped-nsv 0.510 / 0.515, nsf 0.518 / 0.523 (lateral / yaw)"
        );
    }
}
