//! The JSON-RPC decoder and the connection loop of `ferret serve` on any
//! bytes: split into lines by the server's own bounded reader (lines over
//! 4 KiB are skipped), each line answered as a served connection answers.
//!
//! Invariants: nothing panics, and no request makes the server panic
//! inside (a caught panic would answer -32603: counted as a crash here);
//! every reply is one line of JSON, a JSON-RPC 2.0 response with exactly
//! one of `result` and `error`, an error has an integer `code`, a string
//! `message` and `data.kind`; the connection's sessions are closed at the
//! end (the server counts none).
#![no_main]

use ferret_fuzz::{Tally, check_reply};
use ferret_serve::{Connection, Limits, LineReader, Server};
use libfuzzer_sys::fuzz_target;

static TALLY: Tally = Tally::new("protocol", "got a result (not an error)");

fuzz_target!(|data: &[u8]| {
    let server = Server::new(Limits {
        max_message_bytes: 4096,
        ..Limits::default()
    });
    let mut reader = LineReader::new(data, server.limits().max_message_bytes);
    let mut out = Vec::new();
    Connection::new(&server)
        .serve(&mut reader, &mut out)
        .expect("writing to memory does not fail");
    let text = std::str::from_utf8(&out).expect("replies are UTF-8");
    let mut any_result = false;
    for line in text.lines() {
        any_result |= check_reply(line).is_ok();
    }
    TALLY.count(any_result);
    assert_eq!(server.sessions(), 0, "the connection's sessions closed");
});
