//! docs/protocol.md says "every example is a real exchange": its method
//! exchanges, sent to a server in order, get the replies it shows (those
//! not cut with `…`; `status` and `auth` aside, whose uptime and token
//! vary).

use crate::common;

use common::TestServer;
use ferret_serve::{Limits, Server};
use serde_json::Value;

#[test]
fn the_protocol_docs_exchanges_are_real() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let doc = std::fs::read_to_string(root.join("docs/protocol.md")).unwrap();
    let methods = &doc[doc.find("\n## Methods").expect("a Methods section")..];
    // EX2: the first code block of the section.
    let block = methods.split("```").nth(1).expect("the EX2 block");
    let ex2 = Value::String(block.trim_start_matches('\n').to_owned()).to_string();
    let lines: Vec<&str> = methods.lines().collect();
    let server = TestServer::start(Server::new(Limits::default()));
    let mut client = server.client();
    let mut compared = 0;
    for (i, line) in lines.iter().enumerate() {
        let Some(request) = line.strip_prefix("→ ") else {
            continue;
        };
        let request: Value = serde_json::from_str(&request.replace("EX2", &ex2))
            .unwrap_or_else(|e| panic!("line {i}: {e}"));
        let method = request["method"].as_str().unwrap_or_default().to_owned();
        if method == "auth" || method == "status" {
            continue;
        }
        let got = client.exchange(request);
        let shown = lines[i + 1]
            .strip_prefix("← ")
            .unwrap_or_else(|| panic!("a reply after line {i}"));
        if shown.contains('…') {
            continue;
        }
        let want: Value = serde_json::from_str(shown).unwrap_or_else(|e| panic!("{shown}: {e}"));
        assert_eq!(got, want, "{method}");
        compared += 1;
    }
    assert!(compared >= 6, "only {compared} exchanges compared");
}
