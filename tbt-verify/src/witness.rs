//! From a symbolic path to a concrete timed run with exact delays.
//!
//! The path found by the explorer is a list of transitions. Its zones are
//! recomputed *exactly* (without extrapolation) along the same transitions,
//! with one more clock `τ`, never reset, that reads the global time. An
//! abstract path of the `Extra_LU` zone graph is always realisable by the
//! same transitions (the abstraction is a simulation), so every exact zone is
//! non-empty; an empty one is reported as an internal error.
//!
//! A concrete run is then chosen **backwards**, the textbook way: a point of
//! the last zone; then, for each step back, a point of the earlier zone from
//! which, after a delay, the transition's guard holds and its resets lead to
//! the point already chosen. Every point is chosen with `τ` first, as small
//! as possible, then every other clock as small as possible: a bound `x >= c`
//! gives `c`; a strict `x > c` gives `c` plus one time unit of the spec when
//! that fits, else the middle of the interval. Points are integers in a unit `1/S` of the time
//! unit, `S` a power of two that doubles whenever an interval is too narrow,
//! so times are exact rationals and, with a power-of-two time unit, exact
//! doubles.

use crate::Error;
use crate::dbm::{self, Dbm, INF};
use crate::network::{Discrete, Network, Part, raw_constraints};

/// A concrete run: the time of every transition of the path, as integers in
/// units of `1 / scale` of the time unit.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct TimedRun {
    /// The discrete state before each transition, and after the last one.
    pub discrete: Vec<Discrete>,
    /// When each transition is taken.
    pub times: Vec<i64>,
    /// The denominator of the times (a power of two).
    pub scale: i64,
}

/// One step of the exact forward pass.
struct Step {
    discrete: Discrete,
    active: Vec<u32>,
    /// The zone on arrival (before any delay), over `active` and then `τ`.
    arrival: Dbm,
}

fn constrain_scaled(
    zone: &mut Dbm,
    active: &[u32],
    cs: &[tbt_core::automata::ClockConstraint],
    scale: i64,
) -> Result<bool, Error> {
    for c in cs {
        let x = Network::index_of(active, c.clock.0)?;
        for (i, j, b) in raw_constraints(x, c.op, c.bound * scale) {
            if !zone.constrain(i, j, b) {
                return Ok(false);
            }
        }
    }
    Ok(true)
}

fn invariants_scaled(zone: &mut Dbm, net: &Network, d: &[i64], active: &[u32], scale: i64) -> Result<bool, Error> {
    for (process, &loc) in net.processes.iter().zip(d) {
        let inv = &process.locations[loc as usize].invariant;
        if !constrain_scaled(zone, active, inv, scale)? {
            return Ok(false);
        }
    }
    Ok(true)
}

/// Picks a point of `zone` (scaled by `*scale`): `τ` (the last clock) first,
/// then every other clock in order, each as small as fits. May double
/// `*scale` (and `zone`); `rescale` is told the factor.
fn pick(zone: &mut Dbm, scale: &mut i64, unit: f64, mut rescale: impl FnMut(i64)) -> Result<Vec<i64>, Error> {
    let dim = zone.dim();
    let order: Vec<usize> = std::iter::once(dim - 1).chain(1..dim - 1).collect();
    let mut point = vec![0i64; dim];
    for x in order {
        loop {
            let low = zone.get(0, x);
            let high = zone.get(x, 0);
            let lo = -dbm::constant(low);
            let value = if dbm::is_weak(low) {
                Some(lo)
            } else {
                let fits =
                    |v: i64| high == INF || v < dbm::constant(high) || (v == dbm::constant(high) && dbm::is_weak(high));
                // One time unit of the spec, in the current scale (an integer
                // once the scale is at least the time unit, both powers of two).
                let whole = *scale as f64 / unit;
                let step = if whole >= 1.0 && whole.fract() == 0.0 && whole < 1e15 { whole as i64 } else { *scale };
                if fits(lo + step) {
                    Some(lo + step)
                } else if high != INF && dbm::constant(high) - lo >= 2 {
                    Some(lo + (dbm::constant(high) - lo) / 2)
                } else if fits(dbm::constant(high)) && dbm::constant(high) > lo {
                    Some(dbm::constant(high))
                } else {
                    None
                }
            };
            match value {
                Some(v) => {
                    if !(zone.constrain(x, 0, dbm::le(v)) && zone.constrain(0, x, dbm::le(-v))) {
                        return Err(Error::Internal("a witness point left its zone".into()));
                    }
                    point[x] = v;
                    break;
                }
                None => {
                    zone.scale(2);
                    *scale *= 2;
                    for p in &mut point {
                        *p *= 2;
                    }
                    rescale(2);
                }
            }
        }
    }
    Ok(point)
}

/// The concrete run of `path` from the initial state of `net`.
pub(crate) fn concretize(net: &Network, path: &[Vec<Part>]) -> Result<TimedRun, Error> {
    let unit = net.nta.time_unit;
    let internal = |what: &str| Error::Internal(format!("witness: {what}"));
    // Forward, exactly.
    let init = net.initial()?;
    let d0 = init.discrete.clone();
    let a0 = net.active(&d0);
    let mut arrival = Dbm::zero(a0.len() + 2);
    if !invariants_scaled(&mut arrival, net, &d0, &a0, 1)? {
        return Err(internal("the initial state violates an invariant"));
    }
    let mut steps = vec![Step { discrete: d0, active: a0, arrival }];
    for parts in path {
        let last = steps.last().expect("at least the initial step");
        let mut z = last.arrival.clone();
        if net.can_delay(&last.discrete) {
            z.up();
            invariants_scaled(&mut z, net, &last.discrete, &last.active, 1)?;
        }
        for &part in parts {
            if !constrain_scaled(&mut z, &last.active, &net.edge(&last.discrete, part).clocks, 1)? {
                return Err(internal("a guard of the path cannot hold"));
            }
        }
        let (d, reset) = net.apply(&last.discrete, parts)?;
        let active = net.active(&d);
        let mut map = Network::carry(&last.active, &reset, &active)?;
        map.push(last.active.len() + 1); // τ
        let mut next = z.project(&map);
        if !invariants_scaled(&mut next, net, &d, &active, 1)? {
            return Err(internal("an invariant of the path cannot hold"));
        }
        steps.push(Step { discrete: d, active, arrival: next });
    }
    // Backward.
    // A time unit of ticks larger than 1 (bounds such as 30 have ticks of 2)
    // starts finer, so that whole time units of the spec are points.
    let mut scale = if unit > 1.0 && unit <= 1_048_576.0 && unit.fract() == 0.0 { unit as i64 } else { 1i64 };
    let n = path.len();
    let mut times = vec![0i64; n];
    let mut z = steps[n].arrival.clone();
    z.scale(scale);
    let mut later = pick(&mut z, &mut scale, unit, |_| {})?;
    for i in (0..n).rev() {
        let step = &steps[i];
        let next = &steps[i + 1];
        let tau = step.active.len() + 1;
        let dim = tau + 1;
        times[i] = later[next.active.len() + 1];
        // Where the transition is taken: guards, source invariants, the
        // clocks it keeps equal to their later values, τ equal.
        let mut u = Dbm::universe(dim);
        let mut ok = true;
        for &part in &path[i] {
            ok = ok && constrain_scaled(&mut u, &step.active, &net.edge(&step.discrete, part).clocks, scale)?;
        }
        ok = ok && invariants_scaled(&mut u, net, &step.discrete, &step.active, scale)?;
        let (_, reset) = net.apply(&step.discrete, &path[i])?;
        for (k, c) in next.active.iter().enumerate() {
            if reset.contains(c) {
                continue;
            }
            let x = Network::index_of(&step.active, *c)?;
            let v = later[k + 1];
            ok = ok && u.constrain(x, 0, dbm::le(v)) && u.constrain(0, x, dbm::le(-v));
        }
        let t = later[next.active.len() + 1];
        ok = ok && u.constrain(tau, 0, dbm::le(t)) && u.constrain(0, tau, dbm::le(-t));
        if !ok {
            return Err(internal("no valuation takes a transition of the path"));
        }
        if net.can_delay(&step.discrete) {
            u.down();
        }
        let mut a = step.arrival.clone();
        a.scale(scale);
        if !a.intersect(&u) {
            return Err(internal("no valuation reaches a transition of the path"));
        }
        let mut factor = 1;
        later = pick(&mut a, &mut scale, unit, |f| factor *= f)?;
        if factor > 1 {
            for t in &mut times[i..] {
                *t *= factor;
            }
        }
    }
    let discrete = steps.into_iter().map(|s| s.discrete).collect();
    Ok(TimedRun { discrete, times, scale })
}
