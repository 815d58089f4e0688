//! Turning an outcome table over a leaf's propositions into guards: the
//! disjoint cubes of valuations that share an outcome.

/// The indices of the set bits of `mask`, in increasing order.
pub(super) fn bits(mask: u32) -> Vec<usize> {
    (0..32).filter(|i| mask >> i & 1 == 1).collect()
}

/// Splits an outcome table over `n` propositions (bit `i` of the index is
/// proposition `i`) into disjoint cubes that cover every valuation, splitting
/// on propositions in order (value `true` first) and skipping those the
/// outcome does not depend on.
pub(super) fn cubes<T: Copy + PartialEq>(table: &[T], n: usize) -> Vec<(Vec<(usize, bool)>, T)> {
    fn go<T: Copy + PartialEq>(
        table: &[T],
        n: usize,
        var: usize,
        fixed: &mut Vec<(usize, bool)>,
        out: &mut Vec<(Vec<(usize, bool)>, T)>,
    ) {
        let base: usize = fixed.iter().filter(|l| l.1).map(|l| 1 << l.0).sum();
        // The outcomes over the propositions `var..n` (bit 0 of `r` is `var`);
        // propositions below `var` that are not fixed do not matter here.
        let sub: Vec<T> = (0usize..1 << (n - var)).map(|r| table[base | r << var]).collect();
        if sub.iter().all(|o| *o == sub[0]) {
            out.push((fixed.clone(), sub[0]));
            return;
        }
        let lo = sub.iter().step_by(2);
        let hi = sub.iter().skip(1).step_by(2);
        if lo.eq(hi) {
            go(table, n, var + 1, fixed, out);
            return;
        }
        for b in [true, false] {
            fixed.push((var, b));
            go(table, n, var + 1, fixed, out);
            fixed.pop();
        }
    }
    let mut out = Vec::new();
    go(table, n, 0, &mut Vec::new(), &mut out);
    out
}
