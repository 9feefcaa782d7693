//! The standard library as data: the task signatures of `stdlib/tasks.toml`, embedded in the
//! binary with `include_str!` and extensible with more TOML text (a new task kind needs no
//! compiler change). `serde`/`toml` are named here and nowhere else in the front end.
//!
//! A [`Library`] is built once and passed by reference to the stages that need it
//! (`syntax::parse` binds task clauses to its signatures; `syntax::format` prints by them).

use std::collections::BTreeMap;

use serde::Deserialize;

pub mod tasks;
pub mod typing;

pub use tasks::{Element, Pattern, Slot, SlotKind, TaskSignature};
pub use typing::{Effect, Holds, Requirement, TaskTyping};

/// The embedded `stdlib/tasks.toml`.
pub const STANDARD_TASKS: &str = include_str!("../../../../stdlib/tasks.toml");

/// Why library text could not be loaded. Data only; the CLI renders it.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum LibraryError {
    #[error("{file}: {message}")]
    Toml { file: String, message: String },
    #[error("{file}: {message}")]
    Invalid { file: String, message: String },
}

/// The serde mirror of a whole task file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TaskFile {
    common: Option<tasks::CommonEntry>,
    #[serde(default)]
    task: BTreeMap<String, tasks::TaskEntry>,
}

/// Task signatures by canonical name, with the alias table and the common clauses.
/// Invariant: every key of `spellings` (names and aliases) maps to a key of `tasks`, and no
/// spelling is used twice.
#[derive(Clone, Debug, Default)]
pub struct Library {
    tasks: BTreeMap<String, TaskSignature>,
    spellings: BTreeMap<String, String>,
    common: Pattern,
}

impl Library {
    /// The library of `stdlib/tasks.toml` as embedded in this binary.
    pub fn standard() -> Library {
        let mut library = Library::default();
        // The embedded file is checked by the test `standard_library_loads`; failing here would
        // be a build defect, not a user error.
        library
            .add_toml("stdlib/tasks.toml", STANDARD_TASKS)
            .expect("the embedded stdlib/tasks.toml is valid");
        library
    }

    /// The standard library plus the task tables of `text` (named `file` in errors).
    pub fn standard_with(file: &str, text: &str) -> Result<Library, LibraryError> {
        let mut library = Library::standard();
        library.add_toml(file, text)?;
        Ok(library)
    }

    /// Add the `[task.NAME]` tables (and a `[common]` table, which replaces the current one)
    /// of one TOML text. Nothing is added when any table is invalid.
    pub fn add_toml(&mut self, file: &str, text: &str) -> Result<(), LibraryError> {
        let parsed: TaskFile = toml::from_str(text).map_err(|e| LibraryError::Toml {
            file: file.to_owned(),
            message: e.message().to_owned(),
        })?;
        let invalid = |message: String| LibraryError::Invalid {
            file: file.to_owned(),
            message,
        };
        let mut next = self.clone();
        if let Some(common) = parsed.common {
            next.common = Pattern::parse(&common.syntax)
                .map_err(|e| invalid(format!("[common] syntax: {e}")))?;
        }
        for (name, entry) in parsed.task {
            let signature = TaskSignature::from_entry(&name, entry)
                .map_err(|e| invalid(format!("[task.{name}]: {e}")))?;
            for spelling in std::iter::once(&signature.name).chain(&signature.aliases) {
                if let Some(owner) = next.spellings.get(spelling) {
                    return Err(invalid(format!(
                        "[task.{name}]: `{spelling}` is already the keyword of task `{owner}`"
                    )));
                }
                next.spellings
                    .insert(spelling.clone(), signature.name.clone());
            }
            next.tasks.insert(signature.name.clone(), signature);
        }
        next.check_slot_names().map_err(invalid)?;
        *self = next;
        Ok(())
    }

    fn check_slot_names(&self) -> Result<(), String> {
        for task in self.tasks.values() {
            for slot in task.syntax.slots() {
                if self.common.slots().any(|c| c.name == slot.name) {
                    return Err(format!(
                        "[task.{}]: slot `{}` is also a common clause",
                        task.name, slot.name
                    ));
                }
            }
        }
        Ok(())
    }

    /// The signature for a keyword as written (a canonical name or an alias).
    pub fn task(&self, spelling: &str) -> Option<&TaskSignature> {
        self.spellings.get(spelling).and_then(|n| self.tasks.get(n))
    }

    /// Every accepted task keyword (names and aliases), in alphabetical order.
    pub fn spellings(&self) -> impl Iterator<Item = &str> {
        self.spellings.keys().map(String::as_str)
    }

    /// Every task signature, by canonical name.
    pub fn tasks(&self) -> impl Iterator<Item = &TaskSignature> {
        self.tasks.values()
    }

    /// The clauses every task accepts after its own (`start`, `end`, `laban`, `hand`).
    pub fn common(&self) -> &Pattern {
        &self.common
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn standard_library_loads() {
        let lib = Library::standard();
        for name in [
            "grasp", "ptg11", "ptg12", "stg12", "ptg13", "release", "ptg3", "ptg5", "wipe",
        ] {
            assert!(lib.task(name).is_some(), "{name}");
        }
        assert_eq!(lib.task("stg12").unwrap().name, "ptg12");
        assert_eq!(lib.common().slots().count(), 4);
    }

    #[test]
    fn extra_text_adds_a_task_or_is_rejected_whole() {
        let lib = Library::standard_with(
            "pour.toml",
            "[task.pour]\nsyntax = \"into target:object by angle:angle\"\n",
        )
        .unwrap();
        assert!(lib.task("pour").is_some());

        let dup = "[task.bring]\naliases = [\"stg12\"]\nsyntax = \"via points:points\"\n";
        let err = Library::standard_with("dup.toml", dup).unwrap_err();
        assert!(err
            .to_string()
            .contains("already the keyword of task `ptg12`"));

        let typo = "[task.pour]\nsyntaks = \"x\"\n";
        assert!(matches!(
            Library::standard_with("typo.toml", typo),
            Err(LibraryError::Toml { .. })
        ));

        let clash = "[task.pour]\nsyntax = \"hand hand:length\"\n";
        let err = Library::standard_with("clash.toml", clash).unwrap_err();
        assert!(err.to_string().contains("also a common clause"), "{err}");
    }
}
