//! The paper's words for the spine's modes, from bushkit's generic mode description.
//!
//! bushkit names a mode relative to the model's declared axes (the spine: y up, z forward, x
//! lateral) — yaw, fore-aft, fore-aft bending, axial … — and gives the tag holding most of its
//! strain. Valentini & Pennestrì (2016) speak of torsion, sagittal and lateral bending and axial
//! modes, and of spinal regions; the spine file tags its bodies `head`, `cervical`, `thoracic`,
//! `lumbar`, `pelvis` and `viscera`.

use bushkit_modal::{ModeDescription, Motion};

/// The paper's word for a mode's motion: rotation about the vertical is *torsion*, motion in
/// the sagittal (vertical–fore-aft) plane *sagittal bending*, in the frontal plane *lateral
/// bending*, along the spine *axial* — whether the whole body rocks on the buttocks (the first
/// three modes) or the spine deforms.
#[must_use]
pub fn paper_kind(motion: Motion) -> &'static str {
    match motion {
        Motion::RigidBody => "rigid body",
        Motion::Yaw | Motion::Torsion => "torsion",
        Motion::ForeAft | Motion::Pitch | Motion::ForeAftBending => "sagittal bending",
        Motion::Lateral | Motion::Roll | Motion::LateralBending => "lateral bending",
        Motion::Vertical | Motion::Axial => "axial",
    }
}

/// The spinal regions from head to pelvis: two adjacent ones sharing a mode's strain name a
/// junction.
const SPINE: [&str; 4] = ["cervical", "thoracic", "lumbar", "pelvis"];

/// The paper's word for where a mode lives: `whole body on base` when the buttocks hold most
/// of the strain, a junction (`cervicothoracic`, `thoracolumbar`, `lumbopelvic`) when two
/// adjacent regions each hold more than 30 %, else the region with the largest share.
#[must_use]
pub fn paper_region(d: &ModeDescription) -> String {
    if d.region.as_deref() == Some(bushkit_modal::classify::BASE) {
        return "whole body on base".into();
    }
    let total: f64 = d.region_shares.values().sum();
    let mut ranked: Vec<(&str, f64)> = d.region_shares.iter().map(|(k, v)| (k.as_str(), *v)).collect();
    ranked.sort_by(|a, b| b.1.total_cmp(&a.1));
    if total > 0.0
        && let [(a, sa), (b, sb), ..] = ranked[..]
        && sa > 0.3 * total
        && sb > 0.3 * total
        && let (Some(i), Some(j)) = (
            SPINE.iter().position(|r| *r == a),
            SPINE.iter().position(|r| *r == b),
        )
        && i.abs_diff(j) == 1
    {
        return ["cervicothoracic", "thoracolumbar", "lumbopelvic"][i.min(j)].into();
    }
    d.region_label().to_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn motions_map_to_the_papers_words() {
        assert_eq!(paper_kind(Motion::Yaw), "torsion");
        assert_eq!(paper_kind(Motion::ForeAft), "sagittal bending");
        assert_eq!(paper_kind(Motion::ForeAftBending), "sagittal bending");
        assert_eq!(paper_kind(Motion::Roll), "lateral bending");
        assert_eq!(paper_kind(Motion::Axial), "axial");
    }
}
