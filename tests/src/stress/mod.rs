//! The numerical stress suite: seeded random and degenerate configurations drawn through the
//! GPU's float-readback path and compared with the f64 reference, each within an honest
//! bound. `tests/tests/stress.rs` runs a bounded set, `benches/stress.rs` the full one and
//! writes its table to `target/bench/stress.txt`.
//!
//! A stage is a module with a seeded scene generator and a `run` that probes the GPU and
//! calls [`Stats::record`] with each compared value's (GPU, f64 reference, enclosure) and
//! the edges it met; the test and the bench each add a row for it. Every feature that adds a
//! GPU stage (textures, texture stages, fog, blending, assembly, shadows) adds its stage
//! here.

pub mod combiner;
pub mod draw;
pub mod fog;
pub mod lighting;
pub mod pixel_shader;
pub mod sampling;
pub mod shadows;
pub mod texcoords;
pub mod water;

use std::collections::BTreeMap;

/// The stages' seeded xorshift64 generator; each stage draws its values from `next` with
/// its own helpers (an `impl Rng` block in its module).
pub(crate) struct Rng(pub(crate) u64);

impl Rng {
    /// The next 64 random bits.
    pub(crate) fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
}

/// Error statistics of one stage: every compared value's error and bound.
#[derive(Default)]
pub struct Stats {
    /// |gpu - f64 reference| per compared value.
    pub errors: Vec<f64>,
    /// The bound each value was held to.
    pub bounds: Vec<f64>,
    /// Configurations compared.
    pub cases: usize,
    /// Configurations within rounding of a discontinuity (either side accepted), by kind.
    pub edges: BTreeMap<String, usize>,
    /// Configurations at some edge.
    pub at_edge: usize,
    /// Configurations so ill-conditioned (away from any edge) that some bound is >= 1/2:
    /// the f32 path cannot promise anything there (e.g. a 1e10 : 1e-10 scaled matrix).
    pub ill_conditioned: usize,
    /// Values outside their bound (each a failure), with a description of the first few.
    pub failures: Vec<String>,
    /// Non-finite GPU outputs (each a failure).
    pub non_finite: usize,
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    let i = ((sorted.len() - 1) as f64 * q).round() as usize;
    sorted[i]
}

impl Stats {
    /// Records one configuration's compared values: (gpu, f64 reference, enclosure) per
    /// output channel, the edges it met and a description for failures.
    pub fn record(
        &mut self,
        values: &[(f64, f64, engine::reference::interval::Interval)],
        edges: &[engine::reference::enclosure::Edge],
        what: impl Fn(usize) -> String,
    ) {
        self.cases += 1;
        for edge in edges {
            *self.edges.entry(format!("{edge:?}")).or_default() += 1;
        }
        let bound = |&(_, r, i): &(f64, f64, engine::reference::interval::Interval)| {
            (r - i.lo).max(i.hi - r).max(0.0)
        };
        let worst = values.iter().map(bound).fold(0.0, f64::max);
        let bounded = edges.is_empty() && worst < 0.5;
        if !edges.is_empty() {
            self.at_edge += 1;
        } else if !bounded {
            self.ill_conditioned += 1;
        }
        for (k, v) in values.iter().enumerate() {
            let (g, r, i) = *v;
            if !g.is_finite() {
                self.non_finite += 1;
                continue;
            }
            if bounded {
                self.errors.push((g - r).abs());
                self.bounds.push(bound(v));
            }
            if !i.contains(g) {
                self.fail(format!(
                    "{}: gpu {g:e}, f64 {r:e}, enclosure [{:e}, {:e}], edges {edges:?}",
                    what(k),
                    i.lo,
                    i.hi
                ));
            }
        }
    }

    /// Records a failure (the first 20 are described).
    pub fn fail(&mut self, what: String) {
        if self.failures.len() < 20 {
            self.failures.push(what);
        } else {
            self.failures.push(String::new());
        }
    }

    /// Table rows: `stage | cases | at edges | ill-conditioned | max | p99.9 | p50 | max
    /// bound | max err/bound | NaN | failures`, the error columns over the bounded cases.
    pub fn row(&self, stage: &str) -> String {
        let mut e = self.errors.clone();
        e.sort_by(f64::total_cmp);
        let ratio = self
            .errors
            .iter()
            .zip(&self.bounds)
            .filter(|(_, &b)| b > 0.0)
            .map(|(&e, &b)| e / b)
            .fold(0.0, f64::max);
        let max_bound = self.bounds.iter().copied().fold(0.0, f64::max);
        format!(
            "{stage:<28} {:>8} {:>8} {:>8} {:>10.3e} {:>10.3e} {:>10.3e} {:>10.3e} {:>8.3} {:>5} {:>5}",
            self.cases,
            self.at_edge,
            self.ill_conditioned,
            quantile(&e, 1.0),
            quantile(&e, 0.999),
            quantile(&e, 0.5),
            max_bound,
            ratio,
            self.non_finite,
            self.failures.len(),
        )
    }

    /// The header of [`Stats::row`].
    pub fn header() -> String {
        format!(
            "{:<28} {:>8} {:>8} {:>8} {:>10} {:>10} {:>10} {:>10} {:>8} {:>5} {:>5}",
            "stage",
            "cases",
            "at edge",
            "ill-cond",
            "max err",
            "p99.9",
            "p50",
            "max bound",
            "err/bnd",
            "NaN",
            "fail"
        )
    }

    /// The edge counts, one line.
    pub fn edge_line(&self) -> String {
        let parts: Vec<String> = self.edges.iter().map(|(k, v)| format!("{k} {v}")).collect();
        format!("  within rounding of a discontinuity: {}", parts.join(", "))
    }

    /// Panics with the first failures if any value left its bound or was not finite.
    pub fn assert_clean(&self, stage: &str) {
        assert!(
            self.failures.is_empty() && self.non_finite == 0,
            "{stage}: {} values outside their bound, {} non-finite; first: {:#?}",
            self.failures.len(),
            self.non_finite,
            &self.failures[..self.failures.len().min(20)]
        );
    }
}
