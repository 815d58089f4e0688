//! Difference bound matrices (DBMs): the zones of the symbolic semantics.
//!
//! A zone over clocks `x_1 … x_n` is a conjunction of constraints
//! `x_i - x_j ≺ c` (with `x_0 = 0`, `≺` one of `<`, `<=`); the matrix holds the
//! tightest bound of every difference. A bound is encoded as one integer
//! ([`Raw`]), UPPAAL's encoding: `(c, <=)` is `2c + 1`, `(c, <)` is `2c`, and
//! [`INF`] is no bound. With this encoding the order of bounds is the order of
//! integers and a sum of bounds is one addition.
//!
//! Every operation keeps the matrix *canonical* (every entry the tightest bound
//! implied by all others, i.e. closed under Floyd–Warshall's shortest paths),
//! so emptiness is a negative diagonal, inclusion is an entry-wise comparison,
//! and [`Dbm::constrain`] needs only the `O(n²)` incremental closure through
//! the tightened entry.
//!
//! # Why not a crate
//!
//! `clock-zones` (0.4.1, the only DBM crate on crates.io; there is no
//! `clock-dbm`) was considered. Its integer zones use the same encoding of
//! bounds and are correct on the operations they have, but they lack what a
//! checker needs: there is no way to write a bound (so no extrapolation can be
//! implemented on top of them), no subtraction (needed for the exact deadlock
//! test), no scaling (needed for exact rational witnesses), no projection onto
//! a subset of clocks (needed for the active-clock reduction), and additions
//! `expect` on overflow (an abort on user input, which the house rules
//! forbid). Its constraint closes through both ends of the tightened entry
//! (two `O(n²)` passes where one suffices) and does not report emptiness, and
//! its intersection re-closes in `O(n³)`. `benches/dbm.rs` measures one
//! exploration step (delay, guards, a reset, an inclusion test) with both.
//! The operations below are the textbook ones (Bengtsson and Yi, "Timed
//! Automata: Semantics, Algorithms and Tools", 2004), each a few lines, and
//! tested against a brute-force check on valuations.

/// One bound `(c, ≺)` encoded as an integer: `2c + 1` for `<=`, `2c` for `<`.
pub type Raw = i64;

/// No bound (`< ∞`).
pub const INF: Raw = i64::MAX;

/// The bound `(0, <=)`.
pub const LE_ZERO: Raw = 1;

/// The largest constant a bound may carry: sums of two bounds never overflow.
pub const MAX_CONSTANT: i64 = 1 << 60;

/// `(c, <=)`.
#[inline]
pub fn le(c: i64) -> Raw {
    2 * c + 1
}

/// `(c, <)`.
#[inline]
pub fn lt(c: i64) -> Raw {
    2 * c
}

/// The constant of a finite bound.
#[inline]
pub fn constant(b: Raw) -> i64 {
    b >> 1
}

/// `true` for a non-strict (`<=`) bound.
#[inline]
pub fn is_weak(b: Raw) -> bool {
    b & 1 == 1
}

/// The sum of two bounds: `(a, ≺) + (b, ≺')` is `(a + b, <)` if either is strict.
#[inline]
pub fn add(a: Raw, b: Raw) -> Raw {
    if a == INF || b == INF { INF } else { a + b - ((a | b) & 1) }
}

/// The bound that holds exactly where `b` does not: `not (x - y ≺ c)` is
/// `y - x ≺' -c` with the other strictness.
#[inline]
pub fn negate(b: Raw) -> Raw {
    debug_assert!(b != INF);
    // (c, <=) -> (-c, <); (c, <) -> (-c, <=)
    if is_weak(b) { lt(-constant(b)) } else { le(-constant(b)) }
}

/// A canonical, non-empty zone over `dim - 1` clocks (index 0 is the
/// reference clock, always 0).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Dbm {
    dim: usize,
    m: Vec<Raw>,
}

impl Dbm {
    /// The zone where every clock is 0.
    pub fn zero(dim: usize) -> Dbm {
        assert!(dim >= 1, "a DBM has the reference clock");
        Dbm { dim, m: vec![LE_ZERO; dim * dim] }
    }

    /// The zone of every valuation (every clock non-negative).
    pub fn universe(dim: usize) -> Dbm {
        let mut m = vec![INF; dim * dim];
        for i in 0..dim {
            m[i * dim + i] = LE_ZERO;
            m[i] = LE_ZERO; // 0 - x_i <= 0
        }
        Dbm { dim, m }
    }

    /// The number of clocks plus one.
    #[inline]
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// The bound on `x_i - x_j`.
    #[inline]
    pub fn get(&self, i: usize, j: usize) -> Raw {
        self.m[i * self.dim + j]
    }

    #[inline]
    fn set(&mut self, i: usize, j: usize, b: Raw) {
        self.m[i * self.dim + j] = b;
    }

    /// The raw matrix, row by row (for hashing and memory accounting).
    pub fn as_slice(&self) -> &[Raw] {
        &self.m
    }

    /// Delay (`up`): every clock may grow, by the same amount, without bound.
    pub fn up(&mut self) {
        for i in 1..self.dim {
            self.set(i, 0, INF);
        }
    }

    /// Past (`down`): every valuation from which the zone can be reached by
    /// letting time pass.
    pub fn down(&mut self) {
        for j in 1..self.dim {
            let mut b = LE_ZERO;
            for i in 1..self.dim {
                b = b.min(self.get(i, j));
            }
            self.set(0, j, b);
        }
    }

    /// Intersects with `x_i - x_j ≺ c` (`b` encoded); `false` if the result is
    /// empty, in which case the matrix is left in an unspecified state and must
    /// not be used.
    pub fn constrain(&mut self, i: usize, j: usize, b: Raw) -> bool {
        if b >= self.get(i, j) {
            return true;
        }
        if add(self.get(j, i), b) < LE_ZERO {
            return false;
        }
        self.set(i, j, b);
        let n = self.dim;
        // Incremental closure through the new edge i -> j.
        for k in 0..n {
            let ki = self.get(k, i);
            if ki == INF {
                continue;
            }
            let kij = add(ki, b);
            for l in 0..n {
                let jl = self.get(j, l);
                if jl == INF {
                    continue;
                }
                let c = add(kij, jl);
                if c < self.get(k, l) {
                    self.set(k, l, c);
                }
            }
        }
        true
    }

    /// Resets clock `x` (an index `>= 1`) to 0.
    pub fn reset(&mut self, x: usize) {
        for j in 0..self.dim {
            let (a, b) = (self.get(0, j), self.get(j, 0));
            self.set(x, j, a);
            self.set(j, x, b);
        }
        self.set(x, x, LE_ZERO);
    }

    /// Forgets everything about clock `x` (it may be any non-negative value).
    pub fn free(&mut self, x: usize) {
        for j in 0..self.dim {
            if j != x {
                self.set(x, j, INF);
                let b = self.get(j, 0);
                self.set(j, x, b);
            }
        }
        self.set(0, x, LE_ZERO);
    }

    /// `true` if every valuation of `other` is in `self` (both of the same
    /// dimension).
    pub fn includes(&self, other: &Dbm) -> bool {
        debug_assert_eq!(self.dim, other.dim);
        self.m.iter().zip(&other.m).all(|(a, b)| a >= b)
    }

    /// Intersects with `other`; `false` if empty.
    pub fn intersect(&mut self, other: &Dbm) -> bool {
        debug_assert_eq!(self.dim, other.dim);
        for i in 0..self.dim {
            for j in 0..self.dim {
                if i != j && other.get(i, j) < self.get(i, j) && !self.constrain(i, j, other.get(i, j)) {
                    return false;
                }
            }
        }
        true
    }

    /// Floyd–Warshall closure; `false` if the zone is empty.
    pub fn close(&mut self) -> bool {
        let n = self.dim;
        for k in 0..n {
            for i in 0..n {
                let ik = self.get(i, k);
                if ik == INF {
                    continue;
                }
                for j in 0..n {
                    let kj = self.get(k, j);
                    if kj == INF {
                        continue;
                    }
                    let c = add(ik, kj);
                    if c < self.get(i, j) {
                        self.set(i, j, c);
                    }
                }
            }
            if self.get(k, k) < LE_ZERO {
                return false;
            }
        }
        (0..n).all(|i| self.get(i, i) >= LE_ZERO)
    }

    /// LU extrapolation (`Extra_LU`, Behrmann, Bouyer, Larsen and Pelánek,
    /// "Lower and upper bounds in zone-based abstractions of timed automata",
    /// 2006), then closure. `lower[i]` is the largest constant clock `i` is
    /// compared with in a lower bound (`x > c`, `x >= c`, `x == c`), `upper[i]`
    /// the same for upper bounds (`x < c`, `x <= c`, `x == c`, invariants);
    /// both `0` for the reference clock. Sound and complete for the
    /// reachability of locations in diagonal-free networks, and finite.
    pub fn extrapolate_lu(&mut self, lower: &[i64], upper: &[i64]) {
        let n = self.dim;
        debug_assert!(lower.len() == n && upper.len() == n);
        let mut changed = false;
        for (i, &low) in lower.iter().enumerate() {
            for (j, &up) in upper.iter().enumerate() {
                if i == j {
                    continue;
                }
                let b = self.get(i, j);
                if b == INF {
                    continue;
                }
                if i != 0 && b > le(low) {
                    self.set(i, j, INF);
                    changed = true;
                } else if b < lt(-up) {
                    self.set(i, j, lt(-up));
                    changed = true;
                }
            }
        }
        if changed {
            let nonempty = self.close();
            debug_assert!(nonempty, "extrapolation only adds valuations");
        }
    }

    /// The zones whose union is `self` minus `other` (pairwise disjoint; empty
    /// if `other` includes `self`).
    pub fn subtract(&self, other: &Dbm) -> Vec<Dbm> {
        let mut out = Vec::new();
        let mut rest = self.clone();
        for i in 0..self.dim {
            for j in 0..self.dim {
                let b = other.get(i, j);
                if i == j || b == INF || b >= rest.get(i, j) {
                    continue;
                }
                let mut piece = rest.clone();
                if piece.constrain(j, i, negate(b)) {
                    out.push(piece);
                }
                if !rest.constrain(i, j, b) {
                    return out;
                }
            }
        }
        out
    }

    /// Multiplies every constant by `factor` (the same zone in a unit
    /// `factor` times finer).
    pub fn scale(&mut self, factor: i64) {
        for b in &mut self.m {
            if *b != INF {
                *b = if is_weak(*b) { le(constant(*b) * factor) } else { lt(constant(*b) * factor) };
            }
        }
    }

    /// A new zone over the clocks `map` of this one: clock `i` of the result
    /// is clock `map[i - 1]` of `self` (index 0, the reference clock, makes a
    /// clock that is 0 now). Canonical if `self` is.
    pub fn project(&self, map: &[usize]) -> Dbm {
        let dim = map.len() + 1;
        let at = |i: usize| if i == 0 { 0 } else { map[i - 1] };
        let mut m = vec![LE_ZERO; dim * dim];
        for i in 0..dim {
            for j in 0..dim {
                if i != j {
                    m[i * dim + j] = self.get(at(i), at(j));
                }
            }
        }
        Dbm { dim, m }
    }

    /// `true` if the integer valuation `v` (`v[0]` is 0) lies in the zone.
    pub fn contains(&self, v: &[i64]) -> bool {
        (0..self.dim).all(|i| {
            (0..self.dim).all(|j| {
                let b = self.get(i, j);
                b == INF || {
                    let d = v[i] - v[j];
                    d < constant(b) || (d == constant(b) && is_weak(b))
                }
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Every integer valuation with clocks in `0..=max` (`v[0]` is the
    /// reference clock); zones are scaled so that integers are fine enough.
    fn valuations(clocks: usize, max: i64) -> Vec<Vec<i64>> {
        let mut out = vec![vec![0]];
        for _ in 0..clocks {
            out = out.into_iter().flat_map(|v| (0..=max).map(move |c| [v.clone(), vec![c]].concat())).collect();
        }
        out
    }

    /// A constraint `x_i - x_j ≺ c` on a valuation.
    fn holds(v: &[i64], (i, j, b): (usize, usize, Raw)) -> bool {
        let d = v[i] - v[j];
        d < constant(b) || (d == constant(b) && is_weak(b))
    }

    fn constraint(dim: usize) -> impl Strategy<Value = (usize, usize, Raw)> {
        (0..dim, 0..dim, -3i64..=3, any::<bool>())
            .prop_filter("no diagonal", |(i, j, _, _)| i != j)
            .prop_map(|(i, j, c, w)| (i, j, if w { le(c) } else { lt(c) }))
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]

        /// Constraining is exact: a valuation on a grid four times finer (so
        /// chains of strict bounds have points between them) is in the zone
        /// iff it meets every constraint.
        #[test]
        fn constrain_is_exact(cs in proptest::collection::vec(constraint(3), 0..6)) {
            let mut z = Dbm::universe(3);
            let mut nonempty = true;
            for &(i, j, b) in &cs {
                nonempty = nonempty && z.constrain(i, j, b);
            }
            let fine: Vec<_> = cs.iter().map(|&(i, j, b)| (i, j, if is_weak(b) { le(4 * constant(b)) } else { lt(4 * constant(b)) })).collect();
            let points: Vec<_> = valuations(2, 60).into_iter().filter(|v| fine.iter().all(|&c| holds(v, c))).collect();
            prop_assert_eq!(nonempty, !points.is_empty());
            if nonempty {
                let mut scaled = z.clone();
                scaled.scale(4);
                for v in valuations(2, 60) {
                    prop_assert_eq!(scaled.contains(&v), fine.iter().all(|&c| holds(&v, c)), "{:?}", v);
                }
                // Canonical: closing again changes nothing.
                let mut again = z.clone();
                prop_assert!(again.close());
                prop_assert_eq!(&again, &z);
            }
        }

        /// Subtraction gives disjoint pieces whose union is the difference.
        #[test]
        fn subtract_is_exact(a in proptest::collection::vec(constraint(3), 0..4), b in proptest::collection::vec(constraint(3), 0..4)) {
            let make = |cs: &[(usize, usize, Raw)]| {
                let mut z = Dbm::universe(3);
                for &(i, j, r) in cs { if !z.constrain(i, j, r) { return None; } }
                let mut z2 = z; z2.scale(4); Some(z2)
            };
            let (Some(za), Some(zb)) = (make(&a), make(&b)) else { return Ok(()) };
            let pieces = za.subtract(&zb);
            for v in valuations(2, 60) {
                let n = pieces.iter().filter(|p| p.contains(&v)).count();
                let want = za.contains(&v) && !zb.contains(&v);
                prop_assert_eq!(n, usize::from(want), "{:?}", v);
            }
        }

        /// Delay, past, reset and free against their definitions on points.
        #[test]
        fn operations_are_exact(cs in proptest::collection::vec(constraint(3), 0..4)) {
            let mut z = Dbm::universe(3);
            for &(i, j, b) in &cs { if !z.constrain(i, j, b) { return Ok(()) } }
            z.scale(2);
            let inside = |z: &Dbm, v: &[i64]| z.contains(v);
            // Points checked in a small box; witnesses searched in a wide one,
            // four times finer (strict chains need points between grid points).
            let mut fine = z.clone();
            fine.scale(4);
            let wide = 0..=160;
            let mut up = z.clone(); up.up();
            let mut down = z.clone(); down.down();
            let mut reset = z.clone(); reset.reset(1);
            let mut free = z.clone(); free.free(2);
            for v in valuations(2, 12) {
                let from_below = (0..=4 * v[1].min(v[2])).any(|d| inside(&fine, &[0, 4 * v[1] - d, 4 * v[2] - d]));
                prop_assert_eq!(up.contains(&v), from_below, "up {:?}", v);
                let to_above = wide.clone().any(|d| inside(&fine, &[0, 4 * v[1] + d, 4 * v[2] + d]));
                prop_assert_eq!(down.contains(&v), to_above, "down {:?}", v);
                let r = v[1] == 0 && wide.clone().any(|w| inside(&fine, &[0, w, 4 * v[2]]));
                prop_assert_eq!(reset.contains(&v), r, "reset {:?}", v);
                let f = wide.clone().any(|w| inside(&fine, &[0, 4 * v[1], w]));
                prop_assert_eq!(free.contains(&v), f, "free {:?}", v);
            }
        }
    }

    /// `true` if some `w` of `z` simulates `v` (`v ≼_LU w`, Behrmann, Bouyer,
    /// Larsen and Pelánek 2006): for every clock, `w` equals `v`, or lies
    /// between the clock's lower bound and `v` (`L < w < v`), or above `v`
    /// where `v` is already above the upper bound (`U < v < w`). No guard
    /// with those bounds tells `v` from `w` in `v`'s favour. The choices are
    /// intervals per clock, so each combination is a zone: `w` exists iff
    /// one of them meets `z` (exact, with no grid).
    fn in_lu_abstraction(z: &Dbm, v: &[i64], lower: &[i64], upper: &[i64]) -> bool {
        let mut zones = vec![z.clone()];
        for x in 1..v.len() {
            let mut next = vec![];
            for zone in &zones {
                let mut choices: Vec<Vec<(usize, usize, Raw)>> = vec![vec![(x, 0, le(v[x])), (0, x, le(-v[x]))]];
                if lower[x] < v[x] {
                    choices.push(vec![(0, x, lt(-lower[x])), (x, 0, lt(v[x]))]);
                }
                if upper[x] < v[x] {
                    choices.push(vec![(0, x, lt(-v[x]))]);
                }
                for c in choices {
                    let mut w = zone.clone();
                    if c.iter().all(|&(i, j, b)| w.constrain(i, j, b)) {
                        next.push(w);
                    }
                }
            }
            zones = next;
        }
        !zones.is_empty()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// `Extra_LU` only adds valuations, and adds only valuations of the LU
        /// abstraction `a_LU(Z) = {v | ∃ w ∈ Z, v ≼_LU w}` (its soundness);
        /// the result is canonical. Zones and bounds are scaled by 4 so that
        /// strict bounds have grid points between them; every point of a box
        /// larger than every constant is tried.
        #[test]
        fn lu_extrapolation_is_between_the_zone_and_its_abstraction(
            cs in proptest::collection::vec(constraint(3), 0..5),
            bounds in proptest::collection::vec((0i64..=3, 0i64..=3), 2),
        ) {
            let mut z = Dbm::universe(3);
            for &(i, j, b) in &cs { if !z.constrain(i, j, b) { return Ok(()) } }
            z.scale(4);
            let lower: Vec<i64> = [0].into_iter().chain(bounds.iter().map(|b| 4 * b.0)).collect();
            let upper: Vec<i64> = [0].into_iter().chain(bounds.iter().map(|b| 4 * b.1)).collect();
            let mut x = z.clone();
            x.extrapolate_lu(&lower, &upper);
            prop_assert!(x.includes(&z));
            let mut again = x.clone();
            prop_assert!(again.close());
            prop_assert_eq!(&again, &x, "canonical");
            for v in valuations(2, 32) {
                if z.contains(&v) {
                    prop_assert!(x.contains(&v), "lost {:?}", v);
                }
                if x.contains(&v) {
                    prop_assert!(
                        in_lu_abstraction(&z, &v, &lower, &upper),
                        "{:?} is in Extra_LU({:?}) but not in its LU abstraction (L {:?}, U {:?})",
                        v, z, lower, upper
                    );
                }
            }
        }

        /// With bounds at least every constant of the zone, extrapolation
        /// changes nothing.
        #[test]
        fn lu_extrapolation_with_large_bounds_is_the_identity(cs in proptest::collection::vec(constraint(3), 0..5)) {
            let mut z = Dbm::universe(3);
            for &(i, j, b) in &cs { if !z.constrain(i, j, b) { return Ok(()) } }
            let mut x = z.clone();
            x.extrapolate_lu(&[0, 12, 12], &[0, 12, 12]);
            prop_assert_eq!(x, z);
        }
    }

    #[test]
    fn extrapolation_only_grows_and_keeps_small_constraints() {
        // 0 <= x - y <= 1, x <= 100: with L = U = 5 the upper bound on x goes.
        let mut z = Dbm::universe(3);
        assert!(z.constrain(1, 2, le(1)) && z.constrain(2, 1, le(0)) && z.constrain(1, 0, le(100)));
        assert!(z.constrain(0, 2, lt(-50)));
        let before = z.clone();
        z.extrapolate_lu(&[0, 5, 5], &[0, 5, 5]);
        assert!(z.includes(&before));
        assert_eq!(z.get(1, 0), INF);
        assert_eq!(z.get(0, 2), lt(-5));
    }
}
