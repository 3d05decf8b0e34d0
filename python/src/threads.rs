//! The threads the native calls run on. Rayon's global pool does not survive `fork`: a child
//! process (a `ProcessPoolExecutor` worker, a Dask nanny's worker on Linux) inherits the pool's
//! bookkeeping but none of its threads, and its first parallel call would wait forever. So
//! every call runs in a pool this module owns, built again in each process that uses it;
//! the runtime's and the commands' own parallel loops run on it too (rayon uses the pool of
//! the thread it is called from).

use rayon::{ThreadPool, ThreadPoolBuilder};
use std::sync::{Arc, Mutex};

/// The pool and the process that built it.
static POOL: Mutex<Option<(u32, Arc<ThreadPool>)>> = Mutex::new(None);

/// `work` on this process's pool.
pub fn in_pool<R: Send>(work: impl FnOnce() -> R + Send) -> R {
    match pool() {
        Some(pool) => pool.install(work),
        // No threads could be started: the work runs on the calling thread alone.
        None => work(),
    }
}

fn pool() -> Option<Arc<ThreadPool>> {
    let process = std::process::id();
    let mut guard = POOL.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    if let Some((owner, pool)) = guard.as_ref()
        && *owner == process
    {
        return Some(pool.clone());
    }
    let pool = Arc::new(ThreadPoolBuilder::new().build().ok()?);
    *guard = Some((process, pool.clone()));
    Some(pool)
}

/// `work` without the GIL, on this process's pool: how every long native call runs.
pub fn detached<T: Send>(py: pyo3::Python<'_>, work: impl FnOnce() -> T + Send) -> T {
    py.detach(|| in_pool(work))
}
