//! [`ForceWorkspace`], the working memory of [`World::apply_forces`], and the pass that fills it
//! from the bodies.

use rapier3d_f64::dynamics::RigidBodyHandle;
use rapier3d_f64::math::Vector;

use super::{DampingVelocity, World, diverged};
use crate::batch::{Flat, flat};
use crate::element::{BodyState, GenericState, Wrench};
use crate::error::CoreError;

/// The buffers `apply_forces` reuses from step to step. It only contains temporary working
/// memory: everything in it is overwritten by the next `apply_forces` before it is read (only
/// `current_velocity` outlives the call, as the velocity history of the next step).
///
/// Every vector is indexed by slot: entry 0 is the world, entry `i + 1` the body with raw index
/// `i` ([`slot_of`]).
#[derive(Default)]
pub(super) struct ForceWorkspace {
    /// Per-body wrench sums and what to write back.
    pub(super) slots: Vec<Slot>,
    /// The states the elements see, in the batched kernels' layout (`unflat` gives them back as
    /// `GenericState`s).
    pub(super) flat: Vec<Flat>,
    /// The states custom elements see (filled only when there are custom elements).
    pub(super) states: Vec<BodyState>,
    /// rapier's velocities of dynamic bodies as `apply_forces` read them (they become
    /// `World::previous_velocity` when the step is taken); `None` for other slots.
    pub(super) current_velocity: Vec<Option<(Vector, Vector)>>,
    /// Batched elements `apply_forces` redoes one at a time.
    pub(super) redo: Vec<usize>,
}

/// One body's entry in [`World::apply_forces`]'s buffer.
#[derive(Clone, Copy)]
pub(super) struct Slot {
    pub(super) handle: Option<RigidBodyHandle>,
    pub(super) wrench: Wrench,
    pub(super) dynamic: bool,
    pub(super) write: bool,
}

impl Slot {
    const EMPTY: Slot = Slot {
        handle: None,
        wrench: Wrench {
            force: Vector::ZERO,
            torque: Vector::ZERO,
        },
        dynamic: false,
        write: false,
    };
}

/// The slot of a body handle (`None` = the world, slot 0).
pub(super) fn slot_of(h: Option<RigidBodyHandle>) -> usize {
    h.map_or(0, |h| h.into_raw_parts().0 as usize + 1)
}

impl World {
    /// One pass over the bodies: each body's state is read once and shared by all its
    /// elements; the finiteness check and the half-step velocity are done here too.
    #[inline(never)]
    pub(super) fn read_bodies(&mut self) -> Result<(), CoreError> {
        let t = self.time;
        let (v_cap, v_warn2) = self.velocity_cap();
        let half_step = self.options.damping_velocity == DampingVelocity::HalfStep;
        let keep_states = !self.custom.is_empty();
        let ws = &mut self.workspace;
        let (slots, raw) = (&mut ws.slots, &mut ws.current_velocity);
        let (flats, states) = (&mut ws.flat, &mut ws.states);
        slots.iter_mut().for_each(|s| s.handle = None);
        raw.iter_mut().for_each(|r| *r = None);
        if slots.is_empty() {
            slots.push(Slot::EMPTY);
            flats.push(flat(&GenericState::<f64>::WORLD));
            states.push(BodyState::WORLD);
        }
        for (h, rb) in self.physics.bodies.iter() {
            let i = slot_of(Some(h));
            if slots.len() <= i {
                slots.resize(i + 1, Slot::EMPTY);
                flats.resize(i + 1, flat(&GenericState::<f64>::WORLD));
                states.resize(i + 1, BodyState::WORLD);
            }
            if raw.len() <= i {
                raw.resize(i + 1, None);
            }
            let dynamic = rb.is_dynamic();
            let mut state = BodyState::of(rb);
            if dynamic {
                let (p, v, w) = (&state.world_from_body, state.linvel, state.angvel);
                // One sum is finite iff every term is (an overflow to ∞ is a divergence too).
                let sum = p.translation.element_sum() + p.rotation.to_array().iter().sum::<f64>();
                let finite = (sum + v.element_sum() + w.element_sum()).is_finite();
                if !finite || v.length_squared() >= v_warn2 {
                    return Err(diverged(&self.registry.names, h, t, finite, v_cap));
                }
                raw[i] = Some((v, w));
            }
            let prescribed = &self.registry.prescribed;
            if !prescribed.is_empty()
                && let Some((_, m)) = prescribed.iter().find(|(p, _)| *p == h)
            {
                state = m(t);
            } else if let Some(Some((v0, w0))) = self.previous_velocity.get(i).filter(|_| half_step) {
                state.linvel += 0.5 * (state.linvel - *v0);
                state.angvel += 0.5 * (state.angvel - *w0);
            }
            flats[i] = flat(&GenericState::from_state(&state));
            if keep_states {
                states[i] = state;
            }
            let s = &mut slots[i];
            s.handle = Some(h);
            s.wrench = Wrench::default();
            s.dynamic = dynamic;
            s.write = dynamic && (rb.user_force() != Vector::ZERO || rb.user_torque() != Vector::ZERO);
        }
        Ok(())
    }
}
