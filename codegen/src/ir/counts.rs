//! What one call of a generated function costs, read off its instruction list.

/// How many floating-point operations a piece of generated code performs. Negations are
/// sign flips and are not counted; divisions count as multiplications; every call of
/// `sin`, `cos` or `sin_cos` counts once in `sin_cos_calls`, and so does every angle of a
/// `sin_cos_batch` call.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Counts {
    pub additions: usize,
    pub multiplications: usize,
    pub sin_cos_calls: usize,
}

impl Counts {
    /// Additions and multiplications together: what two forms of a function are compared by.
    pub fn flops(&self) -> usize {
        self.additions + self.multiplications
    }
}

impl std::ops::AddAssign for Counts {
    fn add_assign(&mut self, other: Counts) {
        self.additions += other.additions;
        self.multiplications += other.multiplications;
        self.sin_cos_calls += other.sin_cos_calls;
    }
}
