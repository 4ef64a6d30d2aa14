//! Signal statistics and spectra of simulated (or measured) time series.

use rustfft::{FftPlanner, num_complex::Complex};

/// Root mean square `sqrt(Σ x² / n)`; 0 for an empty signal.
pub fn rms(x: &[f64]) -> f64 {
    let mut squares = OnlineSum::default();
    let one_column = squares.extend([x], |_, v| v * v);
    debug_assert!(one_column.is_ok(), "one column has one length");
    squares.mean(0).sqrt()
}

/// Arithmetic mean `Σ x / n`; 0 for an empty signal.
pub fn mean(x: &[f64]) -> f64 {
    let mut sum = OnlineSum::default();
    let one_column = sum.extend([x], |_, v| v);
    debug_assert!(one_column.is_ok(), "one column has one length");
    sum.mean(0)
}

/// `Σ x_i` of `M` streams that advance together (one value of each per sample), each in four
/// interleaved partial sums (`x_i` goes to sum `i mod 4`; a last incomplete group of up to three
/// values is added on its own): four independent additions per value instead of one chain (a
/// running sum over a 30 s record is latency-bound), and a smaller rounding error than one
/// running sum. Values arrive one sample at a time, so statistics of a run are computed as it
/// runs, in constant memory; the streams share one count, so a sample of `M` values costs one
/// group check, not `M`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OnlineSums<const M: usize> {
    /// `partial[k][m]`: partial sum `k` of stream `m`.
    partial: [[f64; M]; 4],
    /// The samples of the group not yet added to `partial`.
    pending: [[f64; M]; 4],
    count: usize,
}

/// One stream's [`OnlineSums`].
pub type OnlineSum = OnlineSums<1>;

impl<const M: usize> Default for OnlineSums<M> {
    fn default() -> Self {
        Self { partial: [[0.0; M]; 4], pending: [[0.0; M]; 4], count: 0 }
    }
}

impl<const M: usize> OnlineSums<M> {
    /// Adds one sample: a value of each stream.
    #[inline(always)]
    pub fn push(&mut self, values: [f64; M]) {
        let slot = self.count % 4;
        self.pending[slot] = values;
        self.count += 1;
        if slot == 3 {
            for (partial, pending) in self.partial.iter_mut().zip(&self.pending) {
                for (p, v) in partial.iter_mut().zip(pending) {
                    *p += v;
                }
            }
        }
    }

    /// The sum of stream `m` so far.
    pub fn sum(&self, m: usize) -> f64 {
        let tail: f64 = self.pending[..self.count % 4].iter().map(|sample| sample[m]).sum();
        let p = |k: usize| self.partial[k][m];
        (p(0) + p(1)) + (p(2) + p(3)) + tail
    }

    /// How many samples were added.
    pub fn count(&self) -> usize {
        self.count
    }

    /// The sum of stream `m` over the count; 0 before any sample.
    pub fn mean(&self, m: usize) -> f64 {
        if self.count == 0 { 0.0 } else { self.sum(m) / self.count as f64 }
    }
}

impl<const M: usize> OnlineSums<M> {
    /// Adds the samples of `M` columns of one length, stream `m` taking `term(m, x)` of each value
    /// `x` of column `m`: the same sums as [`OnlineSums::push`] of each sample, with the whole
    /// groups of four of each column added straight into its partial sums. Fails, adding
    /// nothing, when the columns' lengths differ.
    #[inline]
    pub fn extend(
        &mut self,
        columns: [&[f64]; M],
        term: impl Fn(usize, f64) -> f64,
    ) -> Result<(), ColumnLengths> {
        let len = columns.first().map_or(0, |c| c.len());
        if columns.iter().any(|c| c.len() != len) {
            return Err(ColumnLengths);
        }
        let sample = |n: usize| core::array::from_fn(|m| term(m, columns[m][n]));
        let lead = ((4 - self.count % 4) % 4).min(len);
        for n in 0..lead {
            self.push(sample(n));
        }
        let groups = (len - lead) / 4;
        for (m, column) in columns.iter().enumerate() {
            for group in column[lead..lead + 4 * groups].chunks_exact(4) {
                for (partial, &x) in self.partial.iter_mut().zip(group) {
                    partial[m] += term(m, x);
                }
            }
        }
        self.count += 4 * groups;
        for n in lead + 4 * groups..len {
            self.push(sample(n));
        }
        Ok(())
    }
}

/// [`OnlineSums::extend`] was handed columns of different lengths.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ColumnLengths;

/// Largest absolute value; 0 for an empty signal.
pub fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// One-sided amplitude spectrum of `x` sampled at `fs` (Hz): frequencies `k fs / n` (Hz) and
/// amplitudes `|X_k| · 2 / n` (`/ n` at 0 Hz and Nyquist), in the unit of `x` — a sine of
/// amplitude `A` at a bin frequency shows as `A` (rectangular window, mean removed).
pub fn amplitude_spectrum(x: &[f64], fs: f64) -> (Vec<f64>, Vec<f64>) {
    let n = x.len();
    if n == 0 {
        return (Vec::new(), Vec::new());
    }
    let mean = mean(x);
    let mut buffer: Vec<Complex<f64>> = x.iter().map(|&v| Complex::new(v - mean, 0.0)).collect();
    FftPlanner::new().plan_fft_forward(n).process(&mut buffer);
    let bins = n / 2 + 1;
    let frequencies = (0..bins).map(|k| k as f64 * fs / n as f64).collect();
    let amplitudes = (0..bins)
        .map(|k| {
            let scale = if k == 0 || (n.is_multiple_of(2) && k == n / 2) { 1.0 } else { 2.0 };
            buffer[k].norm() * scale / n as f64
        })
        .collect();
    (frequencies, amplitudes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rms_of_a_sine_is_amplitude_over_root_two() {
        let x: Vec<f64> = (0..1000)
            .map(|n| 3.0 * (core::f64::consts::TAU * 5.0 * n as f64 / 1000.0).sin())
            .collect();
        assert!((rms(&x) - 3.0 / 2f64.sqrt()).abs() < 1e-12);
        assert!(mean(&x).abs() < 1e-12);
        assert_eq!(max_abs(&[-4.0, 2.0]), 4.0);
        assert_eq!(rms(&[]), 0.0);
        // every length modulo the four partial sums
        for n in 1..9 {
            let ones = vec![-2.0; n];
            assert_eq!((rms(&ones), mean(&ones)), (2.0, -2.0), "n = {n}");
        }
    }

    /// The streamed sum equals the four-way partial sums computed over the whole slice (the
    /// reference written out here), bit for bit, for every length modulo 4.
    #[test]
    fn online_sum_is_the_four_way_partial_sum() {
        let x: Vec<f64> = (0..41).map(|n| ((n * 7919) % 101) as f64 / 13.0 - 3.0).collect();
        for len in 0..x.len() {
            let v = &x[..len];
            let groups = len / 4;
            let mut partial = [0.0f64; 4];
            for g in 0..groups {
                for j in 0..4 {
                    partial[j] += v[4 * g + j];
                }
            }
            let tail: f64 = v[4 * groups..].iter().sum();
            let reference = (partial[0] + partial[1]) + (partial[2] + partial[3]) + tail;
            let mut online = OnlineSum::default();
            v.iter().for_each(|&value| online.push([value]));
            assert_eq!(online.sum(0).to_bits(), reference.to_bits(), "length {len}");
            // Beside other streams: each stream's sum is its own.
            let mut three = OnlineSums::<3>::default();
            v.iter().for_each(|&value| three.push([-1.0, value, 1e300]));
            assert_eq!(three.sum(1).to_bits(), reference.to_bits(), "length {len}, beside others");
            assert_eq!((three.sum(0), three.count()), (-(len as f64), len));
            // Columns of different lengths are refused, and nothing is added.
            assert_eq!(three.extend([v, v, &x], |_, x| x), Err(ColumnLengths));
            assert_eq!(three.count(), len);
            // The same from slices, split anywhere.
            for split in 0..=len {
                let mut pieces = OnlineSums::<2>::default();
                pieces
                    .extend([&v[..split], &v[..split]], |m, x| if m == 0 { x } else { -x })
                    .unwrap();
                pieces
                    .extend([&v[split..], &v[split..]], |m, x| if m == 0 { x } else { -x })
                    .unwrap();
                assert_eq!(pieces.sum(0).to_bits(), reference.to_bits(), "{len} split at {split}");
                assert_eq!(pieces.sum(1), -reference, "{len}, negated");
                assert_eq!(pieces.count(), len);
            }
        }
    }

    #[test]
    fn spectrum_shows_a_bin_centred_sine_at_its_amplitude() {
        let fs = 200.0;
        let x: Vec<f64> = (0..2000)
            .map(|n| 1.0 + 0.7 * (core::f64::consts::TAU * 12.5 * n as f64 / fs).cos())
            .collect();
        let (f, a) = amplitude_spectrum(&x, fs);
        let k = f.iter().position(|&v| (v - 12.5).abs() < 1e-9).unwrap();
        assert!((a[k] - 0.7).abs() < 1e-9);
        assert!(a[0].abs() < 1e-9, "mean removed");
        let others: f64 = a.iter().enumerate().filter(|&(i, _)| i != k).map(|(_, v)| v).sum();
        assert!(others < 1e-9);
    }
}
