//! Time and iteration budgets: every planner's loop counts its iterations
//! against one, so no planner can hang, and the error says which limit ran out.

use std::time::{Duration, Instant};

/// Limits on one planning call.
#[derive(Clone, Debug)]
pub struct Budget {
    /// Most iterations (expansions, intermediate goals, steps) allowed.
    pub max_iterations: usize,
    /// Most wall-clock time allowed, if any.
    pub time_limit: Option<Duration>,
    started: Instant,
}

/// Which limit a planner ran past.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum BudgetExceeded {
    /// Iteration count exhausted.
    #[error("iteration budget of {0} exhausted")]
    Iterations(usize),
    /// Wall-clock time exhausted.
    #[error("time budget of {0:?} exhausted")]
    Time(Duration),
}

impl Budget {
    /// A budget starting now.
    pub fn new(max_iterations: usize, time_limit: Option<Duration>) -> Self {
        Budget {
            max_iterations,
            time_limit,
            started: Instant::now(),
        }
    }

    /// No practical limit (for benchmarks and conformance runs).
    pub fn unlimited() -> Self {
        Budget::new(usize::MAX, None)
    }

    /// Fail if the time limit (if any) has passed. For work that is not
    /// counted in iterations, such as rasterising a large configuration
    /// space, so that it too stops at the limit instead of running past it.
    pub fn check_time(&self) -> Result<(), BudgetExceeded> {
        match self.time_limit {
            Some(limit) if self.started.elapsed() > limit => Err(BudgetExceeded::Time(limit)),
            _ => Ok(()),
        }
    }

    /// Fail if `iterations` passes the limit, or (checked every 64 calls)
    /// the time is up.
    #[inline]
    pub fn check(&self, iterations: usize) -> Result<(), BudgetExceeded> {
        if iterations > self.max_iterations {
            return Err(BudgetExceeded::Iterations(self.max_iterations));
        }
        if let Some(limit) = self.time_limit {
            if iterations % 64 == 0 && self.started.elapsed() > limit {
                return Err(BudgetExceeded::Time(limit));
            }
        }
        Ok(())
    }
}
