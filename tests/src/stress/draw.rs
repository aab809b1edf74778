//! Random draws for the stress suite: magnitudes spread over 1e-30 .. 1e30 with the
//! degenerate values (0, exactly 1, the f32 extremes of the domain) over-represented.

use engine::glam::{DVec3, Vec3, Vec4};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;

/// The stress suite's random source (seeded: every run draws the same configurations).
pub struct Draw(pub Pcg64Mcg);

impl Draw {
    /// A stream for `seed`.
    pub fn new(seed: u64) -> Self {
        Self(Pcg64Mcg::seed_from_u64(seed))
    }

    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.0.random::<f64>()
    }

    /// 10^x for x uniform in `[lo, hi)`: log-uniform over those decades.
    pub fn decades(&mut self, lo: f64, hi: f64) -> f64 {
        10f64.powf(self.uniform(lo, hi))
    }

    /// True with probability `p`.
    pub fn chance(&mut self, p: f64) -> bool {
        self.0.random::<f64>() < p
    }

    /// An index below `n`.
    pub fn below(&mut self, n: usize) -> usize {
        self.0.random_range(0..n)
    }

    /// A non-negative magnitude: 0 (10 %), 1 (10 %), 10^[-30, 30] (30 %), else 10^[-2, 2].
    pub fn magnitude(&mut self) -> f64 {
        match self.below(10) {
            0 => 0.0,
            1 => 1.0,
            2..=4 => self.decades(-30.0, 30.0),
            _ => self.decades(-2.0, 2.0),
        }
    }

    /// A signed magnitude (negative one time in four).
    pub fn signed(&mut self) -> f64 {
        let m = self.magnitude();
        if self.chance(0.25) {
            -m
        } else {
            m
        }
    }

    /// A colour: mostly [0, 1], else signed magnitudes per channel (negative and huge).
    pub fn colour(&mut self) -> Vec4 {
        if self.chance(0.6) {
            let c = [0; 4].map(|_| self.uniform(0.0, 1.0) as f32);
            return Vec4::from_array(c);
        }
        Vec4::from_array([0; 4].map(|_| self.signed() as f32))
    }

    /// A uniformly distributed unit vector.
    pub fn unit(&mut self) -> DVec3 {
        loop {
            let v = DVec3::new(
                self.uniform(-1.0, 1.0),
                self.uniform(-1.0, 1.0),
                self.uniform(-1.0, 1.0),
            );
            let l = v.length();
            if l > 1e-3 && l <= 1.0 {
                return v / l;
            }
        }
    }

    /// A unit vector perpendicular to `v` (unit).
    pub fn perpendicular(&mut self, v: DVec3) -> DVec3 {
        loop {
            let p = self.unit().reject_from(v);
            if p.length() > 1e-3 {
                return p.normalize();
            }
        }
    }

    /// A point: unit direction times a magnitude (up to 1e30 units out).
    pub fn point(&mut self) -> Vec3 {
        (self.unit() * self.magnitude()).as_vec3()
    }
}
