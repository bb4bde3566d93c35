//! The tabulated model's tables kept on disk between runs (an adapter: the CLI, the ROS 2 node
//! and the FMU share it; the core only asks a [`TableStore`]).
//!
//! One file per pad table under `$TILTPAD_TABLE_CACHE`, else `$XDG_CACHE_HOME/tiltpad/tables`,
//! else `~/.cache/tiltpad/tables`, named by the key the core gives (a hash of everything the table
//! depends on). Written to a temporary file and renamed, so that a reader never sees half a
//! table; a file that does not read back as a table is rebuilt.

use std::path::PathBuf;

use crate::dynamics::TableStore;

/// A directory of tables.
pub struct DiskStore {
    dir: Option<PathBuf>,
}

impl DiskStore {
    /// The store at its default place (none if no home directory is known: tables are then
    /// built every run).
    pub fn default_place() -> Self {
        let env = |k: &str| std::env::var_os(k).filter(|v| !v.is_empty()).map(PathBuf::from);
        let dir = env("TILTPAD_TABLE_CACHE")
            .or_else(|| env("XDG_CACHE_HOME").map(|d| d.join("tiltpad/tables")))
            .or_else(|| env("HOME").map(|d| d.join(".cache/tiltpad/tables")));
        DiskStore { dir }
    }

    fn path(&self, key: &str) -> Option<PathBuf> {
        self.dir.as_ref().map(|d| d.join(format!("{key}.table")))
    }
}

impl TableStore for DiskStore {
    fn load(&self, key: &str) -> Option<Vec<u8>> {
        std::fs::read(self.path(key)?).ok()
    }

    fn save(&self, key: &str, bytes: &[u8]) {
        let (Some(dir), Some(path)) = (self.dir.as_ref(), self.path(key)) else { return };
        let tmp = dir.join(format!("{key}.{}.tmp", std::process::id()));
        let written = std::fs::create_dir_all(dir)
            .and_then(|_| std::fs::write(&tmp, bytes))
            .and_then(|_| std::fs::rename(&tmp, &path));
        if let Err(e) = written {
            let _ = std::fs::remove_file(&tmp);
            eprintln!("warning: the film table could not be kept in {}: {e} (it is rebuilt next run)", dir.display());
        }
    }
}
