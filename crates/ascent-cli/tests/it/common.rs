//! Helpers shared by the command-line tests: the binary, its JSON summary, the shipped examples.

use assert_cmd::Command;

/// The `ascent` binary under test.
pub fn ascent() -> Command {
    Command::cargo_bin("ascent").unwrap()
}

/// `ascent ARGS --json`, which must succeed, parsed.
pub fn json(args: &[&str]) -> serde_json::Value {
    let out = ascent().args(args).arg("--json").assert().success();
    json_of(&out)
}

/// The JSON a command printed on stdout.
pub fn json_of(out: &assert_cmd::assert::Assert) -> serde_json::Value {
    serde_json::from_slice(&out.get_output().stdout).unwrap()
}

/// The path of a shipped example scenario.
pub fn example(name: &str) -> String {
    format!("{}/../../examples/{name}", env!("CARGO_MANIFEST_DIR"))
}
