//! The examples under `--help` of `ferret` and of each subcommand: the two
//! or three command lines a newcomer needs first. They live here, in one
//! table, so that a test can run every one of them through the parser.

use clap::Command;

/// One example: a command line and what it does.
pub struct Example {
    /// The command line, words separated by spaces (no quoting).
    pub line: &'static str,
    /// What it does, in a few words.
    pub what: &'static str,
}

const fn ex(line: &'static str, what: &'static str) -> Example {
    Example { line, what }
}

/// The examples of each command, by the path of subcommand names that
/// leads to it (empty: `ferret` itself).
pub const EXAMPLES: &[(&[&str], &[Example])] = &[
    (
        &[],
        &[
            ex(
                "ferret",
                "the paper's first experiment, simulated and narrated; figures in ./ferret-out",
            ),
            ex("ferret check domains/paper.fer", "check a domain file"),
            ex(
                "ferret explain --query marked-gas-bottle",
                "what the engine makes of a query of the bundled domain",
            ),
            ex(
                "ferret run ethanol --seed 3",
                "the paper's second experiment, with another seed",
            ),
        ],
    ),
    (
        &["check"],
        &[
            ex("ferret check domains/paper.fer", "check one domain file"),
            ex(
                "ferret check --json domains/paper.fer my-domain.fer",
                "several files, diagnostics as one JSON document",
            ),
        ],
    ),
    (
        &["calibrate"],
        &[
            ex(
                "ferret calibrate runs/ --out sensors.fer",
                "estimate the bundled domain's sensor models from a directory of logs",
            ),
            ex(
                "ferret calibrate --domain my.fer --unlabelled --patch my-calibrated.fer runs/",
                "without labels, writing the domain with the estimates in place",
            ),
            ex(
                "ferret calibrate --unlabelled --unique observed-mark runs/",
                "without labels, from worlds that each hold one marked object",
            ),
        ],
    ),
    (
        &["explain"],
        &[
            ex("ferret explain", "explain the bundled paper domain"),
            ex(
                "ferret explain my-domain.fer --query tea-cup",
                "explain one query of a domain file",
            ),
        ],
    ),
    (
        &["run"],
        &[
            ex(
                "ferret run",
                "the gas-bottles demo (the paper's Figure 3), written to ./ferret-out",
            ),
            ex(
                "ferret run ethanol --seed 3 --strategy ratio --out ethanol-3",
                "another scenario, seed and strategy",
            ),
            ex(
                "ferret run gen-noise:15 --checks bayes --quiet",
                "a generated noisy scenario, the noise-aware engine, summary only",
            ),
            ex(
                "ferret run --mcap gas-bottles.mcap",
                "also a session log that Foxglove opens (docs/logs.md)",
            ),
        ],
    ),
    (
        &["solve"],
        &[
            ex(
                "ferret solve and3.json",
                "exact expected costs of an instance (docs/instances.md)",
            ),
            ex("ferret solve and3.json --json", "the same, as JSON"),
        ],
    ),
    (
        &["eval"],
        &[
            ex(
                "ferret eval --workloads gas-bottles --episodes 20",
                "every strategy on one workload, 20 seeds",
            ),
            ex(
                "ferret eval --workloads depth2,travel --strategies paper,ratio --out results",
                "two strategies on two instance families",
            ),
            ex(
                "ferret eval --shard 0/4 --out shards",
                "the first quarter of a sweep (then `ferret eval merge`)",
            ),
            ex(
                "ferret eval --scenario my-house.toml --strategies paper --episodes 300",
                "your own scenario file (or a directory of them), every seed",
            ),
        ],
    ),
    (
        &["eval", "merge"],
        &[ex(
            "ferret eval merge shards/shard-0-of-4.jsonl shards/shard-1-of-4.jsonl shards/shard-2-of-4.jsonl shards/shard-3-of-4.jsonl --out results",
            "the summary of a sweep run in four shards",
        )],
    ),
    (
        &["serve"],
        &[
            ex(
                "ferret serve --stdio",
                "one connection on stdin / stdout, for a robot process that spawns ferret",
            ),
            ex(
                "ferret serve --listen 127.0.0.1:7347 --max-sessions 64",
                "many clients over TCP on loopback (docs/protocol.md)",
            ),
            ex(
                "ferret serve --stdio --log-dir logs",
                "sessions opened with \"log\": true written as MCAP files under logs/ (docs/logs.md)",
            ),
            ex(
                "ferret serve --listen 0.0.0.0:7347 --token-file token.txt",
                "beyond loopback: every connection must `auth` with the token first",
            ),
        ],
    ),
];

/// `cmd` (the `ferret` command) with the examples under each command's help.
pub fn with_examples(mut cmd: Command) -> Command {
    for (path, examples) in EXAMPLES {
        cmd = under(cmd, path, text(examples));
    }
    cmd
}

/// Sets `help` as the after-help of the subcommand at `path` of `cmd`.
fn under(cmd: Command, path: &[&str], help: String) -> Command {
    match path.split_first() {
        None => cmd.after_help(help),
        Some((first, rest)) => cmd.mut_subcommand(*first, |sub| under(sub, rest, help)),
    }
}

fn text(examples: &[Example]) -> String {
    let mut out = String::from("Examples:");
    for e in examples {
        out += &format!("\n  {}\n      {}", e.line, e.what);
    }
    out
}

#[cfg(test)]
mod tests {
    use clap::{CommandFactory, Parser};

    use super::*;
    use crate::Cli;

    /// Every command under `cmd`, with its path of names.
    fn commands(cmd: &Command, path: Vec<String>, out: &mut Vec<(Vec<String>, Command)>) {
        out.push((path.clone(), cmd.clone()));
        for sub in cmd.get_subcommands().filter(|s| s.get_name() != "help") {
            let mut p = path.clone();
            p.push(sub.get_name().to_owned());
            commands(sub, p, out);
        }
    }

    #[test]
    fn every_command_has_examples_in_its_help() {
        let mut all = Vec::new();
        commands(&with_examples(Cli::command()), Vec::new(), &mut all);
        // ferret, check, calibrate, explain, run, solve, eval, eval merge, serve.
        assert_eq!(
            all.len(),
            9,
            "{:?}",
            all.iter().map(|c| &c.0).collect::<Vec<_>>()
        );
        for (path, mut cmd) in all {
            for help in [cmd.render_help(), cmd.render_long_help()] {
                let help = help.to_string();
                assert!(help.contains("Examples:\n  ferret"), "{path:?}:\n{help}");
            }
        }
    }

    #[test]
    fn every_example_parses_and_belongs_to_its_command() {
        for (path, examples) in EXAMPLES {
            assert!(!examples.is_empty(), "{path:?}");
            for e in *examples {
                let words: Vec<&str> = e.line.split_whitespace().collect();
                assert_eq!(words[0], "ferret", "{}", e.line);
                assert_eq!(&words[1..=path.len()], *path, "{}", e.line);
                if let Err(err) = Cli::try_parse_from(&words) {
                    panic!("{}: {err}", e.line);
                }
            }
        }
    }
}
