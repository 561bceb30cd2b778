//! `ferret serve`, end to end: over stdio until the input ends, over TCP
//! until SIGTERM (exit 0 both), and refused beyond loopback without a token.

use crate::common;

use std::io::{BufRead, BufReader, Write};
use std::net::TcpStream;
use std::process::{Command, Stdio};

use common::{ferret, stderr};
use serde_json::{Value, json};

const OPEN: &str = r#"{"jsonrpc":"2.0","id":1,"method":"open","params":{"domain":{"bundled":"paper"},"query":"marked-gas-bottle"}}"#;

#[test]
fn serve_stdio_answers_each_line_and_exits_0_when_the_input_ends() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_ferret"))
        .args(["serve", "--stdio"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("ferret runs");
    let mut stdin = child.stdin.take().unwrap();
    writeln!(stdin, "{OPEN}").unwrap();
    writeln!(stdin, r#"{{"jsonrpc":"2.0","id":2,"method":"status"}}"#).unwrap();
    stdin.write_all(b"\xff\n").unwrap();
    drop(stdin);
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    let lines: Vec<Value> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 3);
    assert_eq!(lines[0]["result"]["session"], "s1");
    assert_eq!(lines[1]["result"]["sessions"], 1);
    assert_eq!(lines[2]["error"]["code"], -32700);
}

#[test]
fn serve_listen_stops_gracefully_on_sigterm() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_ferret"))
        .args(["serve", "--listen", "127.0.0.1:0"])
        .stderr(Stdio::piped())
        .spawn()
        .expect("ferret runs");
    let mut err = BufReader::new(child.stderr.take().unwrap());
    let mut first = String::new();
    err.read_line(&mut first).unwrap();
    let addr = first
        .trim()
        .strip_prefix("ferret serve: listening on ")
        .unwrap_or_else(|| panic!("{first}"))
        .to_owned();
    let stream = TcpStream::connect(&addr).unwrap();
    let mut reader = BufReader::new(stream.try_clone().unwrap());
    let mut writer = stream;
    writeln!(writer, "{OPEN}").unwrap();
    let mut line = String::new();
    reader.read_line(&mut line).unwrap();
    let reply: Value = serde_json::from_str(&line).unwrap();
    assert_eq!(reply["result"]["query"], json!("marked-gas-bottle"));
    let killed = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(0), "a graceful exit");
    // The connection was closed by the server.
    line.clear();
    assert_eq!(reader.read_line(&mut line).unwrap_or(0), 0);
}

#[test]
fn serve_beyond_loopback_needs_a_token_file() {
    let o = ferret(&["serve", "--listen", "0.0.0.0:0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--token-file"), "{}", stderr(&o));
    let o = ferret(&["serve"]);
    assert_eq!(o.status.code(), Some(2), "a transport is required");
}

/// `--log-dir`: a session opened with `"log": true` is an MCAP file there
/// once closed, holding one `/decisions` message per decision the server
/// gave (two here: the check, then the answer), gb-1's P over time on
/// `/candidates` (the prior, then 1 once its mark was read: perfect checks,
/// one reading decides), the engine's records although the session asked
/// for no trace, and the session's query in its metadata; a `--log-dir`
/// that is not a directory is refused at start.
#[test]
fn serve_log_dir_writes_each_logged_session_as_mcap() {
    let dir = common::out_dir("serve-log-dir");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_ferret"))
        .args(["serve", "--stdio", "--log-dir", dir.to_str().unwrap()])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("ferret runs");
    let mut stdin = child.stdin.take().unwrap();
    let mut out = BufReader::new(child.stdout.take().unwrap());
    let mut call = |id: u64, method: &str, params: Value| -> Value {
        let line = json!({"jsonrpc": "2.0", "id": id, "method": method, "params": params});
        writeln!(stdin, "{line}").unwrap();
        let mut reply = String::new();
        out.read_line(&mut reply).unwrap();
        let reply: Value = serde_json::from_str(&reply).unwrap();
        assert!(reply.get("error").is_none(), "{method}: {reply}");
        reply["result"].clone()
    };
    let open = call(
        1,
        "open",
        json!({"domain": {"bundled": "paper"}, "query": "marked", "checks": "perfect", "log": true, "trace": false}),
    );
    let s = open["session"].clone();
    let object = json!({"type": "object", "id": "gb-1", "cls": "gas-bottle", "at": [1.0, 2.0]});
    call(2, "perceive", json!({"session": s, "percepts": [object]}));
    let check = call(3, "next_decision", json!({"session": s}));
    assert_eq!(check["kind"], "check");
    let reading = json!({"type": "observation", "feature": check["simple_feature"],
        "args": check["args"], "value": true});
    call(
        4,
        "report",
        json!({"session": s, "action": check["action"], "percepts": [reading]}),
    );
    let found = call(5, "next_decision", json!({"session": s}));
    assert_eq!(found["kind"], "found");
    call(6, "close", json!({"session": s}));
    drop(stdin);
    assert_eq!(child.wait().unwrap().code(), Some(0));

    let files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(files.len(), 1, "{files:?}");
    let bytes = std::fs::read(&files[0]).unwrap();
    assert!(bytes.ends_with(mcap::MAGIC), "the log is finished");
    let decisions = mcap::MessageStream::new(&bytes)
        .unwrap()
        .filter(|m| m.as_ref().unwrap().channel.topic == "/decisions")
        .count();
    assert_eq!(decisions, 2);
    let on = |topic: &str| -> Vec<Value> {
        mcap::MessageStream::new(&bytes)
            .unwrap()
            .map(|m| m.unwrap())
            .filter(|m| m.channel.topic == topic)
            .map(|m| serde_json::from_slice(&m.data).unwrap())
            .collect()
    };
    let p: Vec<(f64, String)> = on("/candidates")
        .iter()
        .map(|c| {
            assert_eq!(c["object"], "gb-1");
            (
                c["p"].as_f64().unwrap(),
                c["truth"].as_str().unwrap().to_owned(),
            )
        })
        .collect();
    let (first, last) = (p.first().unwrap(), p.last().unwrap());
    assert!(
        first.0 > 0.0 && first.0 < 1.0 && first.1 == "undecided",
        "{p:?}"
    );
    assert_eq!(*last, (1.0, "true".to_owned()), "{p:?}");
    let events: Vec<Value> = on("/engine/records")
        .iter()
        .map(|r| r["event"].clone())
        .collect();
    assert!(events.contains(&json!("checked")), "{events:?}");
    let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary");
    let meta = summary
        .metadata_indexes
        .iter()
        .map(|i| mcap::read::metadata(&bytes, i).unwrap())
        .find(|m| m.name == "ferret.session")
        .expect("the session's metadata");
    assert_eq!(meta.metadata["query"], "marked");

    let o = ferret(&["serve", "--stdio", "--log-dir", "no/such/dir"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("no/such/dir"), "{}", stderr(&o));
}
