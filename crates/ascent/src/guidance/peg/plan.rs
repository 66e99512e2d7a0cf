//! The burns left to fly, as explicit guidance sees them, and their thrust integrals.
//!
//! Each burn is at full, constant thrust F with exhaust velocity v_e from an initial mass m₀, so
//! its thrust acceleration is a(s) = v_e / (τ − s) with τ = m₀ / ṁ = v_e m₀ / F, and its Δv after
//! s seconds is the rocket equation v_e ln(τ / (τ − s)). A planned coast may precede a burn.

use crate::vehicle::Vehicle;

/// One burn of the remaining flight, after an optional coast.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Burn {
    /// Unpowered time before this burn ignites (s).
    pub coast_before_s: f64,
    /// Full thrust (N).
    pub thrust_n: f64,
    pub exhaust_velocity_m_s: f64,
    /// Mass when the burn starts (now, for the burning stage) (kg).
    pub initial_mass_kg: f64,
    /// Burn time to depletion at full thrust (s).
    pub burn_time_s: f64,
}

impl Burn {
    pub fn mass_flow_kg_s(&self) -> f64 {
        self.thrust_n / self.exhaust_velocity_m_s
    }

    /// τ = m₀ / ṁ, the time to burn the whole initial mass (s).
    pub fn tau_s(&self) -> f64 {
        self.initial_mass_kg / self.mass_flow_kg_s()
    }

    /// Δv of the first `t` seconds of the burn: v_e ln(τ / (τ − t)).
    pub fn delta_v_m_s(&self, t: f64) -> f64 {
        -self.exhaust_velocity_m_s * (-t / self.tau_s()).ln_1p()
    }

    /// Burn time that delivers `dv`: τ (1 − e^(−Δv / v_e)).
    pub fn time_for_delta_v_s(&self, dv: f64) -> f64 {
        -self.tau_s() * (-dv / self.exhaust_velocity_m_s).exp_m1()
    }

    /// The moments ∫₀ᵗ a(s) sᵏ ds for k = 0, 1, 2. With sᵏ/(τ − s) = τ sᵏ⁻¹/(τ − s) − sᵏ⁻¹,
    /// M₀ = Δv(t) and Mₖ = τ Mₖ₋₁ − v_e tᵏ / k.
    fn moments(&self, t: f64) -> [f64; 3] {
        let (tau, ve) = (self.tau_s(), self.exhaust_velocity_m_s);
        let m0 = self.delta_v_m_s(t);
        let m1 = tau * m0 - ve * t;
        let m2 = tau * m1 - ve * t * t / 2.0;
        [m0, m1, m2]
    }
}

/// The burns from now to the last stage's depletion, in order.
#[derive(Clone, Debug, PartialEq)]
pub struct BurnPlan {
    pub burns: Vec<Burn>,
}

/// One burn as far as a cutoff schedule flies it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScheduledBurn {
    pub burn: Burn,
    /// Ignition, from now (s).
    pub start_s: f64,
    /// How long it burns (s).
    pub duration_s: f64,
}

/// The burns up to a cutoff that delivers a given Δv.
#[derive(Clone, Debug, PartialEq)]
pub struct Schedule {
    pub burns: Vec<ScheduledBurn>,
    /// Time to go to cutoff (s).
    pub time_to_go_s: f64,
    /// The Δv delivered (m/s): the one asked for, or everything left if that is less.
    pub delta_v_m_s: f64,
    /// Whether the plan holds the Δv asked for.
    pub feasible: bool,
}

/// Thrust integrals of a schedule over [0, t_go], τ the time from now and a(τ) the thrust
/// acceleration (zero in coasts):
///
/// ```text
/// L = ∫ a dτ,   J = ∫ a τ dτ,   H = ∫ a τ² dτ,
/// S = ∫₀^t_go ∫₀^t a dτ dt = L t_go − J,   Q = ∫₀^t_go ∫₀^t a τ dτ dt = J t_go − H
/// ```
///
/// A thrust along λ + λ̇ (τ − J/L) then gains L λ of velocity and S λ + (Q − S J/L) λ̇ of
/// position, to first order in λ̇ (Jaggers 1977; the Shuttle's UPFG).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThrustIntegrals {
    pub l: f64,
    pub j: f64,
    pub s: f64,
    pub q: f64,
}

impl BurnPlan {
    /// The plan of `vehicle` with stage `stage_index` burning at mass `mass_kg`: what is left
    /// of it, then every later stage after its planned coast.
    pub fn from_vehicle(vehicle: &Vehicle, stage_index: usize, mass_kg: f64) -> BurnPlan {
        let burns = (stage_index..vehicle.stages.len())
            .map(|k| {
                let stage = &vehicle.stages[k];
                let current = k == stage_index;
                let initial = if current {
                    mass_kg
                } else {
                    vehicle.ignition_mass_kg(k)
                };
                let propellant = initial - vehicle.burnout_mass_kg(k);
                Burn {
                    coast_before_s: if current { 0.0 } else { stage.ignition_delay_s },
                    thrust_n: stage.thrust_n(),
                    exhaust_velocity_m_s: stage.exhaust_velocity_m_s(),
                    initial_mass_kg: initial,
                    burn_time_s: (propellant / stage.mass_flow_kg_s()).max(0.0),
                }
            })
            .collect();
        BurnPlan { burns }
    }

    /// Δv of every burn to depletion (m/s).
    pub fn delta_v_m_s(&self) -> f64 {
        self.burns
            .iter()
            .map(|b| b.delta_v_m_s(b.burn_time_s))
            .sum()
    }

    /// The burns that deliver `delta_v` (the whole plan if it holds less), and the cutoff.
    pub fn schedule(&self, delta_v: f64) -> Schedule {
        let mut burns = Vec::with_capacity(self.burns.len());
        let (mut t, mut left) = (0.0, delta_v.max(0.0));
        for burn in &self.burns {
            let full = burn.delta_v_m_s(burn.burn_time_s);
            let start = t + burn.coast_before_s;
            let (duration, dv) = if full >= left {
                (burn.time_for_delta_v_s(left).min(burn.burn_time_s), left)
            } else {
                (burn.burn_time_s, full)
            };
            burns.push(ScheduledBurn {
                burn: *burn,
                start_s: start,
                duration_s: duration,
            });
            t = start + duration;
            left -= dv;
            if left <= 0.0 {
                return Schedule {
                    burns,
                    time_to_go_s: t,
                    delta_v_m_s: delta_v,
                    feasible: true,
                };
            }
        }
        Schedule {
            burns,
            time_to_go_s: t,
            delta_v_m_s: delta_v - left,
            feasible: false,
        }
    }
}

impl Schedule {
    pub fn thrust_integrals(&self) -> ThrustIntegrals {
        let (mut l, mut j, mut h) = (0.0, 0.0, 0.0);
        for b in &self.burns {
            // Moments about the burn's own ignition, shifted to "now" by its start time t₀:
            // ∫ a τ = M₁ + t₀ M₀, ∫ a τ² = M₂ + 2 t₀ M₁ + t₀² M₀.
            let [m0, m1, m2] = b.burn.moments(b.duration_s);
            let t0 = b.start_s;
            l += m0;
            j += m1 + t0 * m0;
            h += m2 + 2.0 * t0 * m1 + t0 * t0 * m0;
        }
        let t_go = self.time_to_go_s;
        ThrustIntegrals {
            l,
            j,
            s: l * t_go - j,
            q: j * t_go - h,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn burn(coast: f64) -> Burn {
        Burn {
            coast_before_s: coast,
            thrust_n: 220_200.0,
            exhaust_velocity_m_s: 4564.693,
            initial_mass_kg: 42_982.0,
            burn_time_s: 316.0,
        }
    }

    /// ∫₀ᵀ f by composite Gauss–Legendre (5 points on 2000 panels).
    fn quad(f: impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
        let n = 2000;
        let h = (b - a) / n as f64;
        (0..n)
            .map(|i| {
                crate::numeric::GAUSS_LEGENDRE_5
                    .iter()
                    .map(|(x, w)| w * h * f(a + (i as f64 + x) * h))
                    .sum::<f64>()
            })
            .sum()
    }

    #[test]
    fn thrust_integrals_match_quadrature_across_a_coast() {
        // Two burns with a 100 s coast between them, against direct quadrature of a(τ) τᵏ
        // and of the double integrals.
        let first = Burn {
            burn_time_s: 120.0,
            ..burn(0.0)
        };
        let plan = BurnPlan {
            burns: vec![first, burn(100.0)],
        };
        let dv = first.delta_v_m_s(120.0) + 500.0;
        let s = plan.schedule(dv);
        assert!(s.feasible);
        let second = burn(100.0).time_for_delta_v_s(500.0);
        assert!((s.time_to_go_s - (220.0 + second)).abs() < 1e-9);
        let a = |t: f64| {
            if t < 120.0 {
                first.exhaust_velocity_m_s / (first.tau_s() - t)
            } else if t < 220.0 {
                0.0
            } else {
                let b = burn(100.0);
                b.exhaust_velocity_m_s / (b.tau_s() - (t - 220.0))
            }
        };
        let t_go = s.time_to_go_s;
        let pieces = [(0.0, 120.0), (220.0, t_go)];
        let int = |f: &dyn Fn(f64) -> f64| pieces.iter().map(|&(x, y)| quad(f, x, y)).sum::<f64>();
        let l = int(&|t| a(t));
        let j = int(&|t| a(t) * t);
        let sq = int(&|t| a(t) * (t_go - t));
        let q = int(&|t| a(t) * t * (t_go - t));
        let got = s.thrust_integrals();
        assert!((got.l - dv).abs() < 1e-9 && (got.l - l).abs() < 1e-8);
        assert!((got.j - j).abs() / j < 1e-11, "{} vs {j}", got.j);
        assert!((got.s - sq).abs() / sq < 1e-11, "{} vs {sq}", got.s);
        assert!((got.q - q).abs() / q < 1e-11, "{} vs {q}", got.q);
    }

    #[test]
    fn a_plan_short_of_delta_v_burns_everything() {
        let plan = BurnPlan {
            burns: vec![burn(0.0)],
        };
        let s = plan.schedule(1e4);
        assert!(!s.feasible);
        assert!((s.time_to_go_s - 316.0).abs() < 1e-12);
        assert!((s.delta_v_m_s - plan.delta_v_m_s()).abs() < 1e-9);
        // The seed's stage 2 burnt out: 4564.693 ln(42982 / 27734) ≈ 2000 m/s.
        assert!((plan.delta_v_m_s() - 2000.0).abs() < 1.0);
    }
}
