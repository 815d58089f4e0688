//! The automata simulation over `(times, valuations)` slices, for the tests
//! of the automata (an adapter to the one trace shape of every engine).

use tbt_core::automata::AutomataError;
use tbt_core::{Tree, Verdict};

/// The whole-trace simulation over valuations in [`Tree::props`] order, in the
/// one trace shape of every engine: `(time, &valuation)` with indexed props.
pub fn simulate(t: &Tree, times: &[f64], vals: &[Vec<bool>]) -> Result<Vec<Verdict>, AutomataError> {
    simulate_run(t, times, vals).map(|r| r.verdicts)
}

/// What a whole-trace simulation reports, with the statuses unwrapped.
pub struct Simulated {
    pub verdicts: Vec<Verdict>,
    pub statuses: Vec<tbt_core::NodeStatus>,
    pub finish: Verdict,
    pub finish_statuses: Vec<tbt_core::NodeStatus>,
}

pub fn simulate_run(t: &Tree, times: &[f64], vals: &[Vec<bool>]) -> Result<Simulated, AutomataError> {
    assert_eq!(times.len(), vals.len(), "a test trace has one valuation per time stamp");
    let trace = times.iter().copied().zip(vals.iter().map(Vec::as_slice));
    let run = tbt_core::automata::simulate_run(t, &tbt_core::Props::indexed(t.props()), trace)?;
    Ok(Simulated {
        verdicts: run.verdicts,
        statuses: run.last.status.expect("simulations report statuses"),
        finish: run.finish.verdict,
        finish_statuses: run.finish.status.expect("simulations report statuses"),
    })
}
