//! The Eurocode high-speed load model HSLM-A (EN 1991-2 Annex E, Table E.1 and Fig. E.2): ten articulated
//! "universal" trains, A1 to A10, that stand for the interoperable high-speed trains in the dynamic check of a
//! railway bridge (docs/model.md "HSLM-A trains").
//!
//! Each train is a power car, an end coach, N intermediate coaches of length D, an end coach and a power car; the
//! coaches share bogies (one bogie of axle spacing d at each coach joint), and every axle carries the same point
//! force P. Table E.1 gives N, D, d and P; the power car and end coach have a fixed geometry (Fig. E.2):
//! - power car: axles at 0, 3, 14 and 17 m (two bogies of 3 m, 11 m between their inner axles);
//! - 3.525 m from the power car's last axle to the end coach's first;
//! - the first intermediate bogie's centre D + 18.7625 m behind the lead axle, then one bogie every D, N + 1 in all;
//! - the rear half is the front half reversed: the train is symmetric, 2N + 14 axles over 37.525 + (N + 2) D m.
//!
//! Table E.1's N, D, d and P are as in the standard; the fixed geometry above was not read from Fig. E.2 itself,
//! which the sources at hand do not show: it is the geometry of the axle lists of the ten trains distributed with
//! CALDINTAV, by Khanh Nguyen Gia (`caldintav/trains/a01.def` … `a10.def` in the GitHub repository
//! `SoftwareImpacts/SIMPAC-2024-175`), whose N, D, d and P agree with Table E.1. The tests check the generator
//! against those lists.

/// One HSLM-A train: a row of EN 1991-2 Table E.1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HslmTrain {
    /// "A1" … "A10".
    pub name: &'static str,
    /// N, the number of intermediate coaches.
    pub coaches: usize,
    /// D (m), the coach length: the distance between consecutive intermediate bogies.
    pub coach_length: f64,
    /// d (m), the axle spacing within a bogie.
    pub bogie_axle_spacing: f64,
    /// P (N), the point force of every axle.
    pub axle_load: f64,
}

const fn train(
    name: &'static str,
    coaches: usize,
    coach_length: f64,
    bogie_axle_spacing: f64,
    axle_load_kn: f64,
) -> HslmTrain {
    HslmTrain {
        name,
        coaches,
        coach_length,
        bogie_axle_spacing,
        axle_load: axle_load_kn * 1e3,
    }
}

/// EN 1991-2 Annex E, Table E.1: N, D (m), d (m), P (kN).
pub const HSLM_A: [HslmTrain; 10] = [
    train("A1", 18, 18.0, 2.0, 170.0),
    train("A2", 17, 19.0, 3.5, 200.0),
    train("A3", 16, 20.0, 2.0, 180.0),
    train("A4", 15, 21.0, 3.0, 190.0),
    train("A5", 14, 22.0, 2.0, 170.0),
    train("A6", 13, 23.0, 2.0, 180.0),
    train("A7", 13, 24.0, 2.0, 190.0),
    train("A8", 12, 25.0, 2.5, 190.0),
    train("A9", 11, 26.0, 2.0, 210.0),
    train("A10", 11, 27.0, 2.0, 210.0),
];

/// The power car's axles (m behind its first axle), the same at both ends of every HSLM-A train.
const POWER_CAR_AXLES: [f64; 4] = [0.0, 3.0, 14.0, 17.0];

/// From the power car's last axle to the end coach's first (m).
const POWER_CAR_TO_END_COACH: f64 = 3.525;

/// The first intermediate bogie's centre lies D plus this behind the lead axle (m).
const FIRST_BOGIE_CENTRE_BEYOND_D: f64 = 18.7625;

/// Offsets are rounded to a micrometre, so that sums of the table's decimals print as the table writes them.
fn micrometres(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}

impl HslmTrain {
    /// The train named `name`: "A1" … "A10", with or without "HSLM-", in any case.
    pub fn find(name: &str) -> Option<HslmTrain> {
        let upper = name.trim().to_ascii_uppercase();
        let short = upper.strip_prefix("HSLM-").unwrap_or(&upper);
        HSLM_A.into_iter().find(|t| t.name == short)
    }

    /// The number of axles, 2N + 14.
    pub fn axle_count(&self) -> usize {
        2 * self.coaches + 14
    }

    /// From the first axle to the last (m): 37.525 + (N + 2) D.
    pub fn length(&self) -> f64 {
        micrometres(
            2.0 * FIRST_BOGIE_CENTRE_BEYOND_D + (self.coaches + 2) as f64 * self.coach_length,
        )
    }

    /// The axles' offsets behind the lead axle (m), ascending from 0: what `train.offsets` takes.
    pub fn axle_offsets(&self) -> Vec<f64> {
        let d = self.bogie_axle_spacing;
        let end_coach = POWER_CAR_AXLES[3] + POWER_CAR_TO_END_COACH;
        let front: Vec<f64> = POWER_CAR_AXLES
            .into_iter()
            .chain([end_coach, end_coach + d])
            .collect();
        let first_centre = self.coach_length + FIRST_BOGIE_CENTRE_BEYOND_D;
        let bogies = (0..=self.coaches).flat_map(|j| {
            let centre = first_centre + j as f64 * self.coach_length;
            [centre - 0.5 * d, centre + 0.5 * d]
        });
        let length = self.length();
        let rear = front.iter().rev().map(|x| length - x);
        front
            .iter()
            .copied()
            .chain(bogies)
            .chain(rear)
            .map(micrometres)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// First-to-last axle lengths of CALDINTAV's axle lists `caldintav/trains/a01.def` … `a10.def` (last row), and
    /// their row counts (axles).
    const CALDINTAV: [(f64, usize); 10] = [
        (397.525, 50),
        (398.525, 48),
        (397.525, 46),
        (394.525, 44),
        (389.525, 42),
        (382.525, 40),
        (397.525, 40),
        (387.525, 38),
        (375.525, 36),
        (388.525, 36),
    ];

    #[test]
    fn lengths_and_axle_counts_match_the_published_lists() {
        for (t, (length, axles)) in HSLM_A.iter().zip(CALDINTAV) {
            let offsets = t.axle_offsets();
            assert_eq!(offsets.len(), axles, "{}", t.name);
            assert_eq!(t.axle_count(), axles, "{}", t.name);
            assert_eq!(*offsets.last().unwrap(), length, "{}", t.name);
            assert_eq!(t.length(), length, "{}", t.name);
            assert_eq!(offsets[0], 0.0);
            assert!(offsets.windows(2).all(|w| w[0] < w[1]), "{}", t.name);
        }
    }

    #[test]
    fn a1_and_a2_are_the_published_axle_lists() {
        // caldintav/trains/a01.def, every row; A2 (d = 3.5 m) checks where d enters.
        let a1 = [
            0.0, 3.0, 14.0, 17.0, 20.525, 22.525, 35.7625, 37.7625, 53.7625, 55.7625, 71.7625,
            73.7625, 89.7625, 91.7625, 107.7625, 109.7625, 125.7625, 127.7625, 143.7625, 145.7625,
            161.7625, 163.7625, 179.7625, 181.7625, 197.7625, 199.7625, 215.7625, 217.7625,
            233.7625, 235.7625, 251.7625, 253.7625, 269.7625, 271.7625, 287.7625, 289.7625,
            305.7625, 307.7625, 323.7625, 325.7625, 341.7625, 343.7625, 359.7625, 361.7625, 375.0,
            377.0, 380.525, 383.525, 394.525, 397.525,
        ];
        assert_eq!(HslmTrain::find("A1").unwrap().axle_offsets(), a1);
        let a2 = HslmTrain::find("hslm-a2").unwrap().axle_offsets();
        for (i, x) in [
            (4, 20.525),
            (5, 24.025),
            (6, 36.0125),
            (7, 39.5125),
            (8, 55.0125),
            (40, 359.0125),
            (41, 362.5125),
            (42, 374.5),
            (43, 378.0),
            (44, 381.525),
            (47, 398.525),
        ] {
            assert_eq!(a2[i], x, "A2 axle {i}");
        }
        assert_eq!(HslmTrain::find("A11"), None);
        assert_eq!(HslmTrain::find("HSLM-A10").unwrap().axle_load, 210e3);
    }
}
