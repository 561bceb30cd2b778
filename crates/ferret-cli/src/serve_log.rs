//! `ferret serve --log-dir DIR`: each session opened with `log: true` is
//! written as an MCAP session log (docs/logs.md), one file per session.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use ferret_core::{ActionId, Decision, Percept, TraceEvent, Truth};
use ferret_mcap::{LogError, SessionLog};
use ferret_serve::{OpenInfo, SessionLogs, SessionRecorder};

use crate::shown::shown_path;

/// Makes one MCAP log per logged session under a directory.
pub struct McapLogs {
    dir: PathBuf,
}

impl McapLogs {
    /// Logs under `dir`, which must be a directory already (checked here,
    /// so a typo fails at start, not at the first logged session).
    pub fn new(dir: &Path) -> anyhow::Result<McapLogs> {
        if !dir.is_dir() {
            anyhow::bail!("--log-dir {} is not a directory", shown_path(dir));
        }
        Ok(McapLogs {
            dir: dir.to_owned(),
        })
    }

    /// The file of `session`: the process id keeps a restarted server's
    /// `s1` from overwriting the last one's.
    fn path(&self, session: &str) -> PathBuf {
        self.dir
            .join(format!("ferret-{}-{session}.mcap", std::process::id()))
    }
}

impl SessionLogs for McapLogs {
    fn recorder(&self, info: &OpenInfo) -> Result<Box<dyn SessionRecorder>, String> {
        let path = self.path(&info.session);
        let metadata = BTreeMap::from([
            ("session".to_owned(), info.session.clone()),
            ("query".to_owned(), info.query.clone()),
            ("strategy".to_owned(), info.strategy.clone()),
            ("seed".to_owned(), info.seed.to_string()),
            ("domain".to_owned(), info.domain_text.clone()),
        ]);
        let log = SessionLog::create(&path, metadata).map_err(|e| e.to_string())?;
        Ok(Box::new(McapRecorder {
            log: Some(log),
            path,
        }))
    }
}

/// One session's log. The recorder hook has no error path (a log must not
/// fail the robot's search), so the first write error is said once on
/// stderr and the log stops; the search goes on.
struct McapRecorder {
    log: Option<SessionLog<BufWriter<File>>>,
    path: PathBuf,
}

impl McapRecorder {
    fn write(&mut self, f: impl FnOnce(&mut SessionLog<BufWriter<File>>) -> Result<(), LogError>) {
        if let Some(log) = &mut self.log
            && let Err(e) = f(log)
        {
            self.stop(&e);
        }
    }

    fn stop(&mut self, e: &LogError) {
        eprintln!(
            "ferret serve: the session log {} stopped: {e}",
            shown_path(&self.path)
        );
        self.log = None;
    }
}

impl SessionRecorder for McapRecorder {
    fn on_perceive(&mut self, percepts: &[Percept]) {
        self.write(|log| log.perceived(percepts));
    }

    fn on_decision(&mut self, decision: &Decision) {
        self.write(|log| log.decision(decision));
    }

    fn on_report(&mut self, action: ActionId, percepts: &[Percept], result: Option<Truth>) {
        self.write(|log| log.reported(action, percepts, result));
    }

    fn on_records(&mut self, records: &[TraceEvent]) {
        self.write(|log| log.records(records));
    }

    fn on_close(&mut self) {
        if let Some(log) = self.log.take()
            && let Err(e) = log.finish()
        {
            self.stop(&e);
        }
    }
}
