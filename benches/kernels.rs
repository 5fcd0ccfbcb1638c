//! Handwritten vs autodiff derivatives of every kernel, and PSD projection of local Hessians.
//!
//! `cargo bench --bench kernels`. Adding a kernel is one `bench_kernel` line in `kernels`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use diffipc::barrier::{
    BarrierEnergy, ClampedLogBarrier, ClampedLogSqBarrier, CubicBarrier, NormalizedClampedLogBarrier,
    TwoStageBarrier,
};
use diffipc::linalg::{PSDProjectionMethod, project_to_psd};
use diffipc::scalar::{Handwritten, autodiff_gradient, autodiff_hessian};
use diffipc::verify::samples::SampleRng;
use nalgebra::{DMatrix, SMatrix, SVector};

/// Benchmark the four derivative paths of `kernel` at `x`, grouped under `name`.
fn bench_kernel<E: Handwritten<N>, const N: usize>(c: &mut Criterion, name: &str, kernel: &E, x: SVector<f64, N>) {
    let mut group = c.benchmark_group(name);
    group.bench_function("handwritten gradient", |b| b.iter(|| kernel.gradient(black_box(&x))));
    group.bench_function("handwritten hessian", |b| b.iter(|| kernel.hessian(black_box(&x))));
    group.bench_function("autodiff gradient", |b| b.iter(|| autodiff_gradient(kernel, black_box(&x))));
    group.bench_function("autodiff hessian", |b| b.iter(|| autodiff_hessian(kernel, black_box(&x))));
    group.finish();
}

const DHAT: f64 = 1e-3;

fn kernels(c: &mut Criterion) {
    let d = SVector::<f64, 1>::new(0.3 * DHAT);
    bench_kernel(c, "clamped log barrier", &BarrierEnergy::new(ClampedLogBarrier, DHAT), d);
    bench_kernel(c, "normalized clamped log barrier", &BarrierEnergy::new(NormalizedClampedLogBarrier, DHAT), d);
    bench_kernel(c, "clamped log squared barrier", &BarrierEnergy::new(ClampedLogSqBarrier, DHAT), d);
    bench_kernel(c, "cubic barrier", &BarrierEnergy::new(CubicBarrier, DHAT), d);
    bench_kernel(c, "two-stage barrier", &BarrierEnergy::new(TwoStageBarrier, DHAT), d);
}

/// A random symmetric indefinite `N x N` matrix.
fn symmetric<const N: usize>(rng: &mut SampleRng) -> SMatrix<f64, N, N> {
    let a = SMatrix::<f64, N, N>::from_fn(|_, _| rng.uniform(-1.0, 1.0));
    a + a.transpose()
}

fn psd_projection(c: &mut Criterion) {
    let mut rng = SampleRng::new(1);
    let mut group = c.benchmark_group("project_to_psd clamp");
    let a6 = symmetric::<6>(&mut rng);
    let a9 = symmetric::<9>(&mut rng);
    let a12 = symmetric::<12>(&mut rng);
    let d12 = DMatrix::from_column_slice(12, 12, a12.as_slice());
    group.bench_function("6x6", |b| b.iter(|| project_to_psd(black_box(&a6), PSDProjectionMethod::Clamp)));
    group.bench_function("9x9", |b| b.iter(|| project_to_psd(black_box(&a9), PSDProjectionMethod::Clamp)));
    group.bench_function("12x12", |b| b.iter(|| project_to_psd(black_box(&a12), PSDProjectionMethod::Clamp)));
    group.bench_function("12x12 dynamic", |b| b.iter(|| project_to_psd(black_box(&d12), PSDProjectionMethod::Clamp)));
    group.finish();
}

criterion_group!(benches, kernels, psd_projection);
criterion_main!(benches);
