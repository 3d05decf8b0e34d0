//! Many states per call: `mass_matrix_and_bias` of both papers' models over 1,024 different
//! states, one call per state (the generated function itself, `*_into` writing each state's
//! output into its place in the caller's buffer as the batch does, and through the interface;
//! and, as this benchmark did until 2026-12-25, into one small buffer reused)
//! against one `mass_matrix_and_bias_batch` call for all of them (the generated `*_lanes`
//! function, four states per call). Per-state times, and the batch's share of the one-state
//! call as the median (10th–90th percentile) of 101 interleaved pairs, since this shared
//! machine's speed drifts. Then the interpreter's batch (four states per run of a program)
//! against its one call per state. With `--features chain-benchmarks`, the planar chains of
//! 4 to 20 links in both angle styles the same way as the papers' models. And paper A's
//! closed form (its stance phase's reactions and torques, what inverse dynamics along a
//! motion evaluates) the same way: the generated one-state functions against one batch each.

use criterion::{Criterion, criterion_group, criterion_main};
use exo_generated::{garcia2023_exoskeleton as paper_a, lavrovsky2014_biped as paper_b};
use exo_interface::Model;
use std::hint::black_box;
use std::time::Instant;

const STATES: usize = 1024;

/// `count` different states of `n` coordinates and rates, one after another.
fn states(count: usize, n: usize) -> (Vec<f64>, Vec<f64>) {
    let value = |k: usize, scale: f64| scale * (0.37 * k as f64).sin() + 0.05 * (k % n) as f64;
    (
        (0..count * n).map(|k| value(k, 2.5)).collect(),
        (0..count * n).map(|k| value(k + 11, 1.5)).collect(),
    )
}

/// The generated one-state function: (q, q̇) into M row by row, then h.
type OneState<'m> = Box<dyn Fn(&[f64], &[f64], &mut [f64]) + 'm>;

/// The three ways to evaluate every state, each giving nanoseconds per state.
struct Ways<'m> {
    model: &'m dyn Model,
    /// The generated one-state function, called once per state.
    direct: OneState<'m>,
    q: Vec<f64>,
    qd: Vec<f64>,
    out: Vec<f64>,
}

impl Ways<'_> {
    fn n(&self) -> usize {
        self.model.info().coordinates.len()
    }

    fn time(&mut self, mut run: impl FnMut(&mut Self)) -> f64 {
        let start = Instant::now();
        run(self);
        start.elapsed().as_nanos() as f64 / STATES as f64
    }

    /// One call per state, each state's M and h written into its place in one buffer for all
    /// the states, as the batch writes them (for the 20-link chains, 4 MB).
    fn direct(&mut self) -> f64 {
        let mut out = std::mem::take(&mut self.out);
        let time = self.time(|ways| {
            let n = ways.n();
            let states = ways.q.chunks_exact(n).zip(ways.qd.chunks_exact(n));
            for ((q, qd), state_out) in states.zip(out.chunks_exact_mut(n * n + n)) {
                (ways.direct)(black_box(q), black_box(qd), state_out);
            }
            black_box(&out);
        });
        self.out = out;
        time
    }

    /// One call per state into one small buffer, reused, which stays in the nearest cache
    /// (how this benchmark measured the one call until 2026-12-25).
    fn direct_reused(&mut self) -> f64 {
        self.time(|ways| {
            let n = ways.n();
            let mut out = vec![0.0; n * n + n];
            for (q, qd) in ways.q.chunks_exact(n).zip(ways.qd.chunks_exact(n)) {
                (ways.direct)(black_box(q), black_box(qd), &mut out);
                black_box(&out);
            }
        })
    }

    /// One call per state through the interface, into each state's place as [`Self::direct`].
    fn interface(&mut self) -> f64 {
        let mut out = std::mem::take(&mut self.out);
        let time = self.time(|ways| {
            let n = ways.n();
            let states = ways.q.chunks_exact(n).zip(ways.qd.chunks_exact(n));
            for ((q, qd), state_out) in states.zip(out.chunks_exact_mut(n * n + n)) {
                let (mass, bias) = state_out.split_at_mut(n * n);
                ways.model
                    .mass_matrix_and_bias(black_box(q), black_box(qd), mass, bias)
                    .expect("runs");
            }
            black_box(&out);
        });
        self.out = out;
        time
    }

    fn batch(&mut self) -> f64 {
        let mut out = std::mem::take(&mut self.out);
        let time = self.time(|ways| {
            ways.model
                .mass_matrix_and_bias_batch(black_box(&ways.q), black_box(&ways.qd), &mut out)
                .expect("runs");
            black_box(&out);
        });
        self.out = out;
        time
    }
}

fn ways<'m>(model: &'m dyn Model, direct: OneState<'m>) -> Ways<'m> {
    let n = model.info().coordinates.len();
    let (q, qd) = states(STATES, n);
    Ways { model, direct, q, qd, out: vec![0.0; STATES * (n * n + n)] }
}

/// A generated module's one-state `mass_matrix_and_bias_into` at its file's parameters,
/// writing M and h into the caller's buffer as the batch does, as a [`OneState`].
macro_rules! one_state {
    ($module:path) => {{
        use $module as module;
        const N: usize = module::N;
        let p = module::Params::default();
        Box::new(move |q: &[f64], qd: &[f64], out: &mut [f64]| {
            let (q, qd) = (q.try_into().expect("n values"), qd.try_into().expect("n values"));
            let (mass, bias) = out.split_at_mut(N * N);
            let mass: &mut [[f64; N]; N] = mass.as_chunks_mut().0.try_into().expect("n rows");
            module::mass_matrix_and_bias_into(&p, q, qd, mass, bias.try_into().expect("n values"))
        }) as OneState<'static>
    }};
}

/// Interleaved runs of each way of evaluating the states.
const RUNS: usize = 101;

/// The median time of each way over the runs.
fn medians<const K: usize>(runs: &[[f64; K]]) -> [f64; K] {
    std::array::from_fn(|way| {
        let mut times: Vec<f64> = runs.iter().map(|run| run[way]).collect();
        times.sort_by(f64::total_cmp);
        times[times.len() / 2]
    })
}

/// The share of way `way` in way `of`, run by run: "median (10th–90th percentile)".
fn share<const K: usize>(runs: &[[f64; K]], way: usize, of: usize) -> String {
    let mut shares: Vec<f64> = runs.iter().map(|run| run[way] / run[of]).collect();
    shares.sort_by(f64::total_cmp);
    let at = |percent: usize| shares[(shares.len() - 1) * percent / 100];
    format!("{:.2} (10th–90th {:.2}–{:.2})", at(50), at(10), at(90))
}

fn paired(name: &str, ways: &mut Ways<'_>) {
    let runs: Vec<[f64; 4]> = (0..RUNS)
        .map(|_| [ways.direct(), ways.interface(), ways.batch(), ways.direct_reused()])
        .collect();
    let [direct, interface, batch, reused] = medians(&runs);
    println!(
        "  {name}: one call {direct:.1} ns (through the interface {interface:.1} ns; into one reused buffer {reused:.1} ns), batched {batch:.1} ns per state: {} of the one-state call ({} of the one call into one reused buffer)",
        share(&runs, 2, 0),
        share(&runs, 2, 3)
    );
}

/// The interpreter the same way: one call per state against one batch, both through the
/// interface (the batch runs each program on four states at once).
fn interpreted(name: &str, text: &str) {
    let file = exo_model_spec::load_str(text, &format!("{name}.yaml")).expect("loads");
    let model = exo_codegen::interpret::Interpreted::new(&file).expect("interprets");
    let mut ways = ways(&model, Box::new(|_: &[f64], _: &[f64], _: &mut [f64]| {}));
    let runs: Vec<[f64; 2]> = (0..RUNS).map(|_| [ways.interface(), ways.batch()]).collect();
    let [one, batch] = medians(&runs);
    println!(
        "  {name}, interpreted: one call {one:.1} ns, batched {batch:.1} ns per state: {} of the one-state call",
        share(&runs, 1, 0)
    );
}

/// Paper A's stance closed form over [`STATES`] states: the generated `reactions` and
/// `torques` once per state against one batch of each through the interface (their
/// `*_lanes` versions), as [`paired`] does for `mass_matrix_and_bias`.
fn closed_form_paired() {
    use exo_interface::{Function, PhaseFunction};
    let model = paper_a::Model::default();
    let p = paper_a::Params::default();
    let n = paper_a::N;
    let (q, qd) = states(STATES, n);
    let (qdd, _) = states(STATES + 1, n);
    let qdd = &qdd[n..];
    let phase = model.info().phase("stance").expect("a stance phase");
    let [reactions, torques] =
        [PhaseFunction::Reactions, PhaseFunction::Torques].map(|f| Function::Phase(phase, f));
    let (mut reaction_out, mut torque_out) = (vec![0.0; 3 * STATES], vec![0.0; 3 * STATES]);
    let per_state = |start: Instant| start.elapsed().as_nanos() as f64 / STATES as f64;
    let direct = || {
        let start = Instant::now();
        let (mut reactions, mut torques) = ([0.0; 3], [0.0; 3]);
        for ((q, qd), qdd) in q.chunks_exact(n).zip(qd.chunks_exact(n)).zip(qdd.chunks_exact(n)) {
            let [q, qd, qdd]: [&[f64; 6]; 3] =
                [q, qd, qdd].map(|values| values.try_into().expect("n values"));
            let [q, qd, qdd] = [q, qd, qdd].map(black_box);
            paper_a::stance::reactions_into(&p, q, qd, qdd, &mut reactions);
            paper_a::stance::torques_into(&p, q, qd, qdd, &mut torques);
            black_box((&reactions, &torques));
        }
        per_state(start)
    };
    let interface = || {
        let start = Instant::now();
        let (mut reactions, mut torques) = ([0.0; 3], [0.0; 3]);
        for ((q, qd), qdd) in q.chunks_exact(n).zip(qd.chunks_exact(n)).zip(qdd.chunks_exact(n)) {
            let state = [black_box(q), black_box(qd), black_box(qdd)];
            model.closed_form(phase, state, &mut reactions, &mut torques).expect("runs");
            black_box((&reactions, &torques));
        }
        per_state(start)
    };
    let mut batch = || {
        let start = Instant::now();
        let states = [black_box(q.as_slice()), black_box(qd.as_slice()), black_box(qdd)];
        model.evaluate_batch(reactions, states, &mut reaction_out).expect("runs");
        model.evaluate_batch(torques, states, &mut torque_out).expect("runs");
        black_box((&reaction_out, &torque_out));
        per_state(start)
    };
    let runs: Vec<[f64; 3]> = (0..RUNS).map(|_| [direct(), interface(), batch()]).collect();
    let [one, through, batched] = medians(&runs);
    println!(
        "  garcia2023_exoskeleton, stance reactions then torques: one call each {one:.1} ns (through the interface, `closed_form`, {through:.1} ns), batched {batched:.1} ns per state: {} of the one-state calls, {} of those through the interface",
        share(&runs, 2, 0),
        share(&runs, 2, 1)
    );
}

/// The chains' batches against their one-state calls, as `paired` does for the papers.
#[cfg(feature = "chain-benchmarks")]
macro_rules! chains {
    ($($module:ident),*) => {$({
        let model = exo_generated::chains::$module::Model::default();
        let direct = one_state!(exo_generated::chains::$module);
        paired(stringify!($module), &mut ways(&model, direct));
    })*};
}

fn benchmarks(c: &mut Criterion) {
    let a = paper_a::Model::default();
    let b = paper_b::Model::default();
    let mut all = [
        ("garcia2023_exoskeleton", ways(&a, one_state!(paper_a))),
        ("lavrovsky2014_biped", ways(&b, one_state!(paper_b))),
    ];
    println!("\nmass_matrix_and_bias over {STATES} states, median of {RUNS} interleaved runs:");
    for (name, ways) in &mut all {
        paired(name, ways);
    }
    #[cfg(feature = "chain-benchmarks")]
    chains!(
        chain4_absolute,
        chain8_absolute,
        chain12_absolute,
        chain16_absolute,
        chain20_absolute,
        chain4_relative,
        chain8_relative,
        chain12_relative,
        chain16_relative,
        chain20_relative
    );
    closed_form_paired();
    interpreted(
        "garcia2023_exoskeleton",
        include_str!("../model-spec/models/garcia2023_exoskeleton.yaml"),
    );
    interpreted(
        "lavrovsky2014_biped",
        include_str!("../model-spec/models/lavrovsky2014_biped.yaml"),
    );
    for (name, ways) in &mut all {
        c.bench_function(&format!("{name}: {STATES} states, one call each"), |bench| {
            bench.iter(|| ways.direct())
        });
        c.bench_function(&format!("{name}: {STATES} states, one batch"), |bench| {
            bench.iter(|| ways.batch())
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30);
    targets = benchmarks
}
criterion_main!(benches);
