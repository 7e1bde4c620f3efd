//! Batch runs: a spec of scenarios × policies × depths × seeds expanded into
//! jobs in a fixed order, run by worker processes (libsumo is one simulation
//! per process), every finished row appended to a journal at once, the final
//! CSV written in job order whatever the number of workers.

pub mod journal;
pub mod pool;
pub mod run;
pub mod spec;
pub mod worker;
