//! Criterion benchmark of the Newton solver's sparse path on a block-banded system.
//!
//! `newton/banded/sparse_N`: one solve of the pendulum-chain boundary-value problem over N
//! nodes of 4 unknowns (the structure of a multiple-shooting walk over N steps) by grouped
//! differences and a sparse LU; `newton/banded/dense_N`: the same solve on the dense path
//! (one residual per column, a dense LU), for contrast. Target (issue 11's for walks): the
//! sparse 40-node solve in at most 4.5 times the 10-node one.
//!
//! The solver is crate-private (its user is the walk solver), so the bench compiles the
//! modules it needs from the crate's sources; the test system is the unit tests' own.
//!
//! Run: `cargo bench -p egait-gait --bench newton -- --warm-up-time 1 --measurement-time 3`.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;

// Each module is the crate's own file; the bench uses only part of each (and, built with
// cfg(test) as benches are, none of the unit tests' imports).
#[allow(dead_code)]
#[path = "../src/shooting/budget.rs"]
mod budget;
#[allow(dead_code)]
#[path = "../src/shooting/newton.rs"]
mod newton;
#[allow(dead_code)]
#[path = "../src/shooting/pendulum_chain.rs"]
mod pendulum_chain;
#[allow(dead_code, unused_imports)]
#[path = "../src/shooting/sparse_newton.rs"]
mod sparse_newton;

use budget::Budget;
use newton::NewtonOptions;
use pendulum_chain::PendulumChain;

fn options() -> NewtonOptions {
    NewtonOptions { tolerance: 1e-12, max_iterations: 30, budget: Budget::unlimited(), chord: false }
}

fn benches(c: &mut Criterion) {
    let mut group = c.benchmark_group("newton/banded");
    for blocks in [10, 40] {
        group.bench_with_input(BenchmarkId::new("sparse", blocks), &blocks, |b, &blocks| {
            b.iter(|| {
                // The pattern (its groups and symbolic LU) is built with the problem, once
                // per walk in the walk solver: inside the timed loop here.
                let mut chain = PendulumChain::new(blocks);
                let seed = chain.seed();
                sparse_newton::solve_sparse(&mut chain, black_box(seed), &options())
                    .expect("the chain converges")
            })
        });
        group.bench_with_input(BenchmarkId::new("dense", blocks), &blocks, |b, &blocks| {
            b.iter(|| {
                let mut chain = PendulumChain::new(blocks);
                let seed = chain.seed();
                newton::solve(&mut chain, black_box(seed), &options()).expect("the chain converges")
            })
        });
    }
    group.finish();
}

criterion_group!(newton_banded, benches);
criterion_main!(newton_banded);
