//! The hand computation of a revolute arm with a preloaded joint spring on a base body held by a
//! bushing, under gravity (z up): potential energy (bushing, joint spring, gravity), kinetic
//! energy in a chart (base origin, base rotation in world axes, joint angle), Newton on the
//! finite-difference gradient, finite-difference Hessian and polarised mass matrix. Shared by
//! tests/joints.rs (the arm built through the Model API) and tests/sdf_arm.rs (the same arm read
//! from SDFormat).

#![allow(dead_code)]

use bushkit_core::rapier::glamx::DPose3;
use bushkit_core::rapier::glamx::glam::DVec3;
use bushkit_model::{JointKind, JointSpring, Model, ModelBody, ModelBushing, ModelJoint, ModelPose};
use nalgebra::{DMatrix, DVector, Matrix3, UnitQuaternion, Vector3};

/// Gravity [m/s²] (the SDFormat importer's 9.81 too).
pub const G: f64 = 9.81;

/// A pose at a point, unrotated.
pub fn at(x: f64, y: f64, z: f64) -> DPose3 {
    DPose3::from_translation(DVec3::new(x, y, z))
}

/// A body with its frame at `pose`, COM `com` in its frame and inertia about the COM.
pub fn link(name: &str, pose: DPose3, mass: f64, com: [f64; 3], inertia: [[f64; 3]; 3]) -> ModelBody {
    let mut b = ModelBody::new(name, mass, inertia);
    b.assembly_from_body = ModelPose::from_pose(&pose);
    b.com = com;
    b
}

/// A revolute joint whose frame is the child's body frame (URDF's convention).
pub fn revolute(
    name: &str,
    parent: &str,
    child: &str,
    parent_from_joint: DPose3,
    axis: [f64; 3],
) -> ModelJoint {
    ModelJoint {
        name: name.into(),
        kind: JointKind::Revolute { axis, limits: None },
        parent: parent.into(),
        child: child.into(),
        parent_from_joint: ModelPose::from_pose(&parent_from_joint),
        child_from_joint: ModelPose::IDENTITY,
        damping: 0.0,
        spring: None,
        source: format!("test:{name}"),
    }
}

/// Generalized symmetric eigenvalues of (K, M), ascending, with M-normalised vectors (columns).
pub fn gen_eigen(k: &DMatrix<f64>, m: &DMatrix<f64>) -> (Vec<f64>, DMatrix<f64>) {
    let l = m.clone().cholesky().expect("hand M positive definite").l();
    let li = l.try_inverse().expect("invertible");
    let a = &li * k * li.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let e = a.symmetric_eigen();
    let mut idx: Vec<usize> = (0..k.nrows()).collect();
    idx.sort_by(|&i, &j| e.eigenvalues[i].total_cmp(&e.eigenvalues[j]));
    let mut v = DMatrix::zeros(k.nrows(), k.nrows());
    for (c, &i) in idx.iter().enumerate() {
        v.set_column(c, &(li.transpose() * e.eigenvectors.column(i)));
    }
    (idx.iter().map(|&i| e.eigenvalues[i]).collect(), v)
}

/// The arm of joints.rs test 3 and sdf_arm.rs, described once for the model and the hand
/// computation. z up.
pub struct Arm {
    pub m_base: f64,
    pub com_base: Vector3<f64>,
    pub i_base: Matrix3<f64>,
    /// Base frame origin at start (world); the bushing holds it there, frames identity.
    pub base0: Vector3<f64>,
    pub k_bushing: [f64; 6],
    /// Joint point in the base frame; the joint frame has the base frame's axes.
    pub joint: Vector3<f64>,
    /// Joint axis in the joint frame.
    pub axis: Vector3<f64>,
    pub m_link: f64,
    pub com_link: Vector3<f64>,
    pub i_link: Matrix3<f64>,
    pub k_joint: f64,
    pub reference: f64,
}

/// A configuration in the hand chart: base origin, base rotation, joint angle.
#[derive(Clone, Copy)]
pub struct Config {
    pub p: Vector3<f64>,
    pub r: UnitQuaternion<f64>,
    pub q: f64,
}

/// The rotation vector of a unit quaternion, 2·atan2(|v|, w)·v/|v| (accurate at small angles,
/// where an arccos of the trace loses half the digits).
pub fn log(r: &UnitQuaternion<f64>) -> Vector3<f64> {
    let (w, v) = (r.scalar(), r.vector().into_owned());
    let (w, v) = if w < 0.0 { (-w, -v) } else { (w, v) };
    let s = v.norm();
    if s == 0.0 { v } else { v * (2.0 * s.atan2(w) / s) }
}

impl Arm {
    /// The arm of joints.rs test 3: an off-centre, non-principal base on a stiff mount and a
    /// link whose weight loads both the mount and the spring.
    pub fn test3() -> Self {
        Self {
            m_base: 5.0,
            com_base: Vector3::new(0.01, -0.02, 0.03),
            i_base: Matrix3::new(0.05, 0.002, 0.0, 0.002, 0.06, 0.001, 0.0, 0.001, 0.07),
            base0: Vector3::new(0.1, 0.2, 0.5),
            k_bushing: [2.0e4, 3.0e4, 4.0e4, 800.0, 900.0, 1000.0],
            joint: Vector3::new(0.05, 0.02, 0.1),
            axis: Vector3::new(0.0, 1.0, 0.0),
            m_link: 1.5,
            com_link: Vector3::new(0.3, 0.0, 0.02),
            i_link: Matrix3::new(0.002, 0.0, 0.0005, 0.0, 0.02, 0.0, 0.0005, 0.0, 0.021),
            k_joint: 40.0,
            reference: 0.4,
        }
    }

    pub fn model(&self) -> Model {
        let mut model = Model::new("arm on a base");
        model.gravity = [0.0, 0.0, -G];
        let rows = |m: &Matrix3<f64>| -> [[f64; 3]; 3] {
            std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]))
        };
        let base_pose = at(self.base0.x, self.base0.y, self.base0.z);
        model.bodies.push(link(
            "base",
            base_pose,
            self.m_base,
            self.com_base.into(),
            rows(&self.i_base),
        ));
        let pj = at(self.joint.x, self.joint.y, self.joint.z);
        model.bodies.push(link(
            "arm",
            base_pose * pj,
            self.m_link,
            self.com_link.into(),
            rows(&self.i_link),
        ));
        let mut mount = ModelBushing::diagonal("mount", "ground", "base", self.k_bushing, [0.0; 6]);
        mount.body_a_from_frame_a = ModelPose::from_pose(&base_pose);
        model.bushings.push(mount);
        let mut j = revolute("hinge", "base", "arm", pj, self.axis.into());
        j.spring = Some(JointSpring {
            stiffness: self.k_joint,
            reference: self.reference,
        });
        model.joints.push(j);
        model
    }

    /// World axis, joint point and link pose of a configuration.
    pub fn link_pose(&self, x: &Config) -> (Vector3<f64>, Vector3<f64>, UnitQuaternion<f64>) {
        let a = x.r * self.axis;
        let pj = x.p + x.r * self.joint;
        let rl = UnitQuaternion::from_scaled_axis(a * x.q) * x.r;
        (a, pj, rl)
    }

    /// The potential energy: bushing (deflection of the base frame from its start, rotation
    /// vector of its rotation), joint spring ½k(q − reference)², gravity −Σ m g·c (relative to
    /// the start, which only shifts V by a constant).
    pub fn potential(&self, x: &Config) -> f64 {
        let d = x.p - self.base0;
        let th = log(&x.r);
        let k = self.k_bushing;
        let bushing = 0.5 * (k[0] * d.x * d.x + k[1] * d.y * d.y + k[2] * d.z * d.z)
            + 0.5 * (k[3] * th.x * th.x + k[4] * th.y * th.y + k[5] * th.z * th.z);
        let spring = 0.5 * self.k_joint * (x.q - self.reference).powi(2);
        let (_, pj, rl) = self.link_pose(x);
        let c_base = x.p + x.r * self.com_base;
        let c_link = pj + rl * self.com_link;
        let c_base0 = self.base0 + self.com_base;
        let c_link0 = self.base0 + self.joint + self.com_link;
        let gravity = G * (self.m_base * (c_base.z - c_base0.z) + self.m_link * (c_link.z - c_link0.z));
        bushing + spring + gravity
    }

    /// The configuration moved by δ = (δp of the base origin, δψ rotation about it in world
    /// axes, δq).
    pub fn moved(x: &Config, d: &DVector<f64>) -> Config {
        Config {
            p: x.p + Vector3::new(d[0], d[1], d[2]),
            r: UnitQuaternion::from_scaled_axis(Vector3::new(d[3], d[4], d[5])) * x.r,
            q: x.q + d[6],
        }
    }

    /// Kinetic energy for chart rates (v of the base origin, ω of the base, q̇) at `x`.
    pub fn kinetic(&self, x: &Config, rate: &DVector<f64>) -> f64 {
        let v = Vector3::new(rate[0], rate[1], rate[2]);
        let w = Vector3::new(rate[3], rate[4], rate[5]);
        let (a, pj, rl) = self.link_pose(x);
        let c_base = x.p + x.r * self.com_base;
        let c_link = pj + rl * self.com_link;
        let v_base = v + w.cross(&(c_base - x.p));
        let w_link = w + a * rate[6];
        let v_link = v + w.cross(&(c_link - x.p)) + (a * rate[6]).cross(&(c_link - pj));
        let (rb, rl) = (x.r.to_rotation_matrix(), rl.to_rotation_matrix());
        let ib = rb.matrix() * self.i_base * rb.matrix().transpose();
        let il = rl.matrix() * self.i_link * rl.matrix().transpose();
        0.5 * self.m_base * v_base.norm_squared()
            + 0.5 * w.dot(&(ib * w))
            + 0.5 * self.m_link * v_link.norm_squared()
            + 0.5 * w_link.dot(&(il * w_link))
    }

    pub fn gradient(&self, x: &Config, h: f64) -> DVector<f64> {
        DVector::from_fn(7, |i, _| {
            let mut e = DVector::zeros(7);
            e[i] = h;
            (self.potential(&Self::moved(x, &e)) - self.potential(&Self::moved(x, &(-&e)))) / (2.0 * h)
        })
    }

    pub fn hessian(&self, x: &Config, h: f64) -> DMatrix<f64> {
        let v = |d: DVector<f64>| self.potential(&Self::moved(x, &d));
        let e = |i: usize| {
            let mut e = DVector::zeros(7);
            e[i] = h;
            e
        };
        let hm = DMatrix::from_fn(7, 7, |i, j| {
            (v(e(i) + e(j)) - v(e(i) - e(j)) - v(e(j) - e(i)) + v(-e(i) - e(j))) / (4.0 * h * h)
        });
        (&hm + hm.transpose()) * 0.5
    }

    /// Newton on the finite-difference gradient of the hand potential.
    pub fn equilibrium(&self) -> Config {
        let mut x = Config {
            p: self.base0,
            r: UnitQuaternion::identity(),
            q: 0.0,
        };
        for _ in 0..50 {
            let g = self.gradient(&x, 1e-6);
            if g.amax() < 1e-9 {
                return x;
            }
            let step = self
                .hessian(&x, 1e-4)
                .lu()
                .solve(&g)
                .expect("hand Hessian invertible");
            x = Self::moved(&x, &(-step));
        }
        panic!("hand Newton did not converge");
    }

    /// The hand mass matrix by polarisation of the kinetic energy (exact for a quadratic form).
    pub fn mass(&self, x: &Config) -> DMatrix<f64> {
        let t = |r: DVector<f64>| self.kinetic(x, &r);
        let e = |i: usize| {
            let mut e = DVector::zeros(7);
            e[i] = 1.0;
            e
        };
        DMatrix::from_fn(7, 7, |i, j| {
            if i == j {
                2.0 * t(e(i))
            } else {
                t(e(i) + e(j)) - t(e(i)) - t(e(j))
            }
        })
    }
}
