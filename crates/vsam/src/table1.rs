//! The VSAM paper's Table 1: for each state, where each action led, and the reward slot.

use crate::{StateActionMap, TransitionModel};
use somrl_traits::{ActionId, StateId};

/// An export of a [`StateActionMap`] in the layout of the paper's Table 1: one row per state,
/// one column per action holding the most frequent next state (blank where the pair was never
/// recorded), and the state's reward slot (blank where the state was never reached).
///
/// ```
/// use vsam::{StateActionMap, Table1};
/// use somrl_traits::{ActionId, StateId, Transition};
/// let mut map = StateActionMap::new(3, 2)?;
/// map.record(&Transition::new(StateId::new(0), ActionId::new(0), 0.0, StateId::new(1), false))?;
/// map.record(&Transition::new(StateId::new(1), ActionId::new(1), -1.0, StateId::new(2), false))?;
/// let t = Table1::from_map(&map, &map.mapped_states(), |s| format!("s{}", s.index()));
/// assert_eq!(t.to_csv(), "state,a1,a2,reward\ns0,s1,,\ns1,,s2,0\ns2,,,-1\n");
/// assert!(t.to_markdown().starts_with("| | a1 | a2 | reward |"));
/// # Ok::<(), vsam::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Table1 {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table1 {
    /// The rows of `states` (in that order), with states written by `label` (the paper writes
    /// SOM units as "row,column") and actions as a1, a2, ...
    pub fn from_map(
        map: &StateActionMap,
        states: &[StateId],
        label: impl Fn(StateId) -> String,
    ) -> Self {
        let n_actions = map.n_actions();
        let mut header = vec![String::new()];
        header.extend((1..=n_actions).map(|a| format!("a{a}")));
        header.push("reward".into());
        let rows = states
            .iter()
            .map(|s| {
                let mut row = vec![label(*s)];
                for a in 0..n_actions {
                    row.push(
                        map.most_frequent_next(*s, ActionId::new(a))
                            .map(&label)
                            .unwrap_or_default(),
                    );
                }
                row.push(map.reward_slot(*s).map(format_reward).unwrap_or_default());
                row
            })
            .collect();
        Self { header, rows }
    }

    /// The rows, each starting with the state's label.
    pub fn rows(&self) -> &[Vec<String>] {
        &self.rows
    }

    /// As a Markdown table.
    pub fn to_markdown(&self) -> String {
        let line = |cells: &[String]| {
            let mut l = String::from("|");
            for c in cells {
                if c.is_empty() {
                    l.push_str(" |");
                } else {
                    l.push_str(&format!(" {c} |"));
                }
            }
            l.push('\n');
            l
        };
        let mut out = line(&self.header);
        out.push_str(&format!("|{}\n", "---|".repeat(self.header.len())));
        for r in &self.rows {
            out.push_str(&line(r));
        }
        out
    }

    /// As CSV (labels containing commas are quoted).
    pub fn to_csv(&self) -> String {
        let field = |s: &String| {
            if s.contains(',') || s.contains('"') {
                format!("\"{}\"", s.replace('"', "\"\""))
            } else {
                s.clone()
            }
        };
        let mut header = self.header.clone();
        header[0] = "state".into();
        let mut out = String::new();
        for r in std::iter::once(&header).chain(&self.rows) {
            out.push_str(&r.iter().map(field).collect::<Vec<_>>().join(","));
            out.push('\n');
        }
        out
    }
}

/// Rewards as the paper prints them: whole numbers without decimals, others to 3 places.
fn format_reward(r: f64) -> String {
    if r.fract() == 0.0 {
        format!("{r:.0}")
    } else {
        format!("{r:.3}")
    }
}
