//! Discrete action sets: the papers' motor commands.

use crate::drive::MotorCommand;
use crate::error::{Error, Result};
use somrl_traits::{ActionId, InvalidParameter};

/// A numbered set of motor commands; action i of an agent is command i.
///
/// ```
/// use robot_model::ActionSet;
/// use somrl_traits::ActionId;
/// let vsam = ActionSet::six();
/// assert_eq!(vsam.len(), 6);
/// let a4 = vsam.command(ActionId::new(3))?; // a4 = (-1, -1): straight back
/// assert_eq!((a4.left(), a4.right()), (-1.0, -1.0));
/// assert!(vsam.command(ActionId::new(6)).is_err());
/// # Ok::<(), robot_model::Error>(())
/// ```
///
/// A file holds `{"commands": [..], "names": [..]}`; loading refuses what
/// [`ActionSet::custom`] refuses, and names that are not one per command.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "ActionSetRaw")
)]
pub struct ActionSet {
    commands: Vec<MotorCommand>,
    names: Vec<String>,
}

/// An action set as a file holds it, before the checks (each command is checked as it is read).
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct ActionSetRaw {
    commands: Vec<MotorCommand>,
    names: Vec<String>,
}

#[cfg(feature = "serde")]
impl TryFrom<ActionSetRaw> for ActionSet {
    type Error = Error;
    fn try_from(raw: ActionSetRaw) -> Result<Self> {
        if raw.names.len() != raw.commands.len() {
            return Err(InvalidParameter::new(
                "names",
                raw.names.len() as f64,
                "one name per command",
            )
            .into());
        }
        Self::custom(raw.commands.into_iter().zip(raw.names).collect())
    }
}

impl ActionSet {
    /// The VSAM paper's six actions as (left, right): a1 (1, 1), a2 (1, 0), a3 (-1, 0),
    /// a4 (-1, -1), a5 (0, -1), a6 (0, 1).
    pub fn six() -> Self {
        let c = [
            (1.0, 1.0),
            (1.0, 0.0),
            (-1.0, 0.0),
            (-1.0, -1.0),
            (0.0, -1.0),
            (0.0, 1.0),
        ];
        Self::of_papers(&c, (1..=6).map(|i| format!("a{i}")).collect())
    }

    /// The NXT study's three actions: both motors forward (1, 1); left backward, right stopped
    /// (-1, 0); right backward, left stopped (0, -1).
    pub fn three() -> Self {
        let c = [(1.0, 1.0), (-1.0, 0.0), (0.0, -1.0)];
        let names = ["forward", "left back", "right back"];
        Self::of_papers(&c, names.map(String::from).to_vec())
    }

    /// A paper's set: (left, right) pairs in [-1, 1], one name each (not checked: constants).
    fn of_papers(commands: &[(f64, f64)], names: Vec<String>) -> Self {
        let commands = commands
            .iter()
            .map(|&(left, right)| MotorCommand { left, right })
            .collect();
        Self { commands, names }
    }

    /// A set of your own (at least one command), with names.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `commands` if there are none.
    pub fn custom(commands: Vec<(MotorCommand, String)>) -> Result<Self> {
        if commands.is_empty() {
            return Err(InvalidParameter::new("commands", 0.0, "at least one action").into());
        }
        let (commands, names) = commands.into_iter().unzip();
        Ok(Self { commands, names })
    }

    /// The number of actions.
    pub fn len(&self) -> usize {
        self.commands.len()
    }

    /// Whether the set is empty (never, for a built set).
    pub fn is_empty(&self) -> bool {
        self.commands.is_empty()
    }

    /// The command of `action`.
    ///
    /// # Errors
    ///
    /// [`Error::ActionOutOfRange`] if `action` is not below [`len`](Self::len).
    pub fn command(&self, action: ActionId) -> Result<MotorCommand> {
        self.commands
            .get(action.index())
            .copied()
            .ok_or(Error::ActionOutOfRange {
                action: action.index(),
                n_actions: self.commands.len(),
            })
    }

    /// The name of `action` ("a1", "forward", ...).
    pub fn name(&self, action: ActionId) -> Option<&str> {
        self.names.get(action.index()).map(String::as_str)
    }
}
