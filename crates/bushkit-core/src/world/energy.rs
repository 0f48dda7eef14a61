//! Energy bookkeeping of a [`World`]: kinetic, elastic and gravitational energy and the power
//! the dampers dissipate.

use super::World;

impl World {
    /// Energy bookkeeping at the current state.
    pub fn energy(&self) -> Energy {
        let mut e = Energy::default();
        for (_, rb) in self.physics.bodies.iter() {
            if !rb.is_dynamic() {
                continue;
            }
            let mp = &rb.mass_properties().local_mprops;
            let m = mp.mass();
            let v = rb.linvel();
            let w_body = rb.position().rotation.inverse() * rb.angvel();
            let i_body = mp.reconstruct_inertia_matrix();
            e.kinetic += 0.5 * m * v.length_squared() + 0.5 * w_body.dot(i_body * w_body);
            e.gravity -= m * self.options.gravity.dot(rb.center_of_mass());
        }
        for el in self.elements() {
            let [ha, hb] = el.bodies();
            if let (Some(a), Some(b)) = (self.state(ha), self.state(hb)) {
                e.elastic += el.potential_energy(&a, &b);
                e.dissipation_rate += el.dissipated_power(&a, &b);
            }
        }
        e
    }
}

/// Energy of a world \[J\] and the power its dampers dissipate \[W\].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Energy {
    /// Kinetic energy of dynamic bodies.
    pub kinetic: f64,
    /// Elastic energy stored in elements.
    pub elastic: f64,
    /// Gravitational potential energy (zero at the world origin).
    pub gravity: f64,
    /// Power dissipated by element damping (≥ 0).
    pub dissipation_rate: f64,
}

impl Energy {
    /// Kinetic + elastic + gravitational.
    pub fn total(&self) -> f64 {
        self.kinetic + self.elastic + self.gravity
    }
}
