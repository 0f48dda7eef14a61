//! Parameters: valid and unique names, compiled values, evaluation order and cycles.

use super::Linker;
use crate::compile::ir::CParam;
use crate::compile::load::RawParam;
use crate::expr::{Code, is_identifier, is_reserved};

impl Linker {
    pub(super) fn params(&mut self, raw: Vec<RawParam>) -> (Vec<CParam>, Vec<usize>) {
        let mut keep = vec![true; raw.len()];
        for (i, p) in raw.iter().enumerate() {
            if !is_identifier(&p.local) {
                self.error(
                    p.name_loc,
                    format!(
                        "parameter name `{}` is not a valid name (letters, digits and `_`, not starting with a digit)",
                        p.name
                    ),
                );
            } else if is_reserved(&p.local) {
                self.error(
                    p.name_loc,
                    format!(
                        "parameter name `{}` is reserved (a function or constant of the expression language)",
                        p.name
                    ),
                );
            }
            if let Some(&first) = self.param_index.get(&p.name) {
                let at = self.loc_string(raw[first].name_loc);
                self.error(
                    p.name_loc,
                    format!("duplicate parameter `{}` (first defined at {at})", p.name),
                );
                keep[i] = false;
            } else {
                self.param_index.insert(p.name.clone(), i);
            }
        }
        let mut params: Vec<CParam> = Vec::with_capacity(raw.len());
        for p in &raw {
            let code = self.value(&p.value, p.eval_scope, p.value_loc).code;
            params.push(CParam {
                name: p.name.clone(),
                code,
                loc: p.value_loc,
                top_include: p.top_include,
                top_prefix: p.top_prefix.clone(),
            });
        }
        for (i, k) in keep.iter().enumerate() {
            if !k {
                params[i].code = Code::poison();
            }
        }
        let order = self.param_order(&mut params, &raw);
        (params, order)
    }

    /// Topological order of the parameters; cycles are reported and their members poisoned.
    pub(super) fn param_order(&mut self, params: &mut [CParam], raw: &[RawParam]) -> Vec<usize> {
        #[derive(Clone, Copy, PartialEq)]
        enum Mark {
            New,
            Active,
            Done,
        }
        let n = params.len();
        let deps: Vec<Vec<usize>> = params.iter().map(|p| p.code.slots().collect()).collect();
        let mut mark = vec![Mark::New; n];
        let mut order = Vec::with_capacity(n);
        let mut in_cycle = vec![false; n];
        for start in 0..n {
            if mark[start] != Mark::New {
                continue;
            }
            // Iterative DFS: (node, next dependency to visit).
            let mut stack: Vec<(usize, usize)> = vec![(start, 0)];
            mark[start] = Mark::Active;
            while let Some(&mut (node, ref mut next)) = stack.last_mut() {
                if let Some(&d) = deps[node].get(*next) {
                    *next += 1;
                    match mark[d] {
                        Mark::New => {
                            mark[d] = Mark::Active;
                            stack.push((d, 0));
                        }
                        Mark::Active => {
                            let k = stack.iter().position(|(x, _)| *x == d).unwrap_or(0);
                            let members: Vec<usize> = stack[k..].iter().map(|(x, _)| *x).collect();
                            if members.iter().all(|&m| !in_cycle[m]) {
                                let mut names: Vec<&str> =
                                    members.iter().map(|&m| raw[m].name.as_str()).collect();
                                names.push(raw[d].name.as_str());
                                let msg = format!(
                                    "parameter cycle: {}",
                                    names
                                        .iter()
                                        .map(|s| format!("`{s}`"))
                                        .collect::<Vec<_>>()
                                        .join(" -> ")
                                );
                                self.error(raw[d].value_loc, msg);
                            }
                            for m in members {
                                in_cycle[m] = true;
                            }
                        }
                        Mark::Done => {}
                    }
                } else {
                    mark[node] = Mark::Done;
                    order.push(node);
                    stack.pop();
                }
            }
        }
        for (i, c) in in_cycle.iter().enumerate() {
            if *c {
                params[i].code = Code::poison();
            }
        }
        order
    }
}
