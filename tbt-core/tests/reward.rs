//! The tree reward (paper Sec. 6.2, SEMANTICS.md 6): which leaf is active,
//! what the reward is, how episodes end, and each shaping choice.

use proptest::collection::vec;
use proptest::prelude::*;
use proptest::sample::select;

use tbt_core::props::Comparison::{Ge, Gt, Le};
use tbt_core::robustness::{self, Outcome, Reward, RewardError, RobustnessMonitor, Shaping, ShapingValue};
use tbt_core::{Formula, Monitor, Node, NodeKind, NodeStatus, ObservationError, Props, Ternary, Tree};

type State = [f64; 3];

fn props() -> Props<State> {
    Props::new()
        .with_comparison("p", |s: &State| s[0], Ge, |_: &State| 0.0)
        .with_comparison("q", |s: &State| s[1], Gt, |_: &State| 0.0)
        .with("r", |s: &State| s[2] > 0.0)
}

fn leaves() -> Vec<Formula> {
    let p = Formula::prop;
    vec![
        Formula::eventually(0.0, 3.0, p("p")).unwrap(),
        Formula::always(0.0, 2.0, p("q")).unwrap(),
        Formula::until(p("p"), 0.0, 4.0, p("q")).unwrap(),
        Formula::eventually(0.0, 4.0, Formula::always(0.0, 1.0, p("p")).unwrap()).unwrap(),
        Formula::eventually(1.0, 2.0, p("q").and(p("r"))).unwrap(),
    ]
}

fn episode() -> impl Strategy<Value = (Vec<Formula>, Vec<State>)> {
    let value = select(vec![-2.0, -1.0, -0.5, 0.0, 0.5, 1.0, 2.0]);
    (vec(select(leaves()), 1..=3), vec([value.clone(), value.clone(), value], 1..=16))
}

/// The start of `node` after the monitor's last step, if it ran.
fn start(status: NodeStatus) -> Option<usize> {
    match status {
        NodeStatus::Idle => None,
        NodeStatus::Running { since } => Some(since),
        NodeStatus::Done { start, .. } | NodeStatus::Halted { start, .. } => Some(start),
    }
}

proptest! {
    /// On a Sequence of action leaves, each step's reward is the active
    /// leaf's robustness at its start on the episode so far (closed, as
    /// rtamt computes it on a partial trace), the active leaf is the one the
    /// tree runs, failure gives a reward `<= 0`, success is the root's, and
    /// the other values of the interval bound it.
    #[test]
    fn reward_follows_the_paper(
        (formulas, states) in episode(),
    ) {
        let tree = std::sync::Arc::new(Tree::new(Node::sequence(formulas.iter().cloned().map(Node::action))).unwrap());
        let mut reward = Reward::new(tree.clone(), props()).unwrap();
        let mut lower = Reward::new(tree.clone(), props()).unwrap().with_shaping(Shaping { value: ShapingValue::Lower, ..Shaping::default() });
        let mut upper = Reward::new(tree.clone(), props()).unwrap().with_shaping(Shaping { value: ShapingValue::Upper, ..Shaping::default() });
        let mut monitor = Monitor::new(tree.clone(), props()).unwrap();
        let times: Vec<f64> = (0..states.len()).map(|k| k as f64).collect();
        for k in 0..states.len() {
            let r = reward.step(times[k], &states[k]).unwrap();
            let lo = lower.step(times[k], &states[k]).unwrap();
            let hi = upper.step(times[k], &states[k]).unwrap();
            let verdict = monitor.step(times[k], &states[k]).unwrap();
            // The active leaf: the running one, else the one deciding at k.
            let running: Vec<_> = tree.ids().filter(|&id| matches!(monitor.status(id), NodeStatus::Running { .. })
                && matches!(tree.node(id).kind(), NodeKind::Action(_))).collect();
            let deciding: Vec<_> = tree.ids().filter(|&id| matches!(monitor.status(id), NodeStatus::Done { at, .. } if at == k)
                && matches!(tree.node(id).kind(), NodeKind::Action(_))).collect();
            let failed = deciding.iter().copied().find(|&id| matches!(monitor.status(id), NodeStatus::Done { value: Ternary::Failure, .. }));
            let want_active = failed.or(running.first().copied()).or(deciding.last().copied());
            prop_assert_eq!(r.active, want_active);
            let active = want_active.expect("a Sequence of actions always has one");
            let NodeKind::Action(f) = tree.node(active).kind() else { unreachable!() };
            let s = start(monitor.status(active)).expect("started");
            let closed = robustness::signal(f, &props(), (s..=k).map(|j| (times[j], &states[j]))).unwrap()[0];
            match r.outcome {
                None => prop_assert_eq!(r.reward, closed),
                Some(Outcome::Failure) => prop_assert_eq!(r.reward, closed.min(0.0)),
                Some(Outcome::Success) => prop_assert_eq!(r.reward, closed),
            }
            prop_assert_eq!(r.outcome == Some(Outcome::Success), verdict.value == Ternary::Success);
            prop_assert_eq!(r.outcome == Some(Outcome::Failure), verdict.value == Ternary::Failure);
            // The interval's bounds, from a fresh monitor of the leaf since its start.
            let mut m = RobustnessMonitor::new(f, props()).unwrap();
            let mut point = None;
            for j in s..=k {
                let d = m.step(times[j], &states[j]).unwrap();
                if d.first == 0 && !d.values.is_empty() { point = Some(d.values[0]); }
            }
            let b = point.map_or_else(|| m.open_bounds().bounds[0], tbt_core::Bounds::point);
            prop_assert_eq!(r.bounds, Some(b));
            if r.outcome != Some(Outcome::Failure) {
                prop_assert_eq!((lo.reward, hi.reward), (b.lo, b.hi));
                prop_assert!(b.lo <= r.reward && r.reward <= b.hi);
            }
            if r.outcome.is_some() {
                prop_assert!(matches!(reward.step(times[k] + 1.0, &states[k]), Err(RewardError::Ended(_))));
                break;
            }
        }
    }
}

/// The pick-and-place spec of the paper (Fig. 8) on a scripted episode.
struct Arm {
    ee: f64,
    cube: f64,
    grip: f64,
    target: f64,
}

fn pick_and_place() -> (Tree, Props<Arm>) {
    let p = Formula::prop;
    let reach = Formula::eventually(0.0, 10.0, Formula::always(0.0, 1.0, p("near")).unwrap()).unwrap();
    let grasp = Formula::eventually(0.0, 5.0, p("closed")).unwrap();
    let place = Formula::eventually(0.0, 10.0, p("placed")).unwrap();
    let tree = Tree::new(Node::sequence([
        Node::action(reach).label("reach"),
        Node::action(grasp).label("grasp"),
        Node::action(place).label("place"),
    ]))
    .unwrap();
    let props = Props::new()
        .with_comparison("near", |a: &Arm| (a.ee - a.cube).abs(), Le, |_: &Arm| 0.05)
        .with_comparison("closed", |a: &Arm| a.grip, Le, |_: &Arm| 0.1)
        .with_comparison("placed", |a: &Arm| (a.cube - a.target).abs(), Le, |_: &Arm| 0.05);
    (tree, props)
}

fn scripted() -> Vec<Arm> {
    let arm = |ee: f64, cube: f64, grip: f64| Arm { ee, cube, grip, target: 1.0 };
    vec![
        arm(0.5, 0.0, 1.0),
        arm(0.25, 0.0, 1.0),
        arm(0.0, 0.0, 1.0),
        arm(0.0, 0.0, 1.0), // reach decided at 3 (always[0,1] from 2)
        arm(0.0, 0.0, 0.5),
        arm(0.0, 0.0, 0.0), // grasp at 5
        arm(0.5, 0.5, 0.0),
        arm(1.0, 1.0, 0.0), // placed at 7
    ]
}

#[test]
fn pick_and_place_episode() {
    let (tree, props) = pick_and_place();
    let (reach, grasp, place) = (tree.find("reach").unwrap(), tree.find("grasp").unwrap(), tree.find("place").unwrap());
    let mut reward = Reward::new(tree, props).unwrap();
    let steps: Vec<_> = scripted().iter().enumerate().map(|(k, a)| reward.step(k as f64, a).unwrap()).collect();
    let active: Vec<_> = steps.iter().map(|s| s.active).collect();
    assert_eq!(active, [reach, reach, reach, grasp, grasp, place, place, place].map(Some));
    // reach at 0: max over the prefix of min over [l, l + 1] of 0.05 - |ee - cube|.
    assert_eq!(steps[0].reward, 0.05 - 0.5);
    assert_eq!(steps[1].reward, 0.05 - 0.25); // closed: position 1 alone in its window
    assert_eq!(steps[2].reward, 0.05); // positive, not decided before t = 3
    // grasp starts at 3, where reach decides; its first value is grip 1.0.
    assert_eq!(steps[3].reward, 0.1 - 1.0);
    assert_eq!(steps[4].reward, 0.1 - 0.5);
    // place starts at 5.
    assert_eq!(steps[5].reward, 0.05 - 1.0);
    assert_eq!(steps[7].outcome, Some(Outcome::Success));
    assert_eq!(steps[7].reward, 0.05);
    assert!(steps[..7].iter().all(|s| s.outcome.is_none()));
    assert!(matches!(reward.step(8.0, &scripted()[0]), Err(RewardError::Ended(Outcome::Success))));
    // Each leaf's robustness at its start: reach from 0, grasp from 3, place from 5.
    let leaves = reward.leaves();
    assert_eq!(
        leaves.iter().map(|l| (l.node, l.start)).collect::<Vec<_>>(),
        [(reach, Some(0)), (grasp, Some(3)), (place, Some(5))]
    );
    // Windows still open: not decided, but their intervals are known.
    assert!(leaves.iter().all(|l| l.rho.is_none()));
    assert_eq!(leaves[2].bounds.map(|b| b.lo), Some(0.05));
    assert_eq!(leaves[1].bounds.map(|b| (b.lo, b.hi)), Some((0.1, f64::INFINITY)));
    // As if each leaf's observations ended at its decision: the reward of
    // its last step (reach saw 0..3, grasp 3..5, place 5..7).
    assert_eq!(leaves.iter().map(|l| l.closed).collect::<Vec<_>>(), [Some(0.05), Some(0.1), Some(0.05)]);
    // A new episode starts from scratch.
    reward.reset();
    assert_eq!(reward.step(0.0, &scripted()[0]).unwrap().active, Some(reach));
}

#[test]
fn shaping_choices() {
    let (tree, props) = pick_and_place();
    let run = |shaping: Shaping| -> Vec<f64> {
        let mut r = Reward::new(tree.clone(), props.clone()).unwrap().with_shaping(shaping);
        scripted().iter().enumerate().map(|(k, a)| r.step(k as f64, a).unwrap().reward).collect()
    };
    let base = run(Shaping::default());
    // Scale multiplies.
    let scaled = run(Shaping { scale: 2.0, ..Shaping::default() });
    assert!(base.iter().zip(&scaled).all(|(b, s)| *s == 2.0 * b));
    // A bonus per leaf that has succeeded: reach from 3 on, grasp from 5 on, place at 7.
    let bonus = run(Shaping { leaf_bonus: 1.0, ..Shaping::default() });
    let counts = [0.0, 0.0, 0.0, 1.0, 1.0, 2.0, 2.0, 3.0];
    for k in 0..8 {
        assert_eq!(bonus[k], base[k] + counts[k], "step {k}");
    }
    let success = run(Shaping { success_bonus: 10.0, ..Shaping::default() });
    assert_eq!(success[7], base[7] + 10.0);
    assert_eq!(&success[..7], &base[..7]);
    let clipped = run(Shaping { clip: Some(0.5), ..Shaping::default() });
    assert!(clipped.iter().zip(&base).all(|(c, b)| *c == b.clamp(-0.5, 0.5)));
    // Lower / upper / middle of the interval: the open eventually of `reach`
    // has hi = +∞, so its middle is its lower bound.
    let lower = run(Shaping { value: ShapingValue::Lower, ..Shaping::default() });
    let upper = run(Shaping { value: ShapingValue::Upper, ..Shaping::default() });
    let middle = run(Shaping { value: ShapingValue::Middle, ..Shaping::default() });
    assert_eq!(upper[0], f64::INFINITY);
    assert_eq!(lower[0], f64::NEG_INFINITY); // always[0,1] from 0 still open
    assert_eq!(middle[0], 0.0);
    assert_eq!(lower[2], 0.05 - 0.25);
    assert_eq!(middle[2], lower[2]);
}

#[test]
fn a_failing_leaf_ends_the_episode_with_a_negative_reward() {
    let p = Formula::prop;
    let tree = Tree::new(Node::selector([
        Node::action(Formula::always(0.0, 2.0, p("p")).unwrap()).label("hold"),
        Node::action(Formula::eventually(0.0, 2.0, p("q")).unwrap()).label("recover"),
    ]))
    .unwrap();
    let hold = tree.find("hold").unwrap();
    let recover = tree.find("recover").unwrap();
    let trace = [[1.0, -1.0, 0.0], [-0.5, -1.0, 0.0], [1.0, 2.0, 0.0]];
    // Default: the failing leaf ends the episode, reward min(ρ, 0) - penalty.
    let mut r = Reward::new(tree.clone(), props())
        .unwrap()
        .with_shaping(Shaping { failure_penalty: 1.0, ..Shaping::default() });
    assert_eq!(r.step(0.0, &trace[0]).unwrap().outcome, None);
    let s = r.step(1.0, &trace[1]).unwrap();
    assert_eq!((s.active, s.outcome, s.reward), (Some(hold), Some(Outcome::Failure), -0.5 - 1.0));
    assert_eq!(r.outcome(), Some(Outcome::Failure));
    // Only the root's decision ends it: the Selector recovers.
    let mut r =
        Reward::new(tree, props()).unwrap().with_shaping(Shaping { end_on_leaf_failure: false, ..Shaping::default() });
    r.step(0.0, &trace[0]).unwrap();
    let s = r.step(1.0, &trace[1]).unwrap();
    assert_eq!((s.active, s.outcome, s.reward), (Some(recover), None, -1.0));
    let s = r.step(2.0, &trace[2]).unwrap();
    assert_eq!((s.active, s.outcome, s.reward), (Some(recover), Some(Outcome::Success), 2.0));
}

#[test]
fn parallel_leaves_give_the_least_and_bad_time_stamps_change_nothing() {
    let p = Formula::prop;
    let tree = Tree::new(Node::parallel(
        2,
        1,
        [
            Node::action(Formula::eventually(0.0, 5.0, p("p")).unwrap()).label("a"),
            Node::action(Formula::eventually(0.0, 5.0, p("q")).unwrap()).label("b"),
        ],
    ))
    .unwrap();
    let b = tree.find("b").unwrap();
    let mut r = Reward::new(tree, props()).unwrap();
    let s = r.step(0.0, &[-0.5, -2.0, 0.0]).unwrap();
    assert_eq!((s.active, s.reward), (Some(b), -2.0));
    assert!(matches!(
        r.step(0.0, &[1.0, 1.0, 0.0]),
        Err(RewardError::Observation(ObservationError::NotIncreasing { .. }))
    ));
    assert_eq!(r.len(), 1);
    let s = r.step(1.0, &[1.0, -1.0, 0.0]).unwrap();
    assert_eq!((s.active, s.reward), (Some(b), -1.0));
    // finish closes the episode: b never succeeded, the Parallel fails.
    let s = r.finish().unwrap();
    assert_eq!((s.outcome, s.active), (Some(Outcome::Failure), Some(b)));
    assert_eq!(s.reward, -1.0);
    assert!(r.finish().is_none());
    let rho: Vec<_> = r.leaves().iter().map(|l| l.rho).collect();
    assert_eq!(rho, [Some(1.0), Some(-1.0)]);
}
