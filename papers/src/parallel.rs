//! Studies run their rows and cases in parallel but fail as a sequential run would: with the
//! first failure in the order of the inputs, whichever thread met one first. (A parallel
//! `collect` into a `Result` keeps the error it happens to meet first, which can differ from
//! run to run.)

use rayon::iter::IndexedParallelIterator;

/// Every result in input order, or the first error in that order.
pub fn in_order<T: Send, E: Send>(
    results: impl IndexedParallelIterator<Item = Result<T, E>>,
) -> Result<Vec<T>, E> {
    let all: Vec<Result<T, E>> = results.collect();
    all.into_iter().collect()
}
