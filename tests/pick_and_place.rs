//! The pick-and-place case study (`examples/pick_and_place.rs`) in short:
//! the same simulation, reward and learner, a few iterations.

#[path = "../examples/pick_and_place/task.rs"]
#[allow(dead_code)]
mod task;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use task::{CATCH, Policy, SPEED, Settings, Task, World};
use tbt::Ternary;
use tbt::robustness::Outcome;

fn world(seed: u64) -> World {
    World::random(&mut ChaCha8Rng::seed_from_u64(seed))
}

#[test]
fn a_short_learning_beats_random_policies() {
    let task = Task::new();
    let settings = Settings { iterations: 18, population: 32, elites: 6, episodes: 3, seed: 11 };
    let (policy, history) = task::learn(&task, settings, |_, _| {});
    assert!(history.last().unwrap().elite > history[0].elite + 100.0, "{history:?}");
    let (learned, episodes) = task::test(&task, &policy, 40, 99);
    let mut worlds = ChaCha8Rng::seed_from_u64(99);
    let mut policies = ChaCha8Rng::seed_from_u64(5);
    let mut reward = task.reward();
    let random = (0..40)
        .filter(|_| {
            let e =
                task::run(&task, &mut reward, &task::random_policy(&mut policies), World::random(&mut worlds), true);
            e.verdict == Some(Ternary::Success)
        })
        .count();
    assert!(random <= 2 && learned > random + 10, "learned {learned}/40, random {random}/40");
    for e in &episodes {
        // The reward ends the episode where the Monitor's root decides.
        let want = if e.outcome == Outcome::Success { Ternary::Success } else { Ternary::Failure };
        assert_eq!(e.verdict, Some(want));
        if e.outcome == Outcome::Success {
            // The active leaf advances in order: reach, grasp, move.
            let active: Vec<usize> = e.steps.iter().map(|s| s.active.unwrap()).collect();
            assert!(active.windows(2).all(|w| w[0] <= w[1] && w[1] <= w[0] + 1), "{active:?}");
            assert_eq!((active[0], *active.last().unwrap()), (0, 2));
            // The cube ends within 5 cm of the target.
            let last = e.steps.last().unwrap().world;
            assert!(task::norm([0, 1, 2].map(|i| last.cube[i] - last.target[i])) <= 0.05);
        }
    }
}

#[test]
fn a_failing_leaf_makes_the_reward_negative_and_ends_the_episode() {
    let task = Task::new();
    // Reaches the cube, but never closes the gripper: grasp_object fails
    // when its 50 steps are over.
    let never_close = Policy([0.0, 0.0, 0.0, 0.5, -1.0, 0.0, 0.0, 0.0]);
    let e = task::run(&task, &mut task.paper_reward(), &never_close, world(3), true);
    assert_eq!((e.outcome, e.verdict), (Outcome::Failure, Some(Ternary::Failure)));
    let last = e.steps.last().unwrap();
    assert_eq!(last.active, Some(1));
    // 0.1 - opening, the gripper wide open.
    assert_eq!(last.reward, 0.1 - 1.0);
    let grasp_start = e.steps.iter().position(|s| s.active == Some(1)).unwrap();
    assert_eq!(e.steps.len() - 1 - grasp_start, 50);
    // While reaching, the reward rose to the hover's robustness, 5 cm.
    assert!(e.steps[..grasp_start].iter().all(|s| s.active == Some(0)));
    assert!((e.steps[grasp_start - 1].reward - 0.05).abs() < 1e-9);
    assert!(e.steps[0].reward < 0.0);
}

#[test]
fn the_world_moves_at_bounded_speed_and_carries_a_held_cube() {
    let mut w = world(1);
    let cube = w.cube;
    // Far command: one step of SPEED.
    let before = w.ee;
    w.step([10.0, 0.0, 0.4], 1.0, false);
    assert!((task::norm([0, 1, 2].map(|i| w.ee[i] - before[i])) - SPEED).abs() < 1e-12);
    // Go to the cube, close: held once the fingers reach it.
    for _ in 0..40 {
        w.step(cube, 1.0, false);
    }
    let gap = |a: [f64; 3], b: [f64; 3]| task::norm([0, 1, 2].map(|i| a[i] - b[i]));
    assert!(gap(w.ee, cube) < 1e-12);
    w.step(cube, 1.0, true);
    assert!(w.held.is_none());
    // The fingers reach the cube at the second step of closing.
    w.step(cube, 1.0, true);
    assert!(w.held.is_some() && w.gripper > 0.1);
    // Carried: the cube follows the end effector; the gripper closes on it.
    w.step([0.5, 0.0, 0.3], 1.0, true);
    assert!(gap(w.cube, w.ee) < 1e-12 && gap(w.cube, cube) > 0.04);
    assert!(w.gripper <= 0.1);
    // Closing a cube's width away from it catches nothing.
    let mut w = world(1);
    let beside = [w.cube[0] + 2.0 * CATCH, w.cube[1], w.cube[2]];
    for _ in 0..40 {
        w.step(beside, 1.0, false);
    }
    for _ in 0..4 {
        w.step(beside, 1.0, true);
    }
    assert!(w.held.is_none() && w.missed && w.gripper == 0.0);
}
