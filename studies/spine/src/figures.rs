//! Figures from linear models: skeletons of bodies and elements, mode shapes.

use bushkit_modal::LinearModel;
use bushkit_plot::{Link, Node, Skeleton};
use nalgebra::DVector;

/// The undeformed skeleton of a linear model: a node per body at its centre of mass (base
/// bodies drawn as ground nodes at the element attachment points), a link per element.
pub fn skeleton(lin: &LinearModel) -> Skeleton {
    deformed(lin, None, 0.0)
}

/// The skeleton displaced by `scale·φ` (translations of the centres of mass).
pub fn deformed(lin: &LinearModel, phi: Option<&DVector<f64>>, scale: f64) -> Skeleton {
    let mut s = Skeleton::new();
    let mut node_of = vec![None; lin.bodies.len()];
    for (i, b) in lin.bodies.iter().enumerate() {
        if b.base.is_some() {
            continue;
        }
        let mut p = b.state.world_com().to_array();
        if let Some(phi) = phi {
            for (a, x) in p.iter_mut().enumerate() {
                if let Some(d) = b.dofs[a] {
                    *x += scale * phi[d];
                }
            }
        }
        let radius = 0.004 + 0.004 * b.mass.max(0.0).cbrt();
        node_of[i] = Some(s.add_node(Node::body(b.name.clone(), p, radius)));
    }
    for e in &lin.elements {
        let ends: Vec<usize> = (0..2)
            .map(|k| match e.bodies[k].and_then(|b| node_of[b]) {
                Some(n) => n,
                None => s.add_node(Node::ground(
                    format!("{} (ground)", e.name),
                    e.attachments[k].to_array(),
                )),
            })
            .collect();
        s.add_link(if e.kind == "spring" {
            Link::spring(ends[0], ends[1])
        } else {
            Link::bushing(ends[0], ends[1])
        });
    }
    s
}

/// Scale so that the largest translation of `phi` is `fraction` of the model height.
pub fn mode_scale(lin: &LinearModel, phi: &DVector<f64>, fraction: f64) -> f64 {
    let ys: Vec<f64> = lin.bodies.iter().map(|b| b.state.world_com().y).collect();
    let height = ys.iter().copied().fold(f64::MIN, f64::max) - ys.iter().copied().fold(f64::MAX, f64::min);
    let mut max: f64 = 0.0;
    for (i, (_, axis)) in lin.dofs.iter().enumerate() {
        if axis.index() < 3 {
            max = max.max(phi[i].abs());
        }
    }
    if max > 0.0 {
        fraction * height.max(0.1) / max
    } else {
        0.0
    }
}
