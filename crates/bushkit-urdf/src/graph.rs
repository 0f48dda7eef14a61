//! Loops among the joints of a file, at the level of links (before links are merged into
//! bodies), reported as the model's joint validation reports them.

use std::collections::{HashMap, VecDeque};

/// The first joint (in file order) that closes a loop, with the joints of the path it closes
/// (in order from its parent to its child): `joints` are `(parent link, child link)`; `world`
/// is a link like the others; a joint from a link to itself is skipped.
pub(crate) fn first_loop(joints: &[(&str, &str)]) -> Option<(usize, Vec<usize>)> {
    let mut adjacent: HashMap<&str, Vec<(&str, usize)>> = HashMap::new();
    for (k, (p, c)) in joints.iter().enumerate() {
        if p == c {
            continue; // a joint between a link and itself is reported on its own
        }
        if let Some(path) = path_between(&adjacent, p, c) {
            return Some((k, path));
        }
        adjacent.entry(p).or_default().push((c, k));
        adjacent.entry(c).or_default().push((p, k));
    }
    None
}

fn path_between<'a>(
    adjacent: &HashMap<&'a str, Vec<(&'a str, usize)>>,
    from: &'a str,
    to: &'a str,
) -> Option<Vec<usize>> {
    let mut came_by: HashMap<&str, Option<(&str, usize)>> = HashMap::from([(from, None)]);
    let mut queue = VecDeque::from([from]);
    while let Some(at) = queue.pop_front() {
        if at == to {
            let mut path = Vec::new();
            let mut cur = at;
            while let Some(Some((prev, k))) = came_by.get(cur) {
                path.push(*k);
                cur = prev;
            }
            path.reverse();
            return Some(path);
        }
        for (next, k) in adjacent.get(at).into_iter().flatten() {
            if !came_by.contains_key(next) {
                came_by.insert(next, Some((at, *k)));
                queue.push_back(next);
            }
        }
    }
    None
}

/// The message of a loop closed by joint `closing` through `path`.
pub(crate) fn loop_message(names: &[&str], closing: usize, path: &[usize], through_world: bool) -> String {
    let mut joints: Vec<String> = path.iter().map(|k| format!("`{}`", names[*k])).collect();
    joints.push(format!("`{}`", names[closing]));
    let through = if through_world { " through the ground" } else { "" };
    format!(
        "joints {} form a loop{through}: bushkit's joints form a tree; close the loop with a stiff bushing \
         in place of `{}` (Drake's linear_bushing_rpy, as in its Strandbeest)",
        joints.join(", "),
        names[closing]
    )
}
