//! A choice among the barriers of this module, itself a [`Barrier`].

use super::{
    Barrier, ClampedLogBarrier, ClampedLogSqBarrier, CubicBarrier, NormalizedClampedLogBarrier, TwoStageBarrier,
};
use crate::scalar::Scalar;

/// One of the five barriers, chosen at run time (the clamped log barrier by default); it
/// forwards every call to the barrier it names.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum BarrierKind {
    /// [`ClampedLogBarrier`].
    #[default]
    ClampedLog,
    /// [`NormalizedClampedLogBarrier`].
    NormalizedClampedLog,
    /// [`ClampedLogSqBarrier`].
    ClampedLogSq,
    /// [`CubicBarrier`].
    Cubic,
    /// [`TwoStageBarrier`].
    TwoStage,
}

macro_rules! dispatch {
    ($self:ident, $method:ident($($arg:expr),*)) => {
        match $self {
            BarrierKind::ClampedLog => ClampedLogBarrier.$method($($arg),*),
            BarrierKind::NormalizedClampedLog => NormalizedClampedLogBarrier.$method($($arg),*),
            BarrierKind::ClampedLogSq => ClampedLogSqBarrier.$method($($arg),*),
            BarrierKind::Cubic => CubicBarrier.$method($($arg),*),
            BarrierKind::TwoStage => TwoStageBarrier.$method($($arg),*),
        }
    };
}

impl Barrier for BarrierKind {
    #[inline(always)]
    fn value<D: Scalar>(&self, d: D, dhat: f64) -> D {
        dispatch!(self, value(d, dhat))
    }
    #[inline(always)]
    fn first_derivative(&self, d: f64, dhat: f64) -> f64 {
        dispatch!(self, first_derivative(d, dhat))
    }
    #[inline]
    fn second_derivative(&self, d: f64, dhat: f64) -> f64 {
        dispatch!(self, second_derivative(d, dhat))
    }
    #[inline(always)]
    fn value_and_first_derivative(&self, d: f64, dhat: f64) -> (f64, f64) {
        dispatch!(self, value_and_first_derivative(d, dhat))
    }
    fn units(&self, dhat: f64) -> f64 {
        dispatch!(self, units(dhat))
    }
}
