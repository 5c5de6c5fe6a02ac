//! Controlled variation (section 1.3): seeded random and Perlin fields in
//! [0, 1], shaped by a graph mapper and scaled onto a parameter range.
//!
//! Everything here is plain IEEE arithmetic (no platform noise library),
//! so the same seed gives the same field on every machine.

use glam::DVec2;

use crate::geom::hash::splitmix64;
use crate::pattern::sections::{Field, MapperKind, Variation};

/// A uniform value in [0, 1) for tile (i, j) under a seed.
pub fn random01(seed: u64, i: i64, j: i64) -> f64 {
    let h = splitmix64(
        seed ^ splitmix64((i as u64).wrapping_mul(0x1000_0000_01B3) ^ splitmix64(j as u64)),
    );
    (h >> 11) as f64 / (1u64 << 53) as f64
}

/// Classic 2-D gradient noise with a seeded permutation.
pub struct Perlin {
    perm: [u8; 512],
}

const GRAD: [DVec2; 8] = [
    DVec2::new(1.0, 0.0),
    DVec2::new(
        std::f64::consts::FRAC_1_SQRT_2,
        std::f64::consts::FRAC_1_SQRT_2,
    ),
    DVec2::new(0.0, 1.0),
    DVec2::new(
        -std::f64::consts::FRAC_1_SQRT_2,
        std::f64::consts::FRAC_1_SQRT_2,
    ),
    DVec2::new(-1.0, 0.0),
    DVec2::new(
        -std::f64::consts::FRAC_1_SQRT_2,
        -std::f64::consts::FRAC_1_SQRT_2,
    ),
    DVec2::new(0.0, -1.0),
    DVec2::new(
        std::f64::consts::FRAC_1_SQRT_2,
        -std::f64::consts::FRAC_1_SQRT_2,
    ),
];

impl Perlin {
    pub fn new(seed: u64) -> Perlin {
        let mut p: [u8; 256] = std::array::from_fn(|i| i as u8);
        let mut state = seed;
        for i in (1..256).rev() {
            state = splitmix64(state);
            let j = (state % (i as u64 + 1)) as usize;
            p.swap(i, j);
        }
        let mut perm = [0u8; 512];
        for i in 0..512 {
            perm[i] = p[i & 255];
        }
        Perlin { perm }
    }

    fn grad(&self, ix: i64, iy: i64) -> DVec2 {
        let a = self.perm[(ix & 255) as usize] as usize;
        GRAD[(self.perm[a + (iy & 255) as usize] & 7) as usize]
    }

    /// Noise in about [-1, 1]; 0 at every lattice point.
    pub fn noise(&self, p: DVec2) -> f64 {
        let (x0, y0) = (p.x.floor(), p.y.floor());
        let (ix, iy) = (x0 as i64, y0 as i64);
        let (fx, fy) = (p.x - x0, p.y - y0);
        let fade = |t: f64| t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
        let (u, v) = (fade(fx), fade(fy));
        let dot = |gx: i64, gy: i64, dx: f64, dy: f64| {
            self.grad(ix + gx, iy + gy).dot(DVec2::new(dx, dy))
        };
        let n00 = dot(0, 0, fx, fy);
        let n10 = dot(1, 0, fx - 1.0, fy);
        let n01 = dot(0, 1, fx, fy - 1.0);
        let n11 = dot(1, 1, fx - 1.0, fy - 1.0);
        let nx0 = n00 + u * (n10 - n00);
        let nx1 = n01 + u * (n11 - n01);
        // unit gradients give |n| ≤ √2/2; scale to about [-1, 1]
        (nx0 + v * (nx1 - nx0)) * std::f64::consts::SQRT_2
    }

    /// Octaves of noise, each twice the frequency and half the amplitude,
    /// mapped to [0, 1].
    pub fn field01(&self, p: DVec2, octaves: u32) -> f64 {
        let (mut sum, mut amp, mut norm, mut f) = (0.0, 1.0, 0.0, 1.0);
        for _ in 0..octaves.max(1) {
            sum += amp * self.noise(p * f);
            norm += amp;
            amp *= 0.5;
            f *= 2.0;
        }
        (0.5 + 0.5 * sum / norm).clamp(0.0, 1.0)
    }
}

/// The graph mapper: [0, 1] → [0, 1] (custom curves may leave that range).
pub fn map(kind: MapperKind, points: Option<&[[f64; 2]]>, t: f64) -> f64 {
    let t = t.clamp(0.0, 1.0);
    match kind {
        MapperKind::Linear => t,
        MapperKind::Ease => t * t * (3.0 - 2.0 * t),
        MapperKind::Sine => 0.5 + 0.5 * (std::f64::consts::TAU * t).sin(),
        MapperKind::Bell => {
            let s = 0.15;
            (-((t - 0.5) / s).powi(2) * 0.5).exp()
        }
        MapperKind::Custom => {
            let pts = points.unwrap_or(&[]);
            match pts {
                [] => t,
                [only] => only[1],
                _ => {
                    if t <= pts[0][0] {
                        return pts[0][1];
                    }
                    for w in pts.windows(2) {
                        let ([x0, y0], [x1, y1]) = (w[0], w[1]);
                        if t <= x1 {
                            let f = if x1 > x0 { (t - x0) / (x1 - x0) } else { 1.0 };
                            return y0 + f * (y1 - y0);
                        }
                    }
                    pts[pts.len() - 1][1]
                }
            }
        }
    }
}

/// Default Perlin frequency: one feature every 50 mm.
pub const DEFAULT_FREQUENCY: f64 = 0.02;

/// A variation ready to sample.
pub struct Sampler<'a> {
    pub v: &'a Variation,
    perlin: Option<Perlin>,
    /// The fabric's bounds, mm, which an image field's picture spans.
    over: crate::geom::poly::BBox,
}

impl<'a> Sampler<'a> {
    /// A sampler of `v`; `over`, the fabric's bounds, is where an image
    /// field's picture lies.
    pub fn new(v: &'a Variation, over: crate::geom::poly::BBox) -> Sampler<'a> {
        Sampler {
            v,
            perlin: (v.field == Field::Perlin).then(|| Perlin::new(v.seed)),
            over,
        }
    }

    /// The parameter value for tile (i, j) centred at `p` (mm).
    pub fn value(&self, i: i64, j: i64, p: DVec2) -> f64 {
        let t = match (&self.perlin, self.v.field) {
            (Some(n), _) => n.field01(
                p * self.v.frequency.unwrap_or(DEFAULT_FREQUENCY),
                self.v.octaves.unwrap_or(1),
            ),
            (None, Field::Image) => match self.v.image.get() {
                Some(g) => {
                    let size = self
                        .over
                        .size()
                        .max(glam::DVec2::splat(crate::geom::tol::SAME_MM));
                    let at = (p - self.over.min) / size;
                    g.at(at.x, at.y)
                }
                // a pattern loaded from its file has its pictures; one
                // parsed from text alone reads mid-grey
                None => 0.5,
            },
            _ => random01(self.v.seed, i, j),
        };
        let m = map(self.v.mapper, self.v.points.as_deref(), t);
        self.v.range[0] + (self.v.range[1] - self.v.range[0]) * m
    }

    /// The parameter's extreme values over all tiles (for spacing).
    pub fn bounds(&self) -> (f64, f64) {
        self.v.bounds()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn random_is_repeatable_and_uniform_enough() {
        assert_eq!(random01(7, 3, 4), random01(7, 3, 4));
        assert_ne!(random01(7, 3, 4), random01(8, 3, 4));
        assert_ne!(random01(7, 3, 4), random01(7, 4, 3));
        let n = 10_000;
        let mean: f64 = (0..n).map(|k| random01(1, k % 100, k / 100)).sum::<f64>() / n as f64;
        assert!((mean - 0.5).abs() < 0.02, "{mean}");
        // known values pin the generator across machines
        assert_eq!(splitmix64(0), 0xE220_A839_7B1D_CDAF);
    }

    #[test]
    fn perlin_is_smooth_repeatable_and_bounded() {
        let a = Perlin::new(42);
        let b = Perlin::new(42);
        let c = Perlin::new(43);
        let mut differs = false;
        for k in 0..200 {
            let p = DVec2::new(k as f64 * 0.173, k as f64 * 0.091);
            assert_eq!(a.noise(p), b.noise(p));
            differs |= a.noise(p) != c.noise(p);
            let v = a.field01(p, 3);
            assert!((0.0..=1.0).contains(&v));
            // Lipschitz: a small step moves the value a little
            assert!((a.noise(p) - a.noise(p + DVec2::splat(1e-4))).abs() < 1e-3);
        }
        assert!(differs);
        assert_eq!(a.noise(DVec2::new(3.0, 5.0)), 0.0);
    }

    #[test]
    fn perlin_values_are_pinned_off_the_lattice() {
        // at a cell's centre every corner is (±½, ±½) away and the fades
        // are ½, so the noise is √2 · ¼ · Σ g·d over the four corners
        for seed in [42, 7] {
            let a = Perlin::new(seed);
            let hand = std::f64::consts::SQRT_2
                * 0.25
                * (a.grad(0, 0).dot(DVec2::new(0.5, 0.5))
                    + a.grad(1, 0).dot(DVec2::new(-0.5, 0.5))
                    + a.grad(0, 1).dot(DVec2::new(0.5, -0.5))
                    + a.grad(1, 1).dot(DVec2::new(-0.5, -0.5)));
            assert!((a.noise(DVec2::new(0.5, 0.5)) - hand).abs() < 1e-15);
        }
        // the values themselves, which pin the seeded shuffle and the
        // interpolation: the README promises the same texture on every
        // machine
        let pinned = [
            (42, [0.5, 0.5], -0.42677669529663687, 0.378063801343818),
            (42, [3.25, 1.75], -0.10335968736956062, 0.5209762879791646),
            (42, [-2.3, 10.6], 0.053874771096411374, 0.479024714363753),
            (7, [0.5, 0.5], 0.0732233047033631, 0.5209209442009609),
            (7, [3.25, 1.75], 0.13346399527114172, 0.5381325700774691),
            (7, [-2.3, 10.6], -0.1538023395514001, 0.5292061791390956),
        ];
        for (seed, p, n, f) in pinned {
            let a = Perlin::new(seed);
            let p = DVec2::from(p);
            assert!(
                (a.noise(p) - n).abs() < 1e-12,
                "seed {seed} at {p}: {}",
                a.noise(p)
            );
            assert!((a.field01(p, 3) - f).abs() < 1e-12, "seed {seed} at {p}");
        }
    }

    #[test]
    fn mapper_shapes() {
        for k in [MapperKind::Linear, MapperKind::Ease] {
            assert_eq!(map(k, None, 0.0), 0.0);
            assert_eq!(map(k, None, 1.0), 1.0);
            assert!((map(k, None, 0.5) - 0.5).abs() < 1e-12);
        }
        assert!(map(MapperKind::Ease, None, 0.1) < 0.1);
        assert!((map(MapperKind::Sine, None, 0.25) - 1.0).abs() < 1e-12);
        assert!((map(MapperKind::Bell, None, 0.5) - 1.0).abs() < 1e-12);
        assert!(map(MapperKind::Bell, None, 0.0) < 0.01);
        let pts = [[0.0, 0.0], [0.5, 1.0], [1.0, 0.0]];
        assert!((map(MapperKind::Custom, Some(&pts), 0.25) - 0.5).abs() < 1e-12);
        assert!((map(MapperKind::Custom, Some(&pts), 0.75) - 0.5).abs() < 1e-12);
    }
}
