//! The outer logic of the control nodes as automata over `{F, R, S}` (Sec. 5.2
//! of the paper): the input is what the children report, the output the node's
//! status. These are the abstract machines of Table 2 and Lemmas 5.5–5.7 (and
//! of the decorators `Not`, `Retry`, `Repeat`); the network built by
//! [`super::builder`] realises them by wiring leaf automata (Algorithms 1 and 2).
//!
//! A `Timeout` has no letter-driven outer automaton: it reads a clock, and its
//! realisation is the clock test described in [`super::builder`].

use crate::automata::{AssignOp, CmpOp};
use crate::ternary::Ternary::{self, Failure, Running, Success};

/// A transition of an [`OuterAutomaton`]: on `input` in `from`, if the guard
/// holds, apply the update, go to `to` and output `output`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OuterTransition {
    /// The source state.
    pub from: usize,
    /// The letter read.
    pub input: Ternary,
    /// A counter guard `(counter, op, constant)`, if any.
    pub guard: Option<(usize, CmpOp, i64)>,
    /// A counter update `(counter, op, constant)`, if any.
    pub update: Option<(usize, AssignOp, i64)>,
    /// The target state.
    pub to: usize,
    /// The letter written.
    pub output: Ternary,
}

/// A Mealy machine with bounded counters (Def. 3.8 without clocks).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OuterAutomaton {
    /// State names, in order.
    pub states: Vec<String>,
    /// The initial state.
    pub initial: usize,
    /// The accepting success state.
    pub success: usize,
    /// The accepting failure state.
    pub failure: usize,
    /// Counters `(name, largest value)`, all starting at `0`.
    pub counters: Vec<(String, i64)>,
    /// The transitions.
    pub transitions: Vec<OuterTransition>,
}

fn t(from: usize, input: Ternary, to: usize, output: Ternary) -> OuterTransition {
    OuterTransition { from, input, guard: None, update: None, to, output }
}

impl OuterAutomaton {
    /// Table 2: a Sequence of `n >= 1` children: states `q1..qn`, `s`, `f`
    /// (`n + 2`, Lemma 5.5) and `3n` transitions.
    pub fn sequence(n: usize) -> OuterAutomaton {
        Self::chain(n, Success)
    }

    /// Lemma 5.6: a Selector of `n >= 1` children, the Sequence with `S` and
    /// `F` exchanged.
    pub fn selector(n: usize) -> OuterAutomaton {
        Self::chain(n, Failure)
    }

    fn chain(n: usize, cont: Ternary) -> OuterAutomaton {
        let mut states: Vec<String> = (1..=n).map(|i| format!("q{i}")).collect();
        states.extend(["s".to_string(), "f".to_string()]);
        let (s, f) = (n, n + 1);
        let (next_exit, stop_exit) = if cont == Success { (s, f) } else { (f, s) };
        let mut transitions = Vec::new();
        for i in 0..n {
            let (to, out) = if i + 1 < n { (i + 1, Running) } else { (next_exit, cont) };
            // Table 2's columns: F, R, S.
            for input in [Failure, Running, Success] {
                transitions.push(match input {
                    Running => t(i, Running, i, Running),
                    x if x == cont => t(i, x, to, out),
                    x => t(i, x, stop_exit, x),
                });
            }
        }
        OuterAutomaton { states, initial: 0, success: s, failure: f, counters: vec![], transitions }
    }

    /// Lemma 5.7 / Fig. 3c: a Parallel with thresholds `M`, `K`: three states
    /// and the counters `m`, `k`. Its input is the sequence of the children's
    /// decisions in counting order.
    pub fn parallel(m: usize, k: usize) -> OuterAutomaton {
        let (successes, failures) = (m as i64, k as i64);
        let mut transitions = vec![t(0, Running, 0, Running)];
        for (c, threshold, input, exit) in [(0, successes, Success, 1), (1, failures, Failure, 2)] {
            if threshold > 1 {
                transitions.push(OuterTransition {
                    from: 0,
                    input,
                    guard: Some((c, CmpOp::Lt, threshold - 1)),
                    update: Some((c, AssignOp::Add, 1)),
                    to: 0,
                    output: Running,
                });
            }
            transitions.push(OuterTransition {
                from: 0,
                input,
                guard: Some((c, CmpOp::Eq, threshold - 1)),
                update: Some((c, AssignOp::Add, 1)),
                to: exit,
                output: input,
            });
        }
        OuterAutomaton {
            states: vec!["q".into(), "s".into(), "f".into()],
            initial: 0,
            success: 1,
            failure: 2,
            counters: vec![("m".into(), successes), ("k".into(), failures)],
            transitions,
        }
    }

    /// The Parallel without counters (Sec. 5.3): a state `(i, j)` for `i < M`
    /// successes and `j < K` failures seen, plus `s` and `f`: `M·K + 2` states.
    pub fn parallel_explicit(m: usize, k: usize) -> OuterAutomaton {
        let id = |i: usize, j: usize| i * k + j;
        let mut states: Vec<String> = (0..m).flat_map(|i| (0..k).map(move |j| format!("q{i}_{j}"))).collect();
        let (s, f) = (states.len(), states.len() + 1);
        states.extend(["s".to_string(), "f".to_string()]);
        let mut transitions = Vec::new();
        for i in 0..m {
            for j in 0..k {
                let q = id(i, j);
                transitions.push(t(q, Running, q, Running));
                transitions.push(if i + 1 < m {
                    t(q, Success, id(i + 1, j), Running)
                } else {
                    t(q, Success, s, Success)
                });
                transitions.push(if j + 1 < k {
                    t(q, Failure, id(i, j + 1), Running)
                } else {
                    t(q, Failure, f, Failure)
                });
            }
        }
        OuterAutomaton { states, initial: 0, success: s, failure: f, counters: vec![], transitions }
    }

    /// `Not`: three states; `S` and `F` exchanged.
    pub fn not() -> OuterAutomaton {
        OuterAutomaton {
            states: vec!["q".into(), "s".into(), "f".into()],
            initial: 0,
            success: 1,
            failure: 2,
            counters: vec![],
            transitions: vec![t(0, Failure, 1, Success), t(0, Running, 0, Running), t(0, Success, 2, Failure)],
        }
    }

    /// `Retry[n]` (`again = F`) or `Repeat[n]` (`again = S`): three states and
    /// a counter `r` of finished attempts; the input is the sequence of the
    /// attempts' statuses.
    fn restart(n: u64, again: Ternary) -> OuterAutomaton {
        let last = n.saturating_sub(1).min(i64::MAX as u64) as i64;
        let (stop, stop_state, again_state) = if again == Failure { (Success, 1, 2) } else { (Failure, 2, 1) };
        let mut transitions = vec![t(0, Running, 0, Running), t(0, stop, stop_state, stop)];
        if last > 0 {
            transitions.push(OuterTransition {
                from: 0,
                input: again,
                guard: Some((0, CmpOp::Lt, last)),
                update: Some((0, AssignOp::Add, 1)),
                to: 0,
                output: Running,
            });
        }
        transitions.push(OuterTransition {
            from: 0,
            input: again,
            guard: Some((0, CmpOp::Eq, last)),
            update: None,
            to: again_state,
            output: again,
        });
        OuterAutomaton {
            states: vec!["q".into(), "s".into(), "f".into()],
            initial: 0,
            success: 1,
            failure: 2,
            counters: vec![("r".into(), last)],
            transitions,
        }
    }

    /// `Retry[n]`: restarts on `F` until `n` attempts failed.
    pub fn retry(n: u64) -> OuterAutomaton {
        Self::restart(n, Failure)
    }

    /// `Repeat[n]`: restarts on `S` until `n` attempts succeeded.
    pub fn repeat(n: u64) -> OuterAutomaton {
        Self::restart(n, Success)
    }

    /// Reads `word` and returns the last output (`R` for the empty word). The
    /// accepting states are absorbing: once there, the output is their value.
    /// `None` if no transition or more than one is enabled somewhere.
    pub fn run(&self, word: &[Ternary]) -> Option<Ternary> {
        let mut q = self.initial;
        let mut counters = vec![0i64; self.counters.len()];
        let mut out = Running;
        for &a in word {
            if q == self.success || q == self.failure {
                continue;
            }
            let enabled: Vec<&OuterTransition> = self
                .transitions
                .iter()
                .filter(|x| {
                    x.from == q && x.input == a && x.guard.is_none_or(|(c, op, z)| op.holds(counters[c].cmp(&z)))
                })
                .collect();
            let [x] = enabled[..] else { return None };
            if let Some((c, op, z)) = x.update {
                counters[c] = match op {
                    AssignOp::Set => z,
                    AssignOp::Add => counters[c] + z,
                    AssignOp::Sub => counters[c] - z,
                };
            }
            q = x.to;
            out = x.output;
        }
        Some(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every word over `{F, R, S}` of length at most `n`.
    fn words(n: usize) -> Vec<Vec<Ternary>> {
        let mut all = vec![vec![]];
        let mut last = vec![vec![]];
        for _ in 0..n {
            last = last
                .iter()
                .flat_map(|w: &Vec<Ternary>| {
                    Ternary::ALL.into_iter().map(move |a| {
                        let mut v = w.clone();
                        v.push(a);
                        v
                    })
                })
                .collect();
            all.extend(last.clone());
        }
        all
    }

    /// The outer logic read letter by letter: the first letter at which the
    /// count of `hit` reaches `need` (output `hit`) or of `stop` reaches
    /// `need_stop` (output `stop`) decides; `R` before.
    fn first_count(w: &[Ternary], hit: Ternary, need: usize, stop: Ternary, need_stop: usize) -> Ternary {
        let (mut h, mut s) = (0, 0);
        for &a in w {
            if a == hit {
                h += 1;
                if h == need {
                    return hit;
                }
            } else if a == stop {
                s += 1;
                if s == need_stop {
                    return stop;
                }
            }
        }
        Running
    }

    #[test]
    fn sequence_and_selector_realise_equations_2_and_3() {
        for n in 1..5 {
            let seq = OuterAutomaton::sequence(n);
            let sel = OuterAutomaton::selector(n);
            assert_eq!((seq.states.len(), seq.transitions.len()), (n + 2, 3 * n));
            assert_eq!((sel.states.len(), sel.transitions.len()), (n + 2, 3 * n));
            for w in words(6) {
                assert_eq!(seq.run(&w), Some(first_count(&w, Success, n, Failure, 1)), "{w:?}");
                assert_eq!(sel.run(&w), Some(first_count(&w, Failure, n, Success, 1)), "{w:?}");
            }
        }
        // Table 2, row q_N: F -> f / F, R -> q_N / R, S -> s / S.
        let seq = OuterAutomaton::sequence(3);
        let row: Vec<_> = seq.transitions.iter().filter(|x| x.from == 2).map(|x| (x.input, x.to, x.output)).collect();
        assert_eq!(row, [(Failure, 4, Failure), (Running, 2, Running), (Success, 3, Success)]);
    }

    #[test]
    fn parallel_realises_equation_4_with_three_states() {
        for n in 1..5 {
            for m in 1..=n {
                for k in 1..=n - m + 1 {
                    let par = OuterAutomaton::parallel(m, k);
                    let exp = OuterAutomaton::parallel_explicit(m, k);
                    assert_eq!(par.states.len(), 3);
                    assert_eq!(exp.states.len(), m * k + 2);
                    for w in words(6) {
                        // At most N decisions are ever reported.
                        if w.iter().filter(|a| a.is_decided()).count() > n {
                            continue;
                        }
                        let want = first_count(&w, Success, m, Failure, k);
                        assert_eq!(par.run(&w), Some(want), "M={m} K={k} {w:?}");
                        assert_eq!(exp.run(&w), Some(want), "M={m} K={k} {w:?}");
                    }
                }
            }
        }
    }

    #[test]
    fn worst_case_sizes_of_section_5_3() {
        // N = 10: the explicit Parallel needs at most 32 states (M = 5 or 6).
        let worst = |n: usize| (1..=n).map(|m| OuterAutomaton::parallel_explicit(m, n - m + 1).states.len()).max();
        assert_eq!(worst(10), Some(32));
        for n in 1..12 {
            let formula = (1..=n).map(|m| -((m * m) as i64) + ((n + 1) * m) as i64 + 2).max();
            assert_eq!(worst(n).map(|x| x as i64), formula);
        }
    }

    #[test]
    fn decorators() {
        let not = OuterAutomaton::not();
        for w in words(4) {
            assert_eq!(not.run(&w), Some(!first_count(&w, Success, 1, Failure, 1)));
        }
        for n in 1..4u64 {
            let retry = OuterAutomaton::retry(n);
            let repeat = OuterAutomaton::repeat(n);
            assert_eq!(retry.states.len(), 3);
            for w in words(5) {
                assert_eq!(retry.run(&w), Some(first_count(&w, Failure, n as usize, Success, 1)), "{w:?}");
                assert_eq!(repeat.run(&w), Some(first_count(&w, Success, n as usize, Failure, 1)), "{w:?}");
            }
        }
    }
}
