//! One session: one search, i.e. one engine built from `open`'s params
//! (domain, query, seed, strategy, checks, target, engine keys), with what
//! the server keeps beside it (its recorder, when it was last used, the
//! objects it knows).

use std::collections::HashSet;
use std::sync::Arc;

use ferret_core::{Engine, EngineConfig, EngineError, Percept};
use ferret_lang::Domain;
use ferret_sim::EngineSettings;

use crate::domains::{Checked, DomainCache};
use crate::messages::{DomainSource, OpenParams};
use crate::recorder::{OpenInfo, SessionLogs, SessionRecorder};
use crate::records::TraceRecords;
use crate::rpc::{ErrorKind, RpcError};

/// A served search.
pub struct Session {
    /// The engine.
    pub engine: Engine,
    /// Its log, when opened with `log: true`.
    pub recorder: Option<Box<dyn SessionRecorder>>,
    /// When it was last touched, by the server's clock (ms).
    pub last_ms: u64,
    /// The ids of the objects it has perceived (for `max_candidates`).
    pub known: HashSet<String>,
    /// The query, printed.
    pub query_text: String,
    /// `bayes` or `perfect`.
    pub checks: &'static str,
    /// `independent` or `unique`.
    pub target: &'static str,
    /// The records kept for `trace`, when opened with `trace: true`.
    pub records: Option<TraceRecords>,
}

/// A config error about `setting`.
pub fn config_error(setting: &str, message: impl Into<String>) -> RpcError {
    RpcError::new(ErrorKind::Config, message).with("setting", setting)
}

/// The protocol's error for an engine refusal.
pub fn engine_error(e: &EngineError) -> RpcError {
    RpcError::new(ErrorKind::Engine, e.to_string())
        .with("engine_kind", e.kind().name())
        .with("percept_index", e.percept_index())
        .with("action", e.action().map(|a| a.0))
}

/// The checked domain `source` names, from `cache` or parsed and checked
/// (and kept there).
fn domain(source: &DomainSource, cache: &DomainCache) -> Result<Checked, RpcError> {
    let (text, file) = match source {
        DomainSource::Text { text } => (text.as_str(), "<domain text>"),
        DomainSource::Bundled { bundled } if bundled == "paper" => {
            (ferret_sim::PAPER_DOMAIN, "paper.fer")
        }
        DomainSource::Bundled { bundled } => {
            return Err(config_error(
                "domain",
                format!("no bundled domain `{bundled}`; bundled: paper"),
            ));
        }
    };
    cache.get_or_check(text, |text| match Domain::parse(&text) {
        Ok(d) => Ok(Checked {
            queries: Arc::new(printed_queries(&text)),
            domain: Arc::new(d),
            text,
        }),
        Err(diags) => Err(refusal(file, &text, &diags)),
    })
}

/// The error for a domain that does not check: its diagnostics, listed
/// and rendered.
fn refusal(file: &str, text: &str, diags: &[ferret_lang::Diagnostic]) -> RpcError {
    let source = ferret_lang::SourceText::new(file, text);
    let rendered: String = diags.iter().map(|d| source.render(d)).collect();
    let list: Vec<serde_json::Value> = diags
        .iter()
        .map(|d| {
            let (line, column) = source.line_col(d.span.start);
            serde_json::json!({
                "line": line,
                "column": column,
                "message": d.message,
                "severity": match d.severity {
                    ferret_lang::Severity::Error => "error",
                    ferret_lang::Severity::Warning => "warning",
                },
                "code": d.kind.code(),
            })
        })
        .collect();
    let first = list
        .first()
        .and_then(|d| d["message"].as_str())
        .unwrap_or("")
        .to_owned();
    RpcError::new(
        ErrorKind::Domain,
        format!(
            "the domain does not check ({} problem(s)); first: {first}",
            list.len()
        ),
    )
    .with("diagnostics", list)
    .with("rendered", rendered.trim_end())
}

/// Each query of the domain's text as `name = find(...)`.
fn printed_queries(text: &str) -> Vec<(String, String)> {
    let Ok(file) = ferret_lang::parse(text) else {
        return Vec::new();
    };
    file.items
        .into_iter()
        .filter_map(|item| match item {
            ferret_lang::ast::Item::Query(q) => {
                let name = q.name.text.to_string();
                let printed = format!("{name} = {}", ferret_lang::print_query(&q.query));
                Some((name, printed))
            }
            _ => None,
        })
        .collect()
}

/// The engine settings `engine` gives on top of `base`, read as `ferret
/// run --engine KEY=VALUE` reads them.
fn engine_settings(
    base: EngineConfig,
    engine: &std::collections::BTreeMap<String, serde_json::Number>,
) -> Result<EngineConfig, RpcError> {
    if engine.is_empty() {
        return Ok(base);
    }
    if engine.contains_key("max-decisions") {
        return Err(config_error(
            "engine",
            "engine key `max-decisions` bounds a simulated episode; a served session has none (count decisions in the client)",
        ));
    }
    let pairs: Vec<String> = engine.iter().map(|(k, v)| format!("{k}={v}")).collect();
    let lines = ferret_eval::harness::engine_assignments(&pairs)
        .map_err(|e| config_error("engine", e.message().to_owned()))?;
    let settings = EngineSettings {
        config: base,
        ..EngineSettings::default()
    };
    ferret_sim::override_engine(&settings, &lines, "engine")
        .map(|s| s.config)
        .map_err(|e| config_error("engine", format!("engine: {}", e.message)))
}

/// Everything `open` needs from the server.
pub struct OpenContext<'a> {
    /// The session's handle.
    pub id: String,
    /// The server's recorder factory, if it has one.
    pub logs: Option<&'a dyn SessionLogs>,
    /// Now, by the server's clock.
    pub now_ms: u64,
    /// [`crate::Limits::max_trace_records`].
    pub max_trace_records: usize,
    /// The server's checked domains.
    pub domains: &'a DomainCache,
}

impl Session {
    /// The session `params` describe, or why it cannot be opened.
    pub fn open(params: &OpenParams, cx: OpenContext<'_>) -> Result<Session, RpcError> {
        if params.log && cx.logs.is_none() {
            return Err(config_error("log", "session logs need --log-dir"));
        }
        let checked = domain(&params.domain, cx.domains)?;
        let domain = checked.domain.clone();
        let Some(query) = domain.query(&params.query).cloned() else {
            let names: Vec<&str> = domain.queries().iter().map(|q| q.name()).collect();
            return Err(config_error(
                "query",
                format!(
                    "the domain declares no query `{}`; declared: {}",
                    params.query,
                    names.join(", ")
                ),
            ));
        };
        let strategy = match params.strategy.as_deref() {
            None => None,
            Some(name) => match ferret_eval::harness::engine_strategy(name) {
                Some(s) => Some((s.make)()),
                None => {
                    let known = ferret_eval::harness::engine_strategy_names();
                    return Err(config_error(
                        "strategy",
                        format!("unknown strategy `{name}`; known: {}", known.join(", ")),
                    ));
                }
            },
        };
        let check_mode =
            ferret_eval::harness::parse_checks(params.checks.as_deref().unwrap_or("bayes"))
                .map_err(|e| config_error("checks", e.message().to_owned()))?;
        let target = match &params.target {
            None => None,
            Some(t) => ferret_eval::harness::parse_target(t)
                .map_err(|e| config_error("target", e.message().to_owned()))?,
        };
        let base = EngineConfig {
            check_mode,
            target,
            // The log draws each candidate's P from the trace.
            record_trace: params.trace || params.log,
            trace_all_candidates: false,
            ..EngineConfig::default()
        };
        let config = engine_settings(base, &params.engine)?;
        let target_model = config.target.unwrap_or(domain.target());
        let mut builder = Engine::builder(domain, query)
            .seed(params.seed)
            .config(config);
        if let Some(strategy) = strategy {
            builder = builder.boxed_strategy(strategy);
        }
        let engine = builder.try_build().map_err(|e| {
            config_error("engine", format!("the engine refuses the settings: {e}"))
                .with("engine_kind", e.kind().name())
        })?;
        let info = OpenInfo {
            session: cx.id,
            domain_text: checked.text.to_string(),
            query: params.query.clone(),
            strategy: engine.strategy_name().to_owned(),
            seed: params.seed,
        };
        let recorder = match (params.log, cx.logs) {
            (true, Some(logs)) => {
                let mut r = logs.recorder(&info).map_err(|why| {
                    config_error("log", format!("the session log cannot be opened: {why}"))
                })?;
                r.on_open(&info);
                Some(r)
            }
            _ => None,
        };
        Ok(Session {
            query_text: checked.printed(&params.query),
            checks: ferret_eval::harness::checks_name(check_mode),
            target: match target_model {
                ferret_lang::model::TargetModel::Independent => "independent",
                ferret_lang::model::TargetModel::Unique => "unique",
            },
            engine,
            recorder,
            last_ms: cx.now_ms,
            known: HashSet::new(),
            records: params
                .trace
                .then(|| TraceRecords::new(cx.max_trace_records)),
        })
    }

    /// Moves the records the last engine call made to the recorder and to
    /// the records kept for `trace`: the engine holds none between calls.
    pub fn take_records(&mut self) {
        if !self.engine.config().record_trace {
            return;
        }
        let events = self.engine.take_trace();
        if let Some(r) = &mut self.recorder {
            r.on_records(&events);
        }
        if let Some(kept) = &mut self.records {
            kept.extend(events);
        }
    }

    /// The object ids of `percepts` this session does not know yet.
    pub fn new_objects<'p>(&self, percepts: &'p [Percept]) -> HashSet<&'p str> {
        percepts
            .iter()
            .filter_map(|p| match p {
                Percept::Object(o) if !self.known.contains(&o.id) => Some(o.id.as_str()),
                _ => None,
            })
            .collect()
    }

    /// Records that `percepts` were applied.
    pub fn learn(&mut self, percepts: &[Percept]) {
        for p in percepts {
            if let Percept::Object(o) = p {
                self.known.insert(o.id.clone());
            }
        }
    }

    /// Tells the recorder the session is closed.
    pub fn close(mut self) {
        if let Some(r) = &mut self.recorder {
            r.on_close();
        }
    }
}
