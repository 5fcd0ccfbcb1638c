use std::fmt;

use nalgebra::SVector;

use super::{CheckOptions, KernelReport, Sample, Tolerances};
use crate::scalar::{Energy, Handwritten};

/// The derivative checks of many kernels, one [`KernelReport`] row each, printable as a table.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Report {
    /// One row per kernel, in the order they were added.
    pub rows: Vec<KernelReport>,
}

impl Report {
    /// An empty report.
    pub fn new() -> Self {
        Self::default()
    }

    /// Check a kernel with handwritten derivatives over `samples` and add its row.
    pub fn add_handwritten<E: Handwritten<N> + ?Sized, const N: usize>(
        &mut self,
        name: &str,
        energy: &E,
        samples: &[SVector<f64, N>],
        options: &CheckOptions,
    ) -> &mut Self {
        self.rows.push(KernelReport::handwritten(name, energy, samples, options));
        self
    }

    /// Check a kernel with handwritten derivatives at `samples`, each with its own options,
    /// and add its row (see [`KernelReport::handwritten_at`]).
    pub fn add_handwritten_at<E: Handwritten<N> + ?Sized, const N: usize>(
        &mut self,
        name: &str,
        energy: &E,
        samples: &[Sample<N>],
    ) -> &mut Self {
        self.rows.push(KernelReport::handwritten_at(name, energy, samples));
        self
    }

    /// Check a kernel whose parameter each sample sets, one energy per sample, and add its
    /// row (see [`KernelReport::handwritten_each`]).
    pub fn add_handwritten_each<E: Handwritten<N>, const N: usize>(
        &mut self,
        name: &str,
        samples: &[(E, Sample<N>)],
    ) -> &mut Self {
        self.rows.push(KernelReport::handwritten_each(name, samples));
        self
    }

    /// Check an energy without handwritten derivatives over `samples` and add its row.
    pub fn add_autodiff_only<E: Energy<N> + ?Sized, const N: usize>(
        &mut self,
        name: &str,
        energy: &E,
        samples: &[SVector<f64, N>],
        options: &CheckOptions,
    ) -> &mut Self {
        self.rows.push(KernelReport::autodiff_only(name, energy, samples, options));
        self
    }

    /// Whether every row is within `tolerances` (and there is at least one row).
    pub fn within(&self, tolerances: &Tolerances) -> bool {
        !self.rows.is_empty() && self.rows.iter().all(|row| row.within(tolerances))
    }

    /// The rows out of `tolerances`.
    pub fn failing(&self, tolerances: &Tolerances) -> Vec<&KernelReport> {
        self.rows.iter().filter(|row| !row.within(tolerances)).collect()
    }
}

/// An error as `1.2e-15`, or `-` when not computed.
fn error_cell(error: Option<f64>) -> String {
    error.map_or_else(|| "-".to_owned(), |e| format!("{e:.1e}"))
}

/// A time per call in nanoseconds, or `-` when not measured.
fn nanoseconds_cell(seconds: Option<f64>) -> String {
    seconds.map_or_else(|| "-".to_owned(), |s| format!("{:.0}", s * 1e9))
}

impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let width = self.rows.iter().map(|row| row.name.len()).chain([6]).max().unwrap_or(6);
        writeln!(
            f,
            "{:<width$}  {:>7}  {:>7}  {:>9}  {:>9}  {:>9}  {:>9}  {:>9}  {:>7}",
            "kernel", "samples", "fd at", "grad hw", "hess hw", "ad vs fd", "hw ns", "ad ns", "ad/hw"
        )?;
        writeln!(
            f,
            "{:<width$}  {:>7}  {:>7}  {:>9}  {:>9}  {:>9}  {:>9}  {:>9}  {:>7}",
            "", "", "", "vs ad", "vs ad", "", "grad+hess", "grad+hess", "speed"
        )?;
        for row in &self.rows {
            let speedup = row
                .handwritten_seconds_per_call
                .map_or_else(|| "-".to_owned(), |hw| format!("{:.1}x", row.autodiff_seconds_per_call / hw));
            writeln!(
                f,
                "{:<width$}  {:>7}  {:>7}  {:>9}  {:>9}  {:>9}  {:>9}  {:>9}  {:>7}",
                row.name,
                row.samples,
                row.finite_difference_samples,
                error_cell(row.worst_gradient_handwritten_vs_autodiff),
                error_cell(row.worst_hessian_handwritten_vs_autodiff),
                error_cell((row.finite_difference_samples > 0).then_some(row.worst_autodiff_vs_finite_difference)),
                nanoseconds_cell(row.handwritten_seconds_per_call),
                nanoseconds_cell(Some(row.autodiff_seconds_per_call)),
                speedup,
            )?;
        }
        Ok(())
    }
}
