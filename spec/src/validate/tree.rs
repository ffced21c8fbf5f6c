//! The joint tree: one joint per segment, every chain of parents ends at `ground`.

use super::{err, Diag, Jnt, Seg};
use syn::Error;

/// Every joint's parent and child resolved: one joint per segment, no cycles.
pub(super) fn check_tree(d: &mut Diag, segs: &[Seg], jnts: &[Jnt]) {
    let mut seg_joint: Vec<Option<usize>> = vec![None; segs.len()];
    let mut ok = true;
    for (ji, j) in jnts.iter().enumerate() {
        let Some(c) = j.child else { continue };
        if let Some(prev) = seg_joint[c] {
            d.push(Error::new_spanned(
                j.child_expr.unwrap(),
                format!(
                    "segment `{}` is already carried by joint `{}`; each segment is carried by exactly one joint",
                    segs[c].name, jnts[prev].name
                ),
            ));
            ok = false;
        } else {
            seg_joint[c] = Some(ji);
        }
    }
    for (s, seg) in segs.iter().enumerate() {
        if seg_joint[s].is_none() {
            d.push(err(
                seg.ident.span(),
                format!(
                    "segment `{0}` is carried by no joint; add a joint with `child: {0}`",
                    seg.name
                ),
            ));
            ok = false;
        }
    }
    if !ok {
        return;
    }
    // 0 = not visited, 1 = on the current chain, 2 = reaches ground (or reported)
    let mut state = vec![0u8; jnts.len()];
    for start in 0..jnts.len() {
        let mut chain = Vec::new();
        let mut cur = start;
        loop {
            if state[cur] == 2 {
                break;
            }
            if state[cur] == 1 {
                let at = chain.iter().position(|&x| x == cur).unwrap();
                report_cycle(d, segs, jnts, &chain[at..]);
                break;
            }
            state[cur] = 1;
            chain.push(cur);
            match jnts[cur].parent {
                Some(Some(p)) => cur = seg_joint[p].unwrap(),
                _ => break,
            }
        }
        for j in chain {
            state[j] = 2;
        }
    }
}

fn report_cycle(d: &mut Diag, segs: &[Seg], jnts: &[Jnt], cycle: &[usize]) {
    // start the description at the first-declared joint of the cycle
    let first = (0..cycle.len()).min_by_key(|&i| cycle[i]).unwrap();
    let order: Vec<usize> = cycle[first..]
        .iter()
        .chain(&cycle[..first])
        .copied()
        .collect();
    let j0 = &jnts[order[0]];
    let seg = |j: &Jnt| &segs[j.child.unwrap()].name;
    let par = |j: &Jnt| &segs[j.parent.unwrap().unwrap()].name;
    let msg = if order.len() == 1 {
        format!(
            "joint `{}` attaches segment `{}` to itself; the parent must be `ground` or another segment",
            j0.name,
            seg(j0)
        )
    } else {
        let links: Vec<String> = order
            .iter()
            .map(|&j| {
                let j = &jnts[j];
                format!("`{}` hangs from `{}` (joint `{}`)", seg(j), par(j), j.name)
            })
            .collect();
        format!(
            "cycle in the joint tree: {}; every chain of parents must end at `ground`",
            links.join(", ")
        )
    };
    d.push(err(j0.ident.span(), msg));
}
