//! Parallel evaluation of many swings: one FMU instance per worker thread of
//! a rayon pool, each reused for every case that thread takes (and, for
//! controlled swings, a SwingController instance beside it).

use std::sync::Mutex;

use crate::simulation::case::SwingCase;
use crate::simulation::fmu::controller::{ControllerFile, ControllerInstance};
use crate::simulation::fmu::{FmuFile, FmuInstance};
use crate::simulation::sample::SwingTrajectory;
use crate::DriverError;
use rayon::prelude::*;

/// A thread pool with one FMU instance per thread.
pub struct Evaluator {
    pool: rayon::ThreadPool,
    instances: Vec<Mutex<FmuInstance>>,
    /// One controller instance per thread, when a controller FMU is loaded.
    controllers: Vec<Mutex<ControllerInstance>>,
}

impl Evaluator {
    /// `threads` workers (0: one per core), each with its own instance.
    pub fn new(fmu: &FmuFile, threads: usize) -> Result<Self, DriverError> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| DriverError::Usage(format!("cannot start the worker threads: {e}")))?;
        let instances = (0..pool.current_num_threads())
            .map(|_| fmu.instance().map(Mutex::new))
            .collect::<Result<_, _>>()?;
        Ok(Self {
            pool,
            instances,
            controllers: Vec::new(),
        })
    }

    /// [`Evaluator::new`], and a controller instance per thread for the
    /// controlled cases.
    pub fn with_controller(
        fmu: &FmuFile,
        controller: &ControllerFile,
        threads: usize,
    ) -> Result<Self, DriverError> {
        let mut evaluator = Self::new(fmu, threads)?;
        evaluator.controllers = (0..evaluator.threads())
            .map(|_| controller.instance().map(Mutex::new))
            .collect::<Result<_, _>>()?;
        Ok(evaluator)
    }

    /// Number of worker threads.
    pub fn threads(&self) -> usize {
        self.instances.len()
    }

    /// Simulates every case; results in the order of `cases`. The order in
    /// which threads take cases does not change any result: each case
    /// starts from the same restored FMU state.
    pub fn run_all(&self, cases: &[SwingCase]) -> Vec<Result<SwingTrajectory, DriverError>> {
        self.pool.install(|| {
            cases
                .par_iter()
                .map(|case| {
                    let worker = rayon::current_thread_index().unwrap_or(0);
                    let mut instance = lock(&self.instances[worker]);
                    match (&case.control, self.controllers.get(worker)) {
                        (Some(_), Some(c)) => instance.run_controlled(case, &mut lock(c)),
                        _ => instance.run(case),
                    }
                })
                .collect()
        })
    }
}

/// The guarded value, even if another thread panicked holding it (an
/// instance is reset before every case that needs it fresh).
fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    match m.lock() {
        Ok(guard) => guard,
        Err(poisoned) => poisoned.into_inner(),
    }
}
