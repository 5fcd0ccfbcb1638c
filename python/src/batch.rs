//! Many rollouts at once: `diffipc.rollout_many` and `diffipc.backward_many` run independent
//! simulations (or backward passes) in parallel on rayon's global pool with the GIL released.
//! Each simulation is advanced exactly as `Simulator.rollout` advances it, so the results are
//! those of running them one by one (what runs in parallel is whole simulations; each one's
//! arithmetic is unchanged).

use diffipc::sim::{Gradients, Rollout as CoreRollout, Simulator as CoreSimulator};
use pyo3::exceptions::{PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use rayon::prelude::*;

use crate::convert::{Count, to_py_err_with};
use crate::rollout::Rollout;
use crate::simulator::{Simulator, diagnostics_dict};

/// Runs `f` on a thread of rayon's global pool: one hand-over to the pool, after which the
/// parallel loops inside `f` (a simulation step has dozens) start from a pool thread and run
/// inline or are stolen, instead of each one waking the pool from the calling thread and
/// waiting for it. Inside the pool already (`rollout_many`), `f` just runs. Measured on a
/// cube of 64 vertices, RAYON_NUM_THREADS=1: 160 steps from Python took 2.3-2.5 s of CPU
/// called from the main thread against 1.9 s from a pool thread.
pub(crate) fn on_pool<T: Send>(f: impl FnOnce() -> T + Send) -> T {
    rayon::join(f, || ()).0
}

/// The items of a sequence argument (a list, a tuple, a numpy array along its first axis);
/// a string or a non-sequence is a TypeError naming `name`.
fn items<'py>(name: &str, obj: &Bound<'py, PyAny>) -> PyResult<Vec<Bound<'py, PyAny>>> {
    let not_a_sequence = || PyTypeError::new_err(format!("{name}: expected a list, got {}", type_name(obj)));
    if obj.is_instance_of::<PyString>() || obj.is_instance_of::<PyDict>() {
        return Err(not_a_sequence());
    }
    let len = obj.len().map_err(|_| not_a_sequence())?;
    (0..len).map(|i| obj.get_item(i)).collect()
}

/// One optional entry per item: None (every entry None) or a sequence of exactly `count`
/// entries, each None or a value.
fn per_item<'py>(
    name: &str,
    obj: Option<&Bound<'py, PyAny>>,
    count: usize,
) -> PyResult<Vec<Option<Bound<'py, PyAny>>>> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else { return Ok(vec![None; count]) };
    let entries = items(name, obj)?;
    if entries.len() != count {
        return Err(PyValueError::new_err(format!(
            "{name}: expected None or one entry (None or an array) per simulation, {count}, got {}",
            entries.len()
        )));
    }
    Ok(entries.into_iter().map(|e| (!e.is_none()).then_some(e)).collect())
}

fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type().name().map_or_else(|_| "?".to_owned(), |n| n.to_string())
}

/// `label`'s core error as the exception type [`to_py_err_with`] gives it, its message
/// prefixed by `label` and followed by `tail`.
fn labelled(label: &str, error: diffipc::Error, tail: &str) -> PyErr {
    let message = format!("{label}: {error}{tail}");
    to_py_err_with(&error, message)
}

/// One simulation's share of `rollout_many`.
struct Job<'a> {
    sim: &'a mut CoreSimulator,
    forces: Vec<Vec<f64>>,
    rollout: CoreRollout,
    /// The step (0-based, of this call) that failed, and why.
    failure: Option<(usize, diffipc::Error)>,
}

/// Advances every simulation of `sims` (a list of `diffipc.Simulator`, each object at most
/// once) by `num_steps` steps in parallel, each as `sim.rollout(num_steps, forces[i])` would,
/// and returns their `diffipc.Rollout`s in order. The simulations run on rayon's global pool
/// (RAYON_NUM_THREADS threads, default one per core) with the GIL released; the results are
/// bit for bit those of the Python loop `[s.rollout(num_steps, f) for s, f in zip(sims,
/// forces)]` (only the diagnostics' wall-clock `seconds` differ).
///
/// `forces`: None (every simulation its held `external_forces`) or a list with one entry per
/// simulation, None or a (num_steps, N_i, 3) array. `progress`: one tqdm bar over all steps of
/// all simulations (None: when the total is >= 100 and stderr is a terminal).
///
/// Errors name the simulation: a bad argument is a ValueError (TypeError for a non-Simulator)
/// before any step; the same Simulator object twice is a ValueError. If steps fail, the others
/// still run to the end; then the first failure's exception (RuntimeError for a step that did
/// not converge) names every failed simulation, and its `rollouts` attribute holds every
/// simulation's Rollout of the steps it took: a failed simulation holds its last good state
/// (where its rollout ends), the others their final states.
#[pyfunction]
#[pyo3(signature = (sims, num_steps, forces = None, progress = None))]
pub fn rollout_many(
    py: Python<'_>,
    sims: &Bound<'_, PyAny>,
    num_steps: Count,
    forces: Option<&Bound<'_, PyAny>>,
    progress: Option<bool>,
) -> PyResult<Vec<Rollout>> {
    let num_steps = num_steps.0;
    let handles = items("sims", sims)?
        .iter()
        .enumerate()
        .map(|(i, s)| {
            s.cast::<Simulator>().cloned().map_err(|_| {
                PyTypeError::new_err(format!("sims[{i}]: expected a diffipc.Simulator, got {}", type_name(s)))
            })
        })
        .collect::<PyResult<Vec<_>>>()?;
    for (j, b) in handles.iter().enumerate() {
        if let Some(i) = handles[..j].iter().position(|a| a.is(b)) {
            return Err(PyValueError::new_err(format!(
                "sims: sims[{i}] and sims[{j}] are the same Simulator object; each entry must be its own \
                 simulation (copy.deepcopy or pickle one to run it twice)"
            )));
        }
    }
    let mut refs = handles
        .iter()
        .enumerate()
        .map(|(i, s)| {
            s.try_borrow_mut()
                .map_err(|_| PyRuntimeError::new_err(format!("sims[{i}]: the Simulator is in use elsewhere")))
        })
        .collect::<PyResult<Vec<_>>>()?;
    let forces = per_item("forces", forces, refs.len())?
        .iter()
        .zip(&refs)
        .enumerate()
        .map(|(i, (f, sim))| sim.read_step_forces(&format!("forces[{i}]"), f.as_ref(), num_steps))
        .collect::<PyResult<Vec<_>>>()?;

    let helpers = py.import("diffipc._frames")?;
    let bar = helpers.call_method1("progress_bar", (num_steps * refs.len(), progress))?;
    let bar = (!bar.is_none()).then(|| bar.unbind());

    let mut jobs: Vec<Job<'_>> = refs
        .iter_mut()
        .zip(forces)
        .map(|(sim, forces)| {
            let rollout = sim.inner.empty_rollout();
            Job { sim: &mut sim.inner, forces, rollout, failure: None }
        })
        .collect();
    py.detach(|| {
        jobs.par_iter_mut().for_each(|job| {
            for (t, f) in job.forces.iter().enumerate() {
                if let Err(e) = job.sim.extend_rollout(&mut job.rollout, f) {
                    job.failure = Some((t, e));
                    break;
                }
                if let Some(bar) = &bar {
                    // A display error is dropped: raising it would discard the rollouts of
                    // simulations already advanced.
                    Python::attach(|py| drop(bar.bind(py).call_method1("update", (1,))));
                }
            }
        })
    });
    if let Some(bar) = &bar {
        drop(bar.bind(py).call_method0("close"));
    }

    let mut failures = Vec::new();
    let mut records = Vec::with_capacity(jobs.len());
    for (i, job) in jobs.into_iter().enumerate() {
        if let Some((t, e)) = job.failure {
            failures.push((i, t, e));
        }
        records.push(job.rollout);
    }
    let mut rollouts = Vec::with_capacity(records.len());
    for (sim, rollout) in refs.iter().zip(records) {
        let list = PyList::empty(py);
        for d in &rollout.diagnostics {
            list.append(diagnostics_dict(py, d)?)?;
        }
        rollouts.push(sim.wrap_rollout(py, rollout, list)?);
    }
    if failures.is_empty() {
        return Ok(rollouts);
    }
    let failed: Vec<String> = failures.iter().map(|(i, t, _)| format!("sims[{i}] at step {t}")).collect();
    let (i, t, error) = failures.swap_remove(0);
    let tail = format!(
        " (step {t} of {num_steps}; failed: {}; each failed simulation holds its last good state, the other {} \
         ran all {num_steps} steps and hold their final states; the exception's `rollouts` attribute has every \
         simulation's Rollout of the steps it took)",
        failed.join(", "),
        refs.len() - failed.len(),
    );
    let err = labelled(&format!("sims[{i}]"), error, &tail);
    drop(refs);
    err.value(py).setattr("rollouts", rollouts)?;
    Err(err)
}

/// The backward passes of many rollouts in parallel (rayon's global pool, GIL released):
/// entry i is `rollouts[i].backward(dloss_dpositions[i], dloss_dvelocities[i])`, bit for bit.
/// `dloss_dpositions`, `dloss_dvelocities`: None (zero for every rollout) or a list with one
/// entry per rollout, None or an array shaped like that rollout's positions. The same Rollout
/// may appear more than once (a backward pass only reads it). Errors name the rollout: bad
/// input is a ValueError before any work; a failed solve (RuntimeError) names the first
/// rollout that failed and discards the other results.
#[pyfunction]
#[pyo3(signature = (rollouts, dloss_dpositions = None, dloss_dvelocities = None))]
pub fn backward_many<'py>(
    py: Python<'py>,
    rollouts: &Bound<'py, PyAny>,
    dloss_dpositions: Option<&Bound<'py, PyAny>>,
    dloss_dvelocities: Option<&Bound<'py, PyAny>>,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let refs = items("rollouts", rollouts)?
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let r = r.cast::<Rollout>().map_err(|_| {
                PyTypeError::new_err(format!("rollouts[{i}]: expected a diffipc.Rollout, got {}", type_name(r)))
            })?;
            r.try_borrow()
                .map_err(|_| PyRuntimeError::new_err(format!("rollouts[{i}]: the Rollout is in use elsewhere")))
        })
        .collect::<PyResult<Vec<_>>>()?;
    let dx = per_item("dloss_dpositions", dloss_dpositions, refs.len())?;
    let dv = per_item("dloss_dvelocities", dloss_dvelocities, refs.len())?;
    let mut jobs = Vec::with_capacity(refs.len());
    for (i, r) in refs.iter().enumerate() {
        let x = r.read_adjoint(&format!("dloss_dpositions[{i}]"), dx[i].as_ref())?;
        let v = r.read_adjoint(&format!("dloss_dvelocities[{i}]"), dv[i].as_ref())?;
        jobs.push((&r.inner, x, v));
    }
    let results: Vec<diffipc::Result<Gradients>> =
        py.detach(|| jobs.par_iter().map(|(rollout, x, v)| rollout.backward(x, v)).collect());
    refs.iter()
        .zip(results)
        .enumerate()
        .map(|(i, (r, g))| match g {
            Ok(g) => r.gradients_dict(py, g),
            Err(e) => Err(labelled(&format!("rollouts[{i}]"), e, " (the other results are discarded)")),
        })
        .collect()
}

/// Registers this file's functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(rollout_many, m)?)?;
    m.add_function(wrap_pyfunction!(backward_many, m)?)?;
    Ok(())
}
