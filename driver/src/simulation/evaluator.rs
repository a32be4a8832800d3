//! Parallel evaluation of many swings: one FMU instance per worker thread of
//! a rayon pool, each reused for every case that thread takes.

use std::sync::Mutex;

use crate::simulation::case::SwingCase;
use crate::simulation::fmu::{FmuFile, FmuInstance};
use crate::simulation::sample::SwingTrajectory;
use crate::DriverError;
use rayon::prelude::*;

/// A thread pool with one FMU instance per thread.
pub struct Evaluator {
    pool: rayon::ThreadPool,
    instances: Vec<Mutex<FmuInstance>>,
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
        Ok(Self { pool, instances })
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
                    let mut instance = match self.instances[worker].lock() {
                        Ok(guard) => guard,
                        Err(poisoned) => poisoned.into_inner(),
                    };
                    instance.run(case)
                })
                .collect()
        })
    }
}
