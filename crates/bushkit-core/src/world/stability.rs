//! The explicit stability estimate of a [`World`] (Gershgorin bound per body) and its cache.

use std::collections::HashMap;

use rapier3d_f64::dynamics::RigidBodyHandle;

use super::{DampingVelocity, World};

/// Estimated explicit stability limit.
#[derive(Clone, Debug, PartialEq)]
pub struct StabilityEstimate {
    /// Estimated largest angular frequency [rad/s] (an upper bound by Gershgorin's theorem).
    pub omega_max: f64,
    /// Critical time step for symplectic Euler with explicit damping \[s\].
    pub critical_dt: f64,
    /// The element that dominates.
    pub element: String,
    /// The body that dominates.
    pub body: String,
}

impl World {
    /// Estimate the largest stable explicit step from each element's stiffness and damping and the
    /// masses and inertias it connects (Gershgorin bound per body: ω² ≤ 2·Σ k/m).
    pub fn stability(&self) -> StabilityEstimate {
        struct Acc {
            k_lin: f64,
            c_lin: f64,
            k_rot: f64,
            c_rot: f64,
            top: (f64, String),
        }
        let mut acc: HashMap<RigidBodyHandle, Acc> = HashMap::new();
        for e in self.elements() {
            let [ha, hb] = e.bodies();
            let (Some(sa), Some(sb)) = (self.state(ha), self.state(hb)) else {
                continue;
            };
            let (bound, levers) = e.stiffness_bound(&sa, &sb);
            for (h, lever) in [(ha, levers[0]), (hb, levers[1])] {
                let Some(h) = h else { continue };
                let a = acc.entry(h).or_insert(Acc {
                    k_lin: 0.0,
                    c_lin: 0.0,
                    k_rot: 0.0,
                    c_rot: 0.0,
                    top: (0.0, String::new()),
                });
                a.k_lin += bound.translational;
                a.c_lin += bound.translational_damping;
                a.k_rot += bound.rotational + bound.translational * lever * lever;
                a.c_rot += bound.rotational_damping + bound.translational_damping * lever * lever;
                let contribution = bound.translational.max(bound.rotational);
                if contribution > a.top.0 {
                    a.top = (contribution, e.name().to_string());
                }
            }
        }
        let mut best = StabilityEstimate {
            omega_max: 0.0,
            critical_dt: f64::INFINITY,
            element: String::new(),
            body: String::new(),
        };
        let damping_gain = match self.options.damping_velocity {
            DampingVelocity::HalfStep => 2.0,
            DampingVelocity::Raw => 1.0,
        };
        let mut keys: Vec<_> = acc.keys().copied().collect();
        keys.sort_by_key(|h| h.into_raw_parts());
        for h in keys {
            let Some(rb) = self.physics.bodies.get(h) else {
                continue;
            };
            if !rb.is_dynamic() {
                continue;
            }
            let a = &acc[&h];
            let mp = &rb.mass_properties().local_mprops;
            let m = mp.mass();
            let i_min = mp.principal_inertia().min_element();
            let rot_locked = rb
                .locked_axes()
                .contains(rapier3d_f64::dynamics::LockedAxes::ROTATION_LOCKED);
            let mut candidates = vec![(2.0 * a.k_lin / m, 2.0 * a.c_lin / m)];
            if !rot_locked && i_min > 0.0 {
                candidates.push((2.0 * a.k_rot / i_min, 2.0 * a.c_rot / i_min));
            }
            for (w2, c_over_m) in candidates {
                let omega = w2.sqrt();
                // Symplectic Euler with explicit damping: dt ≤ (2/ω)(√(1+ζ²) − ζ), ζ = c/(2mω);
                // with k = 0 the damping alone requires dt ≤ 2m/c. The half-step velocity
                // v + ½(v − v_prev) is 2v on the alternating mode that goes unstable, so it
                // doubles the effective damping there.
                let c_over_m = c_over_m * damping_gain;
                let dt = if omega > 0.0 {
                    let zeta = c_over_m / (2.0 * omega);
                    2.0 / omega * ((1.0 + zeta * zeta).sqrt() - zeta)
                } else if c_over_m > 0.0 {
                    2.0 / c_over_m
                } else {
                    f64::INFINITY
                };
                if dt < best.critical_dt {
                    best = StabilityEstimate {
                        omega_max: omega,
                        critical_dt: dt,
                        element: a.top.1.clone(),
                        body: self.name_of(h),
                    };
                }
            }
        }
        best
    }

    /// The estimate `step()` uses: recomputed only when an element set or the body count
    /// changed (see [`World::sets_key`]).
    pub(super) fn cached_stability(&mut self) -> &StabilityEstimate {
        let key = self.sets_key();
        let entry = match self.stability_cache.take() {
            Some((k, s)) if k == key => (k, s),
            _ => (key, self.stability()),
        };
        &self.stability_cache.insert(entry).1
    }
}
