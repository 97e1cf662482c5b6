//! The summary MMG2D prints, from lengths and qualities: `MMG2D_outqua`
//! (`src/mmg2d/quality_2d.c`) for the qualities, `MMG2D_prilen`
//! (`src/mmg2d/length_2d.c`) and `MMG5_displayLengthHisto` (`src/common/quality.c`) for
//! the lengths, with MMG's bins, comparisons and accumulation order.

use std::fmt;

/// The bounds `bd` of MMG2D's edge-length histogram (`MMG2D_prilen`). Bin `k` of
/// [`QualityReport::length_histogram`] is, with MMG's strict and non-strict comparisons:
/// 0: `L <= 0.3`; 1: `0.3 < L <= 0.6`; 2: `0.6 < L < 0.7071`; 3: `0.7071 < L <= 0.9`;
/// 4: `0.9 < L < 1.3`; 5: `1.3 <= L < 1.4142`; 6: `1.4142 <= L < 2`; 7: `2 <= L < 5`;
/// 8: `L >= 5` (and NaN). A length of exactly `0.7071` falls in no bin, as in MMG.
/// `0.7071` and `1.4142` are MMG's literals (`sqrt(1/2)` and `sqrt(2)` to 4 decimals).
#[allow(clippy::approx_constant)]
pub const LENGTH_BOUNDS: [f64; 9] = [0.0, 0.3, 0.6, 0.7071, 0.9, 1.3, 1.4142, 2.0, 5.0];

/// The lower bounds of MMG2D's quality histogram (`MMG2D_outqua`): bin `i` of
/// [`QualityReport::quality_histogram`] holds the qualities `q` with
/// `min(4, floor(5 q)) = i`, so the last bin holds every `q >= 0.8` (qualities above 1
/// included) and the first every `q < 0.2` (and NaN).
pub const QUALITY_BINS: [f64; 5] = [0.0, 0.2, 0.4, 0.6, 0.8];

/// The length extremes and mean over the interior edges.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "cli", derive(serde::Serialize))]
pub struct LengthStats {
    /// The mean length (the sum in MMG's edge order, divided by the count).
    pub mean: f64,
    /// The smallest length.
    pub min: f64,
    /// Its edge: the first shortest in MMG's order, vertices 0-based.
    pub shortest: [usize; 2],
    /// The largest length.
    pub max: f64,
    /// Its edge: the first longest in MMG's order, vertices 0-based.
    pub longest: [usize; 2],
}

/// The best, mean and worst element quality.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "cli", derive(serde::Serialize))]
pub struct QualityStats {
    /// The largest quality (MMG's `BEST`).
    pub best: f64,
    /// The mean quality (MMG's `AVRG.`: the sum in triangle order, divided by the count).
    pub mean: f64,
    /// The smallest quality (MMG's `WRST.`).
    pub worst: f64,
    /// The first triangle with the smallest quality, 0-based. (MMG prints it 1-based,
    /// numbered before it packs its mesh, so its number may not match its output file.)
    pub worst_triangle: usize,
}

/// What MMG2D prints about a mesh: edge lengths (over the interior edges, each once) and
/// element qualities, with MMG's histograms. A measurement: the numbers are plain `f64`
/// and decide nothing.
///
/// [`fmt::Display`] prints it as MMG2D does at its highest verbosity (`-- MESH QUALITY`,
/// then `-- RESULTING EDGE LENGTHS`), with the same formats, so the two can be compared
/// line by line; [`QualityReport::numbers`] gives every number by name.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "cli", derive(serde::Serialize))]
pub struct QualityReport {
    /// The number of interior edges measured.
    pub edges: usize,
    /// Their length statistics; `None` when there is no interior edge.
    pub length: Option<LengthStats>,
    /// How many lengths fall in each bin of [`LENGTH_BOUNDS`].
    pub length_histogram: [usize; 9],
    /// How many lengths satisfy `0.6 < L < 1.3` (MMG's `0.60 < L < 1.30` line: bins 2 to
    /// 4, so a length of exactly 0.7071 is not counted).
    pub edges_near_unit: usize,
    /// The number of triangles.
    pub triangles: usize,
    /// Their quality statistics.
    pub quality: QualityStats,
    /// How many qualities fall in each bin of [`QUALITY_BINS`].
    pub quality_histogram: [usize; 5],
    /// How many qualities exceed 0.12 (MMG's `% > 0.12`).
    pub above_0_12: usize,
    /// How many qualities exceed 0.5 (MMG's `% >  0.5`).
    pub above_0_5: usize,
    /// How many triangles are inverted or flat (quality 0).
    pub inverted: usize,
}

/// MMG2D_prilen's bin of a length, `None` for exactly `bd[3]`.
fn length_bin(len: f64) -> Option<usize> {
    let bd = LENGTH_BOUNDS;
    let bin = if len < bd[3] {
        if len > bd[2] {
            2
        } else if len > bd[1] {
            1
        } else {
            0
        }
    } else if len < bd[5] {
        if len > bd[4] {
            4
        } else if len > bd[3] {
            3
        } else {
            return None;
        }
    } else if len < bd[6] {
        5
    } else if len < bd[7] {
        6
    } else if len < bd[8] {
        7
    } else {
        8
    };
    Some(bin)
}

/// MMG2D_outqua's bin of a quality, `min(4, (int)(5 q))` (a negative or NaN `q` is 0).
fn quality_bin(q: f64) -> usize {
    ((5.0 * q) as usize).min(4)
}

impl QualityReport {
    /// The summary of interior edges `(vertices, length)` in MMG's order and of the
    /// triangles' qualities in triangle order, `inverted` of which are inverted. At least
    /// one quality is expected (the measuring functions refuse a mesh without triangles);
    /// with none, the quality statistics are NaN.
    pub(crate) fn new(edges: &[([usize; 2], f64)], qualities: &[f64], inverted: usize) -> QualityReport {
        let mut length_histogram = [0; 9];
        let mut sum = 0.0;
        let (mut min, mut max) = (1.0e20, 0.0);
        let (mut shortest, mut longest) = ([0; 2], [0; 2]);
        for &(edge, len) in edges {
            sum += len;
            if len < min {
                (min, shortest) = (len, edge);
            }
            if len > max {
                (max, longest) = (len, edge);
            }
            if let Some(k) = length_bin(len) {
                length_histogram[k] += 1;
            }
        }
        let length = (!edges.is_empty()).then(|| LengthStats {
            mean: sum / edges.len() as f64,
            min,
            shortest,
            max,
            longest,
        });
        let mut quality_histogram = [0; 5];
        let (mut best, mut worst, mut worst_triangle, mut total) = (0.0f64, 2.0, 0, 0.0);
        let (mut above_0_12, mut above_0_5) = (0, 0);
        for (t, &q) in qualities.iter().enumerate() {
            if q < worst {
                (worst, worst_triangle) = (q, t);
            }
            above_0_5 += usize::from(q > 0.5);
            above_0_12 += usize::from(q > 0.12);
            total += q;
            best = if best < q { q } else { best };
            quality_histogram[quality_bin(q)] += 1;
        }
        QualityReport {
            edges: edges.len(),
            length,
            length_histogram,
            edges_near_unit: length_histogram[2] + length_histogram[3] + length_histogram[4],
            triangles: qualities.len(),
            quality: QualityStats {
                best,
                mean: total / qualities.len() as f64,
                worst,
                worst_triangle,
            },
            quality_histogram,
            above_0_12,
            above_0_5,
            inverted,
        }
    }

    /// The share of interior edges with `0.6 < L < 1.3` ([`QualityReport::edges_near_unit`]
    /// over [`QualityReport::edges`]; NaN without edges), MMG's `0.60 < L < 1.30` line.
    pub fn near_unit_share(&self) -> f64 {
        self.edges_near_unit as f64 / self.edges as f64
    }

    /// Every number of the report by name, in a fixed order, for output formats that
    /// want flat names (counts as exact `f64`s). Length names are absent when there is
    /// no interior edge. Names: `edges`, `length_mean`, `length_min`, `length_max`,
    /// `edges_near_unit`, `near_unit_share`, `length_bin_<lo>_<hi>` for each bin of
    /// [`LENGTH_BOUNDS`] (`length_bin_5_inf` last), `triangles`, `quality_best`,
    /// `quality_mean`, `quality_worst`, `quality_worst_triangle`, `quality_above_0.12`,
    /// `quality_above_0.5`, `quality_bin_<lo>_<hi>` for each bin of [`QUALITY_BINS`],
    /// `inverted`.
    ///
    /// ```
    /// use orphanfree::quality::quality;
    /// use orphanfree::{MetricField, Tensor};
    /// let v = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    /// let r = quality(&MetricField::Uniform(Tensor::identity()), &v, &[[0, 1, 2], [0, 2, 3]])?;
    /// let numbers = r.numbers();
    /// let get = |name: &str| numbers.iter().find(|(n, _)| n == name).map(|p| p.1);
    /// assert_eq!(get("edges"), Some(1.0));
    /// assert_eq!(get("length_bin_1.4142_2"), Some(1.0)); // the diagonal, sqrt 2
    /// assert_eq!(get("quality_bin_0.8_1"), Some(2.0)); // sqrt(3)/2 each
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn numbers(&self) -> Vec<(String, f64)> {
        let mut out: Vec<(String, f64)> = vec![("edges".into(), self.edges as f64)];
        if let Some(l) = &self.length {
            out.extend([
                ("length_mean".into(), l.mean),
                ("length_min".into(), l.min),
                ("length_max".into(), l.max),
            ]);
        }
        out.push(("edges_near_unit".into(), self.edges_near_unit as f64));
        out.push(("near_unit_share".into(), self.near_unit_share()));
        for (k, &n) in self.length_histogram.iter().enumerate() {
            let hi = LENGTH_BOUNDS.get(k + 1).map_or("inf".to_string(), |b| b.to_string());
            out.push((format!("length_bin_{}_{hi}", LENGTH_BOUNDS[k]), n as f64));
        }
        let q = &self.quality;
        out.extend([
            ("triangles".into(), self.triangles as f64),
            ("quality_best".into(), q.best),
            ("quality_mean".into(), q.mean),
            ("quality_worst".into(), q.worst),
            ("quality_worst_triangle".into(), q.worst_triangle as f64),
            ("quality_above_0.12".into(), self.above_0_12 as f64),
            ("quality_above_0.5".into(), self.above_0_5 as f64),
        ]);
        for (i, &n) in self.quality_histogram.iter().enumerate() {
            let hi = QUALITY_BINS.get(i + 1).copied().unwrap_or(1.0);
            out.push((format!("quality_bin_{}_{hi}", QUALITY_BINS[i]), n as f64));
        }
        out.push(("inverted".into(), self.inverted as f64));
        out
    }
}

/// `100 * (n / (float) total)` as MMG computes its histogram percentages: the quotient
/// in single precision.
fn percent_f32(n: usize, total: usize) -> f64 {
    100.0 * f64::from(n as f32 / total as f32)
}

impl fmt::Display for QualityReport {
    /// MMG2D's `MMG2D_outqua` and `MMG2D_prilen` output, line for line, at verbosity 5
    /// and above (triangle and vertex numbers are 1-based, as MMG prints them).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.write_qualities(f)?;
        self.write_lengths(f)
    }
}

impl QualityReport {
    /// `MMG2D_outqua`'s part of the text: the `-- MESH QUALITY` line, the best, mean and
    /// worst quality, the shares above 0.12 and 0.5, and the histogram from the best bin
    /// down.
    fn write_qualities(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (nt, q) = (self.triangles, &self.quality);
        writeln!(f, "\n  -- MESH QUALITY   {nt}")?;
        writeln!(
            f,
            "     BEST   {:8.6}  AVRG.   {:8.6}  WRST.   {:8.6} ({})",
            q.best,
            q.mean,
            q.worst,
            q.worst_triangle + 1
        )?;
        writeln!(
            f,
            "     HISTOGRAMM:  {:6.2} % > 0.12",
            100.0 * (self.above_0_12 as f64 / nt as f64)
        )?;
        writeln!(
            f,
            "                  {:6.2} % >  0.5",
            100.0 * (self.above_0_5 as f64 / nt as f64)
        )?;
        let top = quality_bin(q.best);
        // MMG's loop runs from the best bin down to (int)(5 worst), so none when worst = 1
        let bottom = (5.0 * q.worst) as usize;
        for i in (bottom..=top).rev() {
            let n = self.quality_histogram[i];
            let lo = i as f64 / 5.0;
            writeln!(
                f,
                "     {lo:5.1} < Q < {:5.1}   {n:7}   {:6.2} %",
                lo + 0.2,
                percent_f32(n, nt)
            )?;
        }
        Ok(())
    }

    /// `MMG2D_prilen`'s part of the text: the `-- RESULTING EDGE LENGTHS` line, then, when
    /// there are interior edges, the mean, smallest and largest length, the near-unit
    /// line and the length histogram.
    fn write_lengths(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let ned = self.edges;
        writeln!(f, "\n  -- RESULTING EDGE LENGTHS  {ned}")?;
        let Some(l) = &self.length else {
            return Ok(());
        };
        writeln!(f, "     AVERAGE LENGTH         {:12.4}", l.mean)?;
        let [a, b] = l.shortest.map(|i| i + 1);
        writeln!(f, "     SMALLEST EDGE LENGTH   {:12.4}   {a:6} {b:6}", l.min)?;
        let [a, b] = l.longest.map(|i| i + 1);
        writeln!(f, "     LARGEST  EDGE LENGTH   {:12.4}   {a:6} {b:6} ", l.max)?;
        let (bd, hl) = (LENGTH_BOUNDS, self.length_histogram);
        if self.edges_near_unit > 0 {
            writeln!(
                f,
                "   {:6.2} < L <{:5.2}  {:8}   {:5.2} %  ",
                bd[2],
                bd[5],
                self.edges_near_unit,
                100.0 * self.edges_near_unit as f64 / ned as f64
            )?;
        }
        writeln!(f, "\n     HISTOGRAMM:")?;
        if hl[0] > 0 {
            writeln!(
                f,
                "     0.00 < L < 0.30  {:8}   {:5.2} %  ",
                hl[0],
                percent_f32(hl[0], ned)
            )?;
        }
        if l.max > 0.2 {
            for k in 2..9 {
                if hl[k - 1] > 0 {
                    writeln!(
                        f,
                        "   {:6.2} < L <{:5.2}  {:8}   {:5.2} %  ",
                        bd[k - 1],
                        bd[k],
                        hl[k - 1],
                        percent_f32(hl[k - 1], ned)
                    )?;
                }
            }
            if hl[8] > 0 {
                writeln!(
                    f,
                    "     5.   < L         {:8}   {:5.2} %  ",
                    hl[8],
                    percent_f32(hl[8], ned)
                )?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn length_bins_follow_mmg_s_comparisons() {
        let bins: Vec<Option<usize>> = [
            0.3,
            0.30001,
            0.6,
            0.65,
            LENGTH_BOUNDS[3],
            0.8,
            0.9,
            1.0,
            1.3,
            LENGTH_BOUNDS[6],
            2.0,
            5.0,
            f64::NAN,
        ]
        .into_iter()
        .map(length_bin)
        .collect();
        let expected = [0, 1, 1, 2, 9, 3, 3, 4, 5, 6, 7, 8, 8].map(|k| (k < 9).then_some(k));
        assert_eq!(bins, expected);
    }

    #[test]
    fn quality_bins_are_fifths_with_the_top_one_open() {
        let bins = [0.0, 0.19999, 0.2, 0.5, 0.8, 1.0, 1.3, -1.0, f64::NAN].map(quality_bin);
        assert_eq!(bins, [0, 0, 1, 2, 4, 4, 4, 0, 0]);
    }

    #[test]
    fn the_report_prints_like_mmg() {
        let edges = [([0, 1], 0.5), ([1, 2], 1.0), ([2, 0], 1.0), ([0, 3], 1.35)];
        let r = QualityReport::new(&edges, &[0.9, 0.7], 0);
        let text = r.to_string();
        let expected = "
  -- MESH QUALITY   2
     BEST   0.900000  AVRG.   0.800000  WRST.   0.700000 (2)
     HISTOGRAMM:  100.00 % > 0.12
                  100.00 % >  0.5
       0.8 < Q <   1.0         1    50.00 %
       0.6 < Q <   0.8         1    50.00 %

  -- RESULTING EDGE LENGTHS  4
     AVERAGE LENGTH               0.9625
     SMALLEST EDGE LENGTH         0.5000        1      2
     LARGEST  EDGE LENGTH         1.3500        1      4 
     0.60 < L < 1.30         2   50.00 %  

     HISTOGRAMM:
     0.30 < L < 0.60         1   25.00 %  
     0.90 < L < 1.30         2   50.00 %  
     1.30 < L < 1.41         1   25.00 %  
";
        assert_eq!(text, expected);
        assert_eq!(r.near_unit_share(), 0.5);
    }
}
