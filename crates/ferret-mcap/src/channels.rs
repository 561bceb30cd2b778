//! The channels of a session log: topics, schemas and message encodings.
//!
//! Scene and log channels use Foxglove's well-known schemas (protobuf, the
//! schema a `FileDescriptorSet` from the `foxglove` crate), so Foxglove's 3D
//! and Log panels show them without configuration; the engine's own records
//! are JSON with a JSON Schema.

use std::collections::BTreeMap;
use std::io::{Seek, Write};

use foxglove::Encode;
use foxglove::messages::{Log, SceneUpdate};
use mcap::records::MessageHeader;

use crate::error::{LogError, LogErrorKind};

/// The map: floor, walls, furniture and sectors (`foxglove.SceneUpdate`).
pub const MAP: &str = "/map";
/// Every object, coloured and labelled by its fate (`foxglove.SceneUpdate`).
pub const OBJECTS: &str = "/objects";
/// The robot and the path it drove (`foxglove.SceneUpdate`).
pub const ROBOT_PATH: &str = "/robot/path";
/// The observation locations, filled once checked (`foxglove.SceneUpdate`).
pub const OBSERVATIONS: &str = "/observations";
/// One message per candidate whenever its P(c) may have changed (JSON).
pub const CANDIDATES: &str = "/candidates";
/// One log message per decision, in words (`foxglove.Log`).
pub const DECISIONS: &str = "/decisions";
/// The engine's trace records, one per event, as its JSON lines (JSON).
pub const ENGINE_RECORDS: &str = "/engine/records";
/// The percepts given to the engine (JSON).
pub const PERCEPTS: &str = "/percepts";

/// Every topic of a session log, in the order the channels are declared.
pub const TOPICS: [&str; 8] = [
    MAP,
    OBJECTS,
    ROBOT_PATH,
    OBSERVATIONS,
    CANDIDATES,
    DECISIONS,
    ENGINE_RECORDS,
    PERCEPTS,
];

/// The JSON Schema of a `/candidates` message.
const CANDIDATE_SCHEMA: &str = r#"{
  "title": "ferret.Candidate",
  "description": "A candidate's P(c) at one moment of the search",
  "type": "object",
  "properties": {
    "object": {"type": "string", "description": "the candidate's object id"},
    "p": {"type": "number", "description": "P(c), Eq. (1) of the paper; for a unique target, its share"},
    "truth": {"type": "string", "enum": ["true", "false", "undecided"]},
    "step": {"type": "integer", "description": "decisions made so far"},
    "observation": {"type": "integer", "description": "checks reported so far (the x-axis of the paper's Figure 3)"}
  },
  "required": ["object", "p", "truth", "step", "observation"]
}"#;

/// The JSON Schema of an `/engine/records` message: ferret-core's
/// `TraceEvent`, tagged by `event`.
const RECORD_SCHEMA: &str = r#"{
  "title": "ferret.TraceEvent",
  "description": "One record of the engine's trace, as in trace.jsonl",
  "type": "object",
  "properties": {
    "event": {"type": "string", "enum": ["perceived", "decided", "checked", "explored", "read"]},
    "step": {"type": "integer"}
  },
  "required": ["event", "step"]
}"#;

/// The JSON Schema of a `/percepts` message.
const PERCEPT_SCHEMA: &str = r#"{
  "title": "ferret.Percepts",
  "description": "The percepts given to the engine in one call (perceive, or a report's results)",
  "type": "object",
  "properties": {
    "step": {"type": "integer"},
    "action": {"type": ["integer", "null"], "description": "the action reported, or null for perceive"},
    "result": {"type": ["string", "null"], "enum": ["true", "false", "undecided", null], "description": "the truth the engine made of a reported check, if known"},
    "percepts": {"type": "array", "items": {"type": "object", "properties": {"kind": {"type": "string"}}, "required": ["kind"]}}
  },
  "required": ["step", "action", "result", "percepts"]
}"#;

/// The declared channels of one MCAP writer.
pub(crate) struct Channels<W: Write + Seek> {
    writer: mcap::Writer<W>,
    ids: BTreeMap<&'static str, u16>,
    sequence: u32,
}

impl<W: Write + Seek> Channels<W> {
    /// Starts the file and declares every channel of [`TOPICS`].
    pub(crate) fn new(out: W, metadata: BTreeMap<String, String>) -> Result<Self, LogError> {
        let options = mcap::WriteOptions::new()
            .compression(Some(mcap::Compression::Zstd))
            .library(format!("ferret-mcap/{}", env!("CARGO_PKG_VERSION")));
        let mut writer = options.create(out)?;
        let scene = proto_schema::<SceneUpdate, W>(&mut writer)?;
        let log = proto_schema::<Log, W>(&mut writer)?;
        let candidate = writer.add_schema(
            "ferret.Candidate",
            "jsonschema",
            CANDIDATE_SCHEMA.as_bytes(),
        )?;
        let record =
            writer.add_schema("ferret.TraceEvent", "jsonschema", RECORD_SCHEMA.as_bytes())?;
        let percept =
            writer.add_schema("ferret.Percepts", "jsonschema", PERCEPT_SCHEMA.as_bytes())?;
        let (proto, json) = (Log::get_message_encoding(), "json".to_owned());
        let none = BTreeMap::new();
        let mut ids = BTreeMap::new();
        for topic in TOPICS {
            let (schema, encoding) = match topic {
                CANDIDATES => (candidate, &json),
                DECISIONS => (log, &proto),
                ENGINE_RECORDS => (record, &json),
                PERCEPTS => (percept, &json),
                _ => (scene, &proto),
            };
            ids.insert(topic, writer.add_channel(schema, topic, encoding, &none)?);
        }
        if !metadata.is_empty() {
            writer.write_metadata(&mcap::records::Metadata {
                name: "ferret.session".to_owned(),
                metadata,
            })?;
        }
        Ok(Channels {
            writer,
            ids,
            sequence: 0,
        })
    }

    /// Writes `data` on `topic` at `log_time` (nanoseconds).
    fn write(&mut self, topic: &'static str, log_time: u64, data: &[u8]) -> Result<(), LogError> {
        let channel_id =
            self.ids.get(topic).copied().ok_or_else(|| {
                LogError::new(LogErrorKind::Encode, format!("no channel {topic}"))
            })?;
        self.sequence = self.sequence.wrapping_add(1);
        let header = MessageHeader {
            channel_id,
            sequence: self.sequence,
            log_time,
            publish_time: log_time,
        };
        Ok(self.writer.write_to_known_channel(&header, data)?)
    }

    /// Writes a message of a Foxglove well-known type.
    pub(crate) fn proto<T: Encode>(
        &mut self,
        topic: &'static str,
        log_time: u64,
        message: &T,
    ) -> Result<(), LogError> {
        let mut data = Vec::new();
        message
            .encode(&mut data)
            .map_err(|e| LogError::new(LogErrorKind::Encode, format!("{topic}: {e}")))?;
        self.write(topic, log_time, &data)
    }

    /// Writes a JSON message.
    pub(crate) fn json(
        &mut self,
        topic: &'static str,
        log_time: u64,
        text: &str,
    ) -> Result<(), LogError> {
        self.write(topic, log_time, text.as_bytes())
    }

    /// Writes the summary and the footer and hands the output back.
    pub(crate) fn finish(mut self) -> Result<W, LogError> {
        self.writer.finish()?;
        Ok(self.writer.into_inner())
    }
}

/// Declares the schema of Foxglove well-known type `T`.
fn proto_schema<T: Encode, W: Write + Seek>(writer: &mut mcap::Writer<W>) -> Result<u16, LogError> {
    let schema = T::get_schema()
        .ok_or_else(|| LogError::new(LogErrorKind::Encode, "a Foxglove type without its schema"))?;
    Ok(writer.add_schema(&schema.name, &schema.encoding, &schema.data)?)
}
