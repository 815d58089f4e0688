//! The pick-and-place case study of the paper (Sec. 6.2, Fig. 8): a policy
//! learned with the spec's robustness as the reward, then tested on 100
//! random episodes.
//!
//! ```text
//! cargo run --release --example pick_and_place [-- --out DIR]
//! ```
//!
//! A small kinematic simulation of the task (`pick_and_place/task.rs`): the
//! end effector moves toward a commanded point at bounded speed, the gripper
//! opens and closes, a grasped cube moves with it; the cube and the target
//! are placed at random in each episode. The spec is
//! `examples/specs/pick_and_place.tbt` (reach the cube and stay near it,
//! close the gripper, bring the cube to the target; distances in metres).
//! During an episode the tree is executed by [`tbt::robustness::Reward`]:
//! the reward of each step is the robustness of the active action leaf on
//! the partial episode, and the policy is told which leaf is active. The
//! policy's eight parameters are learned with the cross-entropy method from
//! the episodes' returns (sums of rewards).
//!
//! Prints the learning curve, one test episode's active leaves over time,
//! and as its last line `success rate: K/100`: the test episodes (cube and
//! target at random, fixed seed) on which the root decides Success under
//! [`tbt::Monitor`]. Pictures, SVG and PNG, go to `--out DIR` (default
//! `target/pick_and_place`): the reward of that episode over time with its
//! active leaves, and the learning curve.

use std::error::Error;
use std::path::PathBuf;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use tbt::Ternary;

#[path = "pick_and_place/plot.rs"]
mod plot;
#[path = "pick_and_place/task.rs"]
mod task;

use task::{Settings, Task, World};

/// The learner's budget: about 8 000 episodes.
const SETTINGS: Settings = Settings { iterations: 25, population: 48, elites: 8, episodes: 6, seed: 7 };
/// The seed of the 100 test episodes (not used in learning).
const TEST_SEED: u64 = 2026;
/// The test episode that is printed and drawn.
const SHOWN: usize = 0;

fn main() -> Result<(), Box<dyn Error>> {
    let out = out_dir()?;
    let task = Task::new();
    println!(
        "learning: {} iterations of {} policies, each on {} random episodes (the same for all in an iteration)",
        SETTINGS.iterations, SETTINGS.population, SETTINGS.episodes
    );
    let (policy, history) = task::learn(&task, SETTINGS, |i, it| {
        println!(
            "  iteration {:>2}: mean return {:>8.2}, elite return {:>8.2}, episodes succeeded {:>5.1} %",
            i + 1,
            it.mean,
            it.elite,
            100.0 * it.success
        );
    });
    let p = &policy.0;
    println!(
        "learned: grasp point cube + ({:+.3}, {:+.3}, {:+.3}) m, approach at {:.0} % speed, close under {:.3} m, \
         carry to target + ({:+.3}, {:+.3}, {:+.3}) m",
        p[0],
        p[1],
        p[2],
        100.0 * (0.5 + p[3]).clamp(0.1, 1.0),
        p[4],
        p[5],
        p[6],
        p[7]
    );

    // Random policies (from the learner's initial distribution) on the same test episodes.
    let mut rng = ChaCha8Rng::seed_from_u64(TEST_SEED);
    let mut policies = ChaCha8Rng::seed_from_u64(TEST_SEED + 1);
    let mut reward = task.reward();
    let random_ok = (0..100)
        .filter(|_| {
            let world = World::random(&mut rng);
            let e = task::run(&task, &mut reward, &task::random_policy(&mut policies), world, true);
            e.verdict == Some(Ternary::Success)
        })
        .count();
    println!("random policies: {random_ok}/100 test episodes succeed");

    let (ok, episodes) = task::test(&task, &policy, 100, TEST_SEED);
    // The shown episode again, with the paper's reward (no bonuses): the
    // same steps, as the shaping does not change how the tree runs.
    let shown = task::run(&task, &mut task.paper_reward(), &policy, episodes[SHOWN].steps[0].world, true);
    print_episode(&task, &shown);
    let mean_steps = episodes.iter().map(|e| e.steps.len()).sum::<usize>() as f64 / episodes.len() as f64;
    println!("test episodes last {mean_steps:.1} steps on average");

    plot::save(&task, &shown, &history, &out)?;
    println!("pictures: {}", out.join("{reward,learning}.{svg,png}").display());
    println!("success rate: {ok}/100");
    Ok(())
}

/// `--out DIR`, default `target/pick_and_place`.
fn out_dir() -> Result<PathBuf, Box<dyn Error>> {
    let mut args = std::env::args().skip(1);
    let mut out = PathBuf::from("target/pick_and_place");
    while let Some(a) = args.next() {
        match a.as_str() {
            "--out" => out = args.next().ok_or("--out needs a directory")?.into(),
            other => return Err(format!("unknown argument `{other}` (usage: pick_and_place [--out DIR])").into()),
        }
    }
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    Ok(out)
}

/// Which leaf was active when, with the reward at the start and end of each stretch.
fn print_episode(task: &Task, episode: &task::Episode) {
    let first = &episode.steps[0].world;
    let p = |v: [f64; 3]| format!("({:.2}, {:.2}, {:.2})", v[0], v[1], v[2]);
    println!("test episode {}: cube at {}, target at {}", SHOWN + 1, p(first.cube), p(first.target));
    let mut start = 0;
    for k in 1..=episode.steps.len() {
        let s = &episode.steps;
        if k == s.len() || s[k].active != s[start].active {
            let name = s[start].active.map_or("(none)", |l| task.leaf_name(l));
            println!(
                "  k = {:>2} .. {:>2}  {:<16} reward {:+.3} -> {:+.3}",
                start,
                k - 1,
                name,
                s[start].reward,
                s[k - 1].reward
            );
            start = k;
        }
    }
    println!(
        "  ended with {:?} at k = {} (return {:.2}); the Monitor's verdict: {:?}",
        episode.outcome,
        episode.steps.len() - 1,
        episode.ret,
        episode.verdict
    );
}
