//! The pick-and-place task of the paper (Sec. 6.2): a small kinematic
//! simulation, a policy with ten parameters that follows the spec's active
//! leaf, an episode run under the spec's [`Reward`], and the cross-entropy
//! method that learns the policy from the episodes' returns.
//!
//! **The world.** The end effector moves toward the point the policy
//! commands by at most [`SPEED`] per step; the gripper opens or closes by
//! [`GRIP_RATE`] per step. When the closing fingers reach the cube's width
//! ([`CONTACT`]) with the cube between them (within [`CATCH`] of the end
//! effector) the cube is held and moves with the end effector; otherwise the
//! fingers close on nothing. A cube that is not held rests on the table. The
//! cube and the target are placed at random in each episode.
//!
//! **The policy** is told which action leaf of the spec is active (the
//! automaton's state, as in the paper's automata-guided learning) and acts:
//! while `reach_object` runs, it goes at a chosen speed to a grasp point,
//! the cube plus an offset, gripper open; while `grasp_object` runs, it
//! stays there and closes the gripper once the cube is nearer than a
//! threshold; while `move_obj2target` runs, it goes to the target plus an
//! offset, gripper closed. Two offsets, a speed and a threshold: eight
//! numbers, all learned. Nothing in the spec's grasp leaf says where the
//! hand should be (it only asks for a closed gripper): the grasp point is
//! learned from the reach leaf's robustness, and from the successes.
//!
//! **The return** of an episode is the sum of the rewards of
//! [`Reward`] over the spec (the robustness of the active leaf on the
//! partial episode), with two of its documented shaping choices: a bonus of
//! 1 per leaf done, so that starting the next leaf (whose first robustness
//! is low) is not a loss, and a bonus for the root's success, so that a
//! success outweighs any failing episode.
//!
//! **The learner** is the cross-entropy method: sample parameters from a
//! normal distribution, run each on the same few random episodes, refit the
//! distribution to the best (the elites), repeat. No crate is used for the
//! normal samples: the Box–Muller transform over the uniform samples of the
//! seeded generator is four lines.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use tbt::robustness::{Outcome, Reward, Shaping};
use tbt::syntax::{TextSpec, parse_text};
use tbt::{Monitor, NodeId, NodeKind, Props, Ternary};

/// The spec of the paper's Fig. 8.
pub const SPEC: &str = include_str!("../specs/pick_and_place.tbt");

/// The signals of the spec, in the order of a state's [`World::row`].
pub const COLUMNS: [&str; 10] =
    ["ee_x", "ee_y", "ee_z", "cube_x", "cube_y", "cube_z", "gripper", "target_x", "target_y", "target_z"];

/// The largest displacement of the end effector in one step (m).
pub const SPEED: f64 = 0.05;
/// How much the gripper opens or closes in one step (1 is fully open).
pub const GRIP_RATE: f64 = 0.3;
/// The opening at which closing fingers touch a cube between them.
pub const CONTACT: f64 = 0.5;
/// The opening while the cube is held.
pub const HOLDING: f64 = 0.05;
/// How far from the end effector the cube's centre may be for the fingers to catch it (m).
pub const CATCH: f64 = 0.02;
/// Where the end effector starts.
pub const HOME: P3 = [0.3, 0.0, 0.4];
/// The height of the cube's centre on the table (m).
pub const TABLE: f64 = 0.02;
/// Steps after which an episode that has not ended is closed (each leaf
/// decides within 52 steps of its start).
pub const MAX_STEPS: usize = 200;

/// A point or vector in metres.
pub type P3 = [f64; 3];

fn sub(a: P3, b: P3) -> P3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn add(a: P3, b: P3) -> P3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// The Euclidean norm.
pub fn norm(a: P3) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// The state of the world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct World {
    /// The end effector's position.
    pub ee: P3,
    /// The gripper's opening, 0 (closed) to 1 (open).
    pub gripper: f64,
    /// The cube's centre.
    pub cube: P3,
    /// Where the cube must go.
    pub target: P3,
    /// While the cube is held: its position relative to the end effector.
    pub held: Option<P3>,
    /// The fingers closed on nothing (until the gripper opens again).
    pub missed: bool,
}

impl World {
    /// A new episode: the cube somewhere on the table in front of the
    /// robot, the target somewhere above it.
    pub fn random(rng: &mut ChaCha8Rng) -> World {
        let cube = [rng.random_range(0.35..0.65), rng.random_range(-0.25..0.25), TABLE];
        let target = [rng.random_range(0.35..0.65), rng.random_range(-0.25..0.25), rng.random_range(0.05..0.25)];
        World { ee: HOME, gripper: 1.0, cube, target, held: None, missed: false }
    }

    /// The values of [`COLUMNS`].
    pub fn row(&self) -> [f64; 10] {
        let (e, c, t) = (self.ee, self.cube, self.target);
        [e[0], e[1], e[2], c[0], c[1], c[2], self.gripper, t[0], t[1], t[2]]
    }

    /// One time step: the end effector moves toward `command` by at most
    /// `speed` times [`SPEED`] (and not below the height of a cube's centre
    /// on the table: the fingers would touch the table), the gripper closes
    /// or opens.
    pub fn step(&mut self, command: P3, speed: f64, close: bool) {
        let d = sub(command, self.ee);
        let n = norm(d);
        let most = SPEED * speed.clamp(0.0, 1.0);
        let s = if n > most { most / n } else { 1.0 };
        self.ee = add(self.ee, [d[0] * s, d[1] * s, d[2] * s]);
        self.ee[2] = self.ee[2].max(TABLE);
        let before = self.gripper;
        if close {
            let floor = if self.held.is_some() { HOLDING } else { 0.0 };
            self.gripper = (self.gripper - GRIP_RATE).max(floor);
            if self.held.is_none() && !self.missed && before > CONTACT && self.gripper <= CONTACT {
                if norm(sub(self.cube, self.ee)) <= CATCH {
                    self.held = Some(sub(self.cube, self.ee));
                    self.gripper = self.gripper.max(HOLDING);
                } else {
                    self.missed = true;
                }
            }
        } else {
            self.gripper = (self.gripper + GRIP_RATE).min(1.0);
            if self.gripper > CONTACT {
                self.held = None;
                self.missed = false;
            }
        }
        match self.held {
            Some(rel) => self.cube = add(self.ee, rel),
            None => self.cube[2] = TABLE,
        }
    }
}

/// The policy's parameters: the offset from the cube of the point where
/// the hand reaches and grasps (3), the approach speed (1, as a change of the
/// fraction 0.5 of [`SPEED`]), the distance under which the gripper closes
/// (1), and the offset from the target of the point the hand carries the
/// cube to (3).
pub const PARAMETERS: usize = 8;

/// A policy that follows the active leaf (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Policy(pub [f64; PARAMETERS]);

impl Policy {
    /// The command for `world` while the action leaf number `leaf` (in
    /// pre-order, from 0) is active: where to go, at which fraction of
    /// [`SPEED`], and whether to close the gripper.
    pub fn act(&self, world: &World, leaf: Option<usize>) -> (P3, f64, bool) {
        let p = &self.0;
        let grasp_point = add(world.cube, [p[0], p[1], p[2]]);
        match leaf {
            Some(0) => (grasp_point, (0.5 + p[3]).clamp(0.1, 1.0), false),
            Some(1) => {
                let close = norm(sub(world.cube, world.ee)) < p[4] || world.gripper < 1.0;
                (grasp_point, 1.0, close)
            }
            Some(_) => (add(world.target, [p[5], p[6], p[7]]), 1.0, true),
            None => (world.ee, 1.0, world.gripper < 1.0),
        }
    }
}

/// The spec, its propositions over [`COLUMNS`], and its action leaves.
pub struct Task {
    /// The parsed spec.
    pub spec: TextSpec,
    /// Its propositions over a [`World::row`].
    pub props: Props<[f64]>,
    /// The action leaves, in pre-order.
    pub leaves: Vec<NodeId>,
    /// The reward's shaping (see the module docs).
    pub shaping: Shaping,
}

impl Task {
    /// The task of `examples/specs/pick_and_place.tbt`.
    pub fn new() -> Task {
        let spec = parse_text(SPEC).expect("the example spec parses");
        let columns: Vec<String> = COLUMNS.iter().map(|c| c.to_string()).collect();
        let props = spec.bind(&columns).expect("the world has every signal of the spec");
        let tree = spec.tree();
        let leaves = tree.ids().filter(|id| matches!(tree.node(*id).kind(), NodeKind::Action(_))).collect();
        let shaping = Shaping { leaf_bonus: 1.0, success_bonus: 500.0, ..Shaping::default() };
        Task { spec, props, leaves, shaping }
    }

    /// A reward for episodes of this task.
    pub fn reward(&self) -> Reward<[f64]> {
        Reward::new(self.spec.tree().clone(), self.props.clone()).expect("the props bind").with_shaping(self.shaping)
    }

    /// A reward with the default shaping: the paper's reward, the
    /// robustness of the active leaf alone (for showing an episode).
    pub fn paper_reward(&self) -> Reward<[f64]> {
        Reward::new(self.spec.tree().clone(), self.props.clone()).expect("the props bind")
    }

    /// The name of action leaf number `leaf`.
    pub fn leaf_name(&self, leaf: usize) -> &str {
        self.spec.tree().node(self.leaves[leaf]).label().unwrap_or("action")
    }
}

impl Default for Task {
    fn default() -> Task {
        Task::new()
    }
}

/// One step of an episode.
#[derive(Clone, Debug)]
pub struct Step {
    /// The world as observed.
    pub world: World,
    /// The reward.
    pub reward: f64,
    /// The active action leaf (its number in pre-order), if any.
    pub active: Option<usize>,
}

/// An episode: its steps, return and outcome.
#[derive(Clone, Debug)]
pub struct Episode {
    /// Every observation with its reward (kept only when asked for).
    pub steps: Vec<Step>,
    /// The sum of the rewards.
    pub ret: f64,
    /// How the reward ended it.
    pub outcome: Outcome,
    /// The root's verdict under the Monitor (when asked for).
    pub verdict: Option<Ternary>,
}

/// Runs `policy` from `world` until the reward ends the episode. With
/// `record`, keeps every step and runs the tree's [`Monitor`] on the same
/// observations for the root's verdict.
pub fn run(task: &Task, reward: &mut Reward<[f64]>, policy: &Policy, mut world: World, record: bool) -> Episode {
    reward.reset();
    let mut monitor =
        record.then(|| Monitor::new(task.spec.tree().clone(), task.props.clone()).expect("the props bind"));
    let mut steps = Vec::new();
    let mut ret = 0.0;
    for k in 0..MAX_STEPS {
        let t = k as f64;
        let row = world.row();
        let step = reward.step(t, &row).expect("time stamps increase, and no step follows the end");
        if let Some(m) = &mut monitor {
            m.step(t, &row[..]).expect("time stamps increase");
        }
        let active = step.active.and_then(|id| task.leaves.iter().position(|l| *l == id));
        ret += step.reward;
        if record {
            steps.push(Step { world, reward: step.reward, active });
        }
        if let Some(outcome) = step.outcome {
            return Episode { steps, ret, outcome, verdict: monitor.map(|m| m.verdict().value) };
        }
        let (command, speed, close) = policy.act(&world, active);
        world.step(command, speed, close);
    }
    // Not reached with this spec (every leaf decides within 52 steps).
    let last = reward.finish().expect("the episode has observations and has not ended");
    ret += last.reward;
    let verdict = monitor.map(|mut m| {
        m.finish();
        m.verdict().value
    });
    Episode { steps, ret, outcome: last.outcome.unwrap_or(Outcome::Failure), verdict }
}

/// One iteration of the learner.
#[derive(Clone, Debug)]
pub struct Iteration {
    /// The mean return of the population.
    pub mean: f64,
    /// The mean return of the elites.
    pub elite: f64,
    /// The share of the population's episodes that succeeded.
    pub success: f64,
}

/// How long the learner runs.
#[derive(Clone, Copy, Debug)]
pub struct Settings {
    /// Iterations.
    pub iterations: usize,
    /// Parameters sampled per iteration.
    pub population: usize,
    /// The best of them, to which the distribution is refit.
    pub elites: usize,
    /// Random episodes each sample is run on (the same for all samples of an iteration).
    pub episodes: usize,
    /// The seed of the generator.
    pub seed: u64,
}

/// The initial distribution's spread: every parameter is drawn from
/// `N(0, INITIAL_SPREAD²)` (the random policies).
pub const INITIAL_SPREAD: f64 = 0.1;

/// The least spread kept while refitting, so that the search never stops.
const LEAST_SPREAD: f64 = 0.002;

/// The spread added to the elites' at the first iteration.
const EXTRA_SPREAD: f64 = 0.03;

/// A standard normal sample (Box–Muller).
fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let u: f64 = 1.0 - rng.random::<f64>(); // in (0, 1]
    let v: f64 = rng.random::<f64>();
    (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
}

/// A policy drawn from the initial distribution.
pub fn random_policy(rng: &mut ChaCha8Rng) -> Policy {
    Policy(std::array::from_fn(|_| INITIAL_SPREAD * normal(rng)))
}

/// Learns a policy with the cross-entropy method; returns the final mean
/// and the account of every iteration.
pub fn learn(task: &Task, settings: Settings, mut report: impl FnMut(usize, &Iteration)) -> (Policy, Vec<Iteration>) {
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    let mut reward = task.reward();
    let mut mean = [0.0; PARAMETERS];
    let mut spread = [INITIAL_SPREAD; PARAMETERS];
    let mut history = Vec::with_capacity(settings.iterations);
    for i in 0..settings.iterations {
        let worlds: Vec<World> = (0..settings.episodes).map(|_| World::random(&mut rng)).collect();
        let mut scored: Vec<(f64, Policy)> = Vec::with_capacity(settings.population);
        let mut successes = 0usize;
        for _ in 0..settings.population {
            let policy = Policy(std::array::from_fn(|j| mean[j] + spread[j] * normal(&mut rng)));
            let mut total = 0.0;
            for w in &worlds {
                let e = run(task, &mut reward, &policy, *w, false);
                total += e.ret;
                successes += usize::from(e.outcome == Outcome::Success);
            }
            scored.push((total / settings.episodes as f64, policy));
        }
        scored.sort_by(|a, b| b.0.total_cmp(&a.0));
        let elites = &scored[..settings.elites];
        // Extra noise, shrinking to nothing at 80 % of the iterations, keeps
        // the search from settling too early (Szita and Lőrincz's noisy CEM).
        let extra = EXTRA_SPREAD * (1.0 - i as f64 / (0.8 * settings.iterations as f64)).max(0.0);
        for j in 0..PARAMETERS {
            let m = elites.iter().map(|(_, p)| p.0[j]).sum::<f64>() / elites.len() as f64;
            let var = elites.iter().map(|(_, p)| (p.0[j] - m).powi(2)).sum::<f64>() / elites.len() as f64;
            mean[j] = m;
            spread[j] = (var + extra * extra).sqrt().max(LEAST_SPREAD);
        }
        let it = Iteration {
            mean: scored.iter().map(|s| s.0).sum::<f64>() / scored.len() as f64,
            elite: elites.iter().map(|s| s.0).sum::<f64>() / elites.len() as f64,
            success: successes as f64 / (settings.population * settings.episodes) as f64,
        };
        report(i, &it);
        history.push(it);
    }
    (Policy(mean), history)
}

/// The root's verdict under the Monitor on `count` random episodes drawn
/// from `seed`: how many succeeded, and the episodes (recorded).
pub fn test(task: &Task, policy: &Policy, count: usize, seed: u64) -> (usize, Vec<Episode>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut reward = task.reward();
    let episodes: Vec<Episode> =
        (0..count).map(|_| run(task, &mut reward, policy, World::random(&mut rng), true)).collect();
    let ok = episodes.iter().filter(|e| e.verdict == Some(Ternary::Success)).count();
    (ok, episodes)
}
