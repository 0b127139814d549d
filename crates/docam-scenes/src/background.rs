//! What the page lies on: a desk surface on the page's plane, drawn procedurally in the page's
//! frame (mm), so its texture is foreshortened by the same perspective as the page.
//!
//! Textures fade to their mean colour where their detail is finer than a pixel's footprint on the
//! desk (a level of detail, so distant grain does not alias).

use serde::{Deserialize, Serialize};

use crate::color::{Linear, Rgb8};

/// A desk surface.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Background {
    /// One flat colour.
    Solid {
        /// The colour (sRGB).
        color: Rgb8,
    },
    /// Wood: growth rings (stripes warped by low-frequency noise) with fine fibre streaks along
    /// the grain.
    Wood {
        /// The colour of the light wood between rings (sRGB).
        light: Rgb8,
        /// The colour of the dark ring wood (sRGB).
        dark: Rgb8,
        /// The direction of the grain from the page's x axis (radians).
        angle: f64,
        /// The spacing of the rings across the grain (mm).
        ring_mm: f64,
        /// How much the rings wander, in ring spacings.
        warp: f64,
        /// The seed of the noise.
        seed: u64,
    },
    /// A plain-weave cloth: threads over and under in a checkerboard.
    Cloth {
        /// The colour of the threads along the weave's first axis (sRGB).
        warp: Rgb8,
        /// The colour of the threads along its second axis (sRGB).
        weft: Rgb8,
        /// The thread spacing (mm).
        thread_mm: f64,
        /// The direction of the first axis from the page's x axis (radians).
        angle: f64,
        /// The seed of the per-thread variation.
        seed: u64,
    },
    /// A flat colour with a soft mottle (laminate, stone, painted wood): the colour times
    /// 1 + `amplitude` × fractal noise of feature size `scale_mm`.
    Mottled {
        /// The mean colour (sRGB).
        color: Rgb8,
        /// The mottle's relative amplitude (about ±amplitude / 2).
        amplitude: f64,
        /// The size of the mottle's largest features (mm).
        scale_mm: f64,
        /// The seed of the noise.
        seed: u64,
    },
}

/// A background prepared for sampling: colours in linear light, directions as unit vectors.
#[derive(Debug, Clone)]
pub(crate) enum BackgroundRaster {
    Solid(Linear),
    Wood {
        light: Linear,
        dark: Linear,
        dir: (f64, f64),
        inv_ring: f64,
        ring_mm: f64,
        warp: f64,
        seed: u64,
    },
    Cloth {
        warp: Linear,
        weft: Linear,
        dir: (f64, f64),
        thread_mm: f64,
        seed: u64,
    },
    Mottled {
        color: Linear,
        amplitude: f64,
        scale_mm: f64,
        seed: u64,
    },
}

/// The mean over a period of the wood's squared ring profile: ∫₀¹ (3t² − 2t³)² dt = 13/35.
const RING_MEAN: f64 = 13.0 / 35.0;

/// The spacing of the wood's fibre streaks across the grain (mm).
const FIBRE_MM: f64 = 0.7;

impl BackgroundRaster {
    pub(crate) fn new(b: &Background) -> Self {
        match *b {
            Background::Solid { color } => Self::Solid(color.to_linear()),
            Background::Wood {
                light,
                dark,
                angle,
                ring_mm,
                warp,
                seed,
            } => Self::Wood {
                light: light.to_linear(),
                dark: dark.to_linear(),
                dir: (angle.cos(), angle.sin()),
                inv_ring: 1.0 / ring_mm.max(1e-3),
                ring_mm: ring_mm.max(1e-3),
                warp,
                seed,
            },
            Background::Cloth {
                warp,
                weft,
                thread_mm,
                angle,
                seed,
            } => Self::Cloth {
                warp: warp.to_linear(),
                weft: weft.to_linear(),
                dir: (angle.cos(), angle.sin()),
                thread_mm: thread_mm.max(1e-3),
                seed,
            },
            Background::Mottled {
                color,
                amplitude,
                scale_mm,
                seed,
            } => Self::Mottled {
                color: color.to_linear(),
                amplitude,
                scale_mm: scale_mm.max(1e-3),
                seed,
            },
        }
    }

    /// The desk's colour (linear, before lighting) at (x, y) (mm, page frame), seen by a pixel
    /// whose footprint on the desk is `footprint_mm` across.
    #[inline]
    pub(crate) fn sample(&self, x: f64, y: f64, footprint_mm: f64) -> Linear {
        match *self {
            Self::Solid(c) => c,
            Self::Wood {
                light,
                dark,
                dir,
                inv_ring,
                ring_mm,
                warp,
                seed,
            } => {
                let along = x * dir.0 + y * dir.1;
                let across = -x * dir.1 + y * dir.0;
                let ring_detail = detail(ring_mm, footprint_mm);
                let wander = warp * fbm(along / 90.0, across / 30.0, seed, 2);
                let phase = across * inv_ring + wander;
                // A smooth periodic bump (the smoothstep of a triangle wave, cheaper than a sine),
                // sharpened by squaring (mean 13/35 over a period), then faded to that mean.
                let tri = 1.0 - (2.0 * (phase - floor(phase)) - 1.0).abs();
                let bump = tri * tri * (3.0 - 2.0 * tri);
                let ring = RING_MEAN + (bump * bump - RING_MEAN) * ring_detail;
                let fibre_detail = detail(FIBRE_MM, footprint_mm);
                let fibre = value_noise(along / 25.0, across / FIBRE_MM, seed ^ 0x9e37) - 0.5;
                let shade = 1.0 + 0.25 * fibre * fibre_detail;
                let mix = ring as f32;
                let shade = shade as f32;
                [0, 1, 2].map(|i| (light[i] + (dark[i] - light[i]) * mix) * shade)
            }
            Self::Cloth {
                warp,
                weft,
                dir,
                thread_mm,
                seed,
            } => {
                let a = (x * dir.0 + y * dir.1) / thread_mm;
                let b = (-x * dir.1 + y * dir.0) / thread_mm;
                let (ia, ib) = (floor(a), floor(b));
                let (fa, fb) = (a - ia, b - ib);
                let k = detail(thread_mm, footprint_mm);
                let warp_on_top = (ia as i64 + ib as i64).rem_euclid(2) == 0;
                // The thread on top: its colour, a per-thread tint and its rounded profile.
                let (color, thread, across) = if warp_on_top {
                    (warp, ia, fa)
                } else {
                    (weft, ib, fb)
                };
                let tint = 0.9 + 0.2 * hash(thread as i64, 0, seed);
                let profile = (std::f64::consts::PI * across).sin();
                // Mean of the profile term 0.7 + 0.3 sin(π t) over a thread is 0.7 + 0.6/π.
                let mean = 0.7 + 0.6 / std::f64::consts::PI;
                let textured = tint * (0.7 + 0.3 * profile);
                let shade = (mean + (textured - mean) * k) as f32;
                if k < 1.0 {
                    // Blend the thread colour toward the two colours' average as detail fades.
                    let t = (1.0 - k) as f32 * 0.5;
                    let other = if warp_on_top { weft } else { warp };
                    return [0, 1, 2].map(|i| (color[i] + (other[i] - color[i]) * t) * shade);
                }
                color.map(|c| c * shade)
            }
            Self::Mottled {
                color,
                amplitude,
                scale_mm,
                seed,
            } => {
                // Three octaves, each faded by its own level of detail.
                let mut m = 0.0;
                let mut size = scale_mm;
                let mut amp = 1.0;
                for o in 0..3u64 {
                    let k = detail(size, footprint_mm);
                    if k > 0.0 {
                        m +=
                            amp * k * (value_noise(x / size, y / size, seed.wrapping_add(o)) - 0.5);
                    }
                    size *= 0.5;
                    amp *= 0.5;
                }
                let shade = (1.0 + amplitude * m) as f32;
                color.map(|c| c * shade)
            }
        }
    }
}

/// How much of a texture feature of size `feature_mm` survives for a pixel footprint of
/// `footprint_mm`: 1 when the feature spans two footprints or more, 0 at one footprint or less.
#[inline]
pub(crate) fn detail(feature_mm: f64, footprint_mm: f64) -> f64 {
    if footprint_mm > 0.0 {
        (feature_mm / footprint_mm - 1.0).clamp(0.0, 1.0)
    } else {
        1.0
    }
}

/// ⌊x⌋ for |x| < 2⁶³, without a library call (the baseline x86-64 target has no rounding
/// instruction).
#[inline]
pub(crate) fn floor(x: f64) -> f64 {
    let t = x as i64 as f64;
    if t > x { t - 1.0 } else { t }
}

/// A hash of the lattice point (i, j) and `seed` to [0, 1): the coordinates mixed by odd
/// multipliers, then one multiply–xorshift round (enough to hide the lattice in a texture).
#[inline]
pub(crate) fn hash(i: i64, j: i64, seed: u64) -> f64 {
    let mut h = seed
        ^ (i as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15)
        ^ (j as u64).wrapping_mul(0xc2b2_ae3d_27d4_eb4f);
    h ^= h >> 32;
    h = h.wrapping_mul(0xd6e8_feb8_6659_fd93);
    h ^= h >> 32;
    (h >> 11) as f64 / (1u64 << 53) as f64
}

/// Value noise in [0, 1]: lattice hashes blended with a smoothstep.
#[inline]
fn value_noise(x: f64, y: f64, seed: u64) -> f64 {
    let (xf, yf) = (floor(x), floor(y));
    let (i, j) = (xf as i64, yf as i64);
    let (tx, ty) = (x - xf, y - yf);
    let (sx, sy) = (tx * tx * (3.0 - 2.0 * tx), ty * ty * (3.0 - 2.0 * ty));
    let a = hash(i, j, seed);
    let b = hash(i + 1, j, seed);
    let c = hash(i, j + 1, seed);
    let d = hash(i + 1, j + 1, seed);
    let top = a + (b - a) * sx;
    let bottom = c + (d - c) * sx;
    top + (bottom - top) * sy
}

/// Fractal sum of `octaves` value noises, centred on 0 (range about [−0.5, 0.5]).
fn fbm(x: f64, y: f64, seed: u64, octaves: u32) -> f64 {
    let (mut sum, mut amp, mut norm, mut f) = (0.0, 1.0, 0.0, 1.0);
    for o in 0..octaves {
        sum += amp * value_noise(x * f, y * f, seed.wrapping_add(u64::from(o)));
        norm += amp;
        amp *= 0.5;
        f *= 2.0;
    }
    sum / norm - 0.5
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floor_agrees_with_the_standard_floor() {
        for x in [
            -2.5,
            -2.0,
            -1e-12,
            0.0,
            1e-12,
            0.999_999,
            1.0,
            7.25,
            -7.25,
            1e15 + 0.5,
        ] {
            assert_eq!(floor(x), x.floor(), "{x}");
        }
    }

    #[test]
    fn ring_mean_is_the_mean_of_the_squared_profile() {
        let n = 100_000;
        let mean = (0..n)
            .map(|i| {
                let t = (f64::from(i) + 0.5) / f64::from(n);
                let tri = 1.0 - (2.0 * t - 1.0).abs();
                let bump = tri * tri * (3.0 - 2.0 * tri);
                bump * bump
            })
            .sum::<f64>()
            / f64::from(n);
        assert!((mean - RING_MEAN).abs() < 1e-9);
    }

    #[test]
    fn value_noise_is_continuous_across_lattice_lines() {
        for k in -3..3 {
            let x = f64::from(k);
            let left = value_noise(x - 1e-9, 0.3, 7);
            let right = value_noise(x + 1e-9, 0.3, 7);
            assert!((left - right).abs() < 1e-6);
            assert!((0.0..=1.0).contains(&left));
        }
    }

    #[test]
    fn texture_detail_fades_to_a_constant_when_the_footprint_is_coarse() {
        let wood = BackgroundRaster::new(&Background::Wood {
            light: Rgb8([120, 80, 50]),
            dark: Rgb8([60, 35, 20]),
            angle: 0.3,
            ring_mm: 4.0,
            warp: 0.0,
            seed: 3,
        });
        let far: Vec<_> = (0..20)
            .map(|i| wood.sample(f64::from(i) * 1.3, 5.0, 10.0))
            .collect();
        assert!(far.windows(2).all(|w| w[0] == w[1]));
        let near: Vec<_> = (0..20)
            .map(|i| wood.sample(f64::from(i) * 1.3, 5.0, 0.1))
            .collect();
        assert!(near.windows(2).any(|w| w[0] != w[1]));
    }
}
